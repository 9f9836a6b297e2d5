//! A simulated leak probe on a digital input: a scenario trips it, the firmware's
//! `LeakDetector` reads the pin.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use auv_drivers::leak::ActiveLevel;
use embedded_hal::digital::{ErrorKind, ErrorType, InputPin};

/// Both ends of the probe's pin (clones share the state).
#[derive(Clone, Debug)]
pub struct SimLeakPin {
    wet: Arc<AtomicBool>,
    active: ActiveLevel,
}

impl SimLeakPin {
    /// A dry probe whose output is `active` when wet.
    pub fn new(active: ActiveLevel) -> Self {
        Self {
            wet: Arc::new(AtomicBool::new(false)),
            active,
        }
    }

    /// The simulator's end: water reaches the probe (`true`) or it dries (`false`).
    pub fn set_wet(&self, wet: bool) {
        self.wet.store(wet, Ordering::Relaxed);
    }

    fn high(&self) -> bool {
        let wet = self.wet.load(Ordering::Relaxed);
        match self.active {
            ActiveLevel::High => wet,
            ActiveLevel::Low => !wet,
        }
    }
}

impl ErrorType for SimLeakPin {
    type Error = ErrorKind;
}

impl InputPin for SimLeakPin {
    fn is_high(&mut self) -> Result<bool, Self::Error> {
        Ok(self.high())
    }

    fn is_low(&mut self) -> Result<bool, Self::Error> {
        Ok(!self.high())
    }
}

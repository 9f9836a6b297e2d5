//! Simulated on-board peripherals behind the embedded-hal 1.0 traits the drivers take
//! (`auv-drivers`): the same driver code reads them on the host as reads the chips on a
//! board.
//!
//! Each device has two ends: the firmware's end implements the trait (`I2c`, `DelayNs`,
//! `SetDutyCycle`, `InputPin`) and is handed to the driver; the simulator's end (a clone
//! sharing the same state) is where the plant writes the physics in (the water's pressure
//! and temperature, a leak) or reads the outputs back (a servo's pulse). Time is virtual: a
//! [`SimClock`] only advances through [`SimDelay`], so a run stays deterministic and a
//! driver that does not wait a conversion out reads what the real part gives, 0.

pub mod board;
pub mod fins;
pub mod leak;
pub mod ms5837;
pub mod pwm;

pub use board::{BoardPeripherals, BoardSpec, SimBoard};
pub use fins::{FinSpec, FinSpecError, SimFins};
pub use leak::SimLeakPin;
pub use ms5837::SimMs5837;
pub use pwm::SimPwm;

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use embedded_hal::delay::DelayNs;

/// Virtual time shared by the devices of one board, ns since start-up.
#[derive(Clone, Debug, Default)]
pub struct SimClock(Arc<AtomicU64>);

impl SimClock {
    /// A clock at 0.
    pub fn new() -> Self {
        Self::default()
    }

    /// Now, ns.
    pub fn now_ns(&self) -> u64 {
        self.0.load(Ordering::Relaxed)
    }

    /// Moves the clock on by `ns`.
    pub fn advance(&self, ns: u64) {
        self.0.fetch_add(ns, Ordering::Relaxed);
    }
}

/// A delay that advances the [`SimClock`] instead of sleeping.
#[derive(Clone, Debug, Default)]
pub struct SimDelay(SimClock);

impl SimDelay {
    /// A delay on `clock`.
    pub const fn new(clock: SimClock) -> Self {
        Self(clock)
    }
}

impl DelayNs for SimDelay {
    fn delay_ns(&mut self, ns: u32) {
        self.0.advance(u64::from(ns));
    }
}

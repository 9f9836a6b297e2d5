//! A simulated PWM channel: the firmware sets a duty cycle, the simulator reads the pulse
//! width back and turns it into a surface angle with the servo's calibration.

use std::sync::Arc;
use std::sync::atomic::{AtomicU16, Ordering};

use auv_core::units::Radians;
use auv_drivers::servo::ServoCalibration;
use embedded_hal::pwm::{ErrorKind, ErrorType, SetDutyCycle};

/// Both ends of one channel (clones share the duty cycle).
#[derive(Clone, Debug)]
pub struct SimPwm {
    duty: Arc<AtomicU16>,
    max: u16,
}

impl SimPwm {
    /// A channel whose timer counts to `max` per period (a 16-bit timer's 65 535, say); the
    /// output starts low (duty 0).
    pub fn new(max: u16) -> Self {
        Self {
            duty: Arc::new(AtomicU16::new(0)),
            max,
        }
    }

    /// The simulator's end: the duty cycle last set.
    pub fn duty(&self) -> u16 {
        self.duty.load(Ordering::Relaxed)
    }

    /// The simulator's end: the surface angle the servo is driven to, read through its
    /// calibration; `None` while the output is off (duty 0: no pulse, the servo holds).
    pub fn angle(&self, calibration: &ServoCalibration) -> Option<Radians> {
        let duty = self.duty();
        (duty > 0).then(|| calibration.angle(calibration.pulse_of_duty(duty, self.max)))
    }
}

impl ErrorType for SimPwm {
    type Error = ErrorKind;
}

impl SetDutyCycle for SimPwm {
    fn max_duty_cycle(&self) -> u16 {
        self.max
    }

    fn set_duty_cycle(&mut self, duty: u16) -> Result<(), Self::Error> {
        if duty > self.max {
            return Err(ErrorKind::Other);
        }
        self.duty.store(duty, Ordering::Relaxed);
        Ok(())
    }
}

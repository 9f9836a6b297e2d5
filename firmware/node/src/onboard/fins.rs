//! Fin servos flown through PWM: after the core's step, each fitted surface's command goes
//! to its servo through the driver ([`FinServo`]) and the servo's calibration.
//!
//! The actuator frame still carries every command (the propeller's ESC, a logger and the
//! simulator's CAN path read it); on a board with PWM fins the servos take theirs from the
//! PWM outputs instead. A PWM write that fails leaves that channel's timer on its last duty
//! (the servo holds its last angle); the failure is counted, and a fin that no longer
//! follows its command is caught by the core's actuator monitor (`ACTUATOR_MISMATCH`, whose
//! action is Failsafe) from the measured surface angles.

use auv_core::actuation::allocation::MAX_SURFACES;
use auv_core::units::Radians;
use auv_drivers::servo::FinServo;
use embedded_hal::pwm::SetDutyCycle;

use super::{Onboard, Peripherals};

/// One PWM servo per fitted surface (index = surface number), `None` where the surface has
/// no servo on this board.
#[derive(Debug)]
pub struct FinPwm<P> {
    servos: [Option<FinServo<P>>; MAX_SURFACES],
    failures: u32,
}

impl<P: SetDutyCycle> FinPwm<P> {
    /// The servos; nothing is written until the first [`Self::command`].
    pub const fn new(servos: [Option<FinServo<P>>; MAX_SURFACES]) -> Self {
        Self {
            servos,
            failures: 0,
        }
    }

    /// Drives every fitted servo to its surface's angle in `surfaces`; returns the angles
    /// commanded (limited by each calibration), `None` for a surface without a servo or
    /// whose write failed.
    pub fn command(
        &mut self,
        surfaces: &[Radians; MAX_SURFACES],
    ) -> [Option<Radians>; MAX_SURFACES] {
        let mut commanded = [None; MAX_SURFACES];
        for ((servo, angle), out) in self.servos.iter_mut().zip(surfaces).zip(&mut commanded) {
            if let Some(servo) = servo.as_mut() {
                match servo.command(*angle) {
                    Ok(limited) => *out = Some(limited),
                    Err(_) => self.failures = self.failures.saturating_add(1),
                }
            }
        }
        commanded
    }

    /// PWM writes that failed since start-up.
    pub const fn failures(&self) -> u32 {
        self.failures
    }

    /// The servos.
    pub const fn servos(&self) -> &[Option<FinServo<P>>; MAX_SURFACES] {
        &self.servos
    }
}

/// A board's sensors (`B`) together with its PWM fin servos.
#[derive(Debug)]
pub struct WithFins<B, P> {
    /// The sensors (depth, leak).
    pub sensors: B,
    /// The fin servos.
    pub fins: FinPwm<P>,
}

impl<B: Peripherals, P: SetDutyCycle> Peripherals for WithFins<B, P> {
    fn read(&mut self) -> Onboard {
        self.sensors.read()
    }

    fn actuate(&mut self, surfaces: &[Radians; MAX_SURFACES]) {
        self.sensors.actuate(surfaces);
        let _ = self.fins.command(surfaces);
    }
}

#[cfg(test)]
mod tests;

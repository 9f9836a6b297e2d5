//! The board's fin servos on simulated PWM outputs: one [`SimPwm`] channel per surface, the
//! calibration each servo really has (what the plant reads the pulse with) and the one the
//! firmware was configured with (what the node's [`FinServo`]s write it with). The two are
//! the same on a correctly set-up vehicle; a test gives the firmware a wrong one to show
//! what a miscalibrated or reversed fin does.

use auv_core::actuation::allocation::MAX_SURFACES;
use auv_core::units::Radians;
use auv_drivers::servo::{FinServo, ServoCalibration};
use auv_node::onboard::FinPwm;

use super::SimPwm;

/// Why a [`FinSpec`] was refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum FinSpecError {
    /// A PWM timer that counts to 0 has no duty resolution at all.
    #[error("the PWM timer's maximum duty must be at least 1")]
    NoResolution,
    /// No surface has a servo.
    #[error("no surface has a PWM servo")]
    NoServo,
}

/// The fin servos a board drives through PWM.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FinSpec {
    max_duty: u16,
    servos: [Option<ServoCalibration>; MAX_SURFACES],
    configured: [Option<ServoCalibration>; MAX_SURFACES],
}

impl FinSpec {
    /// Servos with the calibrations `servos` (index = surface, `None`: no servo), on PWM
    /// timers counting to `max_duty` a period; the firmware is configured with the same
    /// calibrations.
    ///
    /// # Errors
    /// [`FinSpecError`] for a `max_duty` of 0 or no servo at all.
    pub fn new(
        max_duty: u16,
        servos: [Option<ServoCalibration>; MAX_SURFACES],
    ) -> Result<Self, FinSpecError> {
        if max_duty == 0 {
            return Err(FinSpecError::NoResolution);
        }
        if servos.iter().all(Option::is_none) {
            return Err(FinSpecError::NoServo);
        }
        Ok(Self {
            max_duty,
            servos,
            configured: servos,
        })
    }

    /// The same servos with the firmware configured with `configured` instead of their
    /// real calibrations (a miscalibrated or reversed fin in the vehicle's configuration).
    #[must_use]
    pub const fn with_configured(
        self,
        configured: [Option<ServoCalibration>; MAX_SURFACES],
    ) -> Self {
        Self { configured, ..self }
    }

    /// The PWM timers' count per period.
    pub const fn max_duty(&self) -> u16 {
        self.max_duty
    }

    /// The servos' real calibrations.
    pub const fn servos(&self) -> &[Option<ServoCalibration>; MAX_SURFACES] {
        &self.servos
    }

    /// The largest angle error the duty's rounding can give on `surface`: half a count of
    /// the timer through that servo's slope, rad (0 without a servo).
    pub fn quantum(&self, surface: usize) -> f64 {
        self.servos
            .get(surface)
            .copied()
            .flatten()
            .map_or(0.0, |c| {
                let half_count_us = 0.5 * c.period_us() / f32::from(self.max_duty);
                f64::from(
                    (c.angle(c.pulse_us(Radians::ZERO) + half_count_us))
                        .get()
                        .abs(),
                )
            })
    }
}

/// Both ends of the board's PWM outputs (clones share the channels).
#[derive(Clone, Debug)]
pub struct SimFins {
    spec: FinSpec,
    channels: [SimPwm; MAX_SURFACES],
}

impl SimFins {
    /// The outputs, all low.
    pub fn new(spec: FinSpec) -> Self {
        Self {
            spec,
            channels: core::array::from_fn(|_| SimPwm::new(spec.max_duty)),
        }
    }

    /// The set-up.
    pub const fn spec(&self) -> &FinSpec {
        &self.spec
    }

    /// The plant's end: the angle each servo is driven to, through its real calibration;
    /// `None` for a surface without a servo, or whose output has no pulse yet.
    pub fn angles(&self) -> [Option<Radians>; MAX_SURFACES] {
        let mut out = [None; MAX_SURFACES];
        for ((angle, channel), servo) in out.iter_mut().zip(&self.channels).zip(&self.spec.servos) {
            *angle = servo.as_ref().and_then(|c| channel.angle(c));
        }
        out
    }

    /// The firmware's end: the node's servos on these channels, with the calibrations the
    /// firmware was configured with.
    pub fn servos(&self) -> FinPwm<SimPwm> {
        let mut servos: [Option<FinServo<SimPwm>>; MAX_SURFACES] = Default::default();
        for ((servo, channel), calibration) in servos
            .iter_mut()
            .zip(&self.channels)
            .zip(&self.spec.configured)
        {
            *servo = calibration.map(|c| FinServo::new(channel.clone(), c));
        }
        FinPwm::new(servos)
    }
}

#[cfg(test)]
mod tests;

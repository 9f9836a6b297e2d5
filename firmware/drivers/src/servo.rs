//! Fin servos on PWM outputs ([`SetDutyCycle`]): a surface angle becomes a pulse width
//! through a per-servo calibration, and the pulse width a duty cycle of the PWM period.
//!
//! A command that is not finite is replaced by the neutral angle (0 rad, the centre
//! pulse); a finite command beyond the calibrated angle limits is clamped to the nearer
//! limit; the resulting pulse is clamped to the pulse limits. No command can drive a servo
//! past its stops.

use auv_core::units::Radians;
use embedded_hal::pwm::{Error as _, ErrorKind, SetDutyCycle};

/// Why a [`ServoCalibration`] was refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum CalibrationError {
    /// A field is NaN or infinite.
    NonFinite,
    /// The PWM period is not positive, or the pulse limits are not 0 < min < max ≤ period.
    PulseLimits,
    /// The centre pulse is outside the pulse limits.
    Centre,
    /// The slope is zero (two calibration points with the same angle or the same pulse).
    Slope,
    /// The angle limits are not min < 0 < max.
    AngleLimits,
}

/// How one servo turns a surface angle into a pulse width: the pulse at 0 rad, the
/// slope, the direction, and the limits of both, one per surface. (A vehicle keeps them
/// in its configuration: host-sim's vehicle file `[[fin_pwm]]`.)
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct ServoCalibration {
    period_us: f32,
    centre_us: f32,
    us_per_rad: f32,
    inverted: bool,
    min_angle: Radians,
    max_angle: Radians,
    min_pulse_us: f32,
    max_pulse_us: f32,
}

/// The fields of a [`ServoCalibration`] as a configuration states them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ServoSpec {
    /// PWM period, µs (20 000 at the usual 50 Hz).
    pub period_us: f32,
    /// Pulse at 0 rad, µs.
    pub centre_us: f32,
    /// Pulse change per degree of surface angle, µs/° (positive; see `inverted`).
    pub us_per_degree: f32,
    /// True when a positive angle needs a shorter pulse (servo mounted the other way).
    pub inverted: bool,
    /// Angle limits, degrees (min < 0 < max).
    pub min_angle_deg: f32,
    /// Upper angle limit, degrees.
    pub max_angle_deg: f32,
    /// Pulse limits, µs (the servo's end stops).
    pub min_pulse_us: f32,
    /// Upper pulse limit, µs.
    pub max_pulse_us: f32,
}

impl ServoCalibration {
    /// A calibration from its fields, validated.
    pub fn new(spec: &ServoSpec) -> Result<Self, CalibrationError> {
        let fields = [
            spec.period_us,
            spec.centre_us,
            spec.us_per_degree,
            spec.min_angle_deg,
            spec.max_angle_deg,
            spec.min_pulse_us,
            spec.max_pulse_us,
        ];
        if !fields.iter().all(|v| v.is_finite()) {
            return Err(CalibrationError::NonFinite);
        }
        if !(spec.min_pulse_us > 0.0
            && spec.min_pulse_us < spec.max_pulse_us
            && spec.max_pulse_us <= spec.period_us)
        {
            return Err(CalibrationError::PulseLimits);
        }
        if !(spec.min_pulse_us..=spec.max_pulse_us).contains(&spec.centre_us) {
            return Err(CalibrationError::Centre);
        }
        if spec.us_per_degree <= 0.0 {
            return Err(CalibrationError::Slope);
        }
        if !(spec.min_angle_deg < 0.0 && spec.max_angle_deg > 0.0) {
            return Err(CalibrationError::AngleLimits);
        }
        Ok(Self {
            period_us: spec.period_us,
            centre_us: spec.centre_us,
            us_per_rad: spec.us_per_degree * (180.0 / core::f32::consts::PI),
            inverted: spec.inverted,
            min_angle: Radians::from_degrees(spec.min_angle_deg),
            max_angle: Radians::from_degrees(spec.max_angle_deg),
            min_pulse_us: spec.min_pulse_us,
            max_pulse_us: spec.max_pulse_us,
        })
    }

    /// A calibration through two measured points `(angle °, pulse µs)` with the centre where
    /// the line crosses 0°; a falling line is an inverted servo.
    pub fn from_two_points(
        base: &ServoSpec,
        first: (f32, f32),
        second: (f32, f32),
    ) -> Result<Self, CalibrationError> {
        let (a1, p1) = first;
        let (a2, p2) = second;
        if ![a1, p1, a2, p2].iter().all(|v| v.is_finite()) {
            return Err(CalibrationError::NonFinite);
        }
        let slope = (p2 - p1) / (a2 - a1);
        if !slope.is_finite() || slope == 0.0 {
            return Err(CalibrationError::Slope);
        }
        Self::new(&ServoSpec {
            centre_us: p1 - slope * a1,
            us_per_degree: libm::fabsf(slope),
            inverted: slope < 0.0,
            ..*base
        })
    }

    /// The angle actually commanded for `angle`: neutral when not finite, else clamped to
    /// the angle limits.
    pub fn limit(&self, angle: Radians) -> Radians {
        let a = angle.get();
        if a.is_finite() {
            Radians::new(a.clamp(self.min_angle.get(), self.max_angle.get()))
        } else {
            Radians::ZERO
        }
    }

    /// Pulse width for `angle`, µs, within the pulse limits.
    pub fn pulse_us(&self, angle: Radians) -> f32 {
        let sign = if self.inverted { -1.0 } else { 1.0 };
        let pulse = self.centre_us + sign * self.us_per_rad * self.limit(angle).get();
        pulse.clamp(self.min_pulse_us, self.max_pulse_us)
    }

    /// The angle a pulse of `pulse_us` commands (the inverse of [`Self::pulse_us`] within
    /// the limits; a simulated servo or a test bench reads the output with it).
    pub fn angle(&self, pulse_us: f32) -> Radians {
        let sign = if self.inverted { -1.0 } else { 1.0 };
        Radians::new(sign * (pulse_us - self.centre_us) / self.us_per_rad)
    }

    /// Duty cycle for `angle` out of `max_duty` (rounded to the nearest count).
    pub fn duty(&self, angle: Radians, max_duty: u16) -> u16 {
        let fraction = self.pulse_us(angle) / self.period_us;
        let counts = libm::roundf(fraction * f32::from(max_duty));
        // `fraction` is within (0, 1] by the constructor's checks, so this is in range.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let counts = counts.clamp(0.0, f32::from(max_duty)) as u16;
        counts
    }

    /// The pulse width of a duty cycle of `duty` out of `max_duty`, µs.
    pub fn pulse_of_duty(&self, duty: u16, max_duty: u16) -> f32 {
        if max_duty == 0 {
            return 0.0;
        }
        f32::from(duty) / f32::from(max_duty) * self.period_us
    }

    /// PWM period, µs.
    pub const fn period_us(&self) -> f32 {
        self.period_us
    }
}

/// One fin servo: a PWM channel and its calibration.
#[derive(Debug)]
pub struct FinServo<P> {
    pwm: P,
    calibration: ServoCalibration,
}

impl<P: SetDutyCycle> FinServo<P> {
    /// A servo on `pwm`; nothing is written until [`Self::command`].
    pub const fn new(pwm: P, calibration: ServoCalibration) -> Self {
        Self { pwm, calibration }
    }

    /// Drives the servo to `angle` (limited as [`ServoCalibration::limit`] says); returns
    /// the angle commanded.
    pub fn command(&mut self, angle: Radians) -> Result<Radians, ErrorKind> {
        let max = self.pwm.max_duty_cycle();
        let duty = self.calibration.duty(angle, max);
        self.pwm.set_duty_cycle(duty).map_err(|e| e.kind())?;
        Ok(self.calibration.limit(angle))
    }

    /// The calibration.
    pub const fn calibration(&self) -> &ServoCalibration {
        &self.calibration
    }

    /// Gives the PWM channel back.
    pub fn release(self) -> P {
        self.pwm
    }
}

#[cfg(test)]
mod tests;

//! `[[fin_pwm]]`: how each fin servo turns a pulse width into a surface angle, for vehicles
//! whose autopilot drives its fins through PWM (`[onboard] fins = "pwm"` in a scenario).
//!
//! One entry per commanded surface. The line from angle to pulse is stated one of two ways:
//! the neutral pulse `centre_us` with the slope `us_per_degree` and `reversed`, or the pulses
//! measured at the two angle limits, `pulse_at_min_us` and `pulse_at_max_us` (a falling line
//! is a reversed servo). The angle limits default to the surface servo's `limit_deg`; the
//! calibration is built and checked by `auv_drivers::servo::ServoCalibration`, the type the
//! firmware's `FinServo` drives the servo with, so host and firmware read the same numbers.

use auv_core::check::Bound;
use auv_core::units::Radians;
use auv_drivers::servo::{CalibrationError, ServoCalibration, ServoSpec as PwmSpec};
use serde::Deserialize;

use super::{MAX_SURFACES, ServoSpec};
use crate::input::{Checker, FileError};

/// PWM periods a servo can take, µs: a 400 Hz digital servo's 2.5 ms to a 20 Hz frame.
const PERIOD_US: Bound<f64> = Bound::Within {
    min: 2_500.0,
    max: 50_000.0,
};

/// Pulse widths a servo can take, µs (hobby servos: about 500..2500).
const PULSE_US: Bound<f64> = Bound::Within {
    min: 100.0,
    max: 5_000.0,
};

/// One `[[fin_pwm]]` entry as written.
#[derive(Debug, Deserialize, Clone, Copy)]
#[serde(deny_unknown_fields)]
pub struct FinPwmFile {
    /// Commanded surface (0-4).
    pub surface: usize,
    /// PWM period, µs (default 20 000: 50 Hz).
    #[serde(default = "default_period")]
    pub period_us: f64,
    /// Pulse at 0°, µs (with `us_per_degree`).
    pub centre_us: Option<f64>,
    /// Slope, µs per degree of surface angle, positive (with `centre_us`).
    pub us_per_degree: Option<f64>,
    /// A positive angle needs a shorter pulse (with `centre_us`).
    #[serde(default)]
    pub reversed: bool,
    /// Pulse measured at `min_angle_deg`, µs (with `pulse_at_max_us`).
    pub pulse_at_min_us: Option<f64>,
    /// Pulse measured at `max_angle_deg`, µs.
    pub pulse_at_max_us: Option<f64>,
    /// Lower angle limit, degrees (default: −the servo's `limit_deg`).
    pub min_angle_deg: Option<f64>,
    /// Upper angle limit, degrees (default: the servo's `limit_deg`).
    pub max_angle_deg: Option<f64>,
    /// The servo's end stops, µs.
    pub min_pulse_us: f64,
    /// Upper end stop, µs.
    pub max_pulse_us: f64,
}

fn default_period() -> f64 {
    20_000.0
}

// The file's f64 values go to the f32 calibration once, here.
#[allow(clippy::cast_possible_truncation)]
fn narrow(v: f64) -> f32 {
    v as f32
}

fn reason(e: CalibrationError) -> &'static str {
    match e {
        CalibrationError::NonFinite => "a field is not finite",
        CalibrationError::PulseLimits => {
            "the pulse limits must be 0 < min_pulse_us < max_pulse_us ≤ period_us"
        }
        CalibrationError::Centre => "the neutral pulse lies outside min_pulse_us..max_pulse_us",
        CalibrationError::Slope => {
            "the slope is zero (the same pulse at both angles) or not positive"
        }
        CalibrationError::AngleLimits => "the angle limits must be min < 0 < max",
    }
}

/// The checked calibrations, index = surface.
pub(super) fn calibrations(
    c: &Checker<'_>,
    entries: &[FinPwmFile],
    servos: &[ServoSpec; MAX_SURFACES],
    present: &[bool; MAX_SURFACES],
) -> Result<[Option<ServoCalibration>; MAX_SURFACES], FileError> {
    let mut out = [None; MAX_SURFACES];
    for (i, e) in entries.iter().enumerate() {
        let field = format!("fin_pwm[{i}].surface");
        let (Some(slot), Some(servo), Some(true)) = (
            out.get_mut(e.surface),
            servos.get(e.surface),
            present.get(e.surface).copied(),
        ) else {
            return Err(c.invalid(
                &field,
                format!("no fin uses surface {} (0..{MAX_SURFACES})", e.surface),
            ));
        };
        if slot.is_some() {
            return Err(c.invalid(&field, format!("surface {} is calibrated twice", e.surface)));
        }
        *slot = Some(one(c, i, e, *servo)?);
    }
    Ok(out)
}

fn one(
    c: &Checker<'_>,
    i: usize,
    e: &FinPwmFile,
    servo: ServoSpec,
) -> Result<ServoCalibration, FileError> {
    let field = |name: &str| format!("fin_pwm[{i}].{name}");
    let period = c.bound(&field("period_us"), e.period_us, PERIOD_US)?;
    let min_pulse = c.bound(&field("min_pulse_us"), e.min_pulse_us, PULSE_US)?;
    let max_pulse = c.bound(&field("max_pulse_us"), e.max_pulse_us, PULSE_US)?;
    let limit = servo.limit.to_degrees();
    let min_angle = c.finite(&field("min_angle_deg"), e.min_angle_deg.unwrap_or(-limit))?;
    let max_angle = c.finite(&field("max_angle_deg"), e.max_angle_deg.unwrap_or(limit))?;
    let base = PwmSpec {
        period_us: narrow(period),
        centre_us: 0.0,
        us_per_degree: 0.0,
        inverted: e.reversed,
        min_angle_deg: narrow(min_angle),
        max_angle_deg: narrow(max_angle),
        min_pulse_us: narrow(min_pulse),
        max_pulse_us: narrow(max_pulse),
    };
    let built = match (
        e.centre_us,
        e.us_per_degree,
        e.pulse_at_min_us,
        e.pulse_at_max_us,
    ) {
        (Some(centre), Some(slope), None, None) => {
            let centre = c.bound(&field("centre_us"), centre, PULSE_US)?;
            let slope = c.positive(&field("us_per_degree"), slope)?;
            ServoCalibration::new(&PwmSpec {
                centre_us: narrow(centre),
                us_per_degree: narrow(slope),
                ..base
            })
        }
        (None, None, Some(at_min), Some(at_max)) => {
            if e.reversed {
                return Err(c.invalid(
                    &field("reversed"),
                    "with pulse_at_min_us/pulse_at_max_us the direction is the line's own",
                ));
            }
            let at_min = c.bound(&field("pulse_at_min_us"), at_min, PULSE_US)?;
            let at_max = c.bound(&field("pulse_at_max_us"), at_max, PULSE_US)?;
            ServoCalibration::from_two_points(
                &base,
                (narrow(min_angle), narrow(at_min)),
                (narrow(max_angle), narrow(at_max)),
            )
        }
        _ => {
            return Err(c.invalid(
                &format!("fin_pwm[{i}]"),
                "give either centre_us and us_per_degree, or pulse_at_min_us and pulse_at_max_us",
            ));
        }
    };
    let calibration = built.map_err(|e| c.invalid(&format!("fin_pwm[{i}]"), reason(e)))?;
    // Every angle the servo can reach must have its own pulse: a command the pulse limits
    // clip would leave the fin short of what the autopilot asked without a word.
    for angle in [-servo.limit, servo.limit] {
        let a = Radians::new(narrow(angle));
        let back = calibration.angle(calibration.pulse_us(a));
        if (back.get() - a.get()).abs() > 1e-4 {
            return Err(c.invalid(
                &format!("fin_pwm[{i}]"),
                format!(
                    "the servo's ±{limit}° needs pulses beyond the end stops \
                     {min_pulse}..{max_pulse} µs (or beyond the angle limits)"
                ),
            ));
        }
    }
    Ok(calibration)
}

#[cfg(test)]
mod tests;

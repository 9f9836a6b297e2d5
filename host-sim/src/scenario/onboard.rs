//! The `[onboard]` section: the autopilot's own depth sensor (an MS5837-30BA on its I²C) and
//! leak probe, simulated devices the node reads through the drivers, and whether the fins
//! take their commands from the actuator frame (`fins = "can"`, the default) or from the
//! node's PWM outputs through the vehicle's `[[fin_pwm]]` calibration (`fins = "pwm"`).

use auv_core::units::{DegreesCelsius, KilogramsPerCubicMeter, Pascals};
use auv_drivers::depth::DepthConversion;
use auv_drivers::leak::ActiveLevel;
use auv_drivers::ms5837::Osr;
use auv_linux::devices::{BoardSpec, FinSpec};
use serde::Deserialize;

use crate::input::{Checker, FileError};
use crate::vehicle::Vehicle;

/// The section as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OnboardFile {
    /// MS5837 oversampling ratio (256, 512, 1024, 2048, 4096 or 8192).
    #[serde(default = "default_osr")]
    pub osr: u32,
    /// Water temperature around the sensor, °C.
    #[serde(default = "default_water_temperature")]
    pub water_temperature: f64,
    /// Water density for the sensor's pressure and the driver's depth, kg/m³.
    #[serde(default = "default_density")]
    pub density: f64,
    /// Air pressure at the surface, Pa.
    #[serde(default = "default_surface_pressure")]
    pub surface_pressure: f64,
    /// Leak detector debounce, polls (one per control step).
    #[serde(default = "default_leak_samples")]
    pub leak_samples: u8,
    /// When water reaches the leak probe, s (none: the hull stays dry).
    pub leak_time: Option<f64>,
    /// Where the fin servos take their commands: `"can"` (the actuator frame) or `"pwm"`
    /// (the node's PWM outputs, through the vehicle's `[[fin_pwm]]`).
    #[serde(default = "default_fins")]
    pub fins: String,
    /// The PWM timers' count per period (the duty resolution): 65 535 for a 16-bit timer.
    #[serde(default = "default_pwm_max_duty")]
    pub pwm_max_duty: u16,
}

fn default_fins() -> String {
    "can".to_owned()
}
fn default_pwm_max_duty() -> u16 {
    u16::MAX
}

fn default_osr() -> u32 {
    1024
}
fn default_water_temperature() -> f64 {
    12.0
}
fn default_density() -> f64 {
    1025.0
}
fn default_surface_pressure() -> f64 {
    101_325.0
}
fn default_leak_samples() -> u8 {
    3
}

/// The checked section.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Onboard {
    /// The simulated board.
    pub spec: BoardSpec,
    /// The tick the leak probe gets wet.
    pub leak_tick: Option<u32>,
}

// The scenario's f64 values go to the f32 drivers once, here.
#[allow(clippy::cast_possible_truncation)]
fn narrow(v: f64) -> f32 {
    v as f32
}

/// The PWM fin servos of `vehicle` when `raw` asks for them.
fn fins(
    c: &Checker<'_>,
    raw: &OnboardFile,
    vehicle: &Vehicle,
) -> Result<Option<FinSpec>, FileError> {
    match raw.fins.as_str() {
        "can" => return Ok(None),
        "pwm" => {}
        _ => return Err(c.invalid("onboard.fins", "\"can\" or \"pwm\"")),
    }
    for (surface, (present, calibration)) in vehicle
        .surfaces_present
        .iter()
        .zip(&vehicle.fin_pwm)
        .enumerate()
    {
        if *present && calibration.is_none() {
            return Err(c.invalid(
                "onboard.fins",
                format!(
                    "\"pwm\" needs a [[fin_pwm]] calibration of every surface in the vehicle \
                     file; surface {surface} has none"
                ),
            ));
        }
    }
    FinSpec::new(raw.pwm_max_duty, vehicle.fin_pwm)
        .map(Some)
        .map_err(|e| c.invalid("onboard.pwm_max_duty", e.to_string()))
}

/// Checks the section (the leak time is turned into a tick by the caller).
pub(super) fn spec(
    c: &Checker<'_>,
    raw: &OnboardFile,
    vehicle: &Vehicle,
) -> Result<BoardSpec, FileError> {
    let osr = Osr::ALL
        .into_iter()
        .find(|o| o.ratio() == raw.osr)
        .ok_or_else(|| c.invalid("onboard.osr", "one of 256, 512, 1024, 2048, 4096, 8192"))?;
    let conversion = DepthConversion::new(
        KilogramsPerCubicMeter::new(narrow(raw.density)),
        Pascals::new(narrow(raw.surface_pressure)),
    )
    .map_err(|e| {
        c.invalid(
            "onboard",
            format!("{e:?}: density 900..=1100 kg/m³, surface pressure 50..=150 kPa"),
        )
    })?;
    let t = raw.water_temperature;
    if !(t.is_finite() && (-2.0..=40.0).contains(&t)) {
        return Err(c.invalid("onboard.water_temperature", "-2..=40 °C"));
    }
    if raw.leak_samples == 0 {
        return Err(c.invalid("onboard.leak_samples", "at least 1"));
    }
    Ok(BoardSpec {
        osr,
        conversion,
        water_temperature: DegreesCelsius::new(narrow(t)),
        leak_samples: raw.leak_samples,
        leak_active: ActiveLevel::High,
        fins: fins(c, raw, vehicle)?,
    })
}

//! The one declaration of every parameter: key, name, type, unit, bounds, armed rule, field.
//!
//! Keys are grouped by hundreds (1xx heading, 2xx depth, 3xx speed, 4xx roll, 5xx fins,
//! 6xx failsafe and envelope) and never reused. Bounds are what the bus accepts; the
//! configuration check may refuse more (relations between fields). Limits, thresholds and
//! switches change only while disarmed; gains any time.

use super::ArmedRule::{Disarmed, InFlight};
use super::Param;
use super::ParamType::{Bool, F32, U16};
use crate::actuation::slew::SurfaceLimits;
use crate::config::Config;
use crate::units::{Meters, MetersPerSecond, Newtons, Radians, RadiansPerSecond};

fn flag(value: f32) -> bool {
    value >= 0.5
}

fn from_flag(on: bool) -> f32 {
    if on { 1.0 } else { 0.0 }
}

#[allow(clippy::cast_possible_truncation)] // clamped to the u16 range first
fn ticks(value: f32) -> u16 {
    // In range (checked before `set`): 1..=1000 fits a u16 exactly.
    value.clamp(0.0, f32::from(u16::MAX)) as u16
}

fn set_fin_limit(config: &mut Config, value: f32) {
    for fin in &mut config.vehicle.tail.fins {
        fin.limits.max_deflection = Radians::new(value);
    }
}

fn set_fin_rate(config: &mut Config, value: f32) {
    for fin in &mut config.vehicle.tail.fins {
        fin.limits.max_rate = RadiansPerSecond::new(value);
    }
}

/// Fin 0's limits (the parameters set all four alike); NaN fields for a tail without fins.
fn fin0(config: &Config) -> SurfaceLimits {
    config.vehicle.tail.fins.first().map_or(
        SurfaceLimits {
            max_deflection: Radians::new(f32::NAN),
            max_rate: RadiansPerSecond::new(f32::NAN),
        },
        |fin| fin.limits,
    )
}

/// Every parameter, by key.
#[rustfmt::skip]
pub const TABLE: [Param; 31] = [
    // --- heading (seed 000 eq 13) ---
    Param { key: 101, name: "HDG_GAIN_SCALE", kind: F32, unit: "1", min: 0.05, max: 1.0, armed: InFlight,
        description: "scale of the heading gains c1, c2 (eqs 37a-b)",
        get: |c| c.heading.gain_scale, set: |c, v| c.heading.gain_scale = v },
    Param { key: 102, name: "HDG_INT_LENGTHS", kind: F32, unit: "1", min: 0.0, max: 500.0, armed: InFlight,
        description: "heading integral time in vehicle lengths travelled (0: no integral)",
        get: |c| c.heading.integral_lengths, set: |c, v| c.heading.integral_lengths = v },
    Param { key: 103, name: "HDG_INT_LIMIT", kind: F32, unit: "rad", min: 0.0, max: 0.5, armed: InFlight,
        description: "largest integral rudder",
        get: |c| c.heading.integral_limit.get(), set: |c, v| c.heading.integral_limit = Radians::new(v) },
    Param { key: 104, name: "HDG_MAX_RATE", kind: F32, unit: "rad/s", min: 0.01, max: 1.0, armed: Disarmed,
        description: "largest reference turn rate",
        get: |c| c.heading.max_turn_rate.get(), set: |c, v| c.heading.max_turn_rate = RadiansPerSecond::new(v) },
    Param { key: 105, name: "HDG_RATE_FRAC", kind: F32, unit: "1", min: 0.05, max: 1.0, armed: Disarmed,
        description: "reference turn rate as a fraction of V/R",
        get: |c| c.heading.turn_rate_fraction, set: |c, v| c.heading.turn_rate_fraction = v },
    // --- depth cascade (seed 004) ---
    Param { key: 201, name: "DEP_GAIN", kind: F32, unit: "1/s", min: 0.0, max: 5.0, armed: InFlight,
        description: "depth error to depth-rate command, k_z",
        get: |c| c.depth.depth_gain, set: |c, v| c.depth.depth_gain = v },
    Param { key: 202, name: "DEP_MAX_RATE", kind: F32, unit: "m/s", min: 0.01, max: 5.0, armed: Disarmed,
        description: "largest depth rate of the reference",
        get: |c| c.depth.max_depth_rate.get(), set: |c, v| c.depth.max_depth_rate = MetersPerSecond::new(v) },
    Param { key: 203, name: "DEP_RATE_GAIN", kind: F32, unit: "rad·s/m", min: 0.0, max: 20.0, armed: InFlight,
        description: "depth-rate error to pitch command, k_w",
        get: |c| c.depth.depth_rate_gain, set: |c, v| c.depth.depth_rate_gain = v },
    Param { key: 204, name: "DEP_RATE_I_GAIN", kind: F32, unit: "rad/m", min: 0.0, max: 5.0, armed: InFlight,
        description: "depth-rate integral gain, k_wi",
        get: |c| c.depth.depth_rate_integral_gain, set: |c, v| c.depth.depth_rate_integral_gain = v },
    Param { key: 205, name: "DEP_MAX_PITCH", kind: F32, unit: "rad", min: 0.02, max: 1.4, armed: Disarmed,
        description: "largest pitch command of the depth loop",
        get: |c| c.depth.max_pitch_command.get(), set: |c, v| c.depth.max_pitch_command = Radians::new(v) },
    Param { key: 206, name: "DEP_PITCH_GAIN", kind: F32, unit: "1", min: 0.0, max: 20.0, armed: InFlight,
        description: "pitch error to plane demand",
        get: |c| c.depth.pitch_gain, set: |c, v| c.depth.pitch_gain = v },
    Param { key: 207, name: "DEP_PITCH_D_GAIN", kind: F32, unit: "s", min: 0.0, max: 20.0, armed: InFlight,
        description: "pitch rate to plane demand",
        get: |c| c.depth.pitch_rate_gain, set: |c, v| c.depth.pitch_rate_gain = v },
    Param { key: 208, name: "DEP_PITCH_I_GAIN", kind: F32, unit: "1/s", min: 0.0, max: 10.0, armed: InFlight,
        description: "pitch integral gain",
        get: |c| c.depth.pitch_integral_gain, set: |c, v| c.depth.pitch_integral_gain = v },
    Param { key: 209, name: "DEP_SUCTION_FF", kind: Bool, unit: "1", min: 0.0, max: 1.0, armed: Disarmed,
        description: "near-surface suction feed-forward on (1) or off (0)",
        get: |c| from_flag(c.depth.suction_enabled), set: |c, v| c.depth.suction_enabled = flag(v) },
    // --- speed ---
    Param { key: 301, name: "SPD_P_GAIN", kind: F32, unit: "N·s/m", min: 0.0, max: 1000.0, armed: InFlight,
        description: "speed error to thrust, proportional",
        get: |c| c.speed.gains.proportional, set: |c, v| c.speed.gains.proportional = v },
    Param { key: 302, name: "SPD_I_GAIN", kind: F32, unit: "N/m", min: 0.0, max: 1000.0, armed: InFlight,
        description: "speed error to thrust, integral",
        get: |c| c.speed.gains.integral, set: |c, v| c.speed.gains.integral = v },
    Param { key: 303, name: "SPD_MAX_THRUST", kind: F32, unit: "N", min: 0.1, max: 20000.0, armed: Disarmed,
        description: "largest ahead thrust demand",
        get: |c| c.speed.max_thrust.get(), set: |c, v| c.speed.max_thrust = Newtons::new(v) },
    Param { key: 304, name: "SPD_DRAG_FF", kind: Bool, unit: "1", min: 0.0, max: 1.0, armed: Disarmed,
        description: "drag feed-forward on (1) or off (0)",
        get: |c| from_flag(c.speed.drag_feedforward), set: |c, v| c.speed.drag_feedforward = flag(v) },
    // --- roll ---
    Param { key: 401, name: "ROL_GAIN", kind: F32, unit: "1", min: 0.0, max: 10.0, armed: InFlight,
        description: "roll to aileron demand",
        get: |c| c.roll.roll_gain, set: |c, v| c.roll.roll_gain = v },
    Param { key: 402, name: "ROL_D_GAIN", kind: F32, unit: "s", min: 0.0, max: 10.0, armed: InFlight,
        description: "roll rate to aileron demand",
        get: |c| c.roll.roll_rate_gain, set: |c, v| c.roll.roll_rate_gain = v },
    Param { key: 403, name: "ROL_MAX", kind: F32, unit: "rad", min: 0.0, max: 0.5, armed: Disarmed,
        description: "largest aileron demand",
        get: |c| c.roll.max_demand.get(), set: |c, v| c.roll.max_demand = Radians::new(v) },
    // --- tail fins (all four) ---
    Param { key: 501, name: "FIN_MAX_DEFL", kind: F32, unit: "rad", min: 0.02, max: 1.4, armed: Disarmed,
        description: "largest deflection of every tail fin",
        get: |c| fin0(c).max_deflection.get(), set: set_fin_limit },
    Param { key: 502, name: "FIN_MAX_RATE", kind: F32, unit: "rad/s", min: 0.02, max: 20.0, armed: Disarmed,
        description: "slew rate of every tail fin",
        get: |c| fin0(c).max_rate.get(), set: set_fin_rate },
    // --- failsafe thresholds and envelope ---
    Param { key: 601, name: "FS_STALE_TICKS", kind: U16, unit: "ticks", min: 1.0, max: 1000.0, armed: Disarmed,
        description: "missing sensor frames before SENSOR_STALE",
        get: |c| f32::from(c.failsafe.stale_ticks), set: |c, v| c.failsafe.stale_ticks = ticks(v) },
    Param { key: 602, name: "FS_ENV_TICKS", kind: U16, unit: "ticks", min: 1.0, max: 1000.0, armed: Disarmed,
        description: "samples outside the envelope before an envelope fault",
        get: |c| f32::from(c.failsafe.envelope_ticks), set: |c, v| c.failsafe.envelope_ticks = ticks(v) },
    Param { key: 603, name: "FS_SURF_PITCH", kind: F32, unit: "rad", min: 0.02, max: 1.4, armed: Disarmed,
        description: "pitch held in Surface (below ENV_MAX_PITCH)",
        get: |c| c.failsafe.surface_pitch.get(), set: |c, v| c.failsafe.surface_pitch = Radians::new(v) },
    Param { key: 604, name: "FS_SURF_SPEED", kind: F32, unit: "m/s", min: 0.05, max: 10.0, armed: Disarmed,
        description: "speed driven in Surface (at most ENV_MAX_SPEED)",
        get: |c| c.failsafe.surface_speed.get(), set: |c, v| c.failsafe.surface_speed = MetersPerSecond::new(v) },
    Param { key: 605, name: "FS_SURFACED_DEP", kind: F32, unit: "m", min: 0.0, max: 10.0, armed: Disarmed,
        description: "depth at which Surface stops the propeller",
        get: |c| c.failsafe.surfaced_depth.get(), set: |c, v| c.failsafe.surfaced_depth = Meters::new(v) },
    Param { key: 606, name: "FS_ACT_TOL", kind: F32, unit: "rad", min: 0.005, max: 0.5, armed: Disarmed,
        description: "surface position error tolerated by the actuator check",
        get: |c| c.failsafe.actuator.surface_tolerance.get(), set: |c, v| c.failsafe.actuator.surface_tolerance = Radians::new(v) },
    Param { key: 607, name: "ENV_MAX_DEPTH", kind: F32, unit: "m", min: 1.0, max: 6000.0, armed: Disarmed,
        description: "depth envelope (DEPTH_ENVELOPE beyond it)",
        get: |c| c.vehicle.envelope.max_depth.get(), set: |c, v| c.vehicle.envelope.max_depth = Meters::new(v) },
    Param { key: 608, name: "ENV_MAX_PITCH", kind: F32, unit: "rad", min: 0.05, max: 1.5, armed: Disarmed,
        description: "pitch envelope (PITCH_LIMIT beyond it)",
        get: |c| c.vehicle.envelope.max_pitch.get(), set: |c, v| c.vehicle.envelope.max_pitch = Radians::new(v) },
];

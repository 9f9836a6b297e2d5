//! Validation names the wrong field and never panics.

use super::*;
use crate::presets::remus100;
use crate::units::{Rpm, Seconds};
use proptest::prelude::*;

/// A mutation of the preset and the error it must produce.
type Case = (fn(&mut Config), ConfigError);

#[test]
fn each_wrong_field_is_named() {
    let base = remus100();
    let cases: [Case; 17] = [
        (
            |c| c.vehicle.length = Meters::new(f32::NAN),
            ConfigError::NonFinite("vehicle.length"),
        ),
        (
            |c| c.vehicle.length = Meters::new(-1.0),
            ConfigError::OutOfRange("vehicle.length"),
        ),
        (
            |c| c.vehicle.effective_inertia = 0.0,
            ConfigError::OutOfRange("vehicle.effective_inertia"),
        ),
        (
            |c| c.vehicle.axial_drag = 1.0,
            ConfigError::OutOfRange("vehicle.axial_drag"),
        ),
        (
            |c| c.vehicle.tail.fins[2].limits.max_rate = RadiansPerSecond::new(0.0),
            ConfigError::OutOfRange("vehicle.tail.fins[2]"),
        ),
        (
            |c| c.vehicle.tail.fins[0].limits.max_deflection = Radians::new(2.0),
            ConfigError::OutOfRange("vehicle.tail.fins[0]"),
        ),
        (
            |c| c.vehicle.tail.fins[1].angle = Radians::new(f32::NAN),
            ConfigError::NonFinite("vehicle.tail.fins[1]"),
        ),
        (
            |c| c.vehicle.tail.fins[3].limits.max_rate = RadiansPerSecond::new(-1.0),
            ConfigError::OutOfRange("vehicle.tail.fins[3]"),
        ),
        (
            |c| c.estimator.heading_time_constant = Seconds::new(-1.0),
            ConfigError::OutOfRange("estimator.heading_time_constant"),
        ),
        (
            |c| c.estimator.max_gyro_bias = RadiansPerSecond::new(f32::NAN),
            ConfigError::NonFinite("estimator.max_gyro_bias"),
        ),
        (
            |c| c.speed.gains.integral = -1.0,
            ConfigError::OutOfRange("speed.gains"),
        ),
        (
            |c| c.heading.gain_scale = 2.0,
            ConfigError::OutOfRange("heading.gain_scale"),
        ),
        (
            |c| c.heading.design_range.max = 4.0,
            ConfigError::OutOfRange("heading.design_range.max"),
        ),
        (
            |c| c.depth.max_pitch_command = Radians::new(f32::INFINITY),
            ConfigError::NonFinite("depth.max_pitch_command"),
        ),
        (
            |c| c.failsafe.stale_ticks = 0,
            ConfigError::OutOfRange("failsafe.stale_ticks"),
        ),
        (
            |c| c.sensors.max_depth = Meters::new(50.0),
            ConfigError::OutOfRange("sensors.max_depth"),
        ),
        (
            |c| c.sensors.min_depth = Meters::new(f32::NAN),
            ConfigError::NonFinite("sensors.min_depth"),
        ),
    ];
    for (mutate, expected) in cases {
        let mut c = base;
        mutate(&mut c);
        assert_eq!(c.validate(), Err(expected));
    }
}

#[test]
fn component_errors_are_passed_through() {
    let mut c = remus100();
    c.vehicle.propeller.diameter = Meters::new(-0.1);
    assert!(matches!(c.validate(), Err(ConfigError::Propeller(_))));
    let mut c = remus100();
    c.depth.suction.speeds = [1.0, 1.0, 1.0, 1.0];
    assert!(matches!(c.validate(), Err(ConfigError::SuctionTable(_))));
    let mut c = remus100();
    for fin in c.vehicle.tail.fins.iter_mut() {
        fin.angle = Radians::ZERO;
    }
    assert!(matches!(c.validate(), Err(ConfigError::Tail(_))));
}

#[test]
fn every_error_names_the_field_and_what_is_wrong_with_it() {
    extern crate std;
    use std::string::ToString;
    let cases = [
        (
            ConfigError::NonFinite("vehicle.length"),
            "`vehicle.length` is not finite",
        ),
        (
            ConfigError::OutOfRange("heading.gain_scale"),
            "`heading.gain_scale` is out of its range",
        ),
        (
            ConfigError::Propeller(PropellerError::NonFinite),
            "`vehicle.propeller`: a propeller parameter is not finite",
        ),
        (
            ConfigError::Tail(AllocationError::BadLimits),
            "`vehicle.tail`: a surface's deflection or rate limit is invalid",
        ),
        (
            ConfigError::SuctionTable(SuctionTableError::NonFinite),
            "`depth.suction`: a suction table value is not finite",
        ),
    ];
    for (error, message) in cases {
        assert_eq!(error.to_string(), message);
    }
}

proptest! {
    /// Arbitrary values (NaN and ±Inf included) in a spread of fields: validate returns,
    /// and whatever it accepts the autopilot accepts too.
    #[test]
    fn validate_never_panics(
        values in proptest::collection::vec(proptest::num::f32::ANY, 12),
        ticks in 0u16..5,
    ) {
        let mut c = remus100();
        let v = |i: usize| values.get(i).copied().unwrap_or(0.0);
        c.vehicle.length = Meters::new(v(0));
        c.vehicle.turning_radius = Meters::new(v(1));
        c.vehicle.effective_inertia = v(2);
        c.vehicle.tail.fins[1].angle = Radians::new(v(3));
        c.vehicle.propeller.shaft.max_rpm = Rpm::new(v(4));
        c.heading.gain_scale = v(5);
        c.depth.schedule_cap = v(6);
        c.depth.suction.heave[3][2] = v(7);
        c.speed.gains.integral = v(8);
        c.failsafe.max_dt = Seconds::new(v(9));
        c.sensors.max_rate = RadiansPerSecond::new(v(10));
        c.vehicle.planes.body_pitch = v(11);
        c.failsafe.envelope_ticks = ticks;
        let accepted = c.validate().is_ok();
        prop_assert_eq!(accepted, crate::Autopilot::new(c).is_ok());
    }
}

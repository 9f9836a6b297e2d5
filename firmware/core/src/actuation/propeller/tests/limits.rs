//! Propeller command: rpm range and rate limits, bad input held, parameter validation.

use super::*;

#[test]
fn rpm_range_limit_sets_the_limited_flag() {
    let command = invert_once(5000.0, 1.0, 0.0);
    assert!((command.rpm.get() - 1500.0).abs() < 1e-3 && command.limited);
    let command = invert_once(-5000.0, 1.0, 0.0);
    assert!((command.rpm.get() + 1000.0).abs() < 1e-3 && command.limited);
}

#[test]
fn rpm_rate_limit_spreads_a_step_over_several_ticks() {
    let mut params = params();
    params.shaft.max_rate = RpmPerSecond::new(500.0); // 10 rpm per 20 ms tick.
    let mut inverter = PropellerInverter::new();
    let speed = MetersPerSecond::new(1.5);
    let demand = thrust(&params, Rpm::new(1205.0), speed);
    let mut last = 0.0;
    for tick in 0..200 {
        let command = inverter.update(&params, demand, speed, Seconds::new(0.02));
        let rpm = command.rpm.get();
        assert!(rpm - last <= 10.0 + 1e-3);
        // 1205 rpm at 10 rpm per tick: limited for 120 ticks (to 1200), there on the 121st.
        assert_eq!(command.limited, tick < 120, "tick {tick}: {command:?}");
        last = rpm;
    }
    assert!(close(last, 1205.0, OPTIONS.hand));
}

#[test]
fn bad_inputs_hold_the_last_rpm() {
    let mut inverter = PropellerInverter::new();
    inverter.reset(Rpm::new(700.0), &params().shaft);
    let p = params();
    let bad = [
        (f32::NAN, 1.0, 0.02),
        (100.0, f32::INFINITY, 0.02),
        (100.0, 1.0, f32::NAN),
        (100.0, 1.0, -1.0),
    ];
    for (thrust, speed, dt) in bad {
        let command = inverter.update(
            &p,
            Newtons::new(thrust),
            MetersPerSecond::new(speed),
            Seconds::new(dt),
        );
        assert!((command.rpm.get() - 700.0).abs() < 1e-3 && command.limited);
        assert!(command.thrust.is_finite() && command.torque.is_finite());
    }
    let mut broken = p;
    broken.diameter = Meters::ZERO;
    let command = inverter.update(
        &broken,
        Newtons::new(50.0),
        MetersPerSecond::new(1.0),
        Seconds::new(0.02),
    );
    assert!((command.rpm.get() - 700.0).abs() < 1e-3 && command.limited);
    inverter.reset(Rpm::new(f32::NAN), &params().shaft);
    assert!(inverter.last_rpm().get().abs() < 1e-9);
}

#[test]
fn validate_rejects_each_kind_of_bad_parameter() {
    assert_eq!(params().validate(), Ok(()));
    type Breaks = fn(&mut PropellerParams);
    let cases: [(Breaks, PropellerError); 7] = [
        (
            |p| p.diameter = Meters::new(f32::NAN),
            PropellerError::NonFinite,
        ),
        (
            |p| p.kq_astern.c1 = f32::INFINITY,
            PropellerError::NonFinite,
        ),
        (
            |p| p.diameter = Meters::new(-0.2),
            PropellerError::OutOfRange,
        ),
        (|p| p.wake_fraction = 1.0, PropellerError::OutOfRange),
        (|p| p.thrust_deduction = -0.1, PropellerError::OutOfRange),
        (
            |p| p.shaft.max_rate = RpmPerSecond::new(0.0),
            PropellerError::OutOfRange,
        ),
        (|p| p.kt_astern.c0 = 0.0, PropellerError::NoBollardThrust),
    ];
    for (breaks, expected) in cases {
        let mut p = params();
        breaks(&mut p);
        assert_eq!(p.validate(), Err(expected));
    }
}

#[test]
fn a_zero_diameter_or_water_density_is_out_of_range() {
    let mut p = params();
    p.diameter = Meters::ZERO;
    assert_eq!(p.validate(), Err(PropellerError::OutOfRange));
    let mut p = params();
    p.water_density = KilogramsPerCubicMeter::new(0.0);
    assert_eq!(p.validate(), Err(PropellerError::OutOfRange));
}

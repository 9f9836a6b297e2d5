//! `Autopilot::reconfigure`: a parameter change in a running autopilot.

mod common;

use auv_core::params;
use auv_core::{ConfigError, Mode, ModeRequest};
use common::remus_with_stream;

#[test]
fn a_new_tail_rebuilds_the_allocation_while_disarmed() {
    let mut autopilot = remus_with_stream(3);
    let before = *autopilot.virtual_limits();
    let config = params::apply(autopilot.config(), 501, 0.1, false).unwrap();
    assert_eq!(autopilot.reconfigure(config), Ok(()));
    assert_eq!(*autopilot.config(), config);
    let after = *autopilot.virtual_limits();
    assert!(
        after.deflection[2].get() < before.deflection[2].get(),
        "{before:?} {after:?}"
    );
    assert_eq!(autopilot.mode(), Mode::Idle);
}

#[test]
fn while_armed_gains_change_and_the_tail_does_not() {
    let mut autopilot = remus_with_stream(3);
    assert_eq!(
        autopilot.request_mode(ModeRequest::Manual),
        Ok(Mode::Manual)
    );
    let original = *autopilot.config();
    let limits = *autopilot.virtual_limits();
    let mut tail = original;
    tail.vehicle.tail.fins[0].limits.max_rate = auv_core::units::RadiansPerSecond::new(0.5);
    assert_eq!(
        autopilot.reconfigure(tail),
        Err(ConfigError::OutOfRange("vehicle.tail"))
    );
    assert_eq!(*autopilot.config(), original);
    let gain = params::apply(&original, 201, 0.3, true).unwrap();
    assert_eq!(autopilot.reconfigure(gain), Ok(()));
    assert_eq!(
        autopilot.config().depth.depth_gain.to_bits(),
        0.3_f32.to_bits()
    );
    assert_eq!(*autopilot.virtual_limits(), limits);
    assert_eq!(autopilot.mode(), Mode::Manual);
}

#[test]
fn an_invalid_configuration_is_refused_and_the_old_one_stays() {
    let mut autopilot = remus_with_stream(3);
    let original = *autopilot.config();
    let mut bad = original;
    bad.depth.depth_gain = f32::NAN;
    assert_eq!(
        autopilot.reconfigure(bad),
        Err(ConfigError::NonFinite("depth.depth_gain"))
    );
    assert_eq!(*autopilot.config(), original);
}

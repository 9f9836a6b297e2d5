//! The depth step flown with the fins through PWM (`[onboard] fins = "pwm"`: the node's
//! FinServo drivers onto simulated PWM outputs, the plant reading duty → pulse → angle
//! through the vehicle's `[[fin_pwm]]`) against the same step with the fins from the
//! actuator frame, and a fin miscalibrated in the firmware's configuration.
//!
//! The PWM timers count 65 535 a 20 ms period: a count is 0.305 µs, so the duty's rounding
//! moves a fin by at most half a count, 0.153 µs, through its slope (0.0153° at 10 µs/°,
//! 0.0145° at the port servo's 10.5 µs/°). That bound is checked on every command of the
//! PWM run; the closed loop carries it into the trajectory, whose difference from the
//! frame run is measured and printed.

mod common;

use auv_core::fault::FaultFlags;
use auv_drivers::servo::{ServoCalibration, ServoSpec};
use host_sim::runner::Record;
use host_sim::scenario::Scenario;

const SCENARIO: &str = "remus_depth_step_pwm.toml";

/// The f32 rounding of an angle about 0.24 rad, with margin, rad.
const F32_EPS: f64 = 1e-6;

/// The same scenario with the fins taken from the actuator frame.
fn on_can(s: &Scenario) -> Scenario {
    let mut can = s.clone();
    if let Some(o) = can.onboard.as_mut() {
        o.spec.fins = None;
    }
    can
}

#[test]
fn pwm_fins_follow_every_command_within_half_a_duty_count() {
    let s = common::scenario(SCENARIO);
    let fins = s.onboard.and_then(|o| o.spec.fins).expect("PWM fins");
    let records = common::fly(&s);
    let mut worst = [0.0_f64; 4];
    for r in &records {
        let pwm = r.pwm_surfaces.expect("the plant read the PWM outputs");
        for (surface, worst) in worst.iter_mut().enumerate() {
            let error = (pwm[surface] - f64::from(r.command.surfaces[surface])).abs();
            assert!(
                error <= fins.quantum(surface) + F32_EPS,
                "tick {} surface {surface}: {error} rad > {} rad",
                r.tick,
                fins.quantum(surface)
            );
            *worst = worst.max(error);
        }
    }
    println!(
        "largest fin error PWM vs frame, per surface: {:?} ° (half a count: {:?} °)",
        worst.map(f64::to_degrees),
        [0, 1, 2, 3].map(|i| fins.quantum(i).to_degrees())
    );
    // The PWM path was used: the duty's rounding shows on every surface.
    assert!(worst.iter().all(|w| *w > 0.0), "{worst:?}");
}

#[test]
fn pwm_fins_fly_the_step_like_the_frames_fins() {
    let pwm = common::scenario(SCENARIO);
    let (a, b) = (common::fly(&pwm), common::fly(&on_can(&pwm)));
    assert_eq!(a.len(), b.len());
    assert!(b.iter().all(|r| r.pwm_surfaces.is_none()));
    let worst = |f: &dyn Fn(&Record) -> f64| {
        a.iter()
            .zip(&b)
            .map(|(x, y)| (f(x) - f(y)).abs())
            .fold(0.0, f64::max)
    };
    let depth = worst(&|r| r.position[2]);
    let pitch = worst(&|r| r.euler[1]);
    let fin = (0..4)
        .map(|i| worst(&|r| r.surfaces[i]))
        .fold(0.0, f64::max);
    println!(
        "largest difference PWM vs frame fins: depth {:.4} mm, pitch {:.5}°, fin {:.5}°",
        depth * 1e3,
        pitch.to_degrees(),
        fin.to_degrees()
    );
    // Half a count is 0.015° of fin. The closed loop answers the rounding of every command
    // (measured: 0.47 mm of depth, 0.032° of pitch, 0.096° of fin state at worst): within
    // one MS5837 count (0.99 mm) of depth, 0.1° of pitch and 0.2° of fin.
    assert!(depth < 0.99e-3, "{depth} m");
    assert!(pitch.to_degrees() < 0.1, "{pitch} rad");
    assert!(fin.to_degrees() < 0.2, "{fin} rad");
    assert!(
        depth > 0.0,
        "the runs are identical: the PWM outputs were not used"
    );
    common::assert_settled_at(&[&a, &b], 15.0);
}

/// The scenario with the firmware configured with `configured` for `surface` instead of
/// the servo's real calibration.
fn miscalibrated(
    surface: usize,
    configured: impl Fn(&ServoCalibration) -> ServoCalibration,
) -> Scenario {
    let mut s = common::scenario(SCENARIO);
    let onboard = s.onboard.as_mut().expect("[onboard]");
    let fins = onboard.spec.fins.expect("PWM fins");
    let mut wrong = *fins.servos();
    wrong[surface] = wrong[surface].as_ref().map(configured);
    onboard.spec.fins = Some(fins.with_configured(wrong));
    s
}

/// A starboard servo (surface 1, reversed on this vehicle) calibrated as a normal one.
fn not_reversed() -> ServoSpec {
    ServoSpec {
        period_us: 20_000.0,
        centre_us: 1500.0,
        us_per_degree: 10.0,
        inverted: false,
        min_angle_deg: -13.6,
        max_angle_deg: 13.6,
        min_pulse_us: 1100.0,
        max_pulse_us: 1900.0,
    }
}

#[test]
fn a_fin_reversed_in_the_configuration_is_caught_as_an_actuator_mismatch() {
    let s = miscalibrated(1, |_| ServoCalibration::new(&not_reversed()).unwrap());
    let records = common::fly(&s);
    let first = records
        .iter()
        .find(|r| r.faults != 0)
        .expect("the reversed fin latched a fault");
    println!("reversed fin: {:#x} at {:.2} s", first.faults, first.time);
    assert_eq!(first.faults, FaultFlags::ACTUATOR_MISMATCH.bits());
    assert_eq!(first.mode, protocol::Mode::Failsafe);
    // The fins trim from the start (measured: caught at 1.30 s); the monitor waits 1 s of
    // a fin 5° off its command, so not before 1 s.
    assert!(first.time >= 1.0 && first.time < 3.0, "{} s", first.time);
}

#[test]
fn a_fin_trimmed_off_in_the_configuration_changes_the_flight() {
    // 20 µs off the port servo's centre: 1.9° of fin, below the monitor's 5°.
    let s = miscalibrated(3, |_| {
        ServoCalibration::new(&ServoSpec {
            centre_us: 1492.0,
            us_per_degree: 10.5,
            ..not_reversed()
        })
        .unwrap()
    });
    let (a, b) = (common::fly(&s), common::fly(&common::scenario(SCENARIO)));
    let roll = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x.euler[0] - y.euler[0]).abs())
        .fold(0.0, f64::max);
    println!(
        "port fin 1.9° off: roll differs by up to {:.3}°",
        roll.to_degrees()
    );
    assert!(roll.to_degrees() > 0.1, "{roll} rad");
}

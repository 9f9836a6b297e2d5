//! Servo calibration and the PWM output against embedded-hal-mock.
#![allow(clippy::float_cmp)] // exact values (10 Pa steps, the period) are the point

use embedded_hal_mock::eh1::MockError;
use embedded_hal_mock::eh1::pwm::{Mock as PwmMock, Transaction as Pwm};

use super::*;

/// A hobby servo at 50 Hz: 1500 µs centre, 10 µs/°, ±30° of surface, 1100..1900 µs stops.
fn spec() -> ServoSpec {
    ServoSpec {
        period_us: 20_000.0,
        centre_us: 1500.0,
        us_per_degree: 10.0,
        inverted: false,
        min_angle_deg: -30.0,
        max_angle_deg: 30.0,
        min_pulse_us: 1100.0,
        max_pulse_us: 1900.0,
    }
}

fn close(a: f32, b: f32) -> bool {
    (a - b).abs() < 1e-3
}

#[test]
fn zero_degrees_is_the_centre_pulse() {
    let cal = ServoCalibration::new(&spec()).unwrap();
    assert!(close(cal.pulse_us(Radians::ZERO), 1500.0));
    assert_eq!(cal.period_us(), 20_000.0);
}

#[test]
fn ten_degrees_is_a_hundred_microseconds_either_way() {
    let cal = ServoCalibration::new(&spec()).unwrap();
    assert!(close(cal.pulse_us(Radians::from_degrees(10.0)), 1600.0));
    assert!(close(cal.pulse_us(Radians::from_degrees(-10.0)), 1400.0));
    let inverted = ServoCalibration::new(&ServoSpec {
        inverted: true,
        ..spec()
    })
    .unwrap();
    assert!(close(
        inverted.pulse_us(Radians::from_degrees(10.0)),
        1400.0
    ));
    assert!(close(inverted.angle(1400.0).to_degrees(), 10.0));
}

#[test]
fn angle_inverts_pulse_within_the_limits() {
    let cal = ServoCalibration::new(&spec()).unwrap();
    for degrees in [-30.0, -12.5, 0.0, 7.0, 30.0] {
        let pulse = cal.pulse_us(Radians::from_degrees(degrees));
        assert!(close(cal.angle(pulse).to_degrees(), degrees), "{degrees}");
    }
}

#[test]
fn commands_beyond_the_angle_limits_are_clamped_to_them() {
    let cal = ServoCalibration::new(&spec()).unwrap();
    assert!(close(
        cal.limit(Radians::from_degrees(45.0)).to_degrees(),
        30.0
    ));
    assert!(close(
        cal.limit(Radians::from_degrees(-45.0)).to_degrees(),
        -30.0
    ));
    assert!(close(cal.pulse_us(Radians::from_degrees(45.0)), 1800.0));
    assert!(close(cal.pulse_us(Radians::from_degrees(-45.0)), 1200.0));
}

#[test]
fn non_finite_commands_go_to_neutral() {
    let cal = ServoCalibration::new(&spec()).unwrap();
    for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
        assert_eq!(cal.limit(Radians::new(bad)), Radians::ZERO);
        assert!(close(cal.pulse_us(Radians::new(bad)), 1500.0));
    }
}

#[test]
fn the_pulse_limits_hold_even_when_the_angle_limits_reach_past_them() {
    let cal = ServoCalibration::new(&ServoSpec {
        min_angle_deg: -60.0,
        max_angle_deg: 60.0,
        ..spec()
    })
    .unwrap();
    assert!(close(cal.pulse_us(Radians::from_degrees(50.0)), 1900.0));
    assert!(close(cal.pulse_us(Radians::from_degrees(-50.0)), 1100.0));
}

#[test]
fn two_points_give_the_centre_and_slope() {
    let cal = ServoCalibration::from_two_points(&spec(), (-20.0, 1250.0), (20.0, 1730.0)).unwrap();
    // Slope 480/40 = 12 µs/°, centre 1250 + 12·20 = 1490 µs.
    assert!(close(cal.pulse_us(Radians::ZERO), 1490.0));
    assert!(close(cal.pulse_us(Radians::from_degrees(10.0)), 1610.0));
    let falling =
        ServoCalibration::from_two_points(&spec(), (-20.0, 1730.0), (20.0, 1250.0)).unwrap();
    assert!(close(falling.pulse_us(Radians::from_degrees(10.0)), 1370.0));
}

#[test]
fn bad_two_point_calibrations_are_refused() {
    assert_eq!(
        ServoCalibration::from_two_points(&spec(), (10.0, 1500.0), (10.0, 1600.0)),
        Err(CalibrationError::Slope)
    );
    assert_eq!(
        ServoCalibration::from_two_points(&spec(), (-10.0, 1500.0), (10.0, 1500.0)),
        Err(CalibrationError::Slope)
    );
    assert_eq!(
        ServoCalibration::from_two_points(&spec(), (f32::NAN, 1500.0), (10.0, 1500.0)),
        Err(CalibrationError::NonFinite)
    );
}

#[test]
fn bad_calibrations_are_refused_with_their_reason() {
    let cases = [
        (
            ServoSpec {
                centre_us: f32::NAN,
                ..spec()
            },
            CalibrationError::NonFinite,
        ),
        (
            ServoSpec {
                period_us: f32::INFINITY,
                ..spec()
            },
            CalibrationError::NonFinite,
        ),
        (
            ServoSpec {
                min_pulse_us: 0.0,
                ..spec()
            },
            CalibrationError::PulseLimits,
        ),
        (
            ServoSpec {
                min_pulse_us: 1900.0,
                ..spec()
            },
            CalibrationError::PulseLimits,
        ),
        (
            ServoSpec {
                max_pulse_us: 20_001.0,
                ..spec()
            },
            CalibrationError::PulseLimits,
        ),
        (
            ServoSpec {
                centre_us: 1000.0,
                ..spec()
            },
            CalibrationError::Centre,
        ),
        (
            ServoSpec {
                centre_us: 2000.0,
                ..spec()
            },
            CalibrationError::Centre,
        ),
        (
            ServoSpec {
                us_per_degree: 0.0,
                ..spec()
            },
            CalibrationError::Slope,
        ),
        (
            ServoSpec {
                us_per_degree: -10.0,
                ..spec()
            },
            CalibrationError::Slope,
        ),
        (
            ServoSpec {
                min_angle_deg: 0.0,
                ..spec()
            },
            CalibrationError::AngleLimits,
        ),
        (
            ServoSpec {
                max_angle_deg: 0.0,
                ..spec()
            },
            CalibrationError::AngleLimits,
        ),
    ];
    for (bad, reason) in cases {
        assert_eq!(ServoCalibration::new(&bad), Err(reason), "{bad:?}");
    }
    // The edges themselves are valid.
    assert!(
        ServoCalibration::new(&ServoSpec {
            max_pulse_us: 20_000.0,
            centre_us: 1100.0,
            ..spec()
        })
        .is_ok()
    );
    assert!(
        ServoCalibration::new(&ServoSpec {
            centre_us: 1900.0,
            ..spec()
        })
        .is_ok()
    );
}

#[test]
fn duty_is_the_pulse_over_the_period_in_counts() {
    let cal = ServoCalibration::new(&spec()).unwrap();
    // 1500 µs of 20 000 µs at 10 000 counts: 750; 1600 µs: 800.
    assert_eq!(cal.duty(Radians::ZERO, 10_000), 750);
    assert_eq!(cal.duty(Radians::from_degrees(10.0), 10_000), 800);
    // 1500/20000·65535 = 4915.125 → 4915; 1510/20000·65535 = 4947.9 → 4948 (rounded).
    assert_eq!(cal.duty(Radians::ZERO, u16::MAX), 4915);
    assert_eq!(cal.duty(Radians::from_degrees(1.0), u16::MAX), 4948);
    assert!(close(cal.pulse_of_duty(800, 10_000), 1600.0));
    assert_eq!(cal.pulse_of_duty(800, 0), 0.0);
}

#[test]
fn a_full_period_pulse_is_the_full_duty() {
    let cal = ServoCalibration::new(&ServoSpec {
        period_us: 1900.0,
        ..spec()
    })
    .unwrap();
    assert_eq!(cal.duty(Radians::from_degrees(30.0), 1000), 947);
    let full = ServoCalibration::new(&ServoSpec {
        period_us: 1900.0,
        min_angle_deg: -60.0,
        max_angle_deg: 60.0,
        ..spec()
    })
    .unwrap();
    assert_eq!(full.duty(Radians::from_degrees(60.0), 1000), 1000);
}

#[test]
fn command_writes_the_duty_and_returns_the_limited_angle() {
    let pwm = PwmMock::new(&[
        Pwm::max_duty_cycle(10_000),
        Pwm::set_duty_cycle(800),
        Pwm::max_duty_cycle(10_000),
        Pwm::set_duty_cycle(900),
        Pwm::max_duty_cycle(10_000),
        Pwm::set_duty_cycle(750),
    ]);
    let mut servo = FinServo::new(pwm, ServoCalibration::new(&spec()).unwrap());
    assert!(close(
        servo
            .command(Radians::from_degrees(10.0))
            .unwrap()
            .to_degrees(),
        10.0
    ));
    assert!(close(
        servo
            .command(Radians::from_degrees(90.0))
            .unwrap()
            .to_degrees(),
        30.0
    ));
    assert_eq!(
        servo.command(Radians::new(f32::NAN)).unwrap(),
        Radians::ZERO
    );
    assert_eq!(
        servo.calibration(),
        &ServoCalibration::new(&spec()).unwrap()
    );
    servo.release().done();
}

#[test]
fn a_pwm_error_is_reported() {
    let pwm = PwmMock::new(&[
        Pwm::max_duty_cycle(10_000),
        Pwm::set_duty_cycle(750).with_error(MockError::Io(std::io::ErrorKind::Other)),
    ]);
    let mut servo = FinServo::new(pwm, ServoCalibration::new(&spec()).unwrap());
    assert_eq!(servo.command(Radians::ZERO), Err(ErrorKind::Other));
    servo.release().done();
}

//! PWM fin servos in the node's step, against embedded-hal-mock.

use super::*;
use crate::onboard::{Leak, OnboardDepth};
use crate::{Node, NodeConfig};
use auv_core::presets;
use auv_drivers::servo::{ServoCalibration, ServoSpec};
use embedded_hal_mock::eh1::MockError;
use embedded_hal_mock::eh1::pwm::{Mock as PwmMock, Transaction as Pwm};
use protocol::{Message, SensorFrame, Transmitter};

/// 50 Hz, 1500 µs centre, 10 µs/°, ±30°, 1100..1900 µs.
fn calibration(inverted: bool) -> ServoCalibration {
    ServoCalibration::new(&ServoSpec {
        period_us: 20_000.0,
        centre_us: 1500.0,
        us_per_degree: 10.0,
        inverted,
        min_angle_deg: -30.0,
        max_angle_deg: 30.0,
        min_pulse_us: 1100.0,
        max_pulse_us: 1900.0,
    })
    .unwrap()
}

fn degrees(d: [f32; MAX_SURFACES]) -> [Radians; MAX_SURFACES] {
    d.map(Radians::from_degrees)
}

#[test]
fn each_fitted_surface_gets_its_duty_and_the_others_none() {
    // 10 000 counts a period: 1500 µs is 750, each degree 5 counts.
    let first = PwmMock::new(&[Pwm::max_duty_cycle(10_000), Pwm::set_duty_cycle(800)]);
    let third = PwmMock::new(&[Pwm::max_duty_cycle(10_000), Pwm::set_duty_cycle(775)]);
    let mut fins = FinPwm::new([
        Some(FinServo::new(first.clone(), calibration(false))),
        None,
        Some(FinServo::new(third.clone(), calibration(true))),
        None,
        None,
    ]);
    let out = fins.command(&degrees([10.0, 3.0, -5.0, 4.0, 2.0]));
    assert_eq!(out[1], None);
    assert_eq!(out[3], None);
    assert_eq!(out[4], None);
    assert!((out[0].unwrap().to_degrees() - 10.0).abs() < 1e-4);
    assert!((out[2].unwrap().to_degrees() + 5.0).abs() < 1e-4);
    assert_eq!(fins.failures(), 0);
    assert!(fins.servos()[1].is_none() && fins.servos()[0].is_some());
    let (mut first, mut third) = (first, third);
    first.done();
    third.done();
}

#[test]
fn a_failed_write_is_counted_and_the_other_fins_still_driven() {
    let broken = PwmMock::new(&[
        Pwm::max_duty_cycle(10_000),
        Pwm::set_duty_cycle(750).with_error(MockError::Io(std::io::ErrorKind::Other)),
        Pwm::max_duty_cycle(10_000),
        Pwm::set_duty_cycle(750).with_error(MockError::Io(std::io::ErrorKind::Other)),
    ]);
    let good = PwmMock::new(&[
        Pwm::max_duty_cycle(10_000),
        Pwm::set_duty_cycle(700),
        Pwm::max_duty_cycle(10_000),
        Pwm::set_duty_cycle(700),
    ]);
    let mut fins = FinPwm::new([
        Some(FinServo::new(broken.clone(), calibration(false))),
        Some(FinServo::new(good.clone(), calibration(false))),
        None,
        None,
        None,
    ]);
    for _ in 0..2 {
        let out = fins.command(&degrees([0.0, -10.0, 0.0, 0.0, 0.0]));
        assert_eq!(out[0], None);
        assert!(out[1].is_some());
    }
    assert_eq!(fins.failures(), 2);
    let (mut broken, mut good) = (broken, good);
    broken.done();
    good.done();
}

/// Sensors that read a fixed value and remember the surfaces they were given.
#[derive(Default)]
struct Recording {
    reading: Onboard,
    given: Option<[Radians; MAX_SURFACES]>,
}

impl Peripherals for Recording {
    fn read(&mut self) -> Onboard {
        self.reading
    }

    fn actuate(&mut self, surfaces: &[Radians; MAX_SURFACES]) {
        self.given = Some(*surfaces);
    }
}

#[test]
fn the_step_gives_the_boards_actuators_the_commanded_surfaces() {
    let mut node = Node::new(presets::remus100(), NodeConfig::new(10_000).unwrap()).unwrap();
    let mut tx = Transmitter::new();
    let frame = tx
        .encode(&Message::Sensor(SensorFrame {
            tick: 1,
            depth: 5.0,
            speed: 1.5,
            rpm: 1200.0,
            pitch: 0.1,
            ..SensorFrame::default()
        }))
        .unwrap();
    let _ = node.on_frame(frame.id(), frame.payload(), 1);
    let mut board = WithFins {
        sensors: Recording::default(),
        fins: FinPwm::<PwmMock>::new([None, None, None, None, None]),
    };
    assert_eq!(board.read().leak, Leak::Dry);
    let report = node.step_with(1, &mut board);
    assert_eq!(board.sensors.given, Some(report.outputs.surfaces));
}

#[test]
fn with_fins_drives_its_servos_after_the_sensors() {
    let pwm = PwmMock::new(&[Pwm::max_duty_cycle(10_000), Pwm::set_duty_cycle(850)]);
    let reading = Onboard {
        depth: OnboardDepth::Reading(auv_core::units::Meters::new(7.5)),
        leak: Leak::Wet,
    };
    let mut board = WithFins {
        sensors: Recording {
            reading,
            given: None,
        },
        fins: FinPwm::new([
            None,
            None,
            None,
            Some(FinServo::new(pwm.clone(), calibration(false))),
            None,
        ]),
    };
    assert_eq!(board.read(), reading);
    let surfaces = degrees([0.0, 0.0, 0.0, 20.0, 0.0]);
    board.actuate(&surfaces);
    assert_eq!(board.sensors.given, Some(surfaces));
    let mut pwm = pwm;
    pwm.done();
}

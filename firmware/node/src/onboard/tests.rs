//! The on-board peripherals in the node's step.

use super::*;
use crate::{Node, NodeConfig};
use auv_core::fault::FaultFlags;
use auv_core::presets;
use auv_drivers::leak::ActiveLevel;
use auv_drivers::mock::{
    EXAMPLE_D1, EXAMPLE_D2, EXAMPLE_PROM, conversion_transactions, init_transactions,
};
use auv_drivers::ms5837::{ADDRESS, CMD_RESET, Osr};
use embedded_hal::i2c::ErrorKind;
use embedded_hal_mock::eh1::delay::NoopDelay;
use embedded_hal_mock::eh1::digital::{Mock as PinMock, State, Transaction as Pin};
use embedded_hal_mock::eh1::i2c::{Mock as I2cMock, Transaction as I2c};
use protocol::{Message, SensorFrame, Transmitter};

struct Fixed(Onboard);

impl Peripherals for Fixed {
    fn read(&mut self) -> Onboard {
        self.0
    }
}

fn sample() -> NavSample {
    NavSample {
        depth: Meters::new(5.0),
        ..NavSample::default()
    }
}

#[test]
fn an_onboard_depth_replaces_the_frames_depth_only() {
    let out = apply(Some(sample()), OnboardDepth::Reading(Meters::new(7.25))).unwrap();
    assert_eq!(out.depth, Meters::new(7.25));
    assert_eq!(
        NavSample {
            depth: sample().depth,
            ..out
        },
        sample()
    );
    assert_eq!(
        apply(Some(sample()), OnboardDepth::NotFitted),
        Some(sample())
    );
    assert_eq!(apply(None, OnboardDepth::Reading(Meters::new(1.0))), None);
}

#[test]
fn a_failed_onboard_reading_drops_the_sample() {
    assert_eq!(apply(Some(sample()), OnboardDepth::Failed), None);
}

#[test]
fn no_peripherals_read_nothing() {
    assert_eq!(NoPeripherals.read(), Onboard::NONE);
}

fn feed_sensor(node: &mut Node, tx: &mut Transmitter, tick: u32) {
    let frame = tx
        .encode(&Message::Sensor(SensorFrame {
            tick,
            depth: 5.0,
            speed: 1.5,
            rpm: 1200.0,
            heading: 0.001 * f32::from(u16::try_from(tick).unwrap()),
            ..SensorFrame::default()
        }))
        .unwrap();
    let _ = node.on_frame(frame.id(), frame.payload(), tick);
}

#[test]
fn a_wet_leak_detector_raises_leak_and_surfaces_on_that_step() {
    let mut node = Node::new(presets::remus100(), NodeConfig::new(20_000).unwrap()).unwrap();
    let mut tx = Transmitter::new();
    let mut dry = Fixed(Onboard::NONE);
    for tick in 0..5 {
        feed_sensor(&mut node, &mut tx, tick);
        let report = node.step_with(tick, &mut dry);
        assert!(!report.outputs.faults.contains(FaultFlags::LEAK));
    }
    feed_sensor(&mut node, &mut tx, 5);
    let mut wet = Fixed(Onboard {
        depth: OnboardDepth::NotFitted,
        leak: Leak::Wet,
    });
    let report = node.step_with(5, &mut wet);
    assert!(report.outputs.faults.contains(FaultFlags::LEAK));
    assert_eq!(report.outputs.mode, auv_core::Mode::Surface);
}

#[test]
fn the_core_sees_the_onboard_depth() {
    let mut node = Node::new(presets::remus100(), NodeConfig::new(20_000).unwrap()).unwrap();
    let mut tx = Transmitter::new();
    let mut board = Fixed(Onboard {
        depth: OnboardDepth::Reading(Meters::new(200.0)),
        leak: Leak::Dry,
    });
    // 200 m is beyond the REMUS envelope (100 m): only the on-board depth can trip it.
    for tick in 0..3 {
        feed_sensor(&mut node, &mut tx, tick);
        node.step_with(tick, &mut board);
    }
    assert!(
        node.autopilot()
            .faults()
            .contains(FaultFlags::DEPTH_ENVELOPE)
    );
}

#[test]
fn depth_and_leak_reads_the_sensor_through_the_driver() {
    let osr = Osr::Osr256;
    let mut list = init_transactions(&EXAMPLE_PROM);
    list.extend(conversion_transactions(osr.d1_command(), EXAMPLE_D1));
    list.extend(conversion_transactions(osr.d2_command(), EXAMPLE_D2));
    let i2c = I2cMock::new(&list);
    let pin = PinMock::new(&[Pin::get(State::High)]);
    let leak = LeakDetector::new(pin.clone(), ActiveLevel::High, 1).unwrap();
    let mut board = DepthAndLeak::new(
        Ms5837::new(i2c.clone(), NoopDelay::new(), osr),
        DepthConversion::SEA_WATER,
        Some(leak),
    );
    let read = board.read();
    // 3999.8 mbar under the standard atmosphere in sea water: 29.711 m.
    let OnboardDepth::Reading(depth) = read.depth else {
        panic!("{read:?}")
    };
    assert!((depth.get() - 29.711).abs() < 1e-3);
    assert_eq!(read.leak, Leak::Wet);
    assert_eq!(board.failures(), 0);
    let mut i2c = i2c;
    i2c.done();
    let mut pin = pin;
    pin.done();
}

#[test]
fn a_sensor_that_does_not_answer_is_a_failed_depth_and_retried() {
    let i2c = I2cMock::new(&[
        I2c::write(ADDRESS, vec![CMD_RESET]).with_error(ErrorKind::Other),
        I2c::write(ADDRESS, vec![CMD_RESET]).with_error(ErrorKind::Other),
    ]);
    let mut board: DepthAndLeak<_, _, PinMock> = DepthAndLeak::new(
        Ms5837::new(i2c.clone(), NoopDelay::new(), Osr::Osr256),
        DepthConversion::SEA_WATER,
        None,
    );
    assert_eq!(board.read().depth, OnboardDepth::Failed);
    let second = board.read();
    assert_eq!(second.depth, OnboardDepth::Failed);
    assert_eq!(second.leak, Leak::Dry);
    assert_eq!(board.failures(), 2);
    let mut i2c = i2c;
    i2c.done();
}

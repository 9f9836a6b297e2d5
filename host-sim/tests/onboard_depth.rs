//! The depth step flown with the depth read through the MS5837 driver on the node's own I²C
//! (`[onboard]`) against the same step with the depth from the sensor frame, and the leak
//! probe tripped by the scenario.
//!
//! The on-board sensor resolves 0.1 mbar = 10 Pa, 0.99 mm of sea water (1025 kg/m³); the
//! simulated device rounds the plant's pressure to that count, so the node's depth differs
//! from the frame's by at most half a count, 0.5 mm, plus the f32 rounding of the pressure
//! (about 0.02 Pa at 2.5 bar, 0.002 mm). The closed loop carries that input difference
//! through the depth, pitch and plane loops; the trajectories must stay within one count.

mod common;

use auv_core::fault::FaultFlags;
use host_sim::link::{self, Kind};

const SCENARIO: &str = "remus_depth_step_i2c.toml";

/// One count of the MS5837-30BA (10 Pa) in metres of sea water.
const COUNT_M: f64 = 10.0 / (1025.0 * 9.806_65);

#[test]
fn i2c_depth_flies_the_step_like_the_sensor_frame_within_one_count() {
    let mut i2c = common::scenario(SCENARIO);
    let leak = i2c.onboard.and_then(|o| o.leak_tick).expect("a leak tick");
    // Up to the leak: 60 s, the step at 10 s and 50 s of settling.
    i2c.ticks = leak;
    let mut can = i2c.clone();
    can.onboard = None;
    let (a, b) = (common::fly(&i2c), common::fly(&can));
    assert_eq!(a.len(), b.len());
    let worst = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x.position[2] - y.position[2]).abs())
        .fold(0.0, f64::max);
    println!(
        "largest depth difference I2C vs sensor frame: {:.3} mm (one count {:.3} mm)",
        worst * 1e3,
        COUNT_M * 1e3
    );
    assert!(worst <= COUNT_M, "{worst} m");
    // Both reach the new depth and neither latched a fault.
    common::assert_settled_at(&[&a, &b], 15.0);
    // The I²C run really used its own depth: the node differs from the sensor-frame run.
    assert!(
        worst > 0.0,
        "the runs are identical: the on-board depth was not used"
    );
}

#[test]
fn a_tripped_leak_latches_leak_and_surfaces_after_the_debounce() {
    let s = common::scenario(SCENARIO);
    let onboard = s.onboard.expect("[onboard]");
    let leak = onboard.leak_tick.expect("a leak tick");
    let records = common::fly(&s);
    let first = records
        .iter()
        .find(|r| r.faults & FaultFlags::LEAK.bits() != 0)
        .expect("LEAK latched");
    // Wet from tick `leak` on, polled once per step: the 3rd wet poll is tick leak + 2.
    let expected = leak + u32::from(onboard.spec.leak_samples) - 1;
    assert_eq!(first.tick, expected);
    assert_eq!(first.faults, FaultFlags::LEAK.bits());
    assert_eq!(first.mode, protocol::Mode::Surface);
    let before = &records[usize::try_from(expected).unwrap() - 1];
    assert_eq!(before.faults, 0);
    assert_eq!(before.mode, protocol::Mode::Autopilot);
    // Surface: nose up and climbing with thrust by the end (20 s later).
    let last = records.last().unwrap();
    assert_eq!(last.mode, protocol::Mode::Surface);
    assert!(
        last.position[2] < first.position[2] - 1.0,
        "{} m",
        last.position[2]
    );
    assert!(last.command.rpm > 0.0);
}

#[test]
fn onboard_devices_are_refused_on_a_link_that_runs_the_node_elsewhere() {
    let s = common::scenario(SCENARIO);
    let spec = s.onboard.unwrap().spec;
    let kind = Kind::Can {
        iface: "vcan0".to_owned(),
        timing: link::Timing::Lockstep,
        timeout: std::time::Duration::from_millis(10),
        loss_ticks: None,
    };
    assert!(link::open_onboard(&kind, s.preset, s.period, spec).is_err());
}

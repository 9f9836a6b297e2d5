//! Detector tests: each fault's detection time in ticks, and what reaches the loops.

use super::*;
use crate::presets::remus100;
use crate::units::{Meters, MetersPerSecond, Radians};

/// Detection times of the REMUS preset at the project's 100 Hz (ticks), the numbers the
/// module docs state.
struct Options {
    stale: usize,
    /// 1 s at 100 Hz.
    boot: usize,
    /// 1 s at 50 Hz: the deadline is a time, not a tick count.
    boot_at_50_hz: usize,
    frozen: usize,
    envelope: usize,
}

const OPTIONS: Options = Options {
    stale: 3,
    boot: 100,
    boot_at_50_hz: 50,
    frozen: 5,
    envelope: 3,
};

/// The project's control period (100 Hz).
const DT: Seconds = Seconds::new(0.01);

/// A plausible sample whose values change with `k` (so it is never frozen).
fn sample(k: usize) -> NavSample {
    let k = k as f32;
    NavSample {
        heading: Radians::new(0.001 * k),
        depth: Meters::new(5.0 + 0.001 * k),
        speed: MetersPerSecond::new(1.5),
        ..NavSample::default()
    }
}

#[test]
fn stale_after_three_missing_ticks_and_a_gap_of_two_does_not_trip() {
    let config = remus100();
    let mut monitor = FaultMonitor::new();
    assert!(
        monitor
            .observe(Some(&sample(0)), false, config.thresholds(), DT)
            .raised
            .is_empty()
    );
    for _ in 0..OPTIONS.stale - 1 {
        assert!(
            monitor
                .observe(None, false, config.thresholds(), DT)
                .raised
                .is_empty()
        );
    }
    // A gap of 2 followed by a sample: no trip.
    assert!(
        monitor
            .observe(Some(&sample(1)), false, config.thresholds(), DT)
            .raised
            .is_empty()
    );
    for tick in 1..=OPTIONS.stale {
        let raised = monitor.observe(None, false, config.thresholds(), DT).raised;
        assert_eq!(
            raised.contains(FaultFlags::SENSOR_STALE),
            tick == OPTIONS.stale
        );
    }
}

#[test]
fn never_started_stream_trips_at_the_boot_deadline() {
    // 1 s: the 100th tick at 100 Hz and the 50th at 50 Hz (the sum of 100 steps of 0.01 s
    // in f32 is 0.99999934, hence the half-tick tolerance), never before.
    let config = remus100();
    for (dt, boot) in [
        (DT, OPTIONS.boot),
        (Seconds::new(0.02), OPTIONS.boot_at_50_hz),
    ] {
        let mut monitor = FaultMonitor::new();
        for tick in 1..=boot + 3 {
            let raised = monitor.observe(None, false, config.thresholds(), dt).raised;
            assert_eq!(
                raised.contains(FaultFlags::SENSOR_STALE),
                tick >= boot,
                "tick {tick} at dt {dt:?}"
            );
        }
        assert!(!monitor.stream_valid(1));
    }
}

#[test]
fn non_finite_and_implausible_samples_are_dropped_on_the_first_tick() {
    let config = remus100();
    let mut monitor = FaultMonitor::new();
    monitor.observe(Some(&sample(0)), true, config.thresholds(), DT);
    let good = monitor.last_sample();
    let bad_values = [
        NavSample {
            yaw_rate: crate::units::RadiansPerSecond::new(f32::NAN),
            ..sample(1)
        },
        NavSample {
            depth: Meters::new(f32::INFINITY),
            ..sample(1)
        },
        NavSample {
            surfaces: [Radians::new(f32::NEG_INFINITY); 5],
            ..sample(1)
        },
    ];
    for bad in bad_values {
        let o = monitor.observe(Some(&bad), true, config.thresholds(), DT);
        assert!(o.sample.is_none());
        assert!(o.raised.contains(FaultFlags::SENSOR_NON_FINITE));
        assert_eq!(monitor.last_sample(), good);
    }
    let implausible = NavSample {
        pitch: Radians::new(2.0),
        ..sample(2)
    };
    let o = monitor.observe(Some(&implausible), true, config.thresholds(), DT);
    assert!(o.sample.is_none() && o.raised.contains(FaultFlags::SENSOR_OUT_OF_RANGE));
    assert_eq!(monitor.last_sample(), good);
}

#[test]
fn frozen_after_five_identical_samples_while_armed_only() {
    let config = remus100();
    let mut armed = FaultMonitor::new();
    let mut idle = FaultMonitor::new();
    let s = sample(7);
    armed.observe(Some(&s), true, config.thresholds(), DT);
    idle.observe(Some(&s), false, config.thresholds(), DT);
    for repeat in 1..=OPTIONS.frozen {
        let raised = armed
            .observe(Some(&s), true, config.thresholds(), DT)
            .raised;
        assert_eq!(
            raised.contains(FaultFlags::SENSOR_FROZEN),
            repeat == OPTIONS.frozen
        );
        assert!(
            idle.observe(Some(&s), false, config.thresholds(), DT)
                .raised
                .is_empty()
        );
    }
    let mut off = remus100();
    off.failsafe.frozen_ticks = 0;
    let mut disabled = FaultMonitor::new();
    for _ in 0..20 {
        assert!(
            disabled
                .observe(Some(&s), true, off.thresholds(), DT)
                .raised
                .is_empty()
        );
    }
}

#[test]
fn depth_envelope_and_pitch_limit_after_three_samples_beyond() {
    let config = remus100();
    let mut monitor = FaultMonitor::new();
    for k in 1..=OPTIONS.envelope {
        let deep = NavSample {
            depth: Meters::new(100.5),
            ..sample(k)
        };
        let raised = monitor
            .observe(Some(&deep), false, config.thresholds(), DT)
            .raised;
        assert_eq!(
            raised.contains(FaultFlags::DEPTH_ENVELOPE),
            k == OPTIONS.envelope
        );
    }
    assert!(monitor.present().contains(FaultFlags::DEPTH_ENVELOPE));
    monitor.observe(Some(&sample(10)), false, config.thresholds(), DT);
    assert!(monitor.present().is_empty());
    for k in 1..=OPTIONS.envelope {
        let steep = NavSample {
            pitch: Radians::from_degrees(-50.0),
            ..sample(20 + k)
        };
        let raised = monitor
            .observe(Some(&steep), true, config.thresholds(), DT)
            .raised;
        assert_eq!(
            raised.contains(FaultFlags::PITCH_LIMIT),
            k == OPTIONS.envelope
        );
    }
}

#[test]
fn actions_failsafe_wins_over_surface() {
    assert_eq!(FaultFlags::NONE.action(), FaultAction::None);
    assert_eq!(FaultFlags::DEPTH_ENVELOPE.action(), FaultAction::Surface);
    for flag in [
        FaultFlags::SENSOR_STALE,
        FaultFlags::SENSOR_NON_FINITE,
        FaultFlags::SENSOR_OUT_OF_RANGE,
        FaultFlags::SENSOR_FROZEN,
        FaultFlags::PITCH_LIMIT,
        FaultFlags::BAD_TIMESTEP,
    ] {
        assert_eq!(flag.action(), FaultAction::Failsafe);
        assert_eq!(
            (flag | FaultFlags::DEPTH_ENVELOPE).action(),
            FaultAction::Failsafe
        );
    }
}

#[test]
fn each_fault_flag_is_one_bit_at_its_position_in_the_table() {
    for (position, (flag, name)) in FaultFlags::ALL.iter().enumerate() {
        assert_eq!(flag.bits(), 1 << position, "{name}");
    }
    assert_eq!(FaultFlags::from_bits(0x0101).bits(), 0x0101);
    assert_eq!(
        FaultFlags::SENSOR_STALE | FaultFlags::LOOP_OVERRUN,
        FaultFlags::from_bits(0x0101)
    );
    assert!(FaultFlags::SURFACE_ACTION.contains(FaultFlags::OPERATOR_LINK));
    assert!(!FaultFlags::SURFACE_ACTION.intersects(FaultFlags::SENSOR_STALE));
}

#[test]
fn a_leak_is_bit_10_and_surfaces_unless_a_failsafe_fault_is_latched() {
    assert_eq!(FaultFlags::LEAK.bits(), 1 << 10);
    assert!(FaultFlags::SURFACE_ACTION.contains(FaultFlags::LEAK));
    assert_eq!(FaultFlags::LEAK.action(), FaultAction::Surface);
    assert_eq!(
        (FaultFlags::LEAK | FaultFlags::DEPTH_ENVELOPE).action(),
        FaultAction::Surface
    );
    assert_eq!(
        (FaultFlags::LEAK | FaultFlags::SENSOR_STALE).action(),
        FaultAction::Failsafe
    );
}

#[test]
fn a_set_intersects_exactly_the_sets_it_shares_a_flag_with() {
    let latched = FaultFlags::LEAK | FaultFlags::SENSOR_STALE;
    assert!(latched.intersects(FaultFlags::LEAK));
    assert!(latched.intersects(FaultFlags::SURFACE_ACTION));
    assert!(!latched.intersects(FaultFlags::PITCH_LIMIT));
    assert!(!latched.intersects(FaultFlags::NONE));
}

#[test]
fn latching_a_fault_that_is_already_latched_keeps_it() {
    let latched = FaultFlags::LEAK | FaultFlags::SENSOR_STALE;
    assert_eq!(latched.union(FaultFlags::LEAK), latched);
    assert_eq!(latched | latched, latched);
    assert_eq!(
        latched.union(FaultFlags::LEAK | FaultFlags::PITCH_LIMIT),
        FaultFlags::LEAK | FaultFlags::SENSOR_STALE | FaultFlags::PITCH_LIMIT
    );
}

#[test]
fn a_stream_never_seen_is_not_valid_even_for_zero_ticks() {
    let config = remus100();
    let mut monitor = FaultMonitor::new();
    assert!(!monitor.stream_valid(0));
    monitor.observe(Some(&sample(0)), false, config.thresholds(), DT);
    assert!(monitor.stream_valid(0) && monitor.stream_valid(1));
    assert!(!monitor.stream_valid(2));
    monitor.observe(None, false, config.thresholds(), DT);
    assert!(!monitor.stream_valid(0));
}

#[test]
fn a_bad_timestep_during_boot_does_not_move_the_boot_deadline() {
    // A tick with a NaN, infinite, zero or negative dt adds nothing to the time waited: the stream
    // still trips at 1 s of good ticks, never later and never before.
    let config = remus100();
    for bad in [f32::NAN, f32::INFINITY, -0.5, 0.0] {
        let mut monitor = FaultMonitor::new();
        monitor.observe(None, false, config.thresholds(), Seconds::new(bad));
        for tick in 1..=OPTIONS.boot + 3 {
            let raised = monitor.observe(None, false, config.thresholds(), DT).raised;
            assert_eq!(
                raised.contains(FaultFlags::SENSOR_STALE),
                tick >= OPTIONS.boot,
                "tick {tick} after dt {bad}"
            );
        }
    }
}

#[test]
fn depth_and_pitch_exactly_at_the_envelope_limits_never_trip() {
    let config = remus100();
    let envelope = config.vehicle.envelope;
    let mut monitor = FaultMonitor::new();
    for k in 1..=3 * OPTIONS.envelope {
        let at_limit = NavSample {
            depth: envelope.max_depth,
            pitch: if k % 2 == 0 {
                envelope.max_pitch
            } else {
                Radians::new(-envelope.max_pitch.get())
            },
            ..sample(k)
        };
        let o = monitor.observe(Some(&at_limit), true, config.thresholds(), DT);
        assert!(o.sample.is_some(), "sample {k}");
        assert!(o.raised.is_empty(), "sample {k}: {:?}", o.raised);
    }
}

#[test]
fn enabling_the_frozen_check_counts_repeats_from_then_on() {
    // Repeats seen while the check was off (frozen_ticks = 0) do not count once it is on.
    let mut off = remus100();
    off.failsafe.frozen_ticks = 0;
    let on = remus100();
    let s = sample(7);
    let mut monitor = FaultMonitor::new();
    for _ in 0..20 {
        monitor.observe(Some(&s), true, off.thresholds(), DT);
    }
    for repeat in 1..=OPTIONS.frozen {
        let raised = monitor.observe(Some(&s), true, on.thresholds(), DT).raised;
        assert_eq!(
            raised.contains(FaultFlags::SENSOR_FROZEN),
            repeat == OPTIONS.frozen,
            "repeat {repeat}"
        );
    }
}

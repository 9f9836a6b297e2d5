//! Mode and fault behaviour of the whole step: arming, the stale and never-started stream,
//! bad samples, the depth envelope, bad dt, command validation, limits, and a closed loop.

mod common;

use auv_core::actuation::allocation::{Allocator, MAX_SURFACES, SAIL_PLANE, VirtualDemand};
use auv_core::presets::remus100;
use auv_core::units::{
    Meters, MetersPerSecond, NewtonMeters, Radians, RadiansPerSecond, Rpm, Seconds,
};
use auv_core::{
    Autopilot, CommandError, FaultFlags, Inputs, ManualCommand, ManualDemand, Mode, ModeRequest,
    NavSample, Outputs, Setpoint,
};
use common::{fly, remus_with_stream, sample, step};

/// Detection times and tolerances (REMUS preset, 100 Hz).
struct Options {
    /// Ticks from the first missing sample to Failsafe.
    stale_ticks: u32,
    /// Ticks from start-up to the never-started fault (the 1 s boot deadline at 100 Hz).
    boot_ticks: u32,
    /// Ticks of valid samples needed to arm.
    arm_ticks: u32,
    /// Closed loop: heading error after 60 s, degrees.
    heading_deg: f32,
    /// Closed loop: heading overshoot of the 45° change, degrees.
    heading_overshoot_deg: f32,
    /// Closed loop: peak-to-peak heading over the last 30 s, degrees (settled).
    heading_band_deg: f32,
    /// A limit cycle is at least this peak-to-peak, degrees.
    limit_cycle_deg: f32,
    /// Closed loop: depth overshoot of the 8 m change, m.
    depth_overshoot_m: f32,
    /// Closed loop: depth error after 120 s, m.
    depth_m: f32,
    /// Closed loop: speed error after 120 s, m/s.
    speed: f32,
}

const OPTIONS: Options = Options {
    stale_ticks: 3,
    boot_ticks: 100,
    arm_ticks: 3,
    heading_deg: 0.1,
    heading_overshoot_deg: 1.0,
    heading_band_deg: 0.05,
    limit_cycle_deg: 0.5,
    depth_overshoot_m: 0.2,
    depth_m: 0.1,
    speed: 0.02,
};

const SETPOINT: Setpoint = Setpoint {
    heading: Radians::from_degrees(45.0),
    depth: Meters::new(10.0),
    speed: MetersPerSecond::new(1.5),
};

fn armed() -> Autopilot {
    let mut autopilot = remus_with_stream(OPTIONS.arm_ticks);
    autopilot.set_setpoint(SETPOINT).expect("valid setpoint");
    assert_eq!(
        autopilot.request_mode(ModeRequest::Autopilot),
        Ok(Mode::Autopilot)
    );
    for k in 0..10 {
        step(&mut autopilot, Some(sample(100 + k)));
    }
    autopilot
}

#[test]
fn refuses_to_arm_before_the_sensor_stream_is_valid() {
    let mut autopilot = Autopilot::new(remus100()).expect("valid");
    autopilot.set_setpoint(SETPOINT).expect("valid");
    assert_eq!(
        autopilot.request_mode(ModeRequest::Autopilot),
        Err(CommandError::NotAllowed)
    );
    assert_eq!(
        autopilot.request_mode(ModeRequest::Manual),
        Err(CommandError::NotAllowed)
    );
    for k in 0..OPTIONS.arm_ticks {
        assert_eq!(
            autopilot.request_mode(ModeRequest::Manual),
            Err(CommandError::NotAllowed)
        );
        step(&mut autopilot, Some(sample(k)));
    }
    assert_eq!(
        autopilot.request_mode(ModeRequest::Autopilot),
        Ok(Mode::Autopilot)
    );
    // Without a setpoint Autopilot is refused even with a valid stream.
    let mut fresh = remus_with_stream(OPTIONS.arm_ticks);
    assert_eq!(
        fresh.request_mode(ModeRequest::Autopilot),
        Err(CommandError::NotAllowed)
    );
    assert_eq!(fresh.request_mode(ModeRequest::Manual), Ok(Mode::Manual));
}

#[test]
fn never_started_stream_faults_at_the_boot_deadline_and_refuses_to_arm() {
    let mut autopilot = Autopilot::new(remus100()).expect("valid");
    for tick in 1..=OPTIONS.boot_ticks {
        let out = step(&mut autopilot, None);
        let expect = tick == OPTIONS.boot_ticks;
        assert_eq!(
            out.faults.contains(FaultFlags::SENSOR_STALE),
            expect,
            "tick {tick}"
        );
        assert_eq!(out.mode == Mode::Failsafe, expect);
        assert_eq!(out.rpm, Rpm::ZERO);
    }
    // The stream starts: still latched, arming refused until the operator resets.
    for k in 0..5 {
        step(&mut autopilot, Some(sample(k)));
    }
    assert_eq!(autopilot.mode(), Mode::Failsafe);
    assert_eq!(
        autopilot.request_mode(ModeRequest::Manual),
        Err(CommandError::NotAllowed)
    );
    assert_eq!(
        autopilot.request_mode(ModeRequest::ResetFaults),
        Ok(Mode::Idle)
    );
    assert!(autopilot.faults().is_empty());
    assert_eq!(
        autopilot.request_mode(ModeRequest::Manual),
        Ok(Mode::Manual)
    );
}

#[test]
fn stale_stream_gives_failsafe_within_three_ticks_and_latches() {
    let mut autopilot = armed();
    for tick in 1..=OPTIONS.stale_ticks {
        let out = step(&mut autopilot, None);
        assert_eq!(
            out.mode == Mode::Failsafe,
            tick == OPTIONS.stale_ticks,
            "tick {tick}"
        );
    }
    assert!(autopilot.faults().contains(FaultFlags::SENSOR_STALE));
    // Reset is refused while the stream is still missing.
    assert_eq!(
        autopilot.request_mode(ModeRequest::ResetFaults),
        Err(CommandError::NotAllowed)
    );
    // The stream comes back: the fault stays latched, the fins go neutral, the rpm to zero.
    let mut last = step(&mut autopilot, Some(sample(1)));
    for k in 0..200 {
        last = step(&mut autopilot, Some(sample(2 + k)));
        assert_eq!(last.mode, Mode::Failsafe);
    }
    assert!(last.surfaces.iter().all(|a| a.get().abs() < 1e-6));
    assert_eq!(last.rpm, Rpm::ZERO);
    assert_eq!(
        autopilot.request_mode(ModeRequest::Autopilot),
        Err(CommandError::NotAllowed)
    );
    assert_eq!(
        autopilot.request_mode(ModeRequest::Idle),
        Err(CommandError::NotAllowed)
    );
    assert_eq!(
        autopilot.request_mode(ModeRequest::ResetFaults),
        Ok(Mode::Idle)
    );
}

#[test]
fn a_gap_of_two_ticks_does_not_trip() {
    let mut autopilot = armed();
    for k in 0..20 {
        step(&mut autopilot, None);
        step(&mut autopilot, None);
        let out = step(&mut autopilot, Some(sample(200 + k)));
        assert_eq!(out.mode, Mode::Autopilot);
    }
    assert!(autopilot.faults().is_empty());
}

/// Every field of a sample, set to `value`, one at a time.
fn corrupted(value: f32) -> Vec<NavSample> {
    let base = sample(500);
    let mut all = vec![
        NavSample {
            roll: Radians::new(value),
            ..base
        },
        NavSample {
            pitch: Radians::new(value),
            ..base
        },
        NavSample {
            heading: Radians::new(value),
            ..base
        },
        NavSample {
            roll_rate: RadiansPerSecond::new(value),
            ..base
        },
        NavSample {
            pitch_rate: RadiansPerSecond::new(value),
            ..base
        },
        NavSample {
            yaw_rate: RadiansPerSecond::new(value),
            ..base
        },
        NavSample {
            depth: Meters::new(value),
            ..base
        },
        NavSample {
            speed: MetersPerSecond::new(value),
            ..base
        },
        NavSample {
            rpm: Rpm::new(value),
            ..base
        },
    ];
    for i in 0..5 {
        let mut s = base;
        s.surfaces[i] = Radians::new(value);
        all.push(s);
    }
    all
}

#[test]
fn non_finite_or_implausible_sample_faults_at_once_and_never_reaches_the_loops() {
    for (value, flag) in [
        (f32::NAN, FaultFlags::SENSOR_NON_FINITE),
        (f32::INFINITY, FaultFlags::SENSOR_NON_FINITE),
        (f32::NEG_INFINITY, FaultFlags::SENSOR_NON_FINITE),
        (1e9, FaultFlags::SENSOR_OUT_OF_RANGE),
    ] {
        for bad in corrupted(value) {
            let mut autopilot = armed();
            let before = step(&mut autopilot, Some(sample(300)));
            let out = step(&mut autopilot, Some(bad));
            assert!(out.faults.contains(flag), "{bad:?}");
            assert_eq!(out.mode, Mode::Failsafe);
            // The loops' telemetry still holds the last good tick's values: the bad sample
            // did not get into the heading reference, the pitch command or the thrust.
            assert_eq!(out.heading_reference, before.heading_reference);
            let finite = out.surfaces.iter().all(|a| a.is_finite())
                && out.rpm.is_finite()
                && out.heading_reference.is_finite()
                && out.pitch_command.is_finite()
                && out.thrust.is_finite();
            assert!(finite, "{out:?}");
        }
    }
}

/// The Surface action under way: pitch up (θc = surface pitch, 15°), a nose-up plane and a
/// forward rpm.
fn assert_surfacing_with_thrust(out: &Outputs) {
    assert!((out.pitch_command.to_degrees() - 15.0).abs() < 1e-3);
    assert!(
        out.demand.pitch.get() < 0.0,
        "nose-up plane: {:?}",
        out.demand
    );
    assert!(out.rpm.get() > 0.0);
}

#[test]
fn depth_beyond_the_envelope_surfaces_with_thrust_and_latches() {
    let mut autopilot = armed();
    let deep = |k: u32| NavSample {
        depth: Meters::new(100.5),
        ..sample(k)
    };
    let mut out = step(&mut autopilot, Some(deep(1)));
    assert_eq!(out.mode, Mode::Autopilot);
    out = step(&mut autopilot, Some(deep(2)));
    assert_eq!(out.mode, Mode::Autopilot);
    out = step(&mut autopilot, Some(deep(3)));
    assert_eq!(out.mode, Mode::Surface);
    assert!(out.faults.contains(FaultFlags::DEPTH_ENVELOPE));
    for k in 0..100 {
        out = step(&mut autopilot, Some(deep(4 + k)));
    }
    assert_surfacing_with_thrust(&out);
    // Back inside the envelope: still Surface until reset.
    out = step(&mut autopilot, Some(sample(900)));
    assert_eq!(out.mode, Mode::Surface);
    assert_eq!(
        autopilot.request_mode(ModeRequest::Autopilot),
        Err(CommandError::NotAllowed)
    );
    assert_eq!(
        autopilot.request_mode(ModeRequest::ResetFaults),
        Ok(Mode::Idle)
    );
}

#[test]
fn externally_detected_fault_is_latched_with_its_action() {
    let mut autopilot = armed();
    autopilot.raise_fault(FaultFlags::LOOP_OVERRUN);
    assert_eq!(autopilot.mode(), Mode::Failsafe);
    let out = step(&mut autopilot, Some(sample(700)));
    assert!(out.faults.contains(FaultFlags::LOOP_OVERRUN));
    assert_eq!(out.mode, Mode::Failsafe);
    assert_eq!(
        autopilot.request_mode(ModeRequest::Autopilot),
        Err(CommandError::NotAllowed)
    );
    assert_eq!(
        autopilot.request_mode(ModeRequest::ResetFaults),
        Ok(Mode::Idle)
    );
}

#[test]
fn a_leak_surfaces_with_thrust_nose_up_and_stays_latched() {
    let mut autopilot = armed();
    autopilot.raise_fault(FaultFlags::LEAK);
    assert_eq!(autopilot.mode(), Mode::Surface);
    let mut out = step(&mut autopilot, Some(sample(700)));
    assert_eq!(out.mode, Mode::Surface);
    assert!(out.faults.contains(FaultFlags::LEAK));
    for k in 0..100 {
        out = step(&mut autopilot, Some(sample(701 + k)));
    }
    assert_surfacing_with_thrust(&out);
    assert_eq!(
        autopilot.request_mode(ModeRequest::Autopilot),
        Err(CommandError::NotAllowed)
    );
}

#[test]
fn a_leak_while_idle_latches_and_refuses_arming() {
    let mut autopilot = remus_with_stream(OPTIONS.arm_ticks);
    autopilot.set_setpoint(SETPOINT).expect("valid setpoint");
    autopilot.raise_fault(FaultFlags::LEAK);
    assert_eq!(autopilot.mode(), Mode::Surface);
    assert_eq!(
        autopilot.request_mode(ModeRequest::Autopilot),
        Err(CommandError::NotAllowed)
    );
}

#[test]
fn bad_timestep_is_a_latched_fault_and_moves_nothing() {
    for dt in [f32::NAN, 0.0, -0.02, 1.0, f32::INFINITY] {
        let mut autopilot = armed();
        let before = step(&mut autopilot, Some(sample(400)));
        let out = autopilot.step(
            &Inputs {
                nav: Some(sample(401)),
            },
            Seconds::new(dt),
        );
        assert!(out.faults.contains(FaultFlags::BAD_TIMESTEP), "dt {dt}");
        assert_eq!(out.mode, Mode::Failsafe);
        assert_eq!(out.surfaces, before.surfaces);
        step(&mut autopilot, Some(sample(402)));
        assert_eq!(
            autopilot.request_mode(ModeRequest::ResetFaults),
            Ok(Mode::Idle)
        );
    }
}

#[test]
fn setpoints_and_manual_commands_are_validated_on_entry() {
    let mut autopilot = remus_with_stream(3);
    let bad_setpoints = [
        (
            Setpoint {
                heading: Radians::new(f32::NAN),
                ..SETPOINT
            },
            CommandError::NonFinite,
        ),
        (
            Setpoint {
                depth: Meters::new(f32::INFINITY),
                ..SETPOINT
            },
            CommandError::NonFinite,
        ),
        (
            Setpoint {
                depth: Meters::new(100.0),
                ..SETPOINT
            },
            CommandError::OutOfRange,
        ),
        (
            Setpoint {
                depth: Meters::new(-1.0),
                ..SETPOINT
            },
            CommandError::OutOfRange,
        ),
        (
            Setpoint {
                speed: MetersPerSecond::new(3.0),
                ..SETPOINT
            },
            CommandError::OutOfRange,
        ),
        (
            Setpoint {
                heading: Radians::new(1e6),
                ..SETPOINT
            },
            CommandError::OutOfRange,
        ),
    ];
    for (setpoint, error) in bad_setpoints {
        assert_eq!(autopilot.set_setpoint(setpoint), Err(error), "{setpoint:?}");
    }
    assert_eq!(autopilot.setpoint(), None);
    let mut over = [Radians::ZERO; MAX_SURFACES];
    over[0] = Radians::from_degrees(14.0);
    assert_eq!(
        autopilot.set_manual(surfaces_command(over, 0.0)),
        Err(CommandError::OutOfRange)
    );
    let mut sail = [Radians::ZERO; MAX_SURFACES];
    sail[SAIL_PLANE] = Radians::from_degrees(1.0);
    assert_eq!(
        autopilot.set_manual(surfaces_command(sail, 0.0)),
        Err(CommandError::OutOfRange)
    );
    let mut nan_surface = [Radians::ZERO; MAX_SURFACES];
    nan_surface[1] = Radians::new(f32::NAN);
    assert_eq!(
        autopilot.set_manual(surfaces_command(nan_surface, 0.0)),
        Err(CommandError::NonFinite)
    );
    let fast = ManualCommand {
        rpm: Rpm::new(1600.0),
        ..ManualCommand::default()
    };
    assert_eq!(autopilot.set_manual(fast), Err(CommandError::OutOfRange));
    let nan = ManualCommand {
        rpm: Rpm::new(f32::NAN),
        ..ManualCommand::default()
    };
    assert_eq!(autopilot.set_manual(nan), Err(CommandError::NonFinite));
}

#[test]
fn manual_surfaces_and_rpm_are_rate_limited() {
    // REMUS fins: Ω = 60°/s, so 0.6° per 10 ms tick; hard over (13.6°) after
    // ⌈13.6/0.6⌉ = 23 ticks. rpm: 1525 rpm/s, so 15.25 rpm per tick.
    let mut autopilot = remus_with_stream(3);
    let mut surfaces = [Radians::ZERO; MAX_SURFACES];
    surfaces[0] = Radians::from_degrees(13.6);
    surfaces[1] = Radians::from_degrees(-13.6);
    autopilot
        .set_manual(surfaces_command(surfaces, 1000.0))
        .expect("valid");
    assert_eq!(
        autopilot.request_mode(ModeRequest::Manual),
        Ok(Mode::Manual)
    );
    let first = step(&mut autopilot, Some(sample(10)));
    assert!(
        (first.surfaces[0].to_degrees() - 0.6).abs() < 1e-3,
        "{:?}",
        first.surfaces
    );
    assert!((first.surfaces[1].to_degrees() + 0.6).abs() < 1e-3);
    assert!((first.rpm.get() - 15.25).abs() < 1e-3, "{:?}", first.rpm);
    let mut out = first;
    for k in 0..21 {
        out = step(&mut autopilot, Some(sample(11 + k)));
    }
    // 22 ticks: 13.2°, one short of the limit.
    assert!((out.surfaces[0].to_degrees() - 13.2).abs() < 1e-3);
    for k in 21..22 {
        out = step(&mut autopilot, Some(sample(11 + k)));
    }
    assert!((out.surfaces[0].to_degrees() - 13.6).abs() < 1e-3);
    assert!(out.surfaces[2].get().abs() < 1e-6);
}

#[test]
fn closed_loop_reaches_heading_depth_and_speed_on_a_linear_remus() {
    // 45° heading change, 2 m → 10 m, 1.5 m/s, 120 s, on the linear REMUS of `common`.
    let f = fly(remus100(), SETPOINT, 120, 0.0);
    assert!(f.heading_error_half_deg < OPTIONS.heading_deg, "{f:?}");
    assert!((f.end.heading.to_degrees() - 45.0).abs() < OPTIONS.heading_deg);
    assert!(
        f.max_heading_deg - 45.0 < OPTIONS.heading_overshoot_deg,
        "{f:?}"
    );
    assert!(f.heading_band_deg < OPTIONS.heading_band_deg, "{f:?}");
    assert!((f.end.depth - 10.0).abs() < OPTIONS.depth_m, "{f:?}");
    assert!(f.max_depth - 10.0 < OPTIONS.depth_overshoot_m, "{f:?}");
    assert!((f.end.u - 1.5).abs() < OPTIONS.speed, "{f:?}");
}

#[test]
fn slow_rudder_settles_with_gains_that_follow_the_normalized_rate() {
    // REMUS with its 60°/s rudder runs at Ωn = 2.9. After a 0.1 rad/s yaw-rate kick (at
    // 10 s) the preset's gains, which follow eq 36 down to Ωn = 1.5 (scaled by 0.5), settle;
    // they also settle after kicks of 1 rad/s, and with twice the preset's rate-filter time
    // constant (phase margin for the estimator). The gains of Ωn = 5 (the other reading of
    // the seed below Ωn = 5) are more than this rudder can follow and fall into a limit
    // cycle of several degrees peak to peak.
    let settled = fly(remus100(), SETPOINT, 120, 0.1);
    assert!(
        settled.heading_band_deg < OPTIONS.heading_band_deg,
        "{settled:?}"
    );
    let hard = fly(remus100(), SETPOINT, 120, 1.0);
    assert!(hard.heading_band_deg < OPTIONS.heading_band_deg, "{hard:?}");
    let mut slow_filter = remus100();
    slow_filter.estimator.rate_time_constant =
        Seconds::new(2.0 * slow_filter.estimator.rate_time_constant.get());
    let margin = fly(slow_filter, SETPOINT, 120, 0.1);
    assert!(
        margin.heading_band_deg < OPTIONS.heading_band_deg,
        "{margin:?}"
    );
    let mut at_five = remus100();
    at_five.heading.design_range.min = 5.0;
    let cycling = fly(at_five, SETPOINT, 120, 0.1);
    assert!(
        cycling.heading_band_deg > OPTIONS.limit_cycle_deg,
        "{cycling:?}"
    );
}

fn surfaces_command(surfaces: [Radians; MAX_SURFACES], rpm: f32) -> ManualCommand {
    ManualCommand {
        demand: ManualDemand::Surfaces(surfaces),
        rpm: Rpm::new(rpm),
    }
}

fn virtual_command(roll: f32, pitch: f32, yaw: f32) -> ManualCommand {
    ManualCommand {
        demand: ManualDemand::Virtual(VirtualDemand {
            roll: Radians::from_degrees(roll),
            pitch: Radians::from_degrees(pitch),
            yaw: Radians::from_degrees(yaw),
        }),
        rpm: Rpm::new(600.0),
    }
}

#[test]
fn a_virtual_manual_demand_is_allocated_by_the_autopilot() {
    // REMUS cruciform tail: a 4° rudder demand is the two rudders at ±4° (upper and lower
    // fins, opposite hull angles), the stern planes at zero; a pure pitch demand moves only
    // the planes. The surfaces reached after slewing achieve exactly the demand.
    let config = remus100();
    let allocator = Allocator::new(&config.vehicle.tail).unwrap();
    for (roll, pitch, yaw) in [(0.0, 0.0, 4.0), (0.0, -6.0, 0.0), (1.0, 3.0, -5.0)] {
        let mut autopilot = remus_with_stream(3);
        autopilot
            .set_manual(virtual_command(roll, pitch, yaw))
            .expect("within the tail's authority");
        assert_eq!(
            autopilot.request_mode(ModeRequest::Manual),
            Ok(Mode::Manual)
        );
        let mut out = step(&mut autopilot, Some(sample(10)));
        for tick in 0..50 {
            out = step(&mut autopilot, Some(sample(11 + tick)));
        }
        let wanted = VirtualDemand {
            roll: Radians::from_degrees(roll),
            pitch: Radians::from_degrees(pitch),
            yaw: Radians::from_degrees(yaw),
        };
        let expected = allocator.allocate(&wanted, NewtonMeters::ZERO, MetersPerSecond::new(1.0));
        assert_eq!(out.surfaces, expected.surfaces, "{wanted:?}");
        for (got, want) in [
            (out.achieved.roll, wanted.roll),
            (out.achieved.pitch, wanted.pitch),
            (out.achieved.yaw, wanted.yaw),
        ] {
            assert!(
                (got - want).abs().get() < 1e-5,
                "{:?} vs {wanted:?}",
                out.achieved
            );
        }
    }
}

#[test]
fn a_virtual_manual_demand_beyond_the_tail_or_not_finite_is_refused() {
    let mut autopilot = remus_with_stream(3);
    let before = autopilot.set_manual(virtual_command(0.0, 0.0, 4.0));
    assert_eq!(before, Ok(()));
    // REMUS rudders stop at 13.6°: 20° of rudder cannot be given.
    assert_eq!(
        autopilot.set_manual(virtual_command(0.0, 0.0, 20.0)),
        Err(CommandError::OutOfRange)
    );
    for bad in [
        virtual_command(f32::NAN, 0.0, 0.0),
        virtual_command(0.0, f32::INFINITY, 0.0),
        virtual_command(0.0, 0.0, f32::NEG_INFINITY),
    ] {
        assert_eq!(autopilot.set_manual(bad), Err(CommandError::NonFinite));
    }
}

/// `sample(k)` at `depth`, with the shaft and the surfaces where `out` commanded them (an
/// ideal actuator: the feedback check stays quiet however long the test runs).
fn followed(k: u32, depth: f32, out: &Outputs) -> NavSample {
    NavSample {
        depth: Meters::new(depth),
        rpm: out.rpm,
        surfaces: out.surfaces,
        ..sample(k)
    }
}

#[test]
fn the_accepted_setpoint_and_the_estimate_are_read_back() {
    let mut autopilot = Autopilot::new(remus100()).expect("valid");
    assert_eq!(autopilot.setpoint(), None);
    assert_eq!(autopilot.estimate(), None);
    autopilot.set_setpoint(SETPOINT).expect("valid setpoint");
    assert_eq!(autopilot.setpoint(), Some(SETPOINT));
    // The first sample starts the estimate at its values.
    step(&mut autopilot, Some(sample(0)));
    let estimate = autopilot.estimate().expect("a sample was taken in");
    assert_eq!(estimate.depth, sample(0).depth);
    assert_eq!(estimate.speed, sample(0).speed);
}

#[test]
fn arming_restarts_the_estimate_from_the_sample_at_hand_and_a_change_of_armed_mode_does_not() {
    // Idle at 5 m, then the first armed sample reads 7 m (the vehicle was moved while idle):
    // the loops start from 7 m, not from a filtered value on its way there.
    let mut autopilot = remus_with_stream(50);
    autopilot.set_setpoint(SETPOINT).expect("valid setpoint");
    assert_eq!(
        autopilot.request_mode(ModeRequest::Manual),
        Ok(Mode::Manual)
    );
    let out = step(&mut autopilot, Some(followed(50, 7.0, &Outputs::default())));
    assert_eq!(out.mode, Mode::Manual);
    let depth = |a: &Autopilot| a.estimate().expect("estimate").depth;
    assert_eq!(depth(&autopilot), Meters::new(7.0));
    // Manual to Autopilot is no arming: the same 2 m jump is filtered (1 s time constant).
    let mut out = out;
    for k in 0..50 {
        out = step(&mut autopilot, Some(followed(51 + k, 7.0, &out)));
    }
    assert_eq!(
        autopilot.request_mode(ModeRequest::Autopilot),
        Ok(Mode::Autopilot)
    );
    step(&mut autopilot, Some(followed(101, 9.0, &out)));
    let filtered = depth(&autopilot).get();
    assert!(filtered > 7.0 && filtered < 7.5, "{filtered}");
}

#[test]
fn a_propeller_still_turning_when_armed_is_picked_up_at_its_measured_speed() {
    // REMUS shaft: 1525 rpm/s, 15.25 rpm per tick. Idle, the shaft coasting at 600 rpm;
    // Manual asks for 1000 rpm: the ramp starts from 600, not from the Idle command's 0.
    let mut autopilot = Autopilot::new(remus100()).expect("valid");
    let coasting = |k: u32| NavSample {
        rpm: Rpm::new(600.0),
        ..sample(k)
    };
    for k in 0..3 {
        let out = step(&mut autopilot, Some(coasting(k)));
        assert_eq!(out.rpm, Rpm::ZERO);
    }
    autopilot
        .set_manual(surfaces_command([Radians::ZERO; MAX_SURFACES], 1000.0))
        .expect("valid");
    assert_eq!(
        autopilot.request_mode(ModeRequest::Manual),
        Ok(Mode::Manual)
    );
    let out = step(&mut autopilot, Some(coasting(3)));
    assert!((out.rpm.get() - 615.25).abs() < 1e-3, "{:?}", out.rpm);
}

#[test]
fn a_change_of_armed_mode_keeps_the_propeller_ramp_where_it_was_commanded() {
    // Manual ramps toward 1000 rpm; the measured shaft lags behind at 0 rpm. Autopilot takes
    // over from the commanded rpm (one tick's 15.25 rpm away at most), not the measurement.
    let mut autopilot = remus_with_stream(3);
    autopilot.set_setpoint(SETPOINT).expect("valid setpoint");
    autopilot
        .set_manual(surfaces_command([Radians::ZERO; MAX_SURFACES], 1000.0))
        .expect("valid");
    assert_eq!(
        autopilot.request_mode(ModeRequest::Manual),
        Ok(Mode::Manual)
    );
    let mut before = Outputs::default();
    for k in 0..10 {
        before = step(&mut autopilot, Some(sample(10 + k)));
    }
    assert!((before.rpm.get() - 152.5).abs() < 1e-3, "{:?}", before.rpm);
    assert_eq!(
        autopilot.request_mode(ModeRequest::Autopilot),
        Ok(Mode::Autopilot)
    );
    let out = step(&mut autopilot, Some(sample(20)));
    assert_eq!(out.mode, Mode::Autopilot);
    assert!(
        (out.rpm - before.rpm).abs().get() <= 15.25 + 1e-3,
        "{:?} after {:?}",
        out.rpm,
        before.rpm
    );
}

#[test]
fn a_propeller_short_of_its_demand_in_manual_holds_the_speed_integral_as_the_autopilot_takes_over()
{
    // At 1.5 m/s a shaft still ramping up through 152.5 rpm gives less thrust than the speed
    // loop will ask for: on the first Autopilot tick the speed integral holds (it grows by
    // ki·e·dt when the autopilot is armed from Idle, the propeller having followed its
    // command).
    let setpoint = Setpoint {
        speed: MetersPerSecond::new(2.0),
        ..SETPOINT
    };
    let from_manual = {
        let mut autopilot = remus_with_stream(3);
        autopilot.set_setpoint(setpoint).expect("valid setpoint");
        autopilot
            .set_manual(surfaces_command([Radians::ZERO; MAX_SURFACES], 1000.0))
            .expect("valid");
        autopilot.request_mode(ModeRequest::Manual).expect("armed");
        for k in 0..10 {
            step(&mut autopilot, Some(sample(10 + k)));
        }
        autopilot
            .request_mode(ModeRequest::Autopilot)
            .expect("armed");
        step(&mut autopilot, Some(sample(20)))
    };
    let from_idle = {
        let mut autopilot = remus_with_stream(3);
        autopilot.set_setpoint(setpoint).expect("valid setpoint");
        for k in 0..10 {
            step(&mut autopilot, Some(sample(10 + k)));
        }
        autopilot
            .request_mode(ModeRequest::Autopilot)
            .expect("armed");
        step(&mut autopilot, Some(sample(20)))
    };
    assert_eq!(from_manual.mode, Mode::Autopilot);
    assert_eq!(from_idle.mode, Mode::Autopilot);
    let wound = from_idle.thrust.get() - from_manual.thrust.get();
    // REMUS speed loop: ki = 1 N/(m/s)/s, e = 0.5 m/s, dt = 10 ms.
    assert!(
        (wound - 0.005).abs() < 1e-4,
        "{from_manual:?} {from_idle:?}"
    );
}

#[test]
fn surfacing_stops_the_propeller_at_the_surface_and_a_wave_does_not_restart_it() {
    let mut autopilot = armed();
    autopilot.raise_fault(FaultFlags::LEAK);
    let mut out = step(&mut autopilot, Some(sample(700)));
    let mut k = 701;
    for _ in 0..100 {
        out = step(&mut autopilot, Some(followed(k, 5.0, &out)));
        k += 1;
    }
    assert_surfacing_with_thrust(&out);
    // At the surface (the estimate below surfaced_depth, 0.5 m): neutral, the shaft ramps
    // down to 0 rpm.
    for _ in 0..800 {
        out = step(&mut autopilot, Some(followed(k, 0.0, &out)));
        k += 1;
    }
    assert_eq!(out.mode, Mode::Surface);
    assert_eq!(out.rpm, Rpm::ZERO);
    assert_eq!(out.pitch_command, Radians::ZERO);
    assert!(out.surfaces.iter().all(|a| a.get() == 0.0), "{out:?}");
    // A wave trough puts the sensor 1.5 m down for 3 s: the vehicle stays surfaced.
    for _ in 0..300 {
        out = step(&mut autopilot, Some(followed(k, 1.5, &out)));
        k += 1;
        assert_eq!(out.rpm, Rpm::ZERO, "tick {k}");
        assert_eq!(out.pitch_command, Radians::ZERO, "tick {k}");
    }
    assert!(autopilot.estimate().expect("estimate").depth.get() > 1.0);
    assert_eq!(out.mode, Mode::Surface);
}

#[test]
fn failsafe_ramps_the_propeller_down_at_the_shaft_rate() {
    // Manual at 1000 rpm (reached after ⌈1000/15.25⌉ = 66 ticks); a fault: Failsafe drives the
    // shaft to 0 through its rate limit, 15.25 rpm a tick, not at once.
    let mut autopilot = remus_with_stream(3);
    autopilot
        .set_manual(surfaces_command([Radians::ZERO; MAX_SURFACES], 1000.0))
        .expect("valid");
    autopilot.request_mode(ModeRequest::Manual).expect("armed");
    let mut out = Outputs::default();
    for k in 0..70 {
        out = step(&mut autopilot, Some(followed(10 + k, 5.0, &out)));
    }
    assert_eq!(out.rpm, Rpm::new(1000.0));
    autopilot.raise_fault(FaultFlags::LOOP_OVERRUN);
    for tick in 1..=3 {
        out = step(&mut autopilot, Some(followed(100 + tick, 5.0, &out)));
        assert_eq!(out.mode, Mode::Failsafe);
        let expected = 1000.0 - 15.25 * tick as f32;
        assert!((out.rpm.get() - expected).abs() < 1e-3, "{:?}", out.rpm);
    }
}

#[test]
fn manual_reports_the_demand_of_its_surfaces_and_keeps_the_last_heading_reference() {
    // From Autopilot (its heading reference on its way to 45°) to Manual with ±10°
    // on two fins: the demand telemetry is what the commanded surfaces give (before slewing),
    // the heading reference the last one the heading loop had.
    let mut autopilot = armed();
    let before = step(&mut autopilot, Some(sample(300)));
    assert!(before.heading_reference.get() > 0.0, "{before:?}");
    let mut surfaces = [Radians::ZERO; MAX_SURFACES];
    surfaces[0] = Radians::from_degrees(10.0);
    surfaces[1] = Radians::from_degrees(-10.0);
    autopilot
        .set_manual(surfaces_command(surfaces, 0.0))
        .expect("valid");
    assert_eq!(
        autopilot.request_mode(ModeRequest::Manual),
        Ok(Mode::Manual)
    );
    let allocator = Allocator::new(&remus100().vehicle.tail).unwrap();
    let wanted = allocator.achieved(&surfaces);
    assert!(wanted.yaw.get().abs() > 0.05, "{wanted:?}");
    for k in 0..3 {
        let out = step(&mut autopilot, Some(sample(301 + k)));
        assert_eq!(out.mode, Mode::Manual);
        assert_eq!(out.demand, wanted);
        assert_eq!(out.heading_reference, before.heading_reference);
    }
}

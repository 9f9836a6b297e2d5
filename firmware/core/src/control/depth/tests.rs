//! Depth-loop tests: signs, the reference profile, the feed-forward, limits, the gain
//! schedule, anti-windup, closed-loop steps.

use super::*;
use crate::control::suction::PlaneDerivatives;
use crate::presets::remus100;

/// Thresholds of these tests.
struct Options {
    /// Depth error 40 s after a 5 m step (linear model), m.
    settled: f32,
    /// Largest overshoot of the 5 m step, m.
    overshoot: f32,
    /// Depth error 100 s into a step with a buoyancy drift, m.
    drift_settled: f32,
}

const OPTIONS: Options = Options {
    settled: 0.02,
    overshoot: 0.05,
    drift_settled: 0.02,
};

const DT: Seconds = Seconds::new(0.01);

fn params(suction: bool) -> DepthParams {
    DepthParams {
        suction_enabled: suction,
        ..remus100().depth
    }
}

fn planes() -> PlaneDerivatives {
    remus100().vehicle.planes
}

const PLANE_LIMIT: Radians = Radians::from_degrees(13.6);

fn level(speed: f32) -> PitchState {
    PitchState {
        pitch: Radians::ZERO,
        pitch_rate: RadiansPerSecond::ZERO,
        speed: MetersPerSecond::new(speed),
    }
}

fn at(depth: f32, depth_rate: f32) -> DepthState {
    DepthState {
        depth: Meters::new(depth),
        depth_rate: MetersPerSecond::new(depth_rate),
    }
}

fn step(
    loop_: &mut DepthController,
    p: &DepthParams,
    setpoint: f32,
    depth: DepthState,
    pitch: &PitchState,
) -> DepthOutput {
    loop_.update(
        p,
        &planes(),
        KilogramsPerCubicMeter::new(1026.0),
        Meters::new(setpoint),
        &depth,
        pitch,
        PLANE_LIMIT,
        DT,
    )
}

#[test]
fn the_reference_dives_at_the_pitch_limited_rate_and_brakes_onto_the_setpoint() {
    // REMUS at 1.5 m/s: ż_max = min(0.5, 0.6·1.5·sin 20°) = min(0.5, 0.30782) = 0.30782 m/s,
    // a = 0.05 m/s²: 6.156 s to reach it (0.30782/0.05), covering v²/2a = 0.94754 m, the same
    // to stop, and (5 − 1.89508)/0.30782 = 10.087 s at full rate: 22.40 s for a 5 m step (the
    // discrete braking arrives up to a few steps early). The vehicle follows the reference
    // one step behind (depth and rate of the previous step), so θc is the feed-forward
    // −ż_r/u = −0.30782/1.5 = −0.20521 rad plus what that step of lag asks for:
    // k_z·ż_r·dt = 0.4·0.30782·0.01 = 1.23e-3 m/s more rate, (1 + k_w)/u·1.23e-3 = 0.0025
    // rad, and its integral over 10 s, 0.2·1.23e-3/1.5·10 = 0.0016 rad: −0.2093 rad.
    let p = params(false);
    assert!((p.max_rate(MetersPerSecond::new(1.5)) - 0.30782).abs() < 1e-4);
    let mut loop_ = DepthController::new();
    assert_eq!(loop_.reference(), None);
    let (mut z, mut z_rate) = (10.0_f32, 0.0_f32);
    let mut arrived = None;
    let mut cruise_pitch = 0.0_f32;
    for k in 1..=3000 {
        let out = step(&mut loop_, &p, 15.0, at(z, z_rate), &level(1.5));
        let reference = out.reference.get();
        assert_eq!(loop_.reference(), Some(out.reference), "step {k}");
        let rate = (reference - z) / DT.get();
        assert!((-1e-6..=0.30782 + 1e-3).contains(&rate), "step {k}: {rate}");
        // The acceleration limit holds until the step that lands on the setpoint.
        let landed = (reference - 15.0).abs() < 1e-6;
        assert!(
            landed || (rate - z_rate).abs() <= 0.05 * DT.get() + 1e-4,
            "step {k}"
        );
        assert!(reference <= 15.0 + 1e-6);
        if k == 1000 {
            cruise_pitch = out.pitch_command.get();
        }
        if arrived.is_none() && (reference - 15.0).abs() < 1e-6 {
            arrived = Some(k as f32 * DT.get());
        }
        (z, z_rate) = (reference, rate);
    }
    let arrived = arrived.expect("the reference reaches the setpoint");
    assert!(
        (22.2..=22.45).contains(&arrived),
        "arrived after {arrived} s"
    );
    // At 10 s the reference cruises at full rate.
    assert!((cruise_pitch + 0.2093).abs() < 1e-3, "θc = {cruise_pitch}");
}

#[test]
fn deeper_setpoint_gives_nose_down_pitch_command_and_positive_plane() {
    // A vehicle held level 5 m above the setpoint: within seconds the reference has run
    // ahead and the command saturates: θc = −20°, and at level trim δs = +Δ.
    let p = params(false);
    let mut loop_ = DepthController::new();
    let mut out = DepthOutput::default();
    for _ in 0..2000 {
        out = step(&mut loop_, &p, 10.0, at(5.0, 0.0), &level(1.5));
    }
    assert!(
        (out.pitch_command.to_degrees() + 20.0).abs() < 1e-4,
        "{out:?}"
    );
    assert!((out.plane.get() - PLANE_LIMIT.get()).abs() < 1e-6);
    // On the first step the reference has barely moved: rate 0.05·0.01 = 5e-4 m/s,
    // z_r − z = 5e-6 m, so ż_c = 5e-4 + 0.4·5e-6 = 5.02e-4 m/s and
    // θc = −(1 + k_w)·ż_c/u = −3·5.02e-4/1.5 = −1.004e-3 rad (plus one integral step,
    // −0.2·5.02e-4/1.5·0.01 = −6.69e-7; in f32, 5 + 5e-6 is 5.0000048, which moves the
    // result by 2e-7).
    let mut loop_ = DepthController::new();
    let first = step(&mut loop_, &p, 10.0, at(5.0, 0.0), &level(1.5));
    assert!(
        (first.pitch_command.get() + 1.004e-3 + 6.69e-7).abs() < 1e-6,
        "{first:?}"
    );
    assert!(first.plane.get() > 0.0);
    // That integral step alone, to 1 %.
    let (rate_integral, _) = loop_.integrals();
    assert!(
        (rate_integral.get() / -6.69e-7 - 1.0).abs() < 0.01,
        "{rate_integral:?}"
    );
}

#[test]
fn the_commanded_depth_rate_is_capped_at_what_the_pitch_limit_can_give() {
    // 5 m from the setpoint, held there: the reference runs ahead and k_z·(z_r − z) grows
    // past u·sin θmax, where ż_c stops: 1.5·sin 20° = 0.51303 m/s down, or up for a
    // shallower setpoint; at 0.5 m/s the speed is floored at 0.75 m/s: 0.25652 m/s.
    let p = params(false);
    for (speed, setpoint, cap) in [
        (1.5, 10.0, 0.51303),
        (1.5, 0.0, -0.51303),
        (0.5, 10.0, 0.25652),
    ] {
        let mut loop_ = DepthController::new();
        let mut out = DepthOutput::default();
        for _ in 0..2000 {
            out = step(&mut loop_, &p, setpoint, at(5.0, 0.0), &level(speed));
        }
        let rate = out.depth_rate_command.get();
        assert!(
            (rate - cap).abs() < 1e-5,
            "{speed} m/s to {setpoint} m: {rate}"
        );
    }
}

#[test]
fn the_depth_loop_restarts_its_reference_and_integrals_when_reset() {
    let p = params(false);
    let mut loop_ = DepthController::new();
    for _ in 0..500 {
        step(&mut loop_, &p, 10.0, at(5.0, 0.0), &level(1.5));
    }
    assert!(loop_.reference().is_some_and(|r| r.get() > 5.5));
    assert!(loop_.integrals().1.get() != 0.0);
    loop_.reset();
    assert_eq!(loop_, DepthController::new());
    // Re-engaged at 20 m, the reference starts there, not where it was.
    let out = step(&mut loop_, &p, 20.0, at(20.0, 0.0), &level(1.5));
    assert_eq!(out.reference, Meters::new(20.0));
}

#[test]
fn plane_gains_scale_with_inverse_speed_squared_between_floor_and_cap() {
    let p = params(false);
    // u_ref = 1.5: at 1.0 m/s (1.5/1.0)² = 2.25; at 0.75 m/s 4 = cap; at 3 m/s 0.25 = floor;
    // at 6 m/s 0.0625, floored to 0.25; at 0 m/s the cap.
    let at = |u: f32| gain_schedule(&p, MetersPerSecond::new(u));
    assert!((at(1.0) - 2.25).abs() < 1e-6);
    assert!((at(1.5) - 1.0).abs() < 1e-6);
    assert!((at(0.75) - 4.0).abs() < 1e-6);
    assert!((at(0.3) - 4.0).abs() < 1e-6);
    assert!((at(3.0) - 0.25).abs() < 1e-6);
    assert!((at(6.0) - 0.25).abs() < 1e-6);
    assert!((at(0.0) - 4.0).abs() < 1e-6);
    // No speed known (non-finite): the cap, as at rest.
    for bad in [f32::INFINITY, f32::NAN] {
        assert!((at(bad) - 4.0).abs() < 1e-6, "{bad}");
    }
    // The depth-rate stage divides by u floored where the schedule caps: 1.5/√4 = 0.75 m/s.
    assert!((p.speed_floor() - 0.75).abs() < 1e-6);
}

#[test]
fn integrators_stay_bounded_while_saturated() {
    // 100 m of depth error for 200 s with the vehicle held level (the plant "stuck"): the
    // pitch command sits at -θmax and the plane at +Δ, and neither integrator winds up. The
    // depth-rate integral moves only in the first fraction of a second, before θc
    // saturates: θc = −3·ż_c/1.5 reaches −20° at ż_c = 0.1164 m/s, ~2 s into the reference's
    // acceleration, by which time ∫0.2·ż_c/1.5 dt ≈ 0.2·0.1164·2/(2·1.5) = 0.016 rad; the
    // inner integral likewise until the plane saturates, and within its own limit.
    let p = params(false);
    let mut loop_ = DepthController::new();
    let mut early = (Radians::ZERO, Radians::ZERO);
    for k in 0..20_000 {
        let out = step(&mut loop_, &p, 100.0, at(0.0, 0.0), &level(1.5));
        assert!(out.plane.abs().get() <= PLANE_LIMIT.get() + 1e-6);
        assert!(out.pitch_command.abs().get() <= p.max_pitch_command.get() + 1e-6);
        if k == 300 {
            early = loop_.integrals();
        }
    }
    let (rate, inner) = loop_.integrals();
    assert!(rate.abs().get() < 0.03, "depth-rate integral {rate:?}");
    assert!(inner.abs().get() <= p.pitch_integral_limit.get() + 1e-6);
    assert!(
        (rate.get() - early.0.get()).abs() < 1e-6 && (inner.get() - early.1.get()).abs() < 1e-6,
        "still integrating after 3 s: {early:?} -> {rate:?}, {inner:?}"
    );
}

/// Vertical-plane REMUS model: I_y q̇ = M_uuδs u² δs − W·BG·θ − 5 q, ż = −u·θ + w_b, with
/// I_y = 3.45 + 4.88 = 8.33 kg·m² (Prestero), W·BG = 299 N·0.0196 m = 5.86 N·m,
/// M_uuδs = −12.9651 kg/rad, u = 1.5 m/s and a buoyancy drift w_b (m/s, negative = up).
/// The loop sees the true depth and depth rate. Returns (final depth, largest depth, final
/// integrals).
fn depth_step(target: f32, drift: f32, seconds: usize) -> (f32, f32, (Radians, Radians)) {
    let p = params(false);
    let mut loop_ = DepthController::new();
    let (u, dt) = (1.5_f32, DT.get());
    let (mut z, mut theta, mut q) = (0.0_f32, 0.0_f32, 0.0_f32);
    let mut deepest = f32::MIN;
    for _ in 0..seconds * 100 {
        let z_rate = -u * libm::sinf(theta) + drift;
        let pitch = PitchState {
            pitch: Radians::new(theta),
            pitch_rate: RadiansPerSecond::new(q),
            speed: MetersPerSecond::new(u),
        };
        let out = step(&mut loop_, &p, target, at(z, z_rate), &pitch);
        let moment = -12.9651 * u * u * out.plane.get() - 5.86 * theta - 5.0 * q;
        q += moment / 8.33 * dt;
        theta += q * dt;
        z += z_rate * dt;
        deepest = deepest.max(z);
    }
    (z, deepest, loop_.integrals())
}

#[test]
fn depth_step_settles_within_40_s_without_overshoot() {
    // The 5 m reference takes 22.4 s (above); the vehicle follows it within centimetres.
    let (z, deepest, _) = depth_step(5.0, 0.0, 40);
    assert!((z - 5.0).abs() < OPTIONS.settled, "z = {z}");
    assert!(
        deepest - 5.0 < OPTIONS.overshoot,
        "overshoot {}",
        deepest - 5.0
    );
}

#[test]
fn depth_rate_integral_removes_a_buoyancy_drift() {
    // 2 cm/s of rise from positive buoyancy needs a pitch of -0.02/1.5 = -0.0133 rad, which
    // only the integral can hold at zero depth error.
    let (z, _, (rate, inner)) = depth_step(5.0, -0.02, 100);
    assert!((z - 5.0).abs() < OPTIONS.drift_settled, "z = {z}");
    // Settled, the depth-rate integral is the pitch command: θ = asin(−0.02/1.5) =
    // −0.013334 rad; the inner integral the plane that holds it against W·BG·θ:
    // nose-up demand 5.86·θ/(12.9651·1.5²) = −2.6786e-3 rad.
    assert!((rate.get() + 0.013334).abs() < 2e-4, "{rate:?}");
    assert!((inner.get() + 2.6786e-3).abs() < 2e-4, "{inner:?}");
}

#[test]
fn suction_feedforward_can_be_switched_off() {
    let state = level(1.5);
    let run = |enabled: bool| {
        let mut loop_ = DepthController::new();
        step(&mut loop_, &params(enabled), 0.3, at(0.3, 0.0), &state)
    };
    let on = run(true);
    let off = run(false);
    assert_eq!(off.suction, SuctionBias::default());
    assert!(on.suction.plane.get().abs() > 1e-4, "{:?}", on.suction);
    // With no depth error the difference in plane is exactly the bias (no saturation).
    assert!(((on.plane.get() - off.plane.get()) - on.suction.plane.get()).abs() < 1e-3);
    // And the pitch bias (the angle of attack that cancels the suction, −2.3e-4 rad here) is
    // added to the pitch command.
    let alpha = on.suction.pitch.get();
    assert!(alpha.abs() > 1e-4, "{:?}", on.suction);
    let added = on.pitch_command.get() - off.pitch_command.get();
    assert!(
        (added - alpha).abs() < 1e-6,
        "{added} for a bias of {alpha}"
    );
}

#[test]
fn non_finite_input_never_reaches_the_state() {
    let mut loop_ = DepthController::new();
    for bad in [f32::NAN, f32::INFINITY] {
        let out = step(&mut loop_, &params(true), bad, at(bad, bad), &level(bad));
        assert_eq!(out, DepthOutput::default());
        let out = step(&mut loop_, &params(true), 5.0, at(5.0, bad), &level(1.5));
        assert_eq!(out, DepthOutput::default());
    }
    assert_eq!(loop_, DepthController::new());
}

/// Inner-loop tuning with no gain equal to 1, so that each product is seen.
fn inner_params() -> DepthParams {
    DepthParams {
        pitch_gain: 2.0,
        pitch_rate_gain: 0.5,
        pitch_integral_gain: 0.4,
        ..params(false)
    }
}

#[test]
fn the_pitch_loop_is_a_scheduled_pd_plus_integral_with_the_plane_bias() {
    // u = 1.0 m/s: s = (1.5/1.0)² = 2.25. θc = 0, θ = 2° nose up (e = −0.0349066 rad),
    // q = 0.01 rad/s, bias +0.02 rad of plane: the nose-up demand is
    // n = 2.25·(2·(−0.0349066) − 0.5·0.01) − 0.02 = −0.1883297 plus one integral step
    // 2.25·0.4·(−0.0349066)·0.01 = −3.14159e-4, so δs = −n = +0.1886439 rad.
    let p = inner_params();
    let mut loop_ = DepthController::new();
    let state = PitchState {
        pitch: Radians::from_degrees(2.0),
        pitch_rate: RadiansPerSecond::new(0.01),
        speed: MetersPerSecond::new(1.0),
    };
    let out = loop_.pitch_update(
        &p,
        Radians::ZERO,
        &state,
        Radians::new(0.02),
        PLANE_LIMIT,
        DT,
    );
    assert!((out.schedule - 2.25).abs() < 1e-6, "{out:?}");
    assert_eq!(out.pitch_command, Radians::ZERO);
    assert!((out.plane.get() - 0.188_643_9).abs() < 1e-6, "{out:?}");
    let (_, inner) = loop_.integrals();
    assert!((inner.get() + 3.141_59e-4).abs() < 1e-8, "{inner:?}");
    // The mirror image (nose down, pitching down, bias −0.02): n = +0.1883297, and the
    // integral step +3.14159e-4 brings the integral back to 0, so δs = −0.1883297 rad.
    let mirrored = PitchState {
        pitch: Radians::from_degrees(-2.0),
        pitch_rate: RadiansPerSecond::new(-0.01),
        ..state
    };
    let out = loop_.pitch_update(
        &p,
        Radians::ZERO,
        &mirrored,
        Radians::new(-0.02),
        PLANE_LIMIT,
        DT,
    );
    assert!((out.plane.get() + 0.188_329_7).abs() < 1e-6, "{out:?}");
    assert!(loop_.integrals().1.get().abs() < 1e-9);
}

#[test]
fn each_bad_input_to_the_pitch_loop_alone_gives_zero_plane_and_keeps_the_state() {
    let p = inner_params();
    let mut wound = DepthController::new();
    for _ in 0..100 {
        step(&mut wound, &p, 10.0, at(5.0, 0.0), &level(1.5));
    }
    // [θc, θ, q, u, bias, limit, dt]: valid, 5° of pitch error.
    let good = [0.0873, 0.0, 0.0, 1.5, 0.0, PLANE_LIMIT.get(), 0.01];
    let run = |loop_: &mut DepthController, v: [f32; 7]| {
        let state = PitchState {
            pitch: Radians::new(v[1]),
            pitch_rate: RadiansPerSecond::new(v[2]),
            speed: MetersPerSecond::new(v[3]),
        };
        loop_.pitch_update(
            &p,
            Radians::new(v[0]),
            &state,
            Radians::new(v[4]),
            Radians::new(v[5]),
            Seconds::new(v[6]),
        )
    };
    assert!(run(&mut wound.clone(), good).plane.get() < -0.1);
    for v in crate::control::each_input_bad_alone(good, &[0.0, -0.01]) {
        let mut loop_ = wound;
        assert_eq!(run(&mut loop_, v), DepthOutput::default(), "{v:?}");
        assert_eq!(loop_, wound, "{v:?}");
    }
}

#[test]
fn a_reference_that_overflows_an_f32_is_not_kept() {
    // Absurd but finite numbers: 3e38 m up, rising at the largest reference rate
    // (1·1e38·sin 20° = 3.42e37 m/s) for 3 s. The profile's step (−1.03e38 m) is finite,
    // the new reference (−4.03e38 m) is not: the loop keeps no reference rather than an
    // infinite one, and starts again from the depth it sees.
    let p = DepthParams {
        max_depth_rate: MetersPerSecond::new(1e38),
        depth_rate_fraction: 1.0,
        ..params(false)
    };
    let mut loop_ = DepthController::new();
    let fast = PitchState {
        pitch: Radians::ZERO,
        pitch_rate: RadiansPerSecond::ZERO,
        speed: MetersPerSecond::new(1e38),
    };
    let out = loop_.update(
        &p,
        &planes(),
        KilogramsPerCubicMeter::new(1026.0),
        Meters::new(10.0),
        &at(-3e38, -3.42e37),
        &fast,
        PLANE_LIMIT,
        Seconds::new(3.0),
    );
    assert!(!out.reference.is_finite(), "{out:?}");
    assert_eq!(loop_.reference(), None);
}

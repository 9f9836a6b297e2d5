//! Heading-loop tests: seed 000 numbers by hand, the reference, the integral, the floor.

use super::*;
use core::f32::consts::PI;

/// Thresholds of these tests, with the reason for each.
struct Options {
    /// η is printed with two digits in seed 000 ("η = 0.60").
    eta_tolerance: f32,
    /// c1/c2 is printed with two digits ("1.5").
    ratio_tolerance: f32,
    /// The seed's Ω ≅ 175°/s is read off Fig 11 with η rounded to 0.60; eq 23 with the
    /// unrounded η gives 166.8°/s, 4.7 % lower: allow 6 %.
    required_rate_tolerance: f32,
    /// Residual heading error with integral action after 300 s, rad.
    integral_residual: f32,
    /// The PD law alone must leave at least this error, rad (so the test can fail).
    proportional_residual: f32,
}

const OPTIONS: Options = Options {
    eta_tolerance: 0.015,
    ratio_tolerance: 0.05,
    required_rate_tolerance: 0.06,
    integral_residual: 1e-5,
    proportional_residual: 1e-3,
};

/// Gains at Ωn = 5 for every slower rudder.
const AT_FIVE: DesignRange = DesignRange {
    min: 5.0,
    max: 20.0,
};
/// Gains following eq 36 down to Ωn = 1.5 (the presets).
const FOLLOW: DesignRange = DesignRange {
    min: 1.5,
    max: 20.0,
};

const FOOT: f32 = 0.3048;
const KNOT: f32 = 1852.0 / 3600.0;

/// Seed 000 Table 2 vehicle: l = 18.5 ft, Δ = 30°, R/l = 5 (text after eq 31),
/// J = 2.65/(0.693·0.89) = 4.2966 (eq 18), and a rudder rate Ω (varied by the tests).
fn torpedo(rudder_rate_deg: f32) -> YawConstants {
    let length = 18.5 * FOOT; // 5.6388 m
    YawConstants {
        length: Meters::new(length),
        turning_radius: Meters::new(5.0 * length), // 28.194 m
        effective_inertia: 2.65 / (0.693 * 0.89),
        rudder_limit: Radians::from_degrees(30.0),
        rudder_rate: RadiansPerSecond::from_degrees(rudder_rate_deg),
    }
}

/// REMUS-like constants for closed-loop tests (l = 1.33 m, R = 4.7 m, J = 0.619,
/// Δ = 13.6°, Ω = 60°/s; see `presets::remus100`).
fn remus() -> YawConstants {
    YawConstants {
        length: Meters::new(1.33),
        turning_radius: Meters::new(4.7),
        effective_inertia: 0.619,
        rudder_limit: Radians::from_degrees(13.6),
        rudder_rate: RadiansPerSecond::from_degrees(60.0),
    }
}

fn params() -> HeadingParams {
    HeadingParams {
        speed_floor: MetersPerSecond::new(0.5),
        design_range: FOLLOW,
        gain_scale: 1.0,
        integral_lengths: 30.0,
        integral_limit: Radians::from_degrees(10.0),
        max_turn_rate: RadiansPerSecond::from_degrees(10.0),
        turn_rate_fraction: 0.8,
        turn_acceleration_fraction: 0.5,
    }
}

#[test]
fn table_2_torpedo_eta_and_gain_ratio_match_the_seed() {
    // η = (Δ/J)(R/l) = (0.523599/4.2966)·5 = 0.121863·5 = 0.60932 (seed: "η = 0.60").
    let c = torpedo(175.0);
    assert!((c.eta() - 0.60932).abs() < 1e-4, "η = {}", c.eta());
    assert!((c.eta() - 0.60).abs() < OPTIONS.eta_tolerance);
    // c1/c2 = (5/2)η = 1.5233 (eq 38; seed: "the ratio in Eq. (38) is 1.5").
    let gains = heading_gains(&c, MetersPerSecond::new(20.0 * KNOT), FOLLOW, 1.0);
    let ratio = gains.position / gains.rate;
    assert!((ratio - 1.5233).abs() < 1e-3, "c1/c2 = {ratio}");
    assert!((ratio - 1.5).abs() < OPTIONS.ratio_tolerance);
}

#[test]
fn table_2_torpedo_needs_about_175_deg_per_s_for_normalized_rate_5() {
    // Eq 23 solved for Ω at Ωn = 5, V = 20 kn = 10.2889 m/s, l = 5.6388 m:
    // Ω = Ωn·Δ·η·V/l = 5 · 0.523599 · 0.60932 · 1.82466 = 2.9107 rad/s = 166.77°/s
    // (seed: "Ω ≅ 175° per sec").
    let c = torpedo(175.0);
    let speed = MetersPerSecond::new(20.0 * KNOT);
    let required = c
        .rudder_rate_for(OPTIMAL_NORMALIZED_RATE, speed)
        .to_degrees();
    assert!((required - 166.77).abs() < 0.05, "Ω = {required}°/s");
    assert!((required - 175.0).abs() < OPTIONS.required_rate_tolerance * 175.0);
    // And back: Ω = 175°/s gives Ωn = 5 · 175/166.77 = 5.2468.
    assert!((c.normalized_rudder_rate(speed) - 5.2468).abs() < 1e-3);
}

#[test]
fn fast_rudder_gains_are_eq_37() {
    // Ω = 175°/s = 3.054326 rad/s at 20 kn gives Ωn = 5.2468 > 5, so eq 37 applies:
    // ψ̇max = V/R = 10.28889/28.194 = 0.364932 rad/s, Ω/ψ̇max = 8.36958;
    // c1 = -5·8.36958 = -41.848 (eq 37a); c2 = -2·8.36958/0.60932 = -27.472 (eq 37b).
    let c = torpedo(175.0);
    let gains = heading_gains(&c, MetersPerSecond::new(20.0 * KNOT), FOLLOW, 1.0);
    assert!(
        (gains.position + 41.848).abs() < 0.01,
        "c1 = {}",
        gains.position
    );
    assert!((gains.rate + 27.472).abs() < 0.01, "c2 = {}", gains.rate);
    assert!((gains.design_rate - gains.normalized_rate).abs() < 1e-6);
}

#[test]
fn slow_rudder_keeps_the_infinite_slew_ratio_with_eq_37b_at_normalized_rate_5() {
    // Ω = 50°/s gives Ωn = 5·50/166.77 = 1.499 < 5. With the range starting at 5:
    // c2 = eq 37b at Ωn = 5 = -2·5·RΔ/l = -10·5·0.523599 = -26.180,
    // c1 = (5/2)η·c2 = 1.52330·(-26.180) = -39.880.
    let c = torpedo(50.0);
    let speed = MetersPerSecond::new(20.0 * KNOT);
    let gains = heading_gains(&c, speed, AT_FIVE, 1.0);
    assert!(gains.normalized_rate < OPTIMAL_NORMALIZED_RATE);
    assert!((gains.rate + 26.180).abs() < 0.01, "c2 = {}", gains.rate);
    assert!(
        (gains.position + 39.880).abs() < 0.01,
        "c1 = {}",
        gains.position
    );
    // Continuous at Ωn = 5: the rudder that gives exactly Ωn = 5 yields the same gains.
    let at_five = torpedo(166.77);
    let g5 = heading_gains(&at_five, speed, AT_FIVE, 1.0);
    assert!((g5.rate - gains.rate).abs() < 0.01 && (g5.position - gains.position).abs() < 0.02);
}

#[test]
fn slow_rudder_gains_follow_eq_36_down_to_the_range_minimum() {
    // Same rudder, range from 1.5: Ωd = max(1.499, 1.5) = 1.5, c2 = -2·1.5·5·0.523599 =
    // -7.8540, c1 = 1.52330·(-7.8540) = -11.964; the ratio is still (5/2)η.
    let c = torpedo(50.0);
    let speed = MetersPerSecond::new(20.0 * KNOT);
    let gains = heading_gains(&c, speed, FOLLOW, 1.0);
    assert!((gains.design_rate - 1.5).abs() < 1e-6);
    assert!((gains.rate + 7.8540).abs() < 0.001, "c2 = {}", gains.rate);
    assert!(
        (gains.position + 11.964).abs() < 0.002,
        "c1 = {}",
        gains.position
    );
    // Between 1.5 and 5 the gains are eq 37 at the actual Ωn: Ω = 100°/s, Ωn = 2.9983,
    // c2 = -2(Ω/ψ̇max)/η = -2·(1.745329/0.364932)/0.60932 = -15.699.
    let g = heading_gains(&torpedo(100.0), speed, FOLLOW, 1.0);
    assert!((g.rate + 15.699).abs() < 0.01, "c2 = {}", g.rate);
    assert!((g.position / g.rate - 2.5 * c.eta()).abs() < 1e-5);
}

#[test]
fn gain_scale_keeps_the_ratio() {
    let c = torpedo(175.0);
    let speed = MetersPerSecond::new(10.0);
    let full = heading_gains(&c, speed, FOLLOW, 1.0);
    let half = heading_gains(&c, speed, FOLLOW, 0.5);
    assert!((half.position - 0.5 * full.position).abs() < 1e-4);
    assert!((half.position / half.rate - full.position / full.rate).abs() < 1e-5);
}

#[test]
fn speed_floor_bounds_the_gains_near_zero_speed() {
    let mut controller = HeadingController::new();
    let p = params();
    let c = remus();
    for speed in [0.0, 1e-6, -3.0] {
        controller.reset(Radians::ZERO);
        let out = controller.update(
            &p,
            &c,
            Radians::from_degrees(1.0),
            Radians::ZERO,
            RadiansPerSecond::ZERO,
            MetersPerSecond::new(speed),
            c.rudder_limit,
            Seconds::new(0.02),
        );
        let floor = heading_gains(&c, p.speed_floor, p.design_range, 1.0);
        assert!((out.gains.position - floor.position).abs() < 1e-4);
        assert!(out.rudder.is_finite() && out.rudder.abs().get() <= c.rudder_limit.get());
    }
}

#[test]
fn reference_moves_the_short_way_within_the_rate_and_acceleration_limits() {
    // From 170° to -170° is 20° to starboard through 180°, not 340° to port. At 1.5 m/s the
    // rate limit is min(10°/s, 0.8·V/R = 0.8·1.5/4.7 rad/s = 14.6°/s) = 10°/s and the
    // acceleration limit 0.5·ψ̈max = 0.5·(0.237365/0.619)·(1.5/1.33)² = 0.24388 rad/s²
    // = 13.97°/s²: 0.716 s (3.58°) to reach 10°/s, the same to stop, 12.84° cruising
    // (1.284 s): 2.716 s in all. In discrete steps the braking curve √(2a·d) is followed
    // from above, so the reference arrives up to 0.15 s early and the last rate before it
    // stops is small (≤ 1.5°/s, a few steps of acceleration).
    let p = params();
    let c = remus();
    let mut controller = HeadingController::new();
    controller.reset(Radians::from_degrees(170.0));
    let dt = 0.02;
    let (mut previous, mut previous_rate, mut peak_rate) = (170.0_f32, 0.0_f32, 0.0_f32);
    let mut arrived_at = None;
    for step in 1..=200 {
        let out = controller.update(
            &p,
            &c,
            Radians::from_degrees(-170.0),
            Radians::from_degrees(170.0),
            RadiansPerSecond::ZERO,
            MetersPerSecond::new(1.5),
            c.rudder_limit,
            Seconds::new(dt),
        );
        let reference = out.reference.to_degrees();
        let moved = crate::math::wrap_pi((reference - previous) * PI / 180.0) * 180.0 / PI;
        assert!(
            (-1e-3..=10.0 * dt + 1e-3).contains(&moved),
            "step {step}: moved {moved}°"
        );
        let rate = out.reference_rate.to_degrees();
        assert!(rate <= 10.0 + 1e-3);
        assert!((rate - previous_rate).abs() <= 13.97 * dt + 1e-3 || rate == 0.0);
        // Never past the setpoint: between 170° and 190° (= -170°) going through 180°.
        let past = crate::math::wrap_pi((reference + 170.0) * PI / 180.0);
        assert!(
            past <= 1e-6,
            "passed the setpoint at step {step}: {reference}°"
        );
        if arrived_at.is_none() && (reference + 170.0).abs() < 1e-4 {
            arrived_at = Some(step as f32 * dt);
            assert!(previous_rate <= 1.5, "stopped from {previous_rate}°/s");
        }
        peak_rate = peak_rate.max(rate);
        previous = reference;
        previous_rate = rate;
    }
    let arrived = arrived_at.expect("the reference reaches the setpoint");
    assert!(
        (2.55..=2.72).contains(&arrived),
        "arrived after {arrived} s"
    );
    assert!((peak_rate - 10.0).abs() < 1e-3);
}

/// First-order yaw model with a constant cross-current moment: T ṙ = −r − K δ + d,
/// K = 4.23 rad/s per rad (REMUS linear steady turn, r = −2.82·U·δ at U = 1.5 m/s: positive
/// rudder turns to port), T = 0.5 s, d = K·3° (a current that needs 3° of rudder).
/// Returns the final heading error wrt a constant setpoint of 0.
fn steady_error_with_current(integral_lengths: f32) -> f32 {
    steady_error_with_current_of(integral_lengths, 3.0)
}

/// [`steady_error_with_current`] with a current that needs `rudder_deg` of rudder (either
/// sign).
fn steady_error_with_current_of(integral_lengths: f32, rudder_deg: f32) -> f32 {
    let p = HeadingParams {
        integral_lengths,
        ..params()
    };
    let c = remus();
    let (k, t, dt) = (4.23_f32, 0.5_f32, 0.01_f32);
    let d = k * rudder_deg.to_radians();
    let mut controller = HeadingController::new();
    controller.reset(Radians::ZERO);
    let (mut psi, mut r) = (0.0_f32, 0.0_f32);
    for _ in 0..30_000 {
        let out = controller.update(
            &p,
            &c,
            Radians::ZERO,
            Radians::new(psi),
            RadiansPerSecond::new(r),
            MetersPerSecond::new(1.5),
            c.rudder_limit,
            Seconds::new(dt),
        );
        r += (-r - k * out.rudder.get() + d) / t * dt;
        psi += r * dt;
    }
    psi
}

#[test]
fn integral_action_removes_the_steady_error_of_a_cross_current() {
    // PD only: δ = d/K = 3° must come from c1·ψe. Ωn = (60/13.6)(1.33/1.5)/1.3551 = 2.8867
    // with η = (0.237365/0.619)·(4.7/1.33) = 1.3551, so c2 = -2·2.8867·RΔ/l =
    // -2·2.8867·0.838826 = -4.8429 and c1 = (5/2)η·c2 = -16.406: |ψe| = 0.05236/16.406 =
    // 3.19e-3 rad.
    let proportional = steady_error_with_current(0.0);
    assert!(
        (proportional.abs() - 3.19e-3).abs() < 0.05e-3,
        "{proportional}"
    );
    assert!(proportional.abs() > OPTIONS.proportional_residual);
    // With the integral (time constant λi·l/V = 30·1.33/1.5 = 26.6 s, run 300 s ≈ 11 τ).
    let integral = steady_error_with_current(30.0);
    assert!(integral.abs() < OPTIONS.integral_residual, "{integral}");
}

#[test]
fn integral_action_removes_a_cross_current_from_either_side() {
    // The mirror image of the test above: a current from the other side needs −3° of rudder,
    // so the integral must go negative (down to −Δ) as freely as it goes positive.
    for rudder_deg in [3.0, -3.0] {
        let proportional = steady_error_with_current_of(0.0, rudder_deg);
        assert!(proportional.abs() > OPTIONS.proportional_residual);
        let integral = steady_error_with_current_of(30.0, rudder_deg);
        assert!(
            integral.abs() < OPTIONS.integral_residual,
            "{rudder_deg}°: {integral}"
        );
    }
}

/// The peak reference turn rate over a 90° step at `speed` with a fixed limit of 90°/s
/// (never binding), so the speed-based limit `turn_rate_fraction`·V/R is the one that binds.
fn peak_reference_rate(speed: f32) -> f32 {
    let p = HeadingParams {
        max_turn_rate: RadiansPerSecond::from_degrees(90.0),
        ..params()
    };
    let c = remus();
    let mut controller = HeadingController::new();
    controller.reset(Radians::ZERO);
    let mut peak = 0.0_f32;
    for _ in 0..1000 {
        let out = controller.update(
            &p,
            &c,
            Radians::from_degrees(90.0),
            Radians::ZERO,
            RadiansPerSecond::ZERO,
            MetersPerSecond::new(speed),
            c.rudder_limit,
            Seconds::new(0.02),
        );
        peak = peak.max(out.reference_rate.get());
    }
    peak
}

#[test]
fn the_reference_turn_rate_is_a_fraction_of_v_over_r_when_the_fixed_limit_does_not_bind() {
    let c = remus();
    // Seed 000 eq 21: ψ̇max = V/R = 1.5/4.7 = 0.319149 rad/s.
    let rate = c.max_turn_rate(MetersPerSecond::new(1.5)).get();
    assert!((rate - 0.319_149).abs() < 1e-6, "{rate}");
    // 0.8·V/R: 0.255319 rad/s at 1.5 m/s, half of it at 0.75 m/s (the acceleration limit,
    // 0.244 rad/s² at 1.5 m/s and a quarter of it at 0.75, lets both be reached in 90°).
    for (speed, expected) in [(1.5, 0.255_319), (0.75, 0.127_660)] {
        let peak = peak_reference_rate(speed);
        assert!((peak - expected).abs() < 1e-5, "{speed} m/s: {peak}");
    }
}

#[test]
fn the_integral_holds_while_the_reference_turns() {
    let p = params();
    let c = remus();
    let mut controller = HeadingController::new();
    controller.reset(Radians::ZERO);
    // A 0.5° step held open loop (the heading stays at 0; c1·0.5° = −0.14 rad is inside
    // Δ, so the integral is free to run once the reference stops): the error grows while
    // the reference turns, and the integral must not store it.
    let mut turning_steps = 0;
    let mut integrated = false;
    for _ in 0..100 {
        let out = controller.update(
            &p,
            &c,
            Radians::from_degrees(0.5),
            Radians::ZERO,
            RadiansPerSecond::ZERO,
            MetersPerSecond::new(1.5),
            c.rudder_limit,
            Seconds::new(0.02),
        );
        if out.reference_rate.get() != 0.0 {
            turning_steps += 1;
            assert!(out.error.get().abs() > 0.0);
            assert_eq!(controller.integral(), Radians::ZERO, "{out:?}");
        } else {
            integrated |= controller.integral() != Radians::ZERO;
        }
    }
    // The reference turned for a while (0.5° at 14°/s², about 0.38 s), then the integral ran.
    assert!(turning_steps >= 10, "{turning_steps}");
    assert!(integrated);
}

#[test]
fn each_bad_input_alone_gives_zero_rudder_and_keeps_the_state() {
    let p = params();
    let c = remus();
    let mut controller = HeadingController::new();
    controller.reset(Radians::from_degrees(5.0));
    let before = controller;
    // [setpoint, heading, yaw rate, speed, rudder limit, dt]: valid, a 5° error.
    let good = [0.0873, 0.0, 0.0, 1.5, c.rudder_limit.get(), 0.02];
    let run = |controller: &mut HeadingController, v: [f32; 6]| {
        controller.update(
            &p,
            &c,
            Radians::new(v[0]),
            Radians::new(v[1]),
            RadiansPerSecond::new(v[2]),
            MetersPerSecond::new(v[3]),
            Radians::new(v[4]),
            Seconds::new(v[5]),
        )
    };
    assert!(run(&mut controller.clone(), good).rudder.get().abs() > 0.1);
    for v in crate::control::each_input_bad_alone(good, &[0.0, -0.02]) {
        let out = run(&mut controller, v);
        assert_eq!(out.rudder.get().to_bits(), 0.0_f32.to_bits(), "{v:?}");
        assert_eq!(controller, before, "{v:?}");
    }
}

#[test]
fn the_rudder_is_eq_13_on_the_error_and_the_normalized_rate_error_plus_the_integral() {
    // REMUS at 1.5 m/s (gains of the cross-current test: c1 = -16.4061, c2 = -4.84276,
    // l/V = 0.886667 s), the reference sitting 0.5° (8.72665e-3 rad) to port of the heading
    // and the vehicle turning at r = 0.02 rad/s: δr = c1·ψe + c2·(l/V)·(0 − r) =
    // -0.143168 + 0.085877 = -0.0572918 rad. The integral adds c1·ψe·(V/l)/λi·dt =
    // -0.143168/(0.886667·30)·0.02 = -1.07647e-4 rad. Mirrored, all of it changes sign.
    let c = remus();
    for sign in [1.0_f32, -1.0] {
        for (lengths, integral) in [(0.0, 0.0), (30.0, -1.076_47e-4)] {
            let p = HeadingParams {
                integral_lengths: lengths,
                ..params()
            };
            let mut controller = HeadingController::new();
            controller.reset(Radians::from_degrees(sign * 0.5));
            let out = controller.update(
                &p,
                &c,
                Radians::from_degrees(sign * 0.5),
                Radians::ZERO,
                RadiansPerSecond::new(sign * 0.02),
                MetersPerSecond::new(1.5),
                c.rudder_limit,
                Seconds::new(0.02),
            );
            assert_eq!(out.reference_rate, RadiansPerSecond::ZERO);
            let expected = sign * (-0.057_291_8 + integral);
            assert!(
                (out.rudder.get() - expected).abs() < 1e-6,
                "{sign}, λi = {lengths}: {out:?}"
            );
            let stored = controller.integral().get();
            assert!(
                (stored - sign * integral).abs() < 1e-9,
                "{sign}, λi = {lengths}: ∫ = {stored}"
            );
        }
    }
}

#[test]
fn the_reference_starts_at_the_heading_and_a_non_finite_reset_clears_it() {
    let p = params();
    let c = remus();
    let mut controller = HeadingController::new();
    assert_eq!(controller.reference(), None);
    // Not yet engaged: the reference starts at the heading seen (20°), and then turns toward
    // the setpoint (30°).
    let out = controller.update(
        &p,
        &c,
        Radians::from_degrees(30.0),
        Radians::from_degrees(20.0),
        RadiansPerSecond::ZERO,
        MetersPerSecond::new(1.5),
        c.rudder_limit,
        Seconds::new(0.02),
    );
    let reference = out.reference.to_degrees();
    assert!(reference > 20.0 && reference < 20.01, "{reference}");
    assert_eq!(controller.reference(), Some(out.reference));
    controller.reset(Radians::from_degrees(190.0));
    let wrapped = controller.reference().map(Radians::to_degrees);
    assert!(
        wrapped.is_some_and(|r| (r + 170.0).abs() < 1e-3),
        "{wrapped:?}"
    );
    controller.reset(Radians::new(f32::NAN));
    assert_eq!(controller.reference(), None);
}

#[test]
fn large_error_saturates_at_the_rudder_limit() {
    let p = params();
    let c = remus();
    let mut controller = HeadingController::new();
    controller.reset(Radians::ZERO);
    // The reference starts at the current heading, so command a heading 5° away as an
    // already-reached reference: reset at the setpoint, then measure a heading 5° to port.
    controller.reset(Radians::from_degrees(5.0));
    let out = controller.update(
        &p,
        &c,
        Radians::from_degrees(5.0),
        Radians::ZERO,
        RadiansPerSecond::ZERO,
        MetersPerSecond::new(1.5),
        c.rudder_limit,
        Seconds::new(0.02),
    );
    // c1·ψe = -16.41·0.0873 = -1.43 rad, far beyond Δ: the command is -Δ.
    assert!((out.rudder.get() + c.rudder_limit.get()).abs() < 1e-6);
}

#[test]
fn non_finite_input_never_reaches_the_state() {
    let p = params();
    let c = remus();
    let mut controller = HeadingController::new();
    controller.reset(Radians::ZERO);
    let before = controller;
    for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
        let out = controller.update(
            &p,
            &c,
            Radians::new(bad),
            Radians::new(bad),
            RadiansPerSecond::new(bad),
            MetersPerSecond::new(bad),
            c.rudder_limit,
            Seconds::new(0.02),
        );
        assert!(out.rudder.get().to_bits() == 0.0_f32.to_bits());
    }
    assert!(controller == before);
}

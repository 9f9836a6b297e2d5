//! Propeller model and inversion: hand-computed points, round trip, quadrants, saddle.
//! Limits, bad input and validation are in `tests/limits.rs`.

mod limits;

use super::*;
use crate::actuation::shaft::ShaftLimits;
use crate::units::{RpmPerSecond, Seconds};
use proptest::prelude::*;

/// Thresholds of this file.
struct TestOptions {
    /// Round trip thrust → rpm → thrust, relative to the thrust scale (largest polynomial term).
    round_trip: f32,
    /// Hand-computed values, relative.
    hand: f32,
    /// Demand step of the slow saddle sweep, N.
    sweep_step: f32,
}

const OPTIONS: TestOptions = TestOptions {
    round_trip: 1e-4,
    hand: 1e-5,
    sweep_step: 0.005,
};

/// D = 0.2 m, ρ = 1025, w_t = t_p = 0.1 (k = ρD²(1 − t_p) = 36.9);
/// Kt = 0.40 − 0.30J − 0.10J², Kq = 0.05 − 0.04J − 0.01J² forward;
/// astern Kt = 0.30 − 0.25J + 0.10J² (c2 = −forward c2: thrust continuous at n = 0).
/// The rpm rate is effectively unlimited unless a test sets it.
fn params() -> PropellerParams {
    PropellerParams {
        diameter: Meters::new(0.2),
        wake_fraction: 0.1,
        thrust_deduction: 0.1,
        water_density: KilogramsPerCubicMeter::new(1025.0),
        kt_forward: Quadratic {
            c0: 0.40,
            c1: -0.30,
            c2: -0.10,
        },
        kq_forward: Quadratic {
            c0: 0.05,
            c1: -0.04,
            c2: -0.01,
        },
        kt_astern: Quadratic {
            c0: 0.30,
            c1: -0.25,
            c2: 0.10,
        },
        kq_astern: Quadratic {
            c0: 0.04,
            c1: -0.03,
            c2: 0.01,
        },
        shaft: ShaftLimits {
            max_rpm: Rpm::new(1500.0),
            max_astern_rpm: Rpm::new(1000.0),
            max_rate: RpmPerSecond::new(1e9),
        },
    }
}

fn invert_once(thrust: f32, speed: f32, last_rpm: f32) -> PropellerCommand {
    let mut inverter = PropellerInverter::new();
    inverter.reset(Rpm::new(last_rpm), &params().shaft);
    inverter.update(
        &params(),
        Newtons::new(thrust),
        MetersPerSecond::new(speed),
        Seconds::new(0.02),
    )
}

fn close(actual: f32, expected: f32, relative: f32) -> bool {
    (actual - expected).abs() <= relative * expected.abs().max(1e-6)
}

#[test]
fn thrust_and_torque_match_hand_computed_point() {
    // 1200 rpm: n = 20 rev/s; u = 1.5 m/s: ua = 1.35, J = 1.35 / (20 × 0.2) = 0.3375.
    // Kt = 0.40 − 0.30 × 0.3375 − 0.10 × 0.3375² = 0.287359375
    // T = 1025 × 0.2⁴ × 20² × 0.287359375 × 0.9 = 169.656975 N
    // Kq = 0.05 − 0.04 × 0.3375 − 0.01 × 0.3375² = 0.0353609375
    // K_p = −1025 × 0.2⁵ × 20² × 0.0353609375 = −4.639355 N·m
    let (rpm, speed) = (Rpm::new(1200.0), MetersPerSecond::new(1.5));
    assert!(close(
        thrust(&params(), rpm, speed).get(),
        169.656_98,
        OPTIONS.hand
    ));
    assert!(close(
        torque(&params(), rpm, speed).get(),
        -4.639_355,
        OPTIONS.hand
    ));
    assert!(close(
        params().kt_forward.at(0.3375),
        0.287_359_4,
        OPTIONS.hand
    ));
}

#[test]
fn hand_computed_thrust_inverts_to_1200_rpm() {
    let command = invert_once(169.656_98, 1.5, 0.0);
    assert!(
        close(command.rpm.get(), 1200.0, OPTIONS.hand),
        "{command:?}"
    );
    assert_eq!(command.quadrant, Quadrant::Forward);
    assert!(!command.limited);
}

#[test]
fn bollard_thrust_inverts_without_dividing_by_zero() {
    // u = 0: T = ρD⁴n²Kt1(1 − t_p), n = √(100 / (1025 × 0.0016 × 0.4 × 0.9)) = 13.0145 rev/s.
    let ahead = invert_once(100.0, 0.0, 0.0);
    assert!(close(ahead.rpm.get(), 780.868_8, OPTIONS.hand), "{ahead:?}");
    // Astern: n = −√(100 / (1025 × 0.0016 × 0.3 × 0.9)) = −15.0278 rev/s.
    let astern = invert_once(-100.0, 0.0, 0.0);
    assert!(
        close(astern.rpm.get(), -901.669_6, OPTIONS.hand),
        "{astern:?}"
    );
    assert_eq!(astern.quadrant, Quadrant::Astern);
    // Zero thrust at zero speed: the double root n = 0.
    let zero = invert_once(0.0, 0.0, 0.0);
    assert!(zero.rpm.get().abs() < 1e-3 && !zero.limited, "{zero:?}");
    // Tiny speeds near zero stay finite and continuous.
    let creeping = invert_once(100.0, 1e-30, 0.0);
    assert!(close(creeping.rpm.get(), 780.868_8, OPTIONS.hand));
}

#[test]
fn forward_quadrant_is_used_until_kappa_goes_negative() {
    // u = 1.5, ua = 1.35: the forward fold (κ = 0) is at
    // T = k·ua²·(Kt3 − Kt2²/(4Kt1)) = 36.9 × 1.8225 × (−0.1 − 0.09/1.6) = −10.5079 N.
    let above = invert_once(-10.45, 1.5, 0.0);
    assert_eq!(above.quadrant, Quadrant::Forward, "{above:?}");
    let below = invert_once(-10.56, 1.5, 0.0);
    assert_eq!(below.quadrant, Quadrant::Astern, "{below:?}");
    for command in [above, below] {
        assert!(!command.limited);
    }
    assert!(close(above.thrust.get(), -10.45, 1e-4));
    assert!(close(below.thrust.get(), -10.56, 1e-4));
}

#[test]
fn large_braking_demand_reverses_the_propeller() {
    let command = invert_once(-150.0, 1.5, 800.0);
    assert_eq!(command.quadrant, Quadrant::Astern);
    assert!(command.rpm.get() < 0.0 && close(command.thrust.get(), -150.0, 1e-4));
}

#[test]
fn moving_astern_uses_both_quadrants() {
    // u = −1 m/s: positive thrust is forward rotation, negative thrust astern rotation.
    let push = invert_once(80.0, -1.0, 0.0);
    assert!(
        push.rpm.get() > 0.0 && close(push.thrust.get(), 80.0, 1e-4),
        "{push:?}"
    );
    let pull = invert_once(-80.0, -1.0, 0.0);
    assert!(
        pull.rpm.get() < 0.0 && close(pull.thrust.get(), -80.0, 1e-4),
        "{pull:?}"
    );
}

#[test]
fn demand_between_the_quadrants_gives_the_closest_fold_flagged_limited() {
    // With kt_astern.c2 = 0.3 the astern thrust at u = 1.5 is at most
    // −k·0.3·ua² = −36.9 × 0.3 × 1.8225 = −20.17 N, while forward rotation brakes at most to
    // the fold −10.5079 N (at n* = 151.875 rpm): −12 N is reached by neither. The forward
    // fold misses by 1.49 N; the astern parabola's vertex (m = 0.25 × 1.35 / 0.6 > 0) lies
    // outside its quadrant, so its candidate is n = 0 (−6.725 N, misses by 5.27 N).
    let mut p = params();
    p.kt_astern.c2 = 0.3;
    let mut inverter = PropellerInverter::new();
    let command = inverter.update(
        &p,
        Newtons::new(-12.0),
        MetersPerSecond::new(1.5),
        Seconds::new(0.02),
    );
    assert!(command.limited, "{command:?}");
    assert!(close(command.rpm.get(), 151.875, 1e-4), "{command:?}");
    assert!(close(command.thrust.get(), -10.507_85, 1e-4), "{command:?}");
}

#[test]
fn hull_torque_opposes_the_rotation() {
    let speed = MetersPerSecond::new(1.0);
    assert!(torque(&params(), Rpm::new(1000.0), speed).get() < 0.0);
    assert!(torque(&params(), Rpm::new(-800.0), speed).get() > 0.0);
}

#[test]
fn thrust_is_continuous_through_zero_rpm_when_the_polynomials_agree() {
    // kt_astern.c2 = −kt_forward.c2: both branches give k·Kt3·ua² = −6.725 N at n = 0.
    let speed = MetersPerSecond::new(1.5);
    let just_ahead = thrust(&params(), Rpm::new(1e-3), speed).get();
    let just_astern = thrust(&params(), Rpm::new(-1e-3), speed).get();
    assert!((just_ahead - just_astern).abs() < 1e-3);
    assert!(close(just_ahead, -6.725_025, 1e-3));
}

/// Sweeps the demand slowly at u = 1.5 m/s through the quadrant switch and returns the rpm.
fn sweep(from: f32, to: f32) -> Vec<f32> {
    let mut inverter = PropellerInverter::new();
    let mut rpms = Vec::new();
    let steps = libm::roundf((to - from).abs() / OPTIONS.sweep_step);
    for i in 0..=16_000_u16 {
        let fraction = f32::from(i) / steps;
        if fraction > 1.0 {
            break;
        }
        let demand = from + (to - from) * fraction;
        let command = inverter.update(
            &params(),
            Newtons::new(demand),
            MetersPerSecond::new(1.5),
            Seconds::new(0.02),
        );
        assert!(!command.limited && (command.thrust.get() - demand).abs() < 1e-3);
        rpms.push(command.rpm.get());
    }
    rpms
}

#[test]
fn slow_sweep_through_the_saddle_moves_monotonically_with_one_bounded_jump() {
    // Fold at u = 1.5: m* = −Kt2·ua/(2Kt1) = 0.50625, n* = 151.875 rpm, T = −10.5079 N.
    // Astern rpm of the fold thrust: 0.3m² + 0.3375m + 0.18225 = 10.5079/36.9 gives
    // m = 0.248749, 74.625 rpm. So the quadrant switch jumps by 151.875 + 74.625 = 226.5 rpm.
    // Away from the switch one demand step (0.005 N) moves the rpm by at most
    // 60/D·2·√(ΔT/(k·Kt1)) = 300 × 2 × √(0.005/14.76) = 11.0 rpm (√ behaviour at the fold).
    // The sweep samples the fold to within one step, hence the jump bound 226.5 + 11.1.
    let step_bound = 11.1;
    let jump_bound = 226.5 + step_bound;
    for (from, to, direction) in [(50.0, -30.0, -1.0_f32), (-30.0, 50.0, 1.0)] {
        let rpms = sweep(from, to);
        let mut jumps = 0;
        for pair in rpms.windows(2) {
            let change = pair[1] - pair[0];
            assert!(change * direction >= -1e-3, "not monotone: {pair:?}");
            if change.abs() > step_bound {
                jumps += 1;
                assert!(change.abs() <= jump_bound, "jump {change} rpm");
            }
        }
        assert_eq!(jumps, 1, "sweep {from} → {to}");
    }
}

#[test]
fn saddle_region_keeps_the_root_nearest_the_last_rpm() {
    // u = 1.5, T = −8 N lies between the fold (−10.51 N) and the locked-propeller force
    // (−6.73 N): 0.4m² − 0.405m − 0.18225 + 8/36.9 = 0 has the roots
    // m = (0.405 ± √(0.164025 − 0.055285)) / 0.8 = 0.918447 and 0.094053,
    // i.e. 275.534 and 28.216 rpm (rpm = 60·m/D = 300·m).
    let near_low = invert_once(-8.0, 1.5, 60.0);
    assert!(close(near_low.rpm.get(), 28.216, 1e-3), "{near_low:?}");
    let near_high = invert_once(-8.0, 1.5, 250.0);
    assert!(close(near_high.rpm.get(), 275.534, 1e-4), "{near_high:?}");
    // From rest or from astern: the branch where thrust grows with rpm.
    for last in [0.0, -300.0] {
        let entering = invert_once(-8.0, 1.5, last);
        assert!(close(entering.rpm.get(), 275.534, 1e-4), "{entering:?}");
    }
}

/// Thrust scale at an operating point: the largest term of k·(c0m² + c1m·ua + c2ua²), where
/// relative round-off is measured (the terms cancel near zero thrust).
fn thrust_scale(p: &PropellerParams, rpm: f32, speed: f32) -> f32 {
    let q = if rpm >= 0.0 {
        p.kt_forward
    } else {
        p.kt_astern
    };
    let m = rpm / 60.0 * p.diameter.get();
    let ua = speed * (1.0 - p.wake_fraction);
    let terms = [q.c0 * m * m, q.c1 * m * ua, q.c2 * ua * ua];
    p.thrust_scale() * terms.iter().map(|t| t.abs()).fold(0.0, f32::max)
}

proptest! {
    #[test]
    fn thrust_to_rpm_to_thrust_round_trips_over_the_envelope(
        rpm in -990.0_f32..1490.0,
        speed in -1.0_f32..2.5,
        last in -990.0_f32..1490.0,
    ) {
        let p = params();
        let demand = thrust(&p, Rpm::new(rpm), MetersPerSecond::new(speed)).get();
        let command = invert_once(demand, speed, last);
        prop_assert!(!command.limited, "{command:?}");
        let scale = thrust_scale(&p, rpm, speed).max(thrust_scale(&p, command.rpm.get(), speed));
        let error = (command.thrust.get() - demand).abs();
        prop_assert!(
            error <= OPTIONS.round_trip * scale.max(demand.abs()),
            "demand {demand} N at {speed} m/s: {command:?}"
        );
    }
}

#[test]
fn a_stopped_propeller_is_in_the_forward_quadrant_with_the_forward_locked_force() {
    // At n = 0 the forward polynomials give the locked-propeller force and torque, also
    // where the astern ones do not meet them (astern Kt3 0.3 instead of 0.1):
    // k·Kt3·ua² = 36.9 × (−0.1) × 1.35² = −6.725025 N and
    // −ρD³·Kq3·ua² = −1025 × 0.008 × (−0.01) × 1.8225 = 0.149445 N·m.
    let mut p = params();
    p.kt_astern.c2 = 0.3;
    let speed = MetersPerSecond::new(1.5);
    assert_eq!(Quadrant::of(Rpm::ZERO), Quadrant::Forward);
    assert!(close(
        thrust(&p, Rpm::ZERO, speed).get(),
        -6.725_025,
        OPTIONS.hand
    ));
    assert!(close(
        torque(&p, Rpm::ZERO, speed).get(),
        0.149_445,
        OPTIONS.hand
    ));
    let command = PropellerInverter::new().drive(&p, Rpm::ZERO, speed, Seconds::new(0.02));
    assert_eq!(command.quadrant, Quadrant::Forward);
    assert!(close(command.thrust.get(), -6.725_025, OPTIONS.hand));
}

#[test]
fn astern_thrust_and_torque_match_hand_computed_point() {
    // −800 rpm: n = −13.3333 rev/s, m = nD = −2.666667; u = 1 m/s: ua = 0.9.
    // (nD)²·Kt = 0.30 × 7.111111 − 0.25 × (−2.666667) × 0.9 + 0.10 × 0.81 = 2.814444
    // T = −k × 2.814444 = −36.9 × 2.814444 = −103.8489 N (pushing astern)
    // (nD)²·Kq = 0.04 × 7.111111 − 0.03 × (−2.666667) × 0.9 + 0.01 × 0.81 = 0.364544
    // K_p = +ρD³ × 0.364544 = 8.2 × 0.364544 = 2.989264 N·m (the reaction reverses)
    let (rpm, speed) = (Rpm::new(-800.0), MetersPerSecond::new(1.0));
    assert!(close(
        thrust(&params(), rpm, speed).get(),
        -103.848_9,
        OPTIONS.hand
    ));
    assert!(close(
        torque(&params(), rpm, speed).get(),
        2.989_264,
        OPTIONS.hand
    ));
}

#[test]
fn a_demand_met_only_in_the_limit_just_astern_of_zero_rpm_is_flagged_limited() {
    // Exact numbers: D = 0.25, ρ = 1024, w_t = t_p = 0: k = 64; u = 1.5 = ua. With astern
    // Kt3 = 0.25, −36 N = −k·Kt3·ua² is the astern thrust as n → 0⁻, which no n < 0 reaches
    // (the astern quadratic's other root, m = 0.375/0.3, is ahead), and no forward rpm brakes
    // that hard (κ < 0). So no rpm gives it: not met, flagged.
    let mut p = params();
    p.diameter = Meters::new(0.25);
    p.water_density = KilogramsPerCubicMeter::new(1024.0);
    p.wake_fraction = 0.0;
    p.thrust_deduction = 0.0;
    p.kt_astern.c2 = 0.25;
    let command = PropellerInverter::new().update(
        &p,
        Newtons::new(-36.0),
        MetersPerSecond::new(1.5),
        Seconds::new(0.02),
    );
    assert!(command.limited, "{command:?}");
    assert!((command.thrust.get() + 36.0).abs() > 1.0, "{command:?}");
}

#[test]
fn in_the_saddle_the_root_nearer_the_last_rpm_wins_even_from_between_them() {
    // The roots of −8 N at 1.5 m/s are 28.216 and 275.534 rpm (see above); from 135 rpm the
    // low root is the nearer (106.8 rpm away against 140.5).
    let command = invert_once(-8.0, 1.5, 135.0);
    assert!(close(command.rpm.get(), 28.216, 1e-3), "{command:?}");
}

#[test]
fn moving_astern_a_demand_between_the_quadrants_takes_the_nearer_astern_fold() {
    // u = −1 m/s, ua = −0.9, forward Kt3 = +0.2: forward rotation gives at least
    // k·0.2·ua² = 5.978 N (at n = 0), astern rotation at most, at its vertex
    // m = −Kt2·ua/(2Kt1) = −0.375 (−112.5 rpm), −k·ua²·(Kt3 − Kt2²/(4Kt1)) = −1.432238 N.
    // 0 N is reached by neither; the astern fold misses it by less.
    let mut p = params();
    p.kt_forward.c2 = 0.2;
    let command = PropellerInverter::new().update(
        &p,
        Newtons::ZERO,
        MetersPerSecond::new(-1.0),
        Seconds::new(0.02),
    );
    assert!(command.limited, "{command:?}");
    assert_eq!(command.quadrant, Quadrant::Astern);
    assert!(close(command.rpm.get(), -112.5, 1e-4), "{command:?}");
    assert!(close(command.thrust.get(), -1.432_238, 1e-4), "{command:?}");
}

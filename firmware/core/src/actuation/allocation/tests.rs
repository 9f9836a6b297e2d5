//! Allocation: sign conventions named after the physics, hand-computed mixes, the seed's
//! X-tail symmetries, saturation by hand, sail planes, torque compensation, validation.
//! Property tests over random demands and geometries are in `tests/properties.rs`.

mod properties;
mod support;

use super::*;
use crate::units::{NewtonMeters, RadiansPerSecond};
use core::f32::consts::PI;
use support::{OPTIONS, assert_angles, wrench};

const TOP: usize = 0;
const STARBOARD: usize = 1;
const BOTTOM: usize = 2;
const PORT: usize = 3;

fn limits(delta: f32) -> SurfaceLimits {
    SurfaceLimits::new(Radians::new(delta), RadiansPerSecond::new(1.0)).unwrap()
}

fn cruciform() -> Allocator {
    Allocator::new(&TailGeometry::cruciform(limits(0.35), 50.0)).unwrap()
}

fn x_tail() -> Allocator {
    Allocator::new(&TailGeometry::x_tail(limits(0.35), 50.0)).unwrap()
}

fn demand(roll: f32, pitch: f32, yaw: f32) -> VirtualDemand {
    VirtualDemand {
        roll: Radians::new(roll),
        pitch: Radians::new(pitch),
        yaw: Radians::new(yaw),
    }
}

fn allocate(allocator: &Allocator, roll: f32, pitch: f32, yaw: f32) -> Allocation {
    allocator.allocate(
        &demand(roll, pitch, yaw),
        NewtonMeters::ZERO,
        MetersPerSecond::new(1.5),
    )
}

#[test]
fn positive_yaw_demand_deflects_top_rudder_positive() {
    let a = allocate(&cruciform(), 0.0, 0.0, 0.1);
    assert_angles(&a.surfaces, &[0.1, 0.0, -0.1, 0.0, 0.0]);
}

#[test]
fn positive_yaw_demand_puts_tail_force_to_starboard_and_turns_to_port() {
    for allocator in [cruciform(), x_tail()] {
        let (force, moment) = wrench(
            allocator.geometry(),
            &allocate(&allocator, 0.0, 0.0, 0.1).surfaces,
        );
        assert!(force.y > 0.0 && moment.z < 0.0, "{force:?} {moment:?}");
        assert!(force.z.abs() < 1e-6 && moment.x.abs() < 1e-6 && moment.y.abs() < 1e-6);
    }
}

#[test]
fn positive_pitch_demand_lifts_tail_and_pitches_nose_down() {
    let a = allocate(&cruciform(), 0.0, 0.1, 0.0);
    // δs is the port plane's angle; the starboard plane takes −δs.
    assert_angles(&a.surfaces, &[0.0, -0.1, 0.0, 0.1, 0.0]);
    for allocator in [cruciform(), x_tail()] {
        let (force, moment) = wrench(
            allocator.geometry(),
            &allocate(&allocator, 0.0, 0.1, 0.0).surfaces,
        );
        assert!(force.z < 0.0 && moment.y < 0.0, "{force:?} {moment:?}");
        assert!(force.y.abs() < 1e-6 && moment.x.abs() < 1e-6 && moment.z.abs() < 1e-6);
    }
}

#[test]
fn positive_roll_demand_rolls_starboard_down() {
    let a = allocate(&cruciform(), 0.1, 0.0, 0.0);
    assert_angles(&a.surfaces, &[0.1, 0.1, 0.1, 0.1, 0.0]);
    for allocator in [cruciform(), x_tail()] {
        let (force, moment) = wrench(
            allocator.geometry(),
            &allocate(&allocator, 0.1, 0.0, 0.0).surfaces,
        );
        assert!(moment.x > 0.0, "{moment:?}");
        assert!(force.norm() < 1e-6 && moment.y.abs() < 1e-6 && moment.z.abs() < 1e-6);
    }
}

#[test]
fn effectiveness_follows_the_readme_fin_convention_at_any_hull_angle() {
    // A fin at φ lifting along n = (0, cos φ, sin φ) from r = (−1, sin φ, −cos φ) gives
    // (K, M, N) = (1, sin φ, −cos φ); in virtual units (K/4, −M/2, −N/2).
    let mut geometry = TailGeometry::cruciform(limits(0.35), 50.0);
    for (fin, degrees) in geometry
        .fins
        .iter_mut()
        .zip([10.0_f32, 100.0, 200.0, 300.0])
    {
        fin.angle = Radians::from_degrees(degrees);
    }
    let allocator = Allocator::new(&geometry).unwrap();
    let b = allocator.effectiveness();
    for index in 0..TAIL_FINS {
        let mut surfaces = [Radians::ZERO; MAX_SURFACES];
        surfaces[index] = Radians::new(1.0);
        let (_, m) = wrench(&geometry, &surfaces);
        let expected = [m.x / 4.0, -m.y / 2.0, -m.z / 2.0];
        for (row, e) in expected.iter().enumerate() {
            assert!(
                (f64::from(b[(row, index)]) - e).abs() < 1e-6,
                "fin {index} row {row}"
            );
        }
    }
}

#[test]
fn cruciform_mixed_demand_matches_hand_computation() {
    // B⁺ columns: roll (1, 1, 1, 1), pitch (0, −1, 0, 1), yaw (1, 0, −1, 0), so for
    // (δa, δs, δr) = (0.02, 0.05, 0.1): top 0.12, starboard −0.03, bottom −0.08, port 0.07.
    let a = allocate(&cruciform(), 0.02, 0.05, 0.1);
    assert_angles(&a.surfaces, &[0.12, -0.03, -0.08, 0.07, 0.0]);
    assert!(!a.saturated);
}

#[test]
fn x_tail_pitch_demand_moves_all_four_fins() {
    // X tail: B⁺ pitch column = −sin φ / (Σ sin²φ / 2) = −sin φ: starboard fins (45°, 135°)
    // −0.1·sin 45° = −0.070711, port fins (225°, 315°) +0.070711.
    let a = allocate(&x_tail(), 0.0, 0.1, 0.0);
    assert_angles(
        &a.surfaces,
        &[-0.070_711, -0.070_711, 0.070_711, 0.070_711, 0.0],
    );
}

#[test]
fn x_tail_mixed_demand_matches_hand_computation() {
    // δi = δa − sin φi·δs + cos φi·δr (seed 004 eqs 63-66: each fin takes χ/(4·coefficient)
    // of every axis). For (0.02, 0.05, 0.1): 45° 0.02 − 0.035355 + 0.070711 = 0.055355,
    // 135° 0.02 − 0.035355 − 0.070711 = −0.086066, 225° 0.02 + 0.035355 − 0.070711 =
    // −0.015355, 315° 0.02 + 0.035355 + 0.070711 = 0.126066.
    let a = allocate(&x_tail(), 0.02, 0.05, 0.1);
    assert_angles(
        &a.surfaces,
        &[0.055_355, -0.086_066, -0.015_355, 0.126_066, 0.0],
    );
}

#[test]
fn x_tail_yaw_gives_the_sway_force_of_two_cruciform_rudders() {
    // Seed 001 eq 32: each X plane's lift enters the sway force times sin 45°. A pure
    // δr = 0.1 puts ±0.1·cos 45° = ±0.070711 on each fin: sway 4 × 0.070711 × 0.707107 = 0.2,
    // what the cruciform's two rudders at ±0.1 give (2 × 0.1).
    let x = allocate(&x_tail(), 0.0, 0.0, 0.1);
    for angle in &x.surfaces[..TAIL_FINS] {
        assert!((angle.get().abs() - 0.070_711).abs() < OPTIONS.angle);
    }
    let (x_force, _) = wrench(x_tail().geometry(), &x.surfaces);
    let (c_force, _) = wrench(
        cruciform().geometry(),
        &allocate(&cruciform(), 0.0, 0.0, 0.1).surfaces,
    );
    assert!((x_force.y - 0.2).abs() < 1e-6 && (c_force.y - 0.2).abs() < 1e-6);
}

#[test]
fn x_tail_has_the_symmetries_of_seed_004_eq_61() {
    // Seed 004 numbering: X1 = 315° (upper port), X2 = 45°, X3 = 135°, X4 = 225°; a positive
    // δX pushes up, i.e. δX = −δ here on the starboard fins X2, X3.
    let allocator = x_tail();
    let seed_fins = [(PORT, 1.0), (TOP, -1.0), (STARBOARD, -1.0), (BOTTOM, 1.0)];
    let effect = seed_fins.map(|(fin, sign)| {
        let mut surfaces = [Radians::ZERO; MAX_SURFACES];
        surfaces[fin] = Radians::new(sign);
        wrench(allocator.geometry(), &surfaces)
    });
    let [(f1, m1), (f2, m2), (f3, m3), (f4, m4)] = effect;
    // f32 fin angles: sin/cos agree to ~1e-7.
    let same = |a: f64, b: f64| (a - b).abs() < 1e-6;
    // Z_δX1..4 equal (and up), M_δX1..4 equal (nose down).
    assert!(f1.z < 0.0 && same(f1.z, f2.z) && same(f2.z, f3.z) && same(f3.z, f4.z));
    assert!(m1.y < 0.0 && same(m1.y, m2.y) && same(m2.y, m3.y) && same(m3.y, m4.y));
    // Y_δX1 = −Y_δX2, Y_δX3 = −Y_δX4; N_δX1 = N_δX3, N_δX2 = −N_δX1, N_δX4 = N_δX2.
    assert!(same(f1.y, -f2.y) && same(f3.y, -f4.y));
    assert!(same(m1.z, m3.z) && same(m2.z, -m1.z) && same(m4.z, m2.z));
    // K_δX1 = −K_δX3, K_δX2 = −K_δX4 as printed; K_δX3 = −K_δX4 as read (geometry.rs docs).
    assert!(same(m1.x, -m3.x) && same(m2.x, -m4.x) && same(m3.x, -m4.x));
    // And B itself: (roll, pitch, yaw) of the 45° fin = (1/4, −sin 45°/2, cos 45°/2).
    let b = allocator.effectiveness();
    let column = [b[(0, 0)], b[(1, 0)], b[(2, 0)]];
    assert_angles(&column.map(Radians::new), &[0.25, -0.353_553, 0.353_553]);
}

#[test]
fn null_space_reaches_a_demand_the_pseudo_inverse_alone_cannot() {
    // (δa, δr) = (0.2, 0.2): B⁺ gives top 0.4 > Δ = 0.35. On the line
    // (0.4, 0.2, 0, 0.2) + t·(1, −1, 1, −1)/2 the limits allow t ∈ [−0.3, −0.1]; the least
    // |t| = −0.1 gives top 0.35, starboard 0.25, bottom −0.05, port 0.25.
    let a = allocate(&cruciform(), 0.2, 0.0, 0.2);
    assert_angles(&a.surfaces, &[0.35, 0.25, -0.05, 0.25, 0.0]);
    assert!(!a.saturated);
    assert_angles(
        &[a.achieved.roll, a.achieved.pitch, a.achieved.yaw],
        &[0.2, 0.0, 0.2],
    );
}

#[test]
fn saturation_keeps_pitch_then_yaw_and_gives_roll_the_rest() {
    // Δ = 0.35. Pitch 0.3 and yaw 0.3 fix port − starboard = 0.6 and top − bottom = 0.6, so
    // port + starboard and top + bottom lie in [−0.1, 0.1]: roll at most 0.2/4 = 0.05.
    let a = allocate(&cruciform(), 0.3, 0.3, 0.3);
    assert!(a.saturated);
    let achieved = [a.achieved.roll, a.achieved.pitch, a.achieved.yaw];
    assert_angles(&achieved, &[0.05, 0.3, 0.3]);
    // Pitch 0.5 is beyond the planes (0.35); yaw 0.1 still fits; then top − bottom = 0.2
    // leaves top + bottom in [−0.5, 0.5] while port + starboard = 0: roll 0.125.
    let a = allocate(&cruciform(), 0.3, 0.5, 0.1);
    let achieved = [a.achieved.roll, a.achieved.pitch, a.achieved.yaw];
    assert_angles(&achieved, &[0.125, 0.35, 0.1]);
    // X tail: pitch capacity 4 × 0.35 × sin 45° / (2 · ... ) = 0.35·√2 = 0.494975.
    let a = allocate(&x_tail(), 0.0, -1.0, 0.0);
    assert!((a.achieved.pitch.get() + 0.494_975).abs() < OPTIONS.angle);
}

/// A cruciform tail with its starboard plane nearly jammed (Δ = 0.02) and both rudders
/// limited to Δ = 0.05: pitch now comes mostly from the port plane, which also rolls.
fn degraded_cruciform() -> Allocator {
    let mut geometry = TailGeometry::cruciform(limits(0.35), 50.0);
    geometry.fins[STARBOARD].limits = limits(0.02);
    geometry.fins[TOP].limits = limits(0.05);
    geometry.fins[BOTTOM].limits = limits(0.05);
    Allocator::new(&geometry).unwrap()
}

#[test]
fn a_degraded_tail_gets_more_pitch_when_the_wanted_roll_allows_it() {
    // Pitch (port − starboard)/2, roll (sum of the four)/4, yaw (top − bottom)/2 (magnitudes;
    // the hand figures below do not depend on the signs). Pitch alone must keep the roll at
    // zero: the rudders (top = bottom, ±0.05) can cancel 0.1 of port + starboard, so
    // |port − starboard| ≤ 0.12 + 0.02 and the pitch is at most 0.07. With roll wanted in the
    // direction the port plane rolls, the roll may take up to 0.2: port and starboard at
    // their limits give pitch (0.35 + 0.02)/2 = 0.185, with roll (0.33 ± 0.1)/4 ∈
    // [0.0575, 0.1075], of which the largest is kept. The reachable pitch fraction with the
    // roll (0.185/0.3) exceeds the pitch-alone one (0.07/0.3): the bisection of α is needed.
    let allocator = degraded_cruciform();
    let pitch_alone = allocate(&allocator, 0.0, 0.3, 0.0);
    assert!(pitch_alone.saturated);
    assert!((pitch_alone.achieved.pitch.get() - 0.07).abs() < OPTIONS.angle);
    let with_roll = [0.2, -0.2].map(|roll| allocate(&allocator, roll, 0.3, 0.0));
    let pitches = with_roll.map(|a| a.achieved.pitch.get());
    let (helped, other) = if pitches[0] > pitches[1] {
        (&with_roll[0], &with_roll[1])
    } else {
        (&with_roll[1], &with_roll[0])
    };
    assert!(
        (helped.achieved.pitch.get() - 0.185).abs() < OPTIONS.angle,
        "{helped:?}"
    );
    assert!(
        (helped.achieved.roll.get().abs() - 0.1075).abs() < OPTIONS.angle,
        "{helped:?}"
    );
    assert!(helped.achieved.yaw.get().abs() < OPTIONS.angle);
    // Roll wanted the other way cannot help: pitch as alone, no roll.
    assert!(
        (other.achieved.pitch.get() - 0.07).abs() < OPTIONS.angle,
        "{other:?}"
    );
    assert!(other.achieved.roll.get().abs() < OPTIONS.angle, "{other:?}");
}

#[test]
fn propeller_torque_is_cancelled_by_the_fins_roll_moment() {
    // c = 50 N·m per rad at 1 m/s; u = 2 m/s; K_p = −4 N·m (reaction of a forward-running
    // propeller): fins roll δa = 4 / (50 × 2²) = 0.02, whose moment 50 × 4 × 0.02 = +4 cancels.
    let allocator = cruciform();
    let a = allocator.allocate(
        &demand(0.0, 0.0, 0.0),
        NewtonMeters::new(-4.0),
        MetersPerSecond::new(2.0),
    );
    assert_angles(&a.surfaces, &[0.02, 0.02, 0.02, 0.02, 0.0]);
    let fins_roll = allocator.achieved(&a.surfaces).roll.get();
    assert!((50.0 * 4.0 * fins_roll - 4.0).abs() < 1e-4);
    // Net of the propeller the vehicle gets what was asked: no roll.
    assert!(a.achieved.roll.get().abs() < OPTIONS.angle && !a.saturated);
}

#[test]
fn torque_compensation_stays_bounded_at_low_speed() {
    // Below 0.5 m/s the correction uses 0.5 m/s: 4 / (50 × 0.25) = 0.32 rad, at u = 0 too.
    let allocator = cruciform();
    for speed in [0.0, 0.1, -0.3, 0.5] {
        let c = allocator.roll_compensation(NewtonMeters::new(-4.0), MetersPerSecond::new(speed));
        assert!((c.get() - 0.32).abs() < 1e-6, "{speed}: {c:?}");
    }
    let c = allocator.roll_compensation(NewtonMeters::new(f32::NAN), MetersPerSecond::new(1.0));
    assert!(c.get().abs() < 1e-9);
}

fn with_sail(pitch_share: f32) -> Allocator {
    let mut geometry = TailGeometry::x_tail(limits(0.35), 50.0);
    geometry.sail_plane = Some(SailPlane {
        pitch_effectiveness: -0.5,
        pitch_share,
        limits: limits(0.3),
    });
    Allocator::new(&geometry).unwrap()
}

#[test]
fn sail_planes_take_their_share_of_the_pitch_first() {
    // Share 0.5 of δs = 0.1 through effectiveness −0.5: sail −0.1 rad; the tail makes
    // 0.1 − (−0.5)(−0.1) = 0.05: ∓0.05·sin 45° = ∓0.035355 on the starboard/port fins.
    let a = allocate(&with_sail(0.5), 0.0, 0.1, 0.0);
    assert_angles(
        &a.surfaces,
        &[-0.035_355, -0.035_355, 0.035_355, 0.035_355, -0.1],
    );
    assert!((a.achieved.pitch.get() - 0.1).abs() < OPTIONS.angle && !a.saturated);
}

#[test]
fn sail_planes_make_up_what_the_tail_cannot() {
    // Share 0 but δs = 0.6 beyond the X tail's 0.494975: the sail takes the rest,
    // (0.6 − 0.494975) / −0.5 = −0.210051 rad.
    let a = allocate(&with_sail(0.0), 0.0, 0.6, 0.0);
    assert!(
        (a.achieved.pitch.get() - 0.6).abs() < OPTIONS.angle && !a.saturated,
        "{a:?}"
    );
    assert!((a.surfaces[SAIL_PLANE].get() + 0.210_051).abs() < OPTIONS.angle);
}

#[test]
fn non_finite_demand_gives_finite_angles_and_is_flagged() {
    let a = allocate(&x_tail(), f32::NAN, f32::INFINITY, 0.1);
    assert!(a.surfaces.iter().all(|s| s.is_finite()) && a.saturated);
    assert!((a.achieved.yaw.get() - 0.1).abs() < OPTIONS.angle);
}

#[test]
fn bad_geometries_are_refused() {
    let good = TailGeometry::cruciform(limits(0.35), 50.0);
    let mut same_angle = good;
    for fin in &mut same_angle.fins {
        fin.angle = Radians::new(0.3);
    }
    assert_eq!(
        Allocator::new(&same_angle),
        Err(AllocationError::RankDeficient)
    );
    let mut nan = good;
    nan.fins[2].angle = Radians::new(f32::NAN);
    assert_eq!(Allocator::new(&nan), Err(AllocationError::NonFinite));
    let mut bad_limits = good;
    bad_limits.fins[1].limits.max_deflection = Radians::new(-0.1);
    assert_eq!(Allocator::new(&bad_limits), Err(AllocationError::BadLimits));
    let mut no_roll = good;
    no_roll.roll_moment_coefficient = 0.0;
    assert_eq!(
        Allocator::new(&no_roll),
        Err(AllocationError::BadRollCoefficient)
    );
    for (effectiveness, share) in [(0.0, 0.5), (-0.5, 1.5)] {
        let mut sail = good;
        sail.sail_plane = Some(SailPlane {
            pitch_effectiveness: effectiveness,
            pitch_share: share,
            limits: limits(0.3),
        });
        assert_eq!(Allocator::new(&sail), Err(AllocationError::BadSailPlane));
    }
}

#[test]
fn each_non_finite_geometry_value_alone_is_refused_as_non_finite() {
    // Not as a bad sail plane or accepted: a NaN sail effectiveness or share, or an infinite
    // roll moment coefficient, each with everything else valid.
    let good = TailGeometry::cruciform(limits(0.35), 50.0);
    let sail = SailPlane {
        pitch_effectiveness: -0.5,
        pitch_share: 0.5,
        limits: limits(0.3),
    };
    let mut with_sail = good;
    with_sail.sail_plane = Some(sail);
    assert!(Allocator::new(&with_sail).is_ok());
    let mut nan_effectiveness = with_sail;
    nan_effectiveness.sail_plane = Some(SailPlane {
        pitch_effectiveness: f32::NAN,
        ..sail
    });
    let mut nan_share = with_sail;
    nan_share.sail_plane = Some(SailPlane {
        pitch_share: f32::NAN,
        ..sail
    });
    let mut infinite_roll = good;
    infinite_roll.roll_moment_coefficient = f32::INFINITY;
    for bad in [nan_effectiveness, nan_share, infinite_roll] {
        assert_eq!(
            Allocator::new(&bad),
            Err(AllocationError::NonFinite),
            "{bad:?}"
        );
    }
}

#[test]
fn each_non_finite_demand_component_alone_counts_as_zero_and_is_flagged() {
    // The rest of each demand is well within reach: only the bad component sets the flag.
    for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
        for axis in 0..3 {
            let mut wanted = [0.02, 0.05, 0.1];
            wanted[axis] = bad;
            let a = allocate(&cruciform(), wanted[0], wanted[1], wanted[2]);
            assert!(a.saturated, "{wanted:?}: {a:?}");
            let achieved = [a.achieved.roll, a.achieved.pitch, a.achieved.yaw];
            wanted[axis] = 0.0;
            assert_angles(&achieved, &wanted);
        }
    }
}

/// A cruciform tail with a sail-plane pair strong enough to reach a pitch demand of π.
fn with_strong_sail() -> Allocator {
    let mut geometry = TailGeometry::cruciform(limits(0.35), 50.0);
    geometry.sail_plane = Some(SailPlane {
        pitch_effectiveness: -8.0,
        pitch_share: 0.5,
        limits: limits(0.4),
    });
    Allocator::new(&geometry).unwrap()
}

#[test]
fn a_pitch_demand_of_pi_that_the_surfaces_reach_is_met_unflagged() {
    // Sail 0.4 × 8 = 3.2 plus the tail's 0.35: π is inside the reachable set.
    let a = allocate(&with_strong_sail(), 0.0, PI, 0.0);
    assert!(!a.saturated, "{a:?}");
    assert!((a.achieved.pitch.get() - PI).abs() < OPTIONS.angle, "{a:?}");
}

#[test]
fn a_demand_beyond_pi_is_clamped_to_pi_and_flagged_even_when_pi_is_reachable() {
    for (wanted, clamped) in [(4.0, PI), (-4.0, -PI)] {
        let a = allocate(&with_strong_sail(), 0.0, wanted, 0.0);
        assert!(a.saturated, "{a:?}");
        assert!(
            (a.achieved.pitch.get() - clamped).abs() < OPTIONS.angle,
            "{a:?}"
        );
    }
}

#[test]
fn sail_planes_keep_their_share_where_a_tail_face_is_all_but_parallel_to_pitch() {
    // The port plane 10 µrad off 270°: the yaw face of the lateral pair (starboard, port)
    // tilts 5 µrad toward pitch (normal ≈ (−ε, −ε/2, 1)), too little for the tail's line
    // search along pitch to use it, yet the sail planes (8 × 0.4 rad of pitch) move that
    // face's reach by 0.4 × 8 × 5e-6 = 1.6e-5. A yaw of 0.35 + 4e-6, just beyond the
    // tail's own 0.35 but within the whole set's, leaves the sail planes their share:
    // 0.5 × 0.1 / −8 = −0.00625 rad, and the tail the rest of the pitch.
    let mut geometry = TailGeometry::cruciform(limits(0.35), 50.0);
    geometry.fins[PORT].angle = Radians::new(3.0 * core::f32::consts::FRAC_PI_2 + 1e-5);
    geometry.sail_plane = with_strong_sail().geometry().sail_plane;
    let allocator = Allocator::new(&geometry).unwrap();
    let a = allocate(&allocator, 0.0, 0.1, 0.35 + 4e-6);
    assert!(
        (a.surfaces[SAIL_PLANE].get() + 0.006_25).abs() < OPTIONS.angle,
        "{a:?}"
    );
    let achieved = [a.achieved.roll, a.achieved.pitch, a.achieved.yaw];
    assert_angles(&achieved, &[0.0, 0.1, 0.35]);
}

#[test]
fn a_demand_the_surfaces_make_at_their_limits_is_met_and_not_flagged() {
    // Every corner of the reachable set: each surface hard over one way or the other. The
    // demand is on the boundary (only round-off away from it), and reachable: met exactly.
    for allocator in [cruciform(), x_tail(), with_sail(0.5)] {
        for corner in 0..32_u32 {
            let mut surfaces = [Radians::ZERO; MAX_SURFACES];
            for (index, surface) in surfaces.iter_mut().enumerate() {
                let delta = allocator
                    .geometry()
                    .limits(index)
                    .map_or(0.0, |l| l.max_deflection.get());
                let sign = if corner & (1 << index) == 0 {
                    1.0
                } else {
                    -1.0
                };
                *surface = Radians::new(sign * delta);
            }
            let wanted = allocator.achieved(&surfaces);
            let a = allocate(
                &allocator,
                wanted.roll.get(),
                wanted.pitch.get(),
                wanted.yaw.get(),
            );
            assert!(!a.saturated, "{wanted:?}: {a:?}");
            let achieved = [a.achieved.roll, a.achieved.pitch, a.achieved.yaw];
            assert_angles(
                &achieved,
                &[wanted.roll.get(), wanted.pitch.get(), wanted.yaw.get()],
            );
        }
    }
}

#[test]
fn the_null_vector_is_of_unit_length_and_moves_no_axis() {
    // Cruciform, X tail and a skewed tail (fins at 0.1, 1.2, 3.0, 4.0 rad).
    let mut skewed = TailGeometry::cruciform(limits(0.35), 50.0);
    for (fin, angle) in skewed.fins.iter_mut().zip([0.1, 1.2, 3.0, 4.0]) {
        fin.angle = Radians::new(angle);
    }
    let geometries = [
        TailGeometry::cruciform(limits(0.35), 50.0),
        TailGeometry::x_tail(limits(0.35), 50.0),
        skewed,
    ];
    for tail in geometries {
        let b = geometry::effectiveness(&tail);
        let (_, null) = geometry::inverse(&b).expect("full rank");
        assert!((null.norm() - 1.0).abs() < 1e-6, "{null:?}");
        for axis in 0..3 {
            let moved: f32 = (0..4).map(|fin| b[(axis, fin)] * null[fin]).sum();
            assert!(moved.abs() < 1e-6, "axis {axis}: {moved} for {null:?}");
        }
    }
}

#[test]
fn a_tail_is_refused_when_its_rows_are_nearly_dependent_relative_to_their_lengths() {
    let with_angles = |angles: [f32; 4]| {
        let mut tail = TailGeometry::cruciform(limits(0.35), 50.0);
        for (fin, angle) in tail.fins.iter_mut().zip(angles) {
            fin.angle = Radians::new(angle);
        }
        Allocator::new(&tail)
    };
    // Three fins within 0.04 rad and one at π/2: |n| = 3.0e-3 against a product of row
    // lengths of 0.217, a relative 1.4e-2 above the limit 1e-3: accepted.
    assert!(with_angles([0.0, 0.02, 0.04, PI / 2.0]).is_ok());
    // Fins at 0, 0.1, 0.2, 0.3 rad: 2.8e-4 against 9.1e-2, a relative 3.1e-3: accepted.
    assert!(with_angles([0.0, 0.1, 0.2, 0.3]).is_ok());
    // Fins at 0, 0.05, 0.1, 0.15 rad: 3.5e-5 against 4.6e-2, a relative 7.5e-4: refused.
    assert_eq!(
        with_angles([0.0, 0.05, 0.1, 0.15]),
        Err(AllocationError::RankDeficient)
    );
}

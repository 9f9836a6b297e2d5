//! Property tests over random demands and random geometries (cruciform, X, and fins at random
//! hull angles; random per-fin limits; with and without sail planes).

use proptest::prelude::*;

use super::super::*;
use super::support::{OPTIONS, Oracle};
use crate::units::{NewtonMeters, RadiansPerSecond};

fn limits(delta: f32) -> SurfaceLimits {
    SurfaceLimits::new(Radians::new(delta), RadiansPerSecond::new(1.0)).unwrap()
}

/// 0: cruciform, 1: X tail, 2: each fin moved up to ±0.6 rad from the cruciform's angle.
fn geometry(
    kind: u8,
    offsets: [f32; TAIL_FINS],
    deltas: [f32; TAIL_FINS],
    sail: Option<(f32, f32, f32)>,
) -> TailGeometry {
    let mut g = match kind {
        0 => TailGeometry::cruciform(limits(0.35), 40.0),
        _ => TailGeometry::x_tail(limits(0.35), 40.0),
    };
    for (k, ((fin, offset), delta)) in g.fins.iter_mut().zip(offsets).zip(deltas).enumerate() {
        if kind == 2 {
            fin.angle = Radians::new(k as f32 * core::f32::consts::FRAC_PI_2 + offset);
        }
        fin.limits = limits(delta);
    }
    g.sail_plane = sail.map(|(effectiveness, share, delta)| SailPlane {
        pitch_effectiveness: effectiveness,
        pitch_share: share,
        limits: limits(delta),
    });
    g
}

fn any_geometry() -> impl Strategy<Value = TailGeometry> {
    let sail = prop::option::of((
        prop_oneof![-1.0_f32..-0.05, 0.05_f32..1.0],
        0.0_f32..=1.0,
        0.05_f32..0.5,
    ));
    (
        0_u8..3,
        prop::array::uniform4(-0.6_f32..0.6),
        prop::array::uniform4(0.05_f32..0.6),
        sail,
    )
        .prop_map(|(kind, offsets, deltas, sail)| geometry(kind, offsets, deltas, sail))
}

fn tail_only_geometry() -> impl Strategy<Value = TailGeometry> {
    (
        0_u8..3,
        prop::array::uniform4(-0.6_f32..0.6),
        prop::array::uniform4(0.05_f32..0.6),
    )
        .prop_map(|(kind, offsets, deltas)| geometry(kind, offsets, deltas, None))
}

/// Cruciform or X tail with the same limit on every fin.
fn standard_geometry() -> impl Strategy<Value = TailGeometry> {
    (0_u8..2, 0.05_f32..0.6).prop_map(|(kind, delta)| geometry(kind, [0.0; 4], [delta; 4], None))
}

/// The demand that surface angles `fractions`·Δ produce (a feasible demand by construction).
fn reachable(allocator: &Allocator, fractions: [f32; MAX_SURFACES]) -> VirtualDemand {
    let mut surfaces = [Radians::ZERO; MAX_SURFACES];
    for (index, (surface, fraction)) in surfaces.iter_mut().zip(fractions).enumerate() {
        let delta = allocator
            .geometry()
            .limits(index)
            .map_or(0.0, |l| l.max_deflection.get());
        *surface = Radians::new(fraction * delta);
    }
    allocator.achieved(&surfaces)
}

fn axes(d: &VirtualDemand) -> [f32; 3] {
    [d.roll.get(), d.pitch.get(), d.yaw.get()]
}

fn close(a: &VirtualDemand, b: &VirtualDemand) -> bool {
    axes(a)
        .iter()
        .zip(axes(b))
        .all(|(x, y)| (x - y).abs() <= OPTIONS.exact)
}

fn still(allocator: &Allocator, demand: &VirtualDemand) -> Allocation {
    allocator.allocate(demand, NewtonMeters::ZERO, MetersPerSecond::new(1.5))
}

fn any_value() -> impl Strategy<Value = f32> {
    prop_oneof![
        8 => -3.0_f32..3.0,
        1 => Just(f32::NAN),
        1 => Just(f32::INFINITY),
        1 => Just(f32::NEG_INFINITY),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn feasible_demand_is_achieved_exactly(
        geometry in any_geometry(),
        fractions in prop::array::uniform5(-1.0_f32..=1.0),
    ) {
        let Ok(allocator) = Allocator::new(&geometry) else { return Ok(()) };
        let wanted = reachable(&allocator, fractions);
        let a = still(&allocator, &wanted);
        prop_assert!(close(&a.achieved, &wanted), "{wanted:?} → {a:?}");
        prop_assert!(!a.saturated, "{wanted:?} → {a:?}");
    }

    #[test]
    fn no_surface_ever_exceeds_its_limit(
        geometry in any_geometry(),
        demand in [any_value(), any_value(), any_value()],
        torque in any_value(),
        speed in any_value(),
    ) {
        let Ok(allocator) = Allocator::new(&geometry) else { return Ok(()) };
        let [roll, pitch, yaw] = demand.map(Radians::new);
        let (torque, speed) = (NewtonMeters::new(torque * 20.0), MetersPerSecond::new(speed));
        let a = allocator.allocate(&VirtualDemand { roll, pitch, yaw }, torque, speed);
        for (index, surface) in a.surfaces.iter().enumerate() {
            let delta = geometry.limits(index).map_or(0.0, |l| l.max_deflection.get());
            prop_assert!(surface.is_finite() && surface.get().abs() <= delta, "{index}: {a:?}");
        }
        // The reported demand is what the angles give, net of the propeller torque.
        let mut fins = allocator.achieved(&a.surfaces);
        fins.roll -= allocator.roll_compensation(torque, speed);
        prop_assert!(close(&fins, &a.achieved), "{fins:?} vs {a:?}");
    }

    #[test]
    fn saturation_never_overshoots_or_reverses_an_axis(
        geometry in any_geometry(),
        demand in prop::array::uniform3(-3.0_f32..3.0),
    ) {
        let Ok(allocator) = Allocator::new(&geometry) else { return Ok(()) };
        let [roll, pitch, yaw] = demand.map(Radians::new);
        let a = still(&allocator, &VirtualDemand { roll, pitch, yaw });
        // The solver's residual grows with the demand it reduces: an X tail with a sail plane
        // and a 2.6 rad demand left 1.4e-5 rad of pitch where 0 was wanted (saved in
        // proptest-regressions), so the margin is `exact` per radian of the largest demand.
        let largest = demand.iter().fold(0.0_f32, |m, d| m.max(d.abs()));
        let margin = OPTIONS.exact * (1.0 + largest);
        for (got, wanted) in axes(&a.achieved).iter().zip(demand) {
            let fraction = got * wanted.signum();
            prop_assert!(
                fraction >= -margin && fraction <= wanted.abs() + margin,
                "{demand:?} → {a:?}"
            );
        }
    }

    #[test]
    fn priority_keeps_pitch_before_yaw_before_roll(
        geometry in tail_only_geometry(),
        fractions in prop::array::uniform5(-1.0_f32..=1.0),
        extra in prop::array::uniform3(-2.0_f32..2.0),
    ) {
        // Demands near and beyond the reachable set: a reachable point plus a random excess.
        // Whenever the oracle finds (on a grid of fractions) a reachable demand with the
        // wanted pitch and no more than the wanted roll and yaw, pitch must be met in full;
        // likewise pitch and yaw with no more than the wanted roll.
        let Ok(allocator) = Allocator::new(&geometry) else { return Ok(()) };
        let oracle = Oracle::new(&geometry);
        let base = reachable(&allocator, fractions);
        let r = base.roll.get() + extra[0];
        let p = base.pitch.get() + extra[1] * 0.1;
        let y = base.yaw.get() + extra[2];
        let wanted = VirtualDemand { roll: Radians::new(r), pitch: Radians::new(p), yaw: Radians::new(y) };
        let a = still(&allocator, &wanted);
        let [got_r, got_p, got_y] = axes(&a.achieved);
        let grid = || (0..=20_u8).map(|k| f32::from(k) / 20.0);
        let pitch_reachable = grid().any(|b| grid().any(|c| oracle.feasible(b * r, p, c * y)));
        let pitch_and_yaw_reachable = grid().any(|b| oracle.feasible(b * r, p, y));
        if pitch_reachable {
            prop_assert!((got_p - p).abs() <= OPTIONS.exact, "pitch {p} reachable: {a:?}");
        }
        if pitch_and_yaw_reachable {
            prop_assert!((got_y - y).abs() <= OPTIONS.exact, "pitch+yaw reachable: {a:?}");
        }
        if oracle.feasible(r, p, y) {
            prop_assert!((got_r - r).abs() <= OPTIONS.exact && !a.saturated, "reachable: {a:?}");
        }
    }

    #[test]
    fn standard_tails_keep_reachable_pitch_and_yaw_whatever_the_roll(
        geometry in standard_geometry(),
        fractions in prop::array::uniform5(-1.0_f32..=1.0),
        excess in prop::array::uniform2(-3.0_f32..3.0),
    ) {
        // Cruciform and X tails with equal limits: dropping roll (then yaw) never makes pitch
        // (then pitch and yaw) unreachable, so the axis-by-axis reduction is lexicographic.
        let allocator = Allocator::new(&geometry).unwrap();
        let base = reachable(&allocator, fractions);
        let mut demand = base;
        demand.roll += Radians::new(excess[0]);
        let a = still(&allocator, &demand);
        prop_assert!((a.achieved.pitch - base.pitch).abs().get() <= OPTIONS.exact, "{a:?}");
        prop_assert!((a.achieved.yaw - base.yaw).abs().get() <= OPTIONS.exact, "{a:?}");
        demand.yaw += Radians::new(excess[1]);
        let a = still(&allocator, &demand);
        prop_assert!((a.achieved.pitch - base.pitch).abs().get() <= OPTIONS.exact, "{a:?}");
    }
}

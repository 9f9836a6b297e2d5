//! Prioritised saturation: pitch first, then yaw, roll last, lexicographically.
//!
//! The reached demand is a fraction of the wanted one on each axis, a = (β·r, α·p, γ·y) with
//! α, β, γ in [0, 1] (no axis overshoots or changes sign), chosen lexicographically:
//!
//! 1. α as large as any reachable a allows, whatever β and γ;
//! 2. then γ as large as any reachable a with that α allows, whatever β;
//! 3. then β as large as possible.
//!
//! So pitch is met in full whenever some reachable demand has the wanted pitch and no more
//! than the wanted yaw and roll; yaw likewise given pitch; roll gets what is left. Steps 2-3
//! are one two-variable linear programme in (β, γ) ([`super::plane`]); step 1 bisects α on its
//! feasibility (the feasible α form an interval from 0), after a fast path that settles it
//! with two programmes when pitch alone already binds, as on symmetric tails.

use nalgebra::Vector3;

use super::Axis;
use super::geometry::{axes, component};
use super::plane::{HalfPlane, HalfPlanes, Solution, solve};
use super::zonotope::{FULL_FACES, Zonotope};

/// Bisection of α stops when the bracket is this narrow.
const FRACTION_RESOLUTION: f32 = 1e-6;
/// At most this many bisection steps (2⁻²⁴ < f32 resolution of a fraction).
const MAX_BISECTIONS: u32 = 24;

/// The wanted demand when reachable (`false`), else the lexicographic reduction (`true`).
pub(super) fn prioritised(
    full: &Zonotope<FULL_FACES>,
    wanted: &Vector3<f32>,
) -> (Vector3<f32>, bool) {
    if full.contains(wanted) {
        return (*wanted, false);
    }
    let [roll, pitch, yaw] = [Axis::Roll, Axis::Pitch, Axis::Yaw].map(|a| component(wanted, a));
    let pitch_alone = full.reach(&Vector3::zeros(), &axes(0.0, pitch, 0.0));
    let alpha = largest_fraction(pitch_alone, |alpha| {
        yaw_with_free_roll(full, roll, alpha * pitch, yaw).is_some()
    });
    let Solution { t: gamma, x: beta } =
        yaw_with_free_roll(full, roll, alpha * pitch, yaw).unwrap_or(Solution { t: 0.0, x: 0.0 });
    (axes(beta * roll, alpha * pitch, gamma * yaw), true)
}

/// The largest fraction in [0, 1] that `feasible` accepts, given that `known` is accepted and
/// the accepted fractions form an interval from 0.
fn largest_fraction(known: f32, feasible: impl Fn(f32) -> bool) -> f32 {
    if feasible(1.0) {
        return 1.0;
    }
    let mut low = if feasible(known) { known } else { 0.0 };
    if !feasible(low + FRACTION_RESOLUTION) {
        return low;
    }
    let mut high = 1.0_f32;
    for _ in 0..MAX_BISECTIONS {
        if high - low <= FRACTION_RESOLUTION {
            break;
        }
        let middle = 0.5 * (low + high);
        if feasible(middle) {
            low = middle;
        } else {
            high = middle;
        }
    }
    low
}

/// The largest γ in [0, 1] such that (β·roll, pitch, γ·yaw) is reachable for some β in [0, 1],
/// with the largest such β; `None` when no (β, γ) makes it reachable.
fn yaw_with_free_roll(
    full: &Zonotope<FULL_FACES>,
    roll: f32,
    pitch: f32,
    yaw: f32,
) -> Option<Solution> {
    let mut planes = HalfPlanes::new();
    for (normal, support) in full.faces() {
        let a = component(&normal, Axis::Roll) * roll;
        let b = component(&normal, Axis::Yaw) * yaw;
        let k = component(&normal, Axis::Pitch) * pitch;
        // −h ≤ a·β + k + b·γ ≤ h, as two half-planes (capacity: two per face).
        let _ = planes.push(HalfPlane {
            a,
            b,
            c: support - k,
        });
        let _ = planes.push(HalfPlane {
            a: -a,
            b: -b,
            c: support + k,
        });
    }
    solve(&planes)
}

#[cfg(test)]
mod tests {
    use super::super::{TailGeometry, geometry};
    use super::*;
    use crate::actuation::slew::SurfaceLimits;
    use crate::units::{Radians, RadiansPerSecond};
    use core::cell::Cell;

    /// `largest_fraction` on the interval [0, `boundary`]: the result and the number of
    /// feasibility checks it made.
    fn search(known: f32, boundary: f32) -> (f32, u32) {
        let calls = Cell::new(0_u32);
        let result = largest_fraction(known, |fraction| {
            calls.set(calls.get() + 1);
            fraction <= boundary
        });
        (result, calls.get())
    }

    #[test]
    fn a_known_fraction_at_the_boundary_settles_without_bisecting() {
        // The fast path of symmetric tails: pitch alone already binds, so checking 1, the
        // known fraction and one resolution step above it settles the answer.
        assert_eq!(search(0.25, 0.25), (0.25, 3));
        // A fraction of 1 is reachable: one check.
        assert_eq!(search(0.25, 1.0), (1.0, 1));
    }

    #[test]
    fn bisection_stops_once_the_bracket_is_within_the_resolution() {
        // From [0.25, 1]: ⌈log2(0.75 / 1e-6)⌉ = 20 halvings reach a bracket of 1e-6, well
        // before the 24 allowed; 3 checks come first (1, the known fraction, one step above).
        let (result, calls) = search(0.25, 0.616_667);
        assert!(
            (0.616_667 - FRACTION_RESOLUTION..=0.616_667).contains(&result),
            "{result}"
        );
        assert_eq!(calls, 3 + 20);
    }

    fn limits(delta: f32) -> SurfaceLimits {
        SurfaceLimits::new(Radians::new(delta), RadiansPerSecond::new(1.0)).unwrap()
    }

    fn reachable_set(geometry: &TailGeometry) -> Zonotope<FULL_FACES> {
        Zonotope::full(
            &geometry::effectiveness(geometry),
            &geometry::max_deflections(geometry),
        )
    }

    #[test]
    fn a_pitch_beyond_a_symmetric_tail_is_settled_without_bisecting() {
        // Pitch alone binds on the cruciform (the planes' Δ = 0.35) and the X tail
        // (0.35·√2 = 0.494975): its reach from neutral is the fraction, the programme accepts
        // it and refuses one resolution step more, so three checks settle α (not 3 + 20),
        // for either sign of pitch and with roll and yaw wanted too.
        let tails = [
            (TailGeometry::cruciform(limits(0.35), 50.0), 0.35),
            (TailGeometry::x_tail(limits(0.35), 50.0), 0.494_975),
        ];
        for (geometry, capacity) in tails {
            let full = reachable_set(&geometry);
            for pitch in [-1.0, 1.0] {
                let known = full.reach(&Vector3::zeros(), &axes(0.0, pitch, 0.0));
                assert!((known - capacity).abs() < 1e-6, "{pitch}: {known}");
                let calls = Cell::new(0_u32);
                let alpha = largest_fraction(known, |alpha| {
                    calls.set(calls.get() + 1);
                    yaw_with_free_roll(&full, 0.1, alpha * pitch, 0.05).is_some()
                });
                assert_eq!((alpha, calls.get()), (known, 3), "{pitch}");
                let (reached, saturated) = prioritised(&full, &axes(0.1, pitch, 0.05));
                assert!(saturated);
                // The very fraction the fast path settled (bit for bit), not a bisection's.
                let reached = component(&reached, Axis::Pitch);
                assert_eq!(reached.to_bits(), (known * pitch).to_bits());
            }
        }
    }
}

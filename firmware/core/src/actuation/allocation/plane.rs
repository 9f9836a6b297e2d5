//! A two-variable linear programme by Fourier–Motzkin elimination: the largest t in [0, 1]
//! for which some x in [0, 1] satisfies every half-plane x·a + t·b ≤ c.
//!
//! Eliminating x pairs each upper bound on x (a > 0) with each lower bound (a < 0); every pair
//! leaves one bound on t, so the answer is exact (no iteration) and the cost is fixed by the
//! number of half-planes. No slack is added here: callers pass bounds that already carry
//! their round-off allowance, and a point this accepts must pass their later checks.

use heapless::Vec;

use super::zonotope::FULL_FACES;

/// Both sides of every face, plus the bounds of x.
pub(super) const MAX_HALF_PLANES: usize = 2 * FULL_FACES + 2;

/// Coefficients below this (of unit-length half-planes) count as zero.
const ZERO: f32 = 1e-7;

/// x·a + t·b ≤ c.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct HalfPlane {
    /// Coefficient of x.
    pub a: f32,
    /// Coefficient of t.
    pub b: f32,
    /// Bound.
    pub c: f32,
}

impl HalfPlane {
    /// The same half-plane with (a, b) of unit length (or a = b = 0 if it had none).
    fn normalised(self) -> Self {
        let norm = libm::sqrtf(self.a * self.a + self.b * self.b);
        if norm > 0.0 && norm.is_finite() {
            Self {
                a: self.a / norm,
                b: self.b / norm,
                c: self.c / norm,
            }
        } else {
            Self {
                a: 0.0,
                b: 0.0,
                ..self
            }
        }
    }
}

/// The half-planes of one programme (fixed capacity: faces plus the bounds of x).
pub(super) type HalfPlanes = Vec<HalfPlane, MAX_HALF_PLANES>;

/// Bounds on t gathered so far.
struct Interval {
    low: f32,
    high: f32,
}

impl Interval {
    /// Adds coefficient·t ≤ bound; false when it makes the interval empty.
    fn add(&mut self, coefficient: f32, bound: f32) -> bool {
        if coefficient > ZERO {
            self.high = self.high.min(bound / coefficient);
        } else if coefficient < -ZERO {
            self.low = self.low.max(bound / coefficient);
        } else if bound < 0.0 {
            return false;
        }
        self.low <= self.high
    }
}

/// A solution of the programme.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Solution {
    /// The largest feasible t.
    pub t: f32,
    /// The largest x feasible with that t.
    pub x: f32,
}

/// The largest t in [0, 1] such that some x in [0, 1] satisfies all `planes`, with the largest
/// such x; `None` when no (x, t) does. At most [`MAX_HALF_PLANES`] − 2 planes are used.
pub(super) fn solve(planes: &[HalfPlane]) -> Option<Solution> {
    let mut all = HalfPlanes::new();
    let bounds_of_x = [
        HalfPlane {
            a: -1.0,
            b: 0.0,
            c: 0.0,
        },
        HalfPlane {
            a: 1.0,
            b: 0.0,
            c: 1.0,
        },
    ];
    for plane in bounds_of_x.iter().chain(planes) {
        // Capacity is MAX_HALF_PLANES: callers never pass more than 2·FULL_FACES planes.
        let _ = all.push(plane.normalised());
    }
    let t = largest_t(&all)?;
    Some(Solution {
        t,
        x: largest_x(&all, t),
    })
}

/// Fourier–Motzkin: eliminate x, then bound t.
fn largest_t(all: &[HalfPlane]) -> Option<f32> {
    let mut t = Interval {
        low: 0.0,
        high: 1.0,
    };
    for plane in all.iter().filter(|p| libm::fabsf(p.a) <= ZERO) {
        if !t.add(plane.b, plane.c) {
            return None;
        }
    }
    for upper in all.iter().filter(|p| p.a > ZERO) {
        for lower in all.iter().filter(|p| p.a < -ZERO) {
            let coefficient = upper.a * lower.b - lower.a * upper.b;
            let bound = upper.a * lower.c - lower.a * upper.c;
            if !t.add(coefficient, bound) {
                return None;
            }
        }
    }
    Some(crate::math::clamp(t.high, 0.0, 1.0))
}

/// The largest x with a·x ≤ c − b·t for all planes. At a sharp vertex round-off can leave the
/// lower bounds above the upper ones: then the bound with the least worst violation (the
/// planes are of unit length, so a violation is a distance), not an ill-conditioned one.
fn largest_x(all: &[HalfPlane], t: f32) -> f32 {
    let bound = |p: &HalfPlane| (p.c - p.b * t) / p.a;
    let steep = |p: &&HalfPlane| libm::fabsf(p.a) > ZERO;
    let high = all
        .iter()
        .filter(steep)
        .filter(|p| p.a > 0.0)
        .map(bound)
        .fold(1.0, f32::min);
    let low = all
        .iter()
        .filter(steep)
        .filter(|p| p.a < 0.0)
        .map(bound)
        .fold(0.0, f32::max);
    if low <= high {
        return high;
    }
    let violation = |x: f32| {
        all.iter()
            .map(|p| p.a * x + p.b * t - p.c)
            .fold(0.0, f32::max)
    };
    all.iter()
        .filter(steep)
        .map(bound)
        .filter(|x| x.is_finite())
        .min_by(|x, y| violation(*x).total_cmp(&violation(*y)))
        .map_or(0.0, |x| crate::math::clamp(x, 0.0, 1.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plane(a: f32, b: f32, c: f32) -> HalfPlane {
        HalfPlane { a, b, c }
    }

    #[test]
    fn a_plane_with_a_non_finite_coefficient_bounds_nothing() {
        // Its (a, b) has no unit length: it becomes 0·x + 0·t ≤ c and, with c ≥ 0, holds.
        let free = Some(Solution { t: 1.0, x: 1.0 });
        assert_eq!(solve(&[plane(f32::INFINITY, 0.0, 1.0)]), free);
        assert_eq!(solve(&[plane(0.0, f32::INFINITY, 1.0)]), free);
        assert_eq!(solve(&[]), free);
    }

    #[test]
    fn a_plane_of_no_extent_holds_when_its_bound_is_zero_and_fails_when_negative() {
        assert_eq!(
            solve(&[plane(0.0, 0.0, 0.0)]),
            Some(Solution { t: 1.0, x: 1.0 })
        );
        assert_eq!(solve(&[plane(0.0, 0.0, -1.0)]), None);
    }

    #[test]
    fn the_largest_x_is_taken_when_x_has_room_whatever_the_planes_order() {
        // 0.2 ≤ x ≤ 0.8 for every t: t = 1 and x = 0.8, with the lower bound listed first.
        let planes = [plane(-1.0, 0.0, -0.2), plane(1.0, 0.0, 0.8)];
        let solution = solve(&planes).expect("feasible");
        assert!((solution.t - 1.0).abs() < 1e-6, "{solution:?}");
        assert!((solution.x - 0.8).abs() < 1e-6, "{solution:?}");
        // t·1 ≤ 0.5 + x·0 with x ≤ 0.3: t = 0.5 and x = 0.3.
        let planes = [plane(0.0, 1.0, 0.5), plane(1.0, 0.0, 0.3)];
        let solution = solve(&planes).expect("feasible");
        assert!((solution.t - 0.5).abs() < 1e-6 && (solution.x - 0.3).abs() < 1e-6);
    }

    #[test]
    fn crossed_bounds_give_the_x_of_the_least_worst_violation_not_the_upper_bound() {
        // x ≤ 0.5, x ≥ 0.6 and x ≥ 0.55 (as round-off can leave them at a sharp vertex):
        // x = 0.5 violates by 0.1, x = 0.6 by 0.1, x = 0.55 by 0.05 either way.
        let planes = [
            plane(1.0, 0.0, 0.5),
            plane(-1.0, 0.0, -0.6),
            plane(-1.0, 0.0, -0.55),
        ];
        assert!((largest_x(&planes, 0.0) - 0.55).abs() < 1e-6);
        // The same with t in the bounds: x ≤ 0.9 − t, x ≥ 0.6 and x ≥ 0.55 at t = 0.4.
        let planes = [
            plane(1.0, 1.0, 0.9),
            plane(-1.0, 0.0, -0.6),
            plane(-1.0, 0.0, -0.55),
        ];
        assert!((largest_x(&planes, 0.4) - 0.55).abs() < 1e-6);
    }
}

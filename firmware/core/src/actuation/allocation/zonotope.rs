//! The set of virtual demands the surfaces can reach within their limits.
//!
//! With generators g_k (the columns of B) and limits Δ_k, the reachable set
//! Z = {Σ δ_k·g_k : |δ_k| ≤ Δ_k} is a zonotope. In three dimensions each pair of non-parallel
//! generators spans a pair of opposite faces with normal m = g_i × g_j and support
//! h = Σ_k Δ_k·|m·g_k|, and Z = {a : |m·a| ≤ h for every pair}. This makes the feasibility
//! test exact and cheap. With four fins it is the null-space interval test written without
//! the null space: δ = B⁺a + t·n is within the limits for some t exactly when every pair of
//! per-fin t-intervals overlaps, and eliminating t from each pair gives these faces.

use nalgebra::Vector3;

use super::geometry::{Effectiveness, column};
use super::{MAX_SURFACES, TAIL_FINS};

/// Faces (pairs of generators) of the tail fins alone.
pub(super) const TAIL_FACES: usize = 6;
/// Faces of the tail fins plus the sail plane.
pub(super) const FULL_FACES: usize = 10;

/// Generator pairs: the six tail-only pairs first.
const PAIRS: [(usize, usize); FULL_FACES] = [
    (0, 1),
    (0, 2),
    (0, 3),
    (1, 2),
    (1, 3),
    (2, 3),
    (0, 4),
    (1, 4),
    (2, 4),
    (3, 4),
];

/// Unit-normal components below this are round-off and set to zero.
const SNAP: f32 = 1e-6;
/// Two generators this close to parallel (|g_i × g_j| relative to |g_i||g_j|) span no face.
const PARALLEL: f32 = 1e-6;
/// Slack on each face's support for the results of [`Zonotope::reach`], [`Zonotope::line`]
/// and [`Zonotope::faces`], relative (f32 round-off).
const TOLERANCE: f32 = 1e-6;
/// Slack of the membership tests, larger than [`TOLERANCE`] so that a point computed on the
/// boundary by one of those is always accepted.
const ACCEPT: f32 = 4.0 * TOLERANCE;
/// A direction whose component along a face normal is below this fraction of its length moves
/// along the face (the component is round-off of the normal's sin/cos).
const PARALLEL_MOVE: f32 = 1e-5;

/// A pair of opposite faces: |normal·a| ≤ support.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Face {
    pub(super) normal: Vector3<f32>,
    pub(super) support: f32,
}

impl Face {
    /// No constraint (parallel or absent generators).
    const OPEN: Self = Self {
        normal: Vector3::new(0.0, 0.0, 0.0),
        support: f32::INFINITY,
    };

    fn new(
        b: &Effectiveness,
        deflections: &[f32; MAX_SURFACES],
        pair: (usize, usize),
        count: usize,
    ) -> Self {
        let (gi, gj) = (column(b, pair.0), column(b, pair.1));
        let cross = gi.cross(&gj);
        let norm = cross.norm();
        if norm.is_nan() || norm <= PARALLEL * gi.norm() * gj.norm() {
            return Self::OPEN;
        }
        // Components at the round-off of sin/cos (an X fin's cos 90°) are exactly zero, so
        // that a face parallel to an axis stays parallel to it.
        let snapped = (cross / norm).map(|c| if libm::fabsf(c) < SNAP { 0.0 } else { c });
        let normal = snapped / snapped.norm();
        let support = deflections
            .iter()
            .take(count)
            .enumerate()
            .map(|(k, delta)| delta * libm::fabsf(normal.dot(&column(b, k))))
            .sum();
        Self { normal, support }
    }
}

/// The reachable set, as pairs of faces.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Zonotope<const N: usize> {
    pub(super) faces: [Face; N],
}

impl Zonotope<TAIL_FACES> {
    /// What the four tail fins reach.
    pub(super) fn tail(b: &Effectiveness, deflections: &[f32; MAX_SURFACES]) -> Self {
        Self::build(b, deflections, TAIL_FINS)
    }
}

impl Zonotope<FULL_FACES> {
    /// What all surfaces reach (the sail plane's column is zero when it is absent).
    pub(super) fn full(b: &Effectiveness, deflections: &[f32; MAX_SURFACES]) -> Self {
        Self::build(b, deflections, MAX_SURFACES)
    }
}

impl<const N: usize> Zonotope<N> {
    fn build(b: &Effectiveness, deflections: &[f32; MAX_SURFACES], count: usize) -> Self {
        let mut faces = [Face::OPEN; N];
        for (face, pair) in faces.iter_mut().zip(PAIRS) {
            *face = Face::new(b, deflections, pair, count);
        }
        Self { faces }
    }

    /// Each pair of faces as (unit normal m, support h with the round-off slack of
    /// [`Zonotope::contains`]): the reachable set is |m·a| ≤ h for all of them.
    pub(super) fn faces(&self) -> impl Iterator<Item = (Vector3<f32>, f32)> + '_ {
        self.faces
            .iter()
            .filter(|f| f.support.is_finite())
            .map(|f| (f.normal, f.support * (1.0 + TOLERANCE)))
    }

    /// True when `point` is reachable (within round-off).
    pub(super) fn contains(&self, point: &Vector3<f32>) -> bool {
        self.faces
            .iter()
            .all(|f| libm::fabsf(f.normal.dot(point)) <= f.support * (1.0 + ACCEPT))
    }

    /// The largest s in [0, 1] for which `from + s·direction` is reachable, `from` being
    /// reachable (a previous result). Round-off is kept out of both ends: `from` is taken back
    /// onto each face it lies beyond by round-off, and a face whose normal is perpendicular to
    /// `direction` to within round-off does not stop a move along it.
    pub(super) fn reach(&self, from: &Vector3<f32>, direction: &Vector3<f32>) -> f32 {
        let length = direction.norm();
        let mut reach = 1.0_f32;
        for face in &self.faces {
            let q = face.normal.dot(direction);
            if libm::fabsf(q) > PARALLEL_MOVE * length {
                let p = crate::math::clamp(face.normal.dot(from), -face.support, face.support);
                let room = if q > 0.0 {
                    face.support - p
                } else {
                    -face.support - p
                };
                reach = reach.min(room / q);
            }
        }
        crate::math::clamp(reach, 0.0, 1.0)
    }

    /// The interval [low, high] of s for which `point + s·direction` is reachable (within
    /// the round-off of [`Zonotope::contains`]), or `None` when a face parallel to
    /// `direction` excludes the whole line. Round-off can leave low slightly above high when
    /// the interval is a single point.
    pub(super) fn line(
        &self,
        point: &Vector3<f32>,
        direction: &Vector3<f32>,
    ) -> Option<(f32, f32)> {
        let length = direction.norm();
        let (mut low, mut high) = (f32::NEG_INFINITY, f32::INFINITY);
        for face in &self.faces {
            let support = face.support * (1.0 + TOLERANCE);
            let p = face.normal.dot(point);
            let q = face.normal.dot(direction);
            if libm::fabsf(q) > PARALLEL_MOVE * length {
                let (a, b) = ((-support - p) / q, (support - p) / q);
                low = low.max(a.min(b));
                high = high.min(a.max(b));
            } else if libm::fabsf(p) > face.support * (1.0 + ACCEPT) {
                return None;
            }
        }
        Some((low, high))
    }
}

#[cfg(test)]
mod tests {
    use super::super::TailGeometry;
    use super::super::geometry::{self, axes};
    use super::*;
    use crate::actuation::slew::SurfaceLimits;
    use crate::units::{Radians, RadiansPerSecond};

    #[test]
    fn a_move_along_a_face_is_not_stopped_by_its_round_off_tilt() {
        // The port plane 10 µrad off 270°: the lateral pair's yaw face tilts 5 µrad toward
        // pitch. From a point on that face (yaw 0.35: both rudders hard over) with pitch
        // 0.1, a move along pitch runs along the face and the planes' Δ = 0.35 stops it after
        // 0.25 more: s = 0.25/3 for a direction of length 3, either way along pitch.
        let limits = SurfaceLimits::new(Radians::new(0.35), RadiansPerSecond::new(1.0)).unwrap();
        let mut tail = TailGeometry::cruciform(limits, 50.0);
        tail.fins[3].angle = Radians::new(3.0 * core::f32::consts::FRAC_PI_2 + 1e-5);
        let zonotope = Zonotope::tail(
            &geometry::effectiveness(&tail),
            &geometry::max_deflections(&tail),
        );
        let face = zonotope
            .faces
            .iter()
            .find(|f| f.normal.z.abs() > 0.99)
            .unwrap();
        let tilt = face.normal.y;
        assert!((1e-6..1e-5).contains(&tilt.abs()), "{face:?}");
        for sign in [tilt.signum(), -tilt.signum()] {
            let pitch = axes(0.0, sign, 0.0);
            let along_face = pitch - face.normal * face.normal.dot(&pitch);
            let from = face.normal * face.support + along_face * 0.1;
            let s = zonotope.reach(&from, &(pitch * 3.0));
            assert!((s - 0.25 / 3.0).abs() < 1e-4, "{sign}: {s}");
        }
    }

    #[test]
    fn a_move_from_inside_stops_where_it_meets_the_first_face_either_way() {
        // Cruciform, Δ = 0.35: from pitch 0.1 along pitch (length 3) the planes' limit is
        // 0.25 ahead and 0.45 behind: s = 0.25/3 and 0.45/3; a move too short to get there
        // is not stopped (s = 1).
        let zonotope = cruciform();
        let from = axes(0.0, 0.1, 0.0);
        let cases = [(3.0, 0.25 / 3.0), (-3.0, 0.45 / 3.0), (0.2, 1.0)];
        for (pitch, expected) in cases {
            let s = zonotope.reach(&from, &axes(0.0, pitch, 0.0));
            assert!((s - expected).abs() < 1e-5, "{pitch}: {s}");
        }
    }

    fn cruciform() -> Zonotope<TAIL_FACES> {
        let limits = SurfaceLimits::new(Radians::new(0.35), RadiansPerSecond::new(1.0)).unwrap();
        let tail = TailGeometry::cruciform(limits, 50.0);
        Zonotope::tail(
            &geometry::effectiveness(&tail),
            &geometry::max_deflections(&tail),
        )
    }

    #[test]
    fn a_line_parallel_to_a_face_is_empty_beyond_it_and_runs_on_within_it() {
        // Cruciform, Δ = 0.35: the rudders' yaw face is at 0.35, parallel to pitch. Yaw 0.5 is
        // beyond it (no pitch helps); yaw 0.3 leaves pitch its whole range, past both ends.
        let zonotope = cruciform();
        let pitch = axes(0.0, 1.0, 0.0);
        assert_eq!(zonotope.line(&axes(0.0, 0.0, 0.5), &pitch), None);
        assert_eq!(zonotope.line(&axes(0.0, 0.0, 0.36), &pitch), None);
        let (low, high) = zonotope.line(&axes(0.0, 0.0, 0.3), &pitch).expect("inside");
        assert!(low < -0.3 && high > 0.3, "{low} {high}");
    }

    #[test]
    fn a_point_on_a_face_lies_on_its_own_line_across_that_face() {
        // On the yaw face (yaw = 0.35 exactly), along yaw: s = 0 is on the line, the face's
        // round-off slack ahead and the opposite face 0.7 behind.
        let zonotope = cruciform();
        let face = zonotope
            .faces
            .iter()
            .find(|f| f.normal.z > 0.99)
            .expect("a yaw face");
        let on_face = face.normal * face.support;
        let (low, high) = zonotope.line(&on_face, &face.normal).expect("on the face");
        assert!((0.0..1e-5).contains(&high), "{high}");
        assert!((low + 0.7).abs() < 1e-5, "{low}");
    }

    #[test]
    fn a_line_along_a_face_is_not_cut_by_its_round_off_tilt() {
        // As for reach: the port plane 10 µrad off 270° tilts the yaw face 5 µrad toward
        // pitch. From that face with pitch 0.1, the line along pitch (length 3) runs to the
        // planes' Δ = 0.35: s from −0.45/3 to 0.25/3.
        let limits = SurfaceLimits::new(Radians::new(0.35), RadiansPerSecond::new(1.0)).unwrap();
        let mut tail = TailGeometry::cruciform(limits, 50.0);
        tail.fins[3].angle = Radians::new(3.0 * core::f32::consts::FRAC_PI_2 + 1e-5);
        let zonotope = Zonotope::tail(
            &geometry::effectiveness(&tail),
            &geometry::max_deflections(&tail),
        );
        let face = zonotope
            .faces
            .iter()
            .find(|f| f.normal.z > 0.99)
            .expect("a yaw face");
        let pitch = axes(0.0, 1.0, 0.0);
        let along_face = pitch - face.normal * face.normal.dot(&pitch);
        let from = face.normal * face.support + along_face * 0.1;
        let (low, high) = zonotope.line(&from, &(pitch * 3.0)).expect("on the face");
        assert!((high - 0.25 / 3.0).abs() < 1e-4, "{high}");
        assert!((low + 0.45 / 3.0).abs() < 1e-4, "{low}");
    }
}

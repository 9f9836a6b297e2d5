//! The effectiveness matrix of a tail, derived from the README fin convention.
//!
//! A fin at hull angle φ (0 = top, π/2 = starboard, a rotation about +x) sits at
//! r = (x_t, R sin φ, −R cos φ), with x_t < 0 aft of the centre and R its centre of pressure's
//! distance from the axis. A positive deflection δ turns its leading edge toward
//! n = (0, cos φ, sin φ) and gives a lift L·δ along n (README; host-sim's fin model is the
//! same). With the tail arm l = −x_t > 0:
//!
//! ```text
//! F = L·δ·(0, cos φ, sin φ)                      Y ∝ cos φ,  Z ∝ sin φ
//! r × F = L·δ·(R, −x_t·sin φ, x_t·cos φ)          K = L·R·δ,  M = L·l·sin φ·δ,  N = −L·l·cos φ·δ
//! ```
//!
//! Every fin rolls the same way (K > 0 for δ > 0). In the README's virtual units — δr > 0:
//! tail force to starboard, N < 0; δs > 0: tail force up (Z < 0), M < 0; δa > 0: K > 0 — a
//! fin's effect is yaw ∝ +cos φ, pitch ∝ −sin φ, roll ∝ +1. Normalised, its column of B is
//!
//! ```text
//! b(φ) = (roll, pitch, yaw) = (1/4, −sin φ / 2, cos φ / 2)
//! ```
//!
//! so that on the cruciform the top and bottom rudders at (+δ, −δ) give δr = δ, the port and
//! starboard planes at (+δ, −δ) give δs = δ, and all four fins at δ give δa = δ. The scale
//! is fixed (not per geometry), so one unit of virtual demand is the same force and moment on
//! any layout of identical fins: an X tail's pure δr puts ±δr·cos 45° on each fin, and four
//! fins × cos 45° × cos 45° = 2, the sway force of the cruciform's two rudders (seed 001
//! eq 32: each X plane's lift enters the sway force times sin 45°).
//!
//! Seed 004 numbers the X fins from the stern, clockwise from the upper port one: X1 = 315°,
//! X2 = 45°, X3 = 135°, X4 = 225°, and takes positive deflections to push up (footnote 5), i.e.
//! δX = −δ here for the starboard fins X2, X3. Its eq 61 symmetries then hold with one sign
//! read differently: eq 61 prints K_δX3 = K_δX4, which together with its K_δX1 = −K_δX3 and
//! K_δX2 = −K_δX4 would give K_δX1 = K_δX2; but X1 and X2 are mirror images (Y_δX1 = −Y_δX2,
//! Z_δX1 = Z_δX2) and a mirror image rolls the other way, so we read K_δX3 = −K_δX4 (a lost
//! minus sign; eq 66 carries the same sign, and also uses χp where eqs 63-65 use χp − Kp).
//!
//! The sail planes only pitch (seed 004 eq 61: Y_δb = K_δb = N_δb = 0): their column is
//! (0, `pitch_effectiveness`, 0), zero when the vehicle has none.

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

use super::{AllocationError, Axis, MAX_SURFACES, SAIL_PLANE, TAIL_FINS, TailGeometry};

/// B: rows by [`Axis::row`], columns by surface (tail fins, then the sail plane).
pub type Effectiveness = SMatrix<f32, 3, MAX_SURFACES>;
/// The tail fins' pseudo-inverse Bᵀ(BBᵀ)⁻¹.
pub(super) type PseudoInverse = SMatrix<f32, TAIL_FINS, 3>;
/// One value per tail fin.
pub(super) type FinVector = SVector<f32, TAIL_FINS>;
/// One value per surface.
pub(super) type SurfaceVector = SVector<f32, MAX_SURFACES>;

/// Smallest |det(BBᵀ)|^½ relative to the product of B's row norms (Hadamard's bound, 1 for
/// orthogonal rows as on the cruciform and the X tail) accepted as rank 3.
const MIN_CONDITION: f32 = 1e-3;
/// Smallest |sail-plane pitch effectiveness| accepted.
const MIN_SAIL_EFFECTIVENESS: f32 = 1e-3;

/// A vector with its components placed by [`Axis`].
pub(super) fn axes(roll: f32, pitch: f32, yaw: f32) -> Vector3<f32> {
    Vector3::from_fn(|row, _| match Axis::ALL.get(row) {
        Some(Axis::Roll) => roll,
        Some(Axis::Pitch) => pitch,
        Some(Axis::Yaw) => yaw,
        None => 0.0,
    })
}

/// The component of `v` on `axis`.
pub(super) fn component(v: &Vector3<f32>, axis: Axis) -> f32 {
    v.get(axis.row()).copied().unwrap_or(0.0)
}

/// The unit vector of `axis`.
pub(super) fn unit(axis: Axis) -> Vector3<f32> {
    Vector3::from_fn(|row, _| if row == axis.row() { 1.0 } else { 0.0 })
}

/// The column of B of a tail fin at hull angle `angle`: (1/4, −sin φ/2, cos φ/2).
///
/// With the core's f32 sine and cosine, not libm's: `libm::sinf`/`cosf` work in f64, which
/// the Cortex-M4F emulates in software, and they were the image's only f64 code (about
/// 11 KiB of flash with their argument reduction and the soft-float routines).
pub(super) fn fin_column(angle: f32) -> Vector3<f32> {
    let (sin, cos) = crate::math::trig::sin_cos(angle);
    axes(0.25, -0.5 * sin, 0.5 * cos)
}

/// Rejects non-finite numbers, bad limits, bad sail planes and a non-positive roll moment.
pub(super) fn validate(geometry: &TailGeometry) -> Result<(), AllocationError> {
    let angles_finite = geometry.fins.iter().all(|f| f.angle.is_finite());
    let sail_finite = geometry
        .sail_plane
        .is_none_or(|s| s.pitch_effectiveness.is_finite() && s.pitch_share.is_finite());
    if !angles_finite || !sail_finite || !geometry.roll_moment_coefficient.is_finite() {
        return Err(AllocationError::NonFinite);
    }
    let sail_limits_ok = geometry.sail_plane.is_none_or(|s| s.limits.is_valid());
    if !geometry.fins.iter().all(|f| f.limits.is_valid()) || !sail_limits_ok {
        return Err(AllocationError::BadLimits);
    }
    let sail_ok = geometry.sail_plane.is_none_or(|s| {
        libm::fabsf(s.pitch_effectiveness) >= MIN_SAIL_EFFECTIVENESS
            && (0.0..=1.0).contains(&s.pitch_share)
    });
    if !sail_ok {
        return Err(AllocationError::BadSailPlane);
    }
    if geometry.roll_moment_coefficient <= 0.0 {
        return Err(AllocationError::BadRollCoefficient);
    }
    Ok(())
}

/// B for `geometry`.
pub(super) fn effectiveness(geometry: &TailGeometry) -> Effectiveness {
    let sail = geometry.sail_plane.map_or(0.0, |s| s.pitch_effectiveness);
    let column = |index: usize| match geometry.fins.get(index) {
        Some(fin) => fin_column(fin.angle.get()),
        None if index == SAIL_PLANE => axes(0.0, sail, 0.0),
        None => Vector3::zeros(),
    };
    Effectiveness::from_fn(|row, col| column(col).get(row).copied().unwrap_or(0.0))
}

/// Δ of every surface (0 for an absent sail plane).
pub(super) fn max_deflections(geometry: &TailGeometry) -> [f32; MAX_SURFACES] {
    let mut deflections = [0.0; MAX_SURFACES];
    for (index, delta) in deflections.iter_mut().enumerate() {
        *delta = geometry
            .limits(index)
            .map_or(0.0, |l| l.max_deflection.get());
    }
    deflections
}

/// Column `index` of B (zero beyond the last).
pub(super) fn column(b: &Effectiveness, index: usize) -> Vector3<f32> {
    Vector3::from_fn(|row, _| b.get((row, index)).copied().unwrap_or(0.0))
}

/// The tail's pseudo-inverse and the unit vector of its null space.
///
/// The null vector is the four-dimensional cross product of B's rows,
/// n_i = (−1)^i·det(B without column i); by the Cauchy–Binet formula |n|² = det(BBᵀ), which is
/// also the rank test.
pub(super) fn inverse(b: &Effectiveness) -> Result<(PseudoInverse, FinVector), AllocationError> {
    let tail: SMatrix<f32, 3, TAIL_FINS> = b.fixed_columns::<TAIL_FINS>(0).into_owned();
    let minor = |skip: usize| {
        let mut kept = (0..TAIL_FINS).filter(|&i| i != skip).map(|i| column(b, i));
        let (x, y, z) = (kept.next(), kept.next(), kept.next());
        match (x, y, z) {
            (Some(x), Some(y), Some(z)) => x.dot(&y.cross(&z)),
            _ => 0.0,
        }
    };
    let null = FinVector::from_fn(|i, _| if i % 2 == 0 { minor(i) } else { -minor(i) });
    let row_norms: f32 = tail.row_iter().map(|row| row.norm()).product();
    let norm = null.norm();
    if norm.is_nan() || norm <= MIN_CONDITION * row_norms {
        return Err(AllocationError::RankDeficient);
    }
    let gram: Matrix3<f32> = tail * tail.transpose();
    let inverse = gram.try_inverse().ok_or(AllocationError::RankDeficient)?;
    let pseudo_inverse = tail.transpose() * inverse;
    if !pseudo_inverse.iter().all(|v| v.is_finite()) {
        return Err(AllocationError::RankDeficient);
    }
    Ok((pseudo_inverse, null / norm))
}

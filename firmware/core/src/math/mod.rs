//! Scalar maths shared by the loops: clamping, finiteness, angles, f32 sine and cosine.
//!
//! All transcendental maths goes through `libm` (never `std` or compiler intrinsics with
//! platform-specific rounding), which is what lets the host and MCU builds agree bit for bit.

pub mod angle;
pub mod trig;

pub use angle::{wrap_pi, wrap_pi_f64};

/// Clamps `value` to `[low, high]` without panicking (unlike `f32::clamp` when `low > high`):
/// if the bounds are inverted the midpoint is returned; NaN stays NaN.
#[inline]
pub fn clamp(value: f32, low: f32, high: f32) -> f32 {
    if low > high {
        return 0.5 * (low + high);
    }
    if value < low {
        low
    } else if value > high {
        high
    } else {
        value
    }
}

/// True when every value is finite (no NaN, no ±Inf).
#[inline]
pub fn all_finite(values: &[f32]) -> bool {
    values.iter().all(|v| v.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    #[allow(clippy::float_cmp)] // the expected values are exact by construction
    fn clamp_never_panics_on_inverted_bounds() {
        assert_eq!(clamp(5.0, 2.0, -2.0), 0.0);
        assert_eq!(clamp(5.0, -2.0, 2.0), 2.0);
        assert!(clamp(f32::NAN, -1.0, 1.0).is_nan());
    }

    #[test]
    fn nan_stays_nan_even_when_the_bounds_are_equal() {
        assert!(clamp(f32::NAN, 1.0, 1.0).is_nan());
        assert_eq!(clamp(3.0, f32::MAX, f32::MAX).to_bits(), f32::MAX.to_bits());
    }

    #[test]
    fn a_value_on_a_bound_comes_back_bit_for_bit() {
        // -0.0 == 0.0, but the host and MCU builds must agree bit for bit: a value equal to
        // a bound is returned itself, not the bound.
        assert_eq!(clamp(-0.0, 0.0, 1.0).to_bits(), (-0.0f32).to_bits());
        assert_eq!(clamp(0.0, -1.0, -0.0).to_bits(), 0.0f32.to_bits());
    }
}

//! Bound checks on parameters: the one definition of "positive", "a fraction", "finite", ...
//!
//! The core's [`crate::Config::validate`] (f32, field names as `&'static str`) and the host
//! tools' file checks (f64, dotted field paths and file names) judge values by these same
//! functions, so a bound means the same thing everywhere. Each check returns the value when
//! it holds and an [`OutOfBounds`] (the bound and the value) when it does not; the caller
//! wraps it with the field it was checking. Every bound but [`Bound::Finite`] also requires a
//! finite value: NaN and ±∞ never pass.
//!
//! | check | holds for |
//! |---|---|
//! | [`finite`] | any finite value |
//! | [`positive`] | v > 0 |
//! | [`non_negative`] | v ≥ 0 |
//! | [`non_positive`] | v ≤ 0 (a damping derivative) |
//! | [`fraction`] | 0 < v ≤ 1: a share of a whole that is more than nothing (a gain scale, a fraction of a limit) |
//! | [`deduction`] | 0 ≤ v < 1: a part taken from a whole that leaves something (wake fraction, thrust deduction) |
//! | [`probability`] | 0 ≤ v ≤ 1 |
//! | [`at_least`] / [`above`] | v ≥ min / v > min |
//! | [`at_most`] / [`below`] | v ≤ max / v < max |
//! | [`within`] | min ≤ v ≤ max |

use core::fmt;

/// The floating-point types the checks take (f32 in the core, f64 on the host).
pub trait Real: Copy + PartialOrd + fmt::Display + fmt::Debug {
    /// 0.
    const ZERO: Self;
    /// 1.
    const ONE: Self;
    /// Neither NaN nor ±∞.
    fn is_finite(self) -> bool;
}

impl Real for f32 {
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
    fn is_finite(self) -> bool {
        f32::is_finite(self)
    }
}

impl Real for f64 {
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
    fn is_finite(self) -> bool {
        f64::is_finite(self)
    }
}

/// What a value must be (every bound includes "finite").
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[non_exhaustive]
pub enum Bound<T> {
    /// Finite.
    Finite,
    /// v > 0.
    Positive,
    /// v ≥ 0.
    NonNegative,
    /// v ≤ 0.
    NonPositive,
    /// 0 < v ≤ 1.
    Fraction,
    /// 0 ≤ v < 1.
    Deduction,
    /// 0 ≤ v ≤ 1.
    Probability,
    /// v ≥ min.
    AtLeast(T),
    /// v > min.
    Above(T),
    /// v ≤ max.
    AtMost(T),
    /// v < max.
    Below(T),
    /// min ≤ v ≤ max.
    Within {
        /// Least allowed value.
        min: T,
        /// Largest allowed value.
        max: T,
    },
}

impl<T: Real> Bound<T> {
    /// True when `value` is finite and within the bound.
    pub fn holds(self, value: T) -> bool {
        if !value.is_finite() {
            return false;
        }
        let (zero, one) = (T::ZERO, T::ONE);
        match self {
            Self::Finite => true,
            Self::Positive => value > zero,
            Self::NonNegative => value >= zero,
            Self::NonPositive => value <= zero,
            Self::Fraction => value > zero && value <= one,
            Self::Deduction => value >= zero && value < one,
            Self::Probability => value >= zero && value <= one,
            Self::AtLeast(min) => value >= min,
            Self::Above(min) => value > min,
            Self::AtMost(max) => value <= max,
            Self::Below(max) => value < max,
            Self::Within { min, max } => value >= min && value <= max,
        }
    }

    /// `Ok(value)` when the bound holds.
    ///
    /// # Errors
    /// [`OutOfBounds`] with this bound and the value when it does not.
    pub fn check(self, value: T) -> Result<T, OutOfBounds<T>> {
        if self.holds(value) {
            Ok(value)
        } else {
            Err(OutOfBounds { bound: self, value })
        }
    }
}

impl<T: Real> fmt::Display for Bound<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Finite => f.write_str("a finite number"),
            Self::Positive => f.write_str("a finite number > 0"),
            Self::NonNegative => f.write_str("a finite number ≥ 0"),
            Self::NonPositive => f.write_str("a finite number ≤ 0"),
            Self::Fraction => f.write_str("in (0, 1]"),
            Self::Deduction => f.write_str("in [0, 1)"),
            Self::Probability => f.write_str("in [0, 1]"),
            Self::AtLeast(min) => write!(f, "a finite number ≥ {min}"),
            Self::Above(min) => write!(f, "a finite number > {min}"),
            Self::AtMost(max) => write!(f, "a finite number ≤ {max}"),
            Self::Below(max) => write!(f, "a finite number < {max}"),
            Self::Within { min, max } => write!(f, "in [{min}, {max}]"),
        }
    }
}

/// A value that broke its bound.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct OutOfBounds<T> {
    /// The bound it had to meet.
    pub bound: Bound<T>,
    /// The value it had.
    pub value: T,
}

impl<T: Real> OutOfBounds<T> {
    /// True when the value was NaN or ±∞ (rather than finite but outside the bound).
    pub fn non_finite(&self) -> bool {
        !self.value.is_finite()
    }
}

impl<T: Real> fmt::Display for OutOfBounds<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "must be {}, got {}", self.bound, self.value)
    }
}

impl<T: Real> core::error::Error for OutOfBounds<T> {}

/// Finite.
///
/// # Errors
/// NaN or ±∞.
pub fn finite<T: Real>(value: T) -> Result<T, OutOfBounds<T>> {
    Bound::Finite.check(value)
}

/// v > 0.
///
/// # Errors
/// When the bound does not hold (or the value is not finite).
pub fn positive<T: Real>(value: T) -> Result<T, OutOfBounds<T>> {
    Bound::Positive.check(value)
}

/// v ≥ 0.
///
/// # Errors
/// When the bound does not hold (or the value is not finite).
pub fn non_negative<T: Real>(value: T) -> Result<T, OutOfBounds<T>> {
    Bound::NonNegative.check(value)
}

/// v ≤ 0.
///
/// # Errors
/// When the bound does not hold (or the value is not finite).
pub fn non_positive<T: Real>(value: T) -> Result<T, OutOfBounds<T>> {
    Bound::NonPositive.check(value)
}

/// 0 < v ≤ 1.
///
/// # Errors
/// When the bound does not hold (or the value is not finite).
pub fn fraction<T: Real>(value: T) -> Result<T, OutOfBounds<T>> {
    Bound::Fraction.check(value)
}

/// 0 ≤ v < 1.
///
/// # Errors
/// When the bound does not hold (or the value is not finite).
pub fn deduction<T: Real>(value: T) -> Result<T, OutOfBounds<T>> {
    Bound::Deduction.check(value)
}

/// 0 ≤ v ≤ 1.
///
/// # Errors
/// When the bound does not hold (or the value is not finite).
pub fn probability<T: Real>(value: T) -> Result<T, OutOfBounds<T>> {
    Bound::Probability.check(value)
}

/// v ≥ `min`.
///
/// # Errors
/// When the bound does not hold (or the value is not finite).
pub fn at_least<T: Real>(value: T, min: T) -> Result<T, OutOfBounds<T>> {
    Bound::AtLeast(min).check(value)
}

/// v > `min`.
///
/// # Errors
/// When the bound does not hold (or the value is not finite).
pub fn above<T: Real>(value: T, min: T) -> Result<T, OutOfBounds<T>> {
    Bound::Above(min).check(value)
}

/// v ≤ `max`.
///
/// # Errors
/// When the bound does not hold (or the value is not finite).
pub fn at_most<T: Real>(value: T, max: T) -> Result<T, OutOfBounds<T>> {
    Bound::AtMost(max).check(value)
}

/// v < `max`.
///
/// # Errors
/// When the bound does not hold (or the value is not finite).
pub fn below<T: Real>(value: T, max: T) -> Result<T, OutOfBounds<T>> {
    Bound::Below(max).check(value)
}

/// `min` ≤ v ≤ `max`.
///
/// # Errors
/// When the bound does not hold (or the value is not finite).
pub fn within<T: Real>(value: T, min: T, max: T) -> Result<T, OutOfBounds<T>> {
    Bound::Within { min, max }.check(value)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_two_fraction_intervals_differ_only_at_their_ends() {
        assert!(fraction(1.0_f32).is_ok() && fraction(0.0_f32).is_err());
        assert!(deduction(0.0_f64).is_ok() && deduction(1.0_f64).is_err());
        assert!(fraction(0.5_f64).is_ok() && deduction(0.5_f32).is_ok());
        assert!(probability(0.0_f64).is_ok() && probability(1.0_f64).is_ok());
    }

    #[test]
    fn each_bound_holds_at_its_closed_ends_and_not_past_its_open_ones() {
        let cases: [(Bound<f64>, f64, bool); 28] = [
            (Bound::Finite, -1e300, true),
            (Bound::Positive, 1e-9, true),
            (Bound::Positive, 0.0, false),
            (Bound::NonNegative, 0.0, true),
            (Bound::NonNegative, -1e-9, false),
            (Bound::NonPositive, 0.0, true),
            (Bound::NonPositive, 1e-9, false),
            (Bound::Fraction, 1.0, true),
            (Bound::Fraction, 1.5, false),
            (Bound::Deduction, 0.0, true),
            (Bound::Deduction, -0.5, false),
            (Bound::Probability, 0.5, true),
            (Bound::Probability, -0.5, false),
            (Bound::Probability, 1.5, false),
            (Bound::AtLeast(2.0), 2.0, true),
            (Bound::AtLeast(2.0), 1.9, false),
            (Bound::Above(2.0), 2.1, true),
            (Bound::Above(2.0), 2.0, false),
            (Bound::AtMost(2.0), 2.0, true),
            (Bound::AtMost(2.0), 2.1, false),
            (Bound::Below(2.0), 1.9, true),
            (Bound::Below(2.0), 2.0, false),
            (Bound::Within { min: 0.0, max: 5.0 }, 0.0, true),
            (Bound::Within { min: 0.0, max: 5.0 }, 2.5, true),
            (Bound::Within { min: 0.0, max: 5.0 }, 5.0, true),
            (Bound::Within { min: 0.0, max: 5.0 }, -0.1, false),
            (Bound::Within { min: 0.0, max: 5.0 }, 5.1, false),
            (
                Bound::Within {
                    min: -3.0,
                    max: -1.0,
                },
                -2.0,
                true,
            ),
        ];
        for (bound, value, holds) in cases {
            assert_eq!(bound.holds(value), holds, "{bound:?} {value}");
            assert_eq!(bound.check(value).is_ok(), holds, "{bound:?} {value}");
        }
    }

    #[test]
    fn no_bound_passes_nan_or_infinity() {
        let bounds = [
            Bound::Finite,
            Bound::Positive,
            Bound::NonNegative,
            Bound::NonPositive,
            Bound::Fraction,
            Bound::Deduction,
            Bound::Probability,
            Bound::AtLeast(f64::NEG_INFINITY),
            Bound::Above(f64::NEG_INFINITY),
            Bound::AtMost(f64::INFINITY),
            Bound::Below(f64::INFINITY),
            Bound::Within {
                min: f64::NEG_INFINITY,
                max: f64::INFINITY,
            },
        ];
        for bound in bounds {
            for value in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let error = bound.check(value).unwrap_err();
                assert!(error.non_finite(), "{bound:?} {value}");
            }
        }
    }

    #[test]
    fn the_message_states_the_bound_and_the_value() {
        extern crate std;
        use std::string::ToString;
        assert_eq!(
            positive(-2.5_f64).unwrap_err().to_string(),
            "must be a finite number > 0, got -2.5"
        );
        assert_eq!(
            within(7.0_f32, 0.0, 5.0).unwrap_err().to_string(),
            "must be in [0, 5], got 7"
        );
        assert!(!non_negative(-1.0_f64).unwrap_err().non_finite());
    }
}

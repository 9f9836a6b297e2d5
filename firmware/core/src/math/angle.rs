//! Angles: the one wrapping function, in f32 for the flight code and f64 for the plant.
//!
//! Every angle difference in the project (heading error, fin angle of attack, the heading
//! a sensor reports, the figures of a manoeuvre) is wrapped to the same half-open interval
//! **(−π, π]**: the short way round, with a half turn counted as +π.

use core::f32::consts::PI;

/// Wraps `angle` to (−π, π] (f32, the flight code's precision; `libm` for bit-identical
/// host and MCU results).
#[inline]
pub fn wrap_pi(angle: f32) -> f32 {
    let two_pi = 2.0 * PI;
    // The IEEE remainder is exact and |remainder| <= two_pi / 2 = PI (2·PI is exact): only
    // −π itself needs moving, onto +π.
    let mut wrapped = libm::remainderf(angle, two_pi);
    if wrapped <= -PI {
        wrapped += two_pi;
    }
    wrapped
}

/// Wraps `angle` to (−π, π] in f64 (the plant and the analysis). One turn off at most, the
/// usual case in a simulation step, costs a comparison and an addition; further away the
/// remainder is taken.
#[inline]
pub fn wrap_pi_f64(angle: f64) -> f64 {
    use core::f64::consts::PI;
    let near = one_turn_f64(angle);
    if near > -PI && near <= PI {
        near
    } else {
        remainder_f64(angle)
    }
}

/// `angle` moved by one turn toward (−π, π]; it may still lie outside (then
/// [`wrap_pi_f64`] takes the remainder instead, which gives the same value where this one
/// lands inside).
#[inline]
fn one_turn_f64(angle: f64) -> f64 {
    use core::f64::consts::{PI, TAU};
    if angle > PI {
        angle - TAU
    } else if angle <= -PI {
        angle + TAU
    } else {
        angle
    }
}

/// `angle` wrapped to (−π, π] by the IEEE remainder (exact, and |remainder| <= TAU / 2 = PI:
/// only −π itself needs moving, onto +π).
#[inline]
fn remainder_f64(angle: f64) -> f64 {
    use core::f64::consts::{PI, TAU};
    let wrapped = libm::remainder(angle, TAU);
    if wrapped <= -PI {
        wrapped + TAU
    } else {
        wrapped
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_takes_the_short_way() {
        assert!((wrap_pi(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-6);
        assert!((wrap_pi(-3.0 * PI / 2.0) - PI / 2.0).abs() < 1e-6);
        assert!((wrap_pi(0.1) - 0.1).abs() < 1e-7);
        assert!(wrap_pi(PI) > 0.0);
        assert!(wrap_pi(-PI) > 0.0);
    }

    #[test]
    fn both_precisions_share_the_half_open_interval() {
        use core::f64::consts::PI as PI64;
        for (angle, expected) in [
            (3.0 * PI64, PI64),
            (-PI64, PI64),
            (PI64, PI64),
            (0.5, 0.5),
            (-0.5, -0.5),
            (2.5 * PI64, 0.5 * PI64),
            (-2.5 * PI64, -0.5 * PI64),
            (1e6, 1e6 - 159_155.0 * 2.0 * PI64),
        ] {
            let got = wrap_pi_f64(angle);
            assert!(
                (got - expected).abs() < 1e-9,
                "{angle}: {got} vs {expected}"
            );
            assert!(got > -PI64 && got <= PI64, "{angle}: {got}");
            #[allow(clippy::cast_possible_truncation)] // the f32 view of the same angle
            let narrow = wrap_pi(angle as f32);
            assert!(narrow > -PI && narrow <= PI, "{angle}: {narrow}");
        }
        assert!(wrap_pi_f64(f64::NAN).is_nan());
        assert!(wrap_pi(f32::NAN).is_nan());
    }

    #[test]
    #[allow(clippy::float_cmp)] // the odd multiples of π are exact in f64, and so is +π
    fn a_half_turn_several_turns_away_is_plus_pi_and_far_negative_angles_come_in() {
        use core::f64::consts::PI as PI64;
        // −3π is one turn short of −π (the one-turn step lands on −π exactly), ±7π need the
        // remainder, which gives −π for 7π: each is the half turn, counted as +π.
        for turns in [-3.0, 7.0, -7.0] {
            assert_eq!(wrap_pi_f64(turns * PI64), PI64, "{turns}π");
        }
        // Far below −π, as far above it (1e6 in the table above).
        let got = wrap_pi_f64(-1e6);
        let expected = -1e6 + 159_155.0 * 2.0 * PI64;
        assert!((got - expected).abs() < 1e-9, "{got} vs {expected}");
    }
}

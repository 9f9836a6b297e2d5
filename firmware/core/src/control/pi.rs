//! Integrators with anti-windup, and the PI controller built on them.
//!
//! Every loop of the core ends in a saturation (a surface's Δ, a pitch-command limit, a
//! thrust limit). A plain integrator keeps integrating while its output is pinned at the
//! limit, and then overshoots by however much it wound up. The integrator here uses
//! *conditional integration with clamping*: it never integrates in a direction that would push
//! the loop output further beyond its bounds, it is clamped to its own `limit`, and it rejects
//! non-finite input. The consequences, which the tests check:
//!
//! - under sustained saturation the state stays within `[low − rest, high − rest]` extended by
//!   at most one step of integration, and always within `±limit`;
//! - after the saturation ends the loop recovers without the windup overshoot (the overshoot
//!   bound of the test is stated in its options struct).

use crate::math::clamp;

/// A clamped integrator with conditional integration (anti-windup).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Integrator {
    value: f32,
}

impl Integrator {
    /// An integrator at zero.
    pub const fn new() -> Self {
        Self { value: 0.0 }
    }

    /// The integrated value (in the loop's output unit).
    pub const fn value(&self) -> f32 {
        self.value
    }

    /// Sets the state (bumpless transfer, mode changes). Non-finite values reset to zero.
    pub fn reset(&mut self, value: f32) {
        self.value = if value.is_finite() { value } else { 0.0 };
    }

    /// Integrates `rate` over `dt` and returns the new value.
    ///
    /// `rest` is the rest of the loop output (proportional, derivative and feed-forward
    /// terms), so that the loop output is `rest + value`, which must stay in `[low, high]`.
    /// The state may grow toward `high − rest` (or fall toward `low − rest`) but never past it
    /// in the direction of integration; it is then clamped to `±limit`. A state that is
    /// already beyond `high − rest` because `rest` grew is kept, not discharged: discharging
    /// it would make the integrator a second proportional path. Any non-finite argument, a
    /// non-positive `dt` or a negative `limit` leaves the state unchanged.
    pub fn update(
        &mut self,
        rate: f32,
        rest: f32,
        low: f32,
        high: f32,
        limit: f32,
        dt: f32,
    ) -> f32 {
        let usable = crate::math::all_finite(&[rate, rest, low, high, limit, dt])
            && dt > 0.0
            && limit >= 0.0
            && low <= high;
        if !usable {
            return self.value;
        }
        let mut next = self.value + rate * dt;
        if rate > 0.0 {
            let ceiling = high - rest;
            next = next.min(self.value.max(ceiling));
        } else if rate < 0.0 {
            let floor = low - rest;
            next = next.max(self.value.min(floor));
        }
        let next = clamp(next, -limit, limit);
        if next.is_finite() {
            self.value = next;
        }
        self.value
    }
}

/// Gains and limits of a [`PiController`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct PiGains {
    /// Proportional gain (output unit per error unit).
    pub proportional: f32,
    /// Integral gain (output unit per error unit per second).
    pub integral: f32,
    /// Largest magnitude of the integral term (output unit).
    pub integral_limit: f32,
}

impl PiGains {
    /// True when every gain is finite and non-negative.
    pub fn is_valid(&self) -> bool {
        [self.proportional, self.integral, self.integral_limit]
            .iter()
            .all(|v| v.is_finite() && *v >= 0.0)
    }
}

/// PI controller: `output = clamp(feedforward + kp·error + ∫ki·error, low, high)` with the
/// anti-windup [`Integrator`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct PiController {
    integrator: Integrator,
}

impl PiController {
    /// A controller with a zero integral.
    pub const fn new() -> Self {
        Self {
            integrator: Integrator::new(),
        }
    }

    /// The integral term.
    pub const fn integral(&self) -> f32 {
        self.integrator.value()
    }

    /// Resets the integral term.
    pub fn reset(&mut self, integral: f32) {
        self.integrator.reset(integral);
    }

    /// One step. Non-finite `error` or `feedforward` leave the state unchanged and return the
    /// clamped feed-forward plus integral (or `low`/`high` midpoint logic of [`clamp`]).
    pub fn update(
        &mut self,
        gains: &PiGains,
        error: f32,
        feedforward: f32,
        low: f32,
        high: f32,
        dt: f32,
    ) -> f32 {
        let proportional = gains.proportional * error;
        let rest = feedforward + proportional;
        if !rest.is_finite() {
            let fallback = if feedforward.is_finite() {
                feedforward
            } else {
                0.0
            };
            return clamp(fallback + self.integrator.value(), low, high);
        }
        let integral = self.integrator.update(
            gains.integral * error,
            rest,
            low,
            high,
            gains.integral_limit,
            dt,
        );
        clamp(rest + integral, low, high)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Thresholds of this file's tests.
    struct Options {
        /// Step of the simulations, s.
        dt: f32,
        /// Largest overshoot allowed after a long saturation, as a fraction of the step size.
        max_overshoot_fraction: f32,
    }

    const OPTIONS: Options = Options {
        dt: 0.01,
        max_overshoot_fraction: 0.05,
    };

    const GAINS: PiGains = PiGains {
        proportional: 2.0,
        integral: 1.0,
        integral_limit: 10.0,
    };

    /// First-order plant y' = u + d − y (τ = 1 s), setpoint 1, command limited to ±1.5.
    /// Returns (final output, peak output after the disturbance ends, largest |integral|).
    fn run(anti_windup: bool, steps: usize) -> (f32, f32, f32) {
        run_mirrored(1.0, anti_windup, steps)
    }

    /// [`run`] with the setpoint and the disturbance multiplied by `sign` (−1: the mirror
    /// image, saturated at −1.5); the outputs are multiplied back, so they compare with
    /// [`run`]'s.
    fn run_mirrored(sign: f32, anti_windup: bool, steps: usize) -> (f32, f32, f32) {
        let mut pi = PiController::new();
        let mut naive_integral = 0.0_f32;
        let (setpoint, limit) = (sign, 1.5_f32);
        let mut y = 0.0_f32;
        let mut peak = f32::MIN;
        let mut largest_integral = 0.0_f32;
        // A load disturbance d = -1.2 holds the output down for the first 20 s: holding
        // y = 1 would need u = 2.2, so the command sits at +1.5 and y settles at 0.3. Then
        // the disturbance vanishes.
        for k in 0..steps {
            let t = k as f32 * OPTIONS.dt;
            let disturbance = if t < 20.0 { -1.2 * sign } else { 0.0 };
            let error = setpoint - y;
            let u = if anti_windup {
                pi.update(&GAINS, error, 0.0, -limit, limit, OPTIONS.dt)
            } else {
                naive_integral += GAINS.integral * error * OPTIONS.dt;
                clamp(GAINS.proportional * error + naive_integral, -limit, limit)
            };
            let integral = if anti_windup {
                pi.integral()
            } else {
                naive_integral
            };
            largest_integral = largest_integral.max(integral.abs());
            y += (u + disturbance - y) * OPTIONS.dt;
            if t > 20.0 {
                peak = peak.max(sign * y);
            }
        }
        (sign * y, peak, largest_integral)
    }

    #[test]
    fn integrator_stays_bounded_under_sustained_saturation() {
        // While saturated at +1.5 with the error near +0.7, the proportional part is about
        // 1.4, so the integral may only climb to 1.5 - 1.4 = 0.1 plus one step (1·0.7·0.01).
        let (_, _, largest) = run(true, 2000);
        assert!(largest < 0.2, "integral wound up to {largest}");
        let (_, _, naive) = run(false, 2000);
        assert!(
            naive > 5.0,
            "the naive integrator should wind up, got {naive}"
        );
    }

    #[test]
    fn integrator_stays_bounded_and_recovers_when_saturated_at_the_low_limit() {
        // The mirror image of the two tests around this one: the command pinned at −1.5 must
        // wind the integral down no further than it winds it up at +1.5.
        let (_, _, largest) = run_mirrored(-1.0, true, 2000);
        assert!(largest < 0.2, "integral wound down to -{largest}");
        let (settled, peak, _) = run_mirrored(-1.0, true, 4000);
        assert!((settled - 1.0).abs() < 0.01, "settled at -{settled}");
        assert!(
            peak < 1.0 + OPTIONS.max_overshoot_fraction,
            "anti-windup overshoot: peak -{peak}"
        );
    }

    #[test]
    fn recovers_without_windup_overshoot() {
        // Setpoint 1; the naive loop overshoots by the wound-up integral, the anti-windup
        // loop by less than 5 % of the setpoint.
        let (settled, peak, _) = run(true, 4000);
        assert!((settled - 1.0).abs() < 0.01, "settled at {settled}");
        assert!(
            peak < 1.0 + OPTIONS.max_overshoot_fraction,
            "anti-windup overshoot: peak {peak}"
        );
        let (_, naive_peak, _) = run(false, 4000);
        assert!(
            naive_peak > 1.0 + 2.0 * OPTIONS.max_overshoot_fraction,
            "the naive loop should overshoot, peak {naive_peak}"
        );
    }

    #[test]
    fn non_finite_input_never_reaches_the_state() {
        let mut integrator = Integrator::new();
        integrator.update(1.0, 0.0, -1.0, 1.0, 1.0, 0.1);
        let before = integrator.value();
        for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
            integrator.update(bad, 0.0, -1.0, 1.0, 1.0, 0.1);
            integrator.update(1.0, bad, -1.0, 1.0, 1.0, 0.1);
            integrator.update(1.0, 0.0, -1.0, 1.0, 1.0, bad);
        }
        assert!(integrator.value().to_bits() == before.to_bits());
        let mut pi = PiController::new();
        let out = pi.update(&GAINS, f32::NAN, 0.0, -1.0, 1.0, 0.1);
        assert!(out.is_finite());
        assert!(pi.integral().to_bits() == 0.0_f32.to_bits());
    }

    #[test]
    fn a_zero_or_negative_step_leaves_the_state_unchanged_even_beyond_the_limit() {
        // A state set beyond a (since lowered) limit is only clamped by a real step.
        for dt in [0.0, -0.1] {
            let mut integrator = Integrator::new();
            integrator.reset(0.5);
            let value = integrator.update(1.0, 0.0, -1.0, 1.0, 0.3, dt);
            assert_eq!(value.to_bits(), 0.5_f32.to_bits(), "dt {dt}");
        }
        let mut integrator = Integrator::new();
        integrator.reset(0.5);
        assert!((integrator.update(1.0, 0.0, -1.0, 1.0, 0.3, 0.1) - 0.3).abs() < 1e-6);
    }

    #[test]
    fn resetting_sets_the_integral_and_a_non_finite_value_zeroes_it() {
        let mut integrator = Integrator::new();
        integrator.reset(0.25);
        assert_eq!(integrator.value().to_bits(), 0.25_f32.to_bits());
        integrator.reset(f32::NAN);
        assert_eq!(integrator.value().to_bits(), 0.0_f32.to_bits());
        let mut pi = PiController::new();
        pi.reset(-0.25);
        assert_eq!(pi.integral().to_bits(), (-0.25_f32).to_bits());
        pi.reset(f32::INFINITY);
        assert_eq!(pi.integral().to_bits(), 0.0_f32.to_bits());
    }

    #[test]
    fn a_non_finite_error_holds_the_output_at_feedforward_plus_integral() {
        // The integral keeps the output where it was; a non-finite feed-forward counts as 0.
        let mut pi = PiController::new();
        pi.reset(0.3);
        let out = pi.update(&GAINS, f32::NAN, 0.2, -1.0, 1.0, 0.1);
        assert!((out - 0.5).abs() < 1e-6, "{out}");
        let out = pi.update(&GAINS, f32::INFINITY, f32::NAN, -1.0, 1.0, 0.1);
        assert!((out - 0.3).abs() < 1e-6, "{out}");
        assert_eq!(pi.integral().to_bits(), 0.3_f32.to_bits());
        // Clamped to the output range like any other output.
        let out = pi.update(&GAINS, f32::NAN, 0.9, -1.0, 1.0, 0.1);
        assert_eq!(out.to_bits(), 1.0_f32.to_bits());
    }

    #[test]
    fn gains_are_valid_only_when_finite_and_non_negative() {
        assert!(GAINS.is_valid());
        assert!(
            PiGains {
                integral: 0.0,
                ..GAINS
            }
            .is_valid()
        );
        for bad in [-1.0, f32::NAN, f32::INFINITY] {
            for index in 0..3 {
                let mut gains = GAINS;
                *[
                    &mut gains.proportional,
                    &mut gains.integral,
                    &mut gains.integral_limit,
                ][index] = bad;
                assert!(!gains.is_valid(), "{gains:?}");
            }
        }
    }

    #[test]
    fn integral_is_clamped_to_its_limit() {
        let mut integrator = Integrator::new();
        for _ in 0..1000 {
            integrator.update(10.0, 0.0, -100.0, 100.0, 0.3, 0.1);
        }
        assert!((integrator.value() - 0.3).abs() < 1e-6);
    }
}

//! Speed loop: surge-speed error → thrust demand (drag feed-forward plus PI).
//!
//! In steady straight running the propeller's delivered thrust balances the axial drag,
//! X_p = −X_u|u|·u|u| (seed 002 eq 3.7 with Table A.1's X_u|u|; seed 001 eq 34 for MUN). The
//! feed-forward supplies that thrust at the setpoint speed, so the PI only has to correct
//! model errors, currents and the speed loss in turns; its integrator uses the anti-windup
//! of [`crate::control::pi`] against the thrust limits, and also holds while the propeller
//! cannot deliver the last demand ([`Delivery`]): while the rpm ramps at its rate limit
//! (arming from rest, a large speed step) or sits at its range limit, the speed error is the
//! ramp's, not a model error, and integrating it would only store an overshoot for when the
//! rpm catches up. The thrust → rpm inversion is
//! [`crate::actuation::propeller::PropellerInverter`]'s job.

use crate::control::pi::{Integrator, PiGains};
use crate::units::{MetersPerSecond, Newtons, Seconds};

/// Speed-loop tuning.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct SpeedParams {
    /// Thrust per m/s of speed error (N·s/m), integral gain (N/m) and integral limit (N).
    pub gains: PiGains,
    /// Largest forward thrust demand.
    pub max_thrust: Newtons,
    /// Largest astern thrust demand (a positive number; the demand is ≥ −this).
    pub max_astern_thrust: Newtons,
    /// The drag feed-forward is applied when true.
    pub drag_feedforward: bool,
}

/// Seed 002 eq 3.7: the thrust that balances the axial drag X_u|u|·u|u| at `speed`
/// (`axial_drag` is X_u|u| in kg/m, negative).
pub fn drag_thrust(axial_drag: f32, speed: MetersPerSecond) -> Newtons {
    let u = speed.get();
    Newtons::new(-axial_drag * u * libm::fabsf(u))
}

/// How the propeller answered the last thrust demand.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Delivery {
    /// Delivered (or nothing is known): integrate both ways.
    #[default]
    Full,
    /// A limit (rpm rate or range) kept the thrust below the demand: the integral may not
    /// grow.
    Short,
    /// A limit kept the thrust above the demand: the integral may not shrink.
    Over,
}

impl Delivery {
    /// From the propeller's `limited` flag and the thrust it delivered against the demand.
    pub fn of(limited: bool, delivered: Newtons, demanded: Newtons) -> Self {
        if !limited || !delivered.is_finite() || !demanded.is_finite() {
            Self::Full
        } else if delivered.get() < demanded.get() {
            Self::Short
        } else if delivered.get() > demanded.get() {
            Self::Over
        } else {
            Self::Full
        }
    }
}

/// Speed-loop state.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct SpeedController {
    integrator: Integrator,
}

impl SpeedController {
    /// Zero integral.
    pub const fn new() -> Self {
        Self {
            integrator: Integrator::new(),
        }
    }

    /// Zeroes the integral (engaging the loop).
    pub fn reset(&mut self) {
        self.integrator.reset(0.0);
    }

    /// The integral thrust.
    pub const fn integral(&self) -> Newtons {
        Newtons::new(self.integrator.value())
    }

    /// Thrust demand T = −X_u|u|·u_ref|u_ref| + kp·(u_ref − u) + ∫ki·(u_ref − u), limited to
    /// [−max_astern, max]. `last` is how the propeller answered the previous demand: the
    /// integral holds in the direction the propeller could not follow. Non-finite input
    /// gives zero thrust and leaves the state unchanged.
    pub fn update(
        &mut self,
        params: &SpeedParams,
        axial_drag: f32,
        setpoint: MetersPerSecond,
        speed: MetersPerSecond,
        last: Delivery,
        dt: Seconds,
    ) -> Newtons {
        let inputs = [setpoint.get(), speed.get(), dt.get(), axial_drag];
        if !crate::math::all_finite(&inputs) || dt.get() <= 0.0 {
            return Newtons::ZERO;
        }
        let feedforward = if params.drag_feedforward {
            drag_thrust(axial_drag, setpoint).get()
        } else {
            0.0
        };
        let gains = &params.gains;
        let error = setpoint.get() - speed.get();
        let rest = feedforward + gains.proportional * error;
        let (low, high) = (
            -params.max_astern_thrust.get().abs(),
            params.max_thrust.get().abs(),
        );
        if !rest.is_finite() {
            return Newtons::new(crate::math::clamp(
                feedforward + self.integrator.value(),
                low,
                high,
            ));
        }
        // The integrator never integrates toward a bound it is at; holding it in one
        // direction is that bound moved to the present output.
        let present = rest + self.integrator.value();
        let (hold_low, hold_high) = match last {
            Delivery::Full => (low, high),
            Delivery::Short => (low, present.min(high)),
            Delivery::Over => (present.max(low), high),
        };
        self.integrator.update(
            gains.integral * error,
            rest,
            hold_low,
            hold_high,
            gains.integral_limit,
            dt.get(),
        );
        Newtons::new(crate::math::clamp(
            rest + self.integrator.value(),
            low,
            high,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Thresholds of these tests.
    struct Options {
        /// Settled speed error after 240 s, m/s.
        settled: f32,
        /// Speed overshoot after an rpm ramp from rest with the hold, m/s (measured 0.037:
        /// what the recovery from the dip integrates once the rpm has caught up).
        ramp_overshoot: f32,
        /// Without the hold the overshoot is at least this, m/s (measured 0.113).
        naive_ramp_overshoot: f32,
        /// Largest |integral| during and after the ramp with the hold, N (measured 0.69).
        ramp_integral: f32,
        /// Without the hold the integral reaches at least this, N (measured 2.14).
        naive_ramp_integral: f32,
    }

    const OPTIONS: Options = Options {
        settled: 1e-3,
        ramp_overshoot: 0.045,
        naive_ramp_overshoot: 0.09,
        ramp_integral: 1.0,
        naive_ramp_integral: 2.0,
    };

    fn params() -> SpeedParams {
        SpeedParams {
            gains: PiGains {
                proportional: 6.4,
                integral: 1.0,
                integral_limit: 10.0,
            },
            max_thrust: Newtons::new(40.0),
            max_astern_thrust: Newtons::new(20.0),
            drag_feedforward: true,
        }
    }

    #[test]
    fn feedforward_balances_the_remus_drag_at_1_5_m_per_s() {
        // Seed 002 Table A.1: X_u|u| = -2.8652 kg/m, X_prop = 6.4467 N at 1.5 m/s:
        // 2.8652·1.5² = 6.4467 N.
        let t = drag_thrust(-2.8652, MetersPerSecond::new(1.5));
        assert!((t.get() - 6.4467).abs() < 1e-3);
        // At the setpoint with no error the demand is the feed-forward alone.
        let mut loop_ = SpeedController::new();
        let demand = loop_.update(
            &params(),
            -2.8652,
            MetersPerSecond::new(1.5),
            MetersPerSecond::new(1.5),
            Delivery::Full,
            Seconds::new(0.01),
        );
        assert!((demand.get() - 6.4467).abs() < 1e-3);
    }

    #[test]
    fn speed_settles_on_a_drag_plant_with_a_wrong_drag_model() {
        // Plant: (m - X_u̇) u̇ = T - 2·2.8652·u|u| (drag twice what the feed-forward assumes),
        // m - X_u̇ = 30.5 + 1.5244 = 32.02 kg. The integral must make up the difference.
        let p = params();
        let mut loop_ = SpeedController::new();
        let (mut u, dt) = (0.0_f32, 0.01_f32);
        for _ in 0..24_000 {
            let t = loop_.update(
                &p,
                -2.8652,
                MetersPerSecond::new(1.5),
                MetersPerSecond::new(u),
                Delivery::Full,
                Seconds::new(dt),
            );
            assert!(t.get() <= 40.0 && t.get() >= -20.0);
            u += (t.get() - 2.0 * 2.8652 * u * u.abs()) / 32.02 * dt;
        }
        assert!((u - 1.5).abs() < OPTIONS.settled, "u = {u}");
        // The integral holds the missing 6.4467 N.
        assert!((loop_.integral().get() - 6.4467).abs() < 0.05);
    }

    #[test]
    fn thrust_demand_is_limited() {
        let p = params();
        let mut loop_ = SpeedController::new();
        let high = loop_.update(
            &p,
            -2.8652,
            MetersPerSecond::new(10.0),
            MetersPerSecond::ZERO,
            Delivery::Full,
            Seconds::new(0.01),
        );
        assert!((high.get() - 40.0).abs() < 1e-6);
        let low = loop_.update(
            &p,
            -2.8652,
            MetersPerSecond::ZERO,
            MetersPerSecond::new(10.0),
            Delivery::Full,
            Seconds::new(0.01),
        );
        assert!((low.get() + 20.0).abs() < 1e-6);
    }

    /// Surge plant (m − X_u̇)·u̇ = X_p − 2.8652·u|u| (REMUS, 32.02 kg) with the REMUS
    /// propeller behind the inverter at 150 rpm/s, starting at 1.5 m/s with the propeller
    /// stopped (arming a coasting vehicle). Returns (slowest, fastest after the slowest,
    /// largest integral) over 60 s; `track` passes the propeller's limit flags back.
    fn ramp_from_rest(track: bool) -> (f32, f32, f32) {
        use crate::actuation::propeller::PropellerInverter;
        let p = params();
        let mut propeller_params = crate::presets::REMUS100_PROPELLER;
        propeller_params.shaft.max_rate = crate::units::RpmPerSecond::new(150.0);
        let mut loop_ = SpeedController::new();
        let mut inverter = PropellerInverter::new();
        let (mut u, dt) = (1.5_f32, 0.01_f32);
        let mut last = Delivery::Full;
        let (mut slowest, mut fastest, mut largest) = (u, 0.0_f32, 0.0_f32);
        for _ in 0..6_000 {
            let speed = MetersPerSecond::new(u);
            let demand = loop_.update(
                &p,
                -2.8652,
                MetersPerSecond::new(1.5),
                speed,
                last,
                Seconds::new(dt),
            );
            let command = inverter.update(&propeller_params, demand, speed, Seconds::new(dt));
            if track {
                last = Delivery::of(command.limited, command.thrust, demand);
            }
            u += (command.thrust.get() - 2.8652 * u * u.abs()) / 32.02 * dt;
            if u < slowest {
                (slowest, fastest) = (u, u);
            }
            fastest = fastest.max(u);
            largest = largest.max(loop_.integral().get().abs());
        }
        (slowest, fastest, largest)
    }

    #[test]
    fn the_integral_holds_while_the_rpm_ramps_so_the_speed_does_not_overshoot() {
        // The ramp to the ~760 rpm of 1.5 m/s takes ~5 s, during which the vehicle slows to
        // ~1.0 m/s (a dip the rpm rate limit makes, not a model error: the feed-forward is
        // exact here). Holding the integral while the propeller is short of the demand
        // leaves only what the recovery integrates once the rpm has caught up.
        let (slowest, fastest, largest) = ramp_from_rest(true);
        assert!(slowest < 1.2, "the ramp should slow the vehicle: {slowest}");
        assert!(
            fastest - 1.5 < OPTIONS.ramp_overshoot,
            "overshoot to {fastest}"
        );
        assert!(largest < OPTIONS.ramp_integral, "integral {largest} N");
        // Without the hold the integral also stores the ramp's speed error.
        let (_, naive_fastest, naive_largest) = ramp_from_rest(false);
        assert!(
            naive_fastest - 1.5 > OPTIONS.naive_ramp_overshoot,
            "the naive loop should overshoot more: {naive_fastest}"
        );
        assert!(
            naive_largest > OPTIONS.naive_ramp_integral,
            "{naive_largest}"
        );
    }

    #[test]
    fn delivery_is_read_from_the_limit_flag_and_the_thrust_gap() {
        let (five, six) = (Newtons::new(5.0), Newtons::new(6.0));
        assert_eq!(Delivery::of(false, five, six), Delivery::Full);
        assert_eq!(Delivery::of(true, five, six), Delivery::Short);
        assert_eq!(Delivery::of(true, six, five), Delivery::Over);
        assert_eq!(
            Delivery::of(true, Newtons::new(f32::NAN), six),
            Delivery::Full
        );
    }

    #[test]
    fn a_limited_propeller_that_delivers_the_demand_exactly_is_full() {
        // At the limit with no gap (the demand is the limit itself) the integral is free.
        let five = Newtons::new(5.0);
        assert_eq!(Delivery::of(true, five, five), Delivery::Full);
        // A non-finite thrust on either side is "nothing known", never short or over.
        for bad in [f32::INFINITY, f32::NEG_INFINITY] {
            assert_eq!(Delivery::of(true, Newtons::new(bad), five), Delivery::Full);
            assert_eq!(Delivery::of(true, five, Newtons::new(bad)), Delivery::Full);
        }
    }

    /// The loop after `steps` of 10 ms at `speed` with the setpoint 1.5 m/s, all delivered.
    fn wound_at(speed: f32, steps: usize) -> SpeedController {
        let mut loop_ = SpeedController::new();
        for _ in 0..steps {
            loop_.update(
                &params(),
                -2.8652,
                MetersPerSecond::new(1.5),
                MetersPerSecond::new(speed),
                Delivery::Full,
                Seconds::new(0.01),
            );
        }
        loop_
    }

    #[test]
    fn resetting_the_speed_loop_zeroes_its_integral() {
        // 1 s at 1.0 m/s: the integral grows by 1·0.5 N per second.
        let mut loop_ = wound_at(1.0, 100);
        assert!(
            (loop_.integral().get() - 0.5).abs() < 1e-3,
            "{:?}",
            loop_.integral()
        );
        loop_.reset();
        assert_eq!(loop_.integral(), Newtons::ZERO);
    }

    #[test]
    fn each_bad_input_alone_gives_zero_thrust_and_keeps_the_integral() {
        let p = params();
        let wound = wound_at(1.0, 100);
        // [axial drag, setpoint, speed, dt]: valid, 0.5 m/s slow.
        let good = [-2.8652, 1.5, 1.0, 0.01];
        let run = |loop_: &mut SpeedController, v: [f32; 4]| {
            loop_.update(
                &p,
                v[0],
                MetersPerSecond::new(v[1]),
                MetersPerSecond::new(v[2]),
                Delivery::Full,
                Seconds::new(v[3]),
            )
        };
        assert!(run(&mut wound.clone(), good).get() > 6.0);
        for v in crate::control::each_input_bad_alone(good, &[0.0, -0.01]) {
            let mut loop_ = wound;
            let thrust = run(&mut loop_, v);
            assert_eq!(thrust.get().to_bits(), 0.0_f32.to_bits(), "{v:?}");
            assert_eq!(loop_, wound, "{v:?}");
        }
    }

    #[test]
    fn a_speed_error_too_large_for_an_f32_holds_the_thrust_at_feedforward_plus_integral() {
        // −3.4e38 m/s is finite, but kp·(u_ref − u) = 6.4·3.4e38 is not: the demand is the
        // drag feed-forward 6.4467 N plus the integral 0.5 N, and the integral holds.
        let mut loop_ = wound_at(1.0, 100);
        let before = loop_.integral();
        let thrust = loop_.update(
            &params(),
            -2.8652,
            MetersPerSecond::new(1.5),
            MetersPerSecond::new(-3.4e38),
            Delivery::Full,
            Seconds::new(0.01),
        );
        assert!((thrust.get() - 6.9467).abs() < 1e-3, "{thrust:?}");
        assert_eq!(loop_.integral(), before);
    }

    #[test]
    fn the_integral_does_not_grow_while_short_nor_shrink_while_over_from_either_sign() {
        // A positive integral (5 s at 1.0 m/s, 0.5 m/s slow: +2.5 N) and a negative one (5 s
        // at 2.0 m/s: −2.5 N), each then held 0.5 m/s slow with the propeller short of the
        // demand, and 0.5 m/s fast with it over: the integral stays where it was (the hold
        // bound is the present output, rest + I, whatever the integral's sign).
        let p = params();
        let cases = [(1.0, Delivery::Short), (2.0, Delivery::Over)];
        for wound_speed in [1.0, 2.0] {
            for (speed, last) in cases {
                let mut loop_ = wound_at(wound_speed, 500);
                let before = loop_.integral();
                assert!((before.get().abs() - 2.5).abs() < 1e-3, "{before:?}");
                for _ in 0..100 {
                    loop_.update(
                        &p,
                        -2.8652,
                        MetersPerSecond::new(1.5),
                        MetersPerSecond::new(speed),
                        last,
                        Seconds::new(0.01),
                    );
                }
                // (rest + I) − rest is I up to rounding.
                let held = loop_.integral().get() - before.get();
                assert!(
                    held.abs() < 1e-5,
                    "{wound_speed} m/s, {last:?}: moved {held}"
                );
                // Delivered in full, the same error moves it by 0.5 N per second.
                loop_.update(
                    &p,
                    -2.8652,
                    MetersPerSecond::new(1.5),
                    MetersPerSecond::new(speed),
                    Delivery::Full,
                    Seconds::new(0.01),
                );
                let moved = loop_.integral().get() - before.get();
                assert!((moved.abs() - 0.005).abs() < 1e-5, "{last:?}: {moved}");
            }
        }
    }
}

//! Estimator tests: noise attenuation by hand-computed factors, no lag for real motion,
//! gyro-bias and heave learning, gaps, start-up averaging, non-finite input.

use super::*;
use crate::math::wrap_pi;

/// Thresholds of these tests, with the reason for each.
struct Options {
    /// Relative tolerance of a measured noise standard deviation against the closed form
    /// (60 000 samples at a correlation time of 150 samples: about 3 % sampling error).
    noise_relative: f32,
    /// Tracking error of a consistent turn (f32 rounding over 20 s of 10 ms steps), rad.
    tracking: f32,
    /// Relative error of a learned bias after 6 of its time constants (e^-6 = 0.25 %, plus
    /// the coupling with the fast pole).
    learned_relative: f32,
}

const OPTIONS: Options = Options {
    noise_relative: 0.15,
    tracking: 2e-4,
    learned_relative: 0.02,
};

const DT: Seconds = Seconds::new(0.01);

/// The REMUS preset's estimator time constants.
fn params() -> EstimatorParams {
    crate::presets::remus100().estimator
}

/// xorshift32 noise, uniform in [−a, a] (standard deviation a/√3).
struct Noise(u32);

impl Noise {
    fn next(&mut self, amplitude: f32) -> f32 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 17;
        self.0 ^= self.0 << 5;
        let unit = (self.0 >> 8) as f32 / (1u32 << 24) as f32;
        amplitude * (2.0 * unit - 1.0)
    }
}

fn level(heading: f32, yaw_rate: f32, depth: f32) -> NavSample {
    NavSample {
        heading: Radians::new(heading),
        yaw_rate: RadiansPerSecond::new(yaw_rate),
        depth: Meters::new(depth),
        speed: MetersPerSecond::new(1.5),
        ..NavSample::default()
    }
}

/// Standard deviation of ψ̂ − ψ for a still vehicle with white compass noise of standard
/// deviation `sigma` (uniform) and a perfect gyro, over 600 s after 20 s of start.
#[allow(clippy::cast_possible_truncation)] // a few milliradians fit f32; summed in f64
fn heading_noise(p: &EstimatorParams, sigma: f32) -> f32 {
    let mut noise = Noise(0x2545_f491);
    let amplitude = sigma * libm::sqrtf(3.0);
    let mut e = Estimator::new();
    let (mut sum, mut sum_sq, mut n) = (0.0_f64, 0.0_f64, 0.0_f64);
    for k in 0..62_000 {
        e.update(p, &level(0.3 + noise.next(amplitude), 0.0, 5.0), DT);
        if k >= 2_000 {
            let err = f64::from(wrap_pi(e.estimate().map_or(0.0, |s| s.heading.get()) - 0.3));
            sum += err;
            sum_sq += err * err;
            n += 1.0;
        }
    }
    let mean = sum / n;
    ((sum_sq / n - mean * mean).sqrt()) as f32
}

#[test]
fn compass_noise_is_attenuated_by_the_first_order_factor() {
    // Without the bias state ψ̂ is a first-order low-pass of the compass: y⁺ = p·y + (1 − p)·x
    // with p = τ/(τ + dt), so var(y)/var(x) = (1 − p)/(1 + p). REMUS τψ = 1.5 s, dt = 10 ms:
    // p = 1.5/1.51 = 0.993377, (1 − p)/(1 + p) = 0.006623/1.993377 = 0.0033224, and 0.5° of
    // compass noise becomes 0.5°·√0.0033224 = 0.5°·0.057641 = 0.028820°.
    let mut p = params();
    assert!((p.heading_time_constant.get() - 1.5).abs() < 1e-6);
    p.gyro_bias_time_constant = Seconds::ZERO;
    let sigma = heading_noise(&p, 0.5_f32.to_radians()).to_degrees();
    assert!(
        (sigma - 0.028820).abs() < OPTIONS.noise_relative * 0.028820,
        "σ(ψ̂) = {sigma}°"
    );
    // The slow bias pole adds little: still within 15 % of the first-order figure.
    let with_bias = heading_noise(&params(), 0.5_f32.to_radians()).to_degrees();
    assert!(
        with_bias < (1.0 + OPTIONS.noise_relative) * 0.028820,
        "σ(ψ̂) with the bias state = {with_bias}°"
    );
}

#[test]
fn a_consistent_turn_passes_without_lag_through_plus_minus_180_degrees() {
    // A 20°/s turn for 20 s (400°: through ±180° twice) with a perfect compass and gyro:
    // the prediction alone carries the turn, so the estimate sits on the truth.
    let mut e = Estimator::new();
    let rate = 20.0_f32.to_radians();
    let mut worst = 0.0_f32;
    for k in 0..2_000 {
        let truth = wrap_pi(2.5 + rate * k as f32 * DT.get());
        e.update(&params(), &level(truth, rate, 5.0), DT);
        let estimate = e.estimate().map_or(f32::NAN, |s| s.heading.get());
        worst = worst.max(wrap_pi(estimate - truth).abs());
        assert!(estimate > -core::f32::consts::PI && estimate <= core::f32::consts::PI);
    }
    assert!(worst < OPTIONS.tracking, "largest error {worst} rad");
}

/// Runs a still vehicle whose gyro reads `bias` for `seconds`; returns (heading error, the
/// learned bias).
fn biased_gyro(p: &EstimatorParams, bias: f32, seconds: u32) -> (f32, f32) {
    let mut e = Estimator::new();
    for _ in 0..seconds * 100 {
        e.update(p, &level(0.0, bias, 5.0), DT);
    }
    let s = e.estimate().unwrap_or_default();
    (s.heading.get(), s.gyro_bias.get())
}

#[test]
fn a_gyro_bias_is_learned_and_leaves_no_heading_error() {
    // 0.5°/s of bias. Without the bias state the steady heading error is bias·τψ (the
    // low-pass must push the prediction back every step): 0.5°/s·1.5 s = 0.75° (τψ in the
    // backward-Euler form, (p/(1 − p))·dt = 150·0.01 = 1.5 s exactly).
    let bias = 0.5_f32.to_radians();
    let mut p = params();
    p.gyro_bias_time_constant = Seconds::ZERO;
    let (error, learned) = biased_gyro(&p, bias, 60);
    assert!(
        (error.to_degrees() - 0.75).abs() < 0.01,
        "{}°",
        error.to_degrees()
    );
    assert!(learned.abs() < 1e-9);
    // With it (τb = 60 s, run 6τb = 360 s) the bias is learned and the error goes to zero.
    let p = params();
    assert!((p.gyro_bias_time_constant.get() - 60.0).abs() < 1e-6);
    let (error, learned) = biased_gyro(&p, bias, 360);
    assert!(
        (learned - bias).abs() < OPTIONS.learned_relative * bias,
        "learned {learned}"
    );
    assert!(error.to_degrees().abs() < 0.02, "{}°", error.to_degrees());
}

#[test]
fn the_gyro_bias_estimate_is_bounded() {
    // 5°/s of bias against a 1°/s bound: the estimate stops at the bound.
    let p = params();
    let (_, learned) = biased_gyro(&p, 5.0_f32.to_radians(), 120);
    assert!((learned - p.max_gyro_bias.get()).abs() < 1e-6, "{learned}");
}

#[test]
fn depth_rate_follows_the_pitch_at_once_and_learns_the_heave() {
    // Nose down 10° at 1.5 m/s: ż = 1.5·sin 10° = 0.26047 m/s from the kinematics, known from
    // the first step. Add a heave term the kinematics miss, 0.05 m/s: the depth observer
    // learns it (both poles at τz = 1 s; after 10 s the error is e^-10·(1 + 10) ≈ 5e-4 of it).
    let p = params();
    assert!((p.depth_time_constant.get() - 1.0).abs() < 1e-6);
    let pitch = (-10.0_f32).to_radians();
    let true_rate = 1.5 * libm::sinf(-pitch) + 0.05;
    let mut e = Estimator::new();
    let mut depth = 5.0_f32;
    let sample = |depth: f32| NavSample {
        pitch: Radians::new(pitch),
        ..level(0.0, 0.0, depth)
    };
    e.update(&p, &sample(depth), DT);
    let first = e.estimate().unwrap_or_default();
    assert!((first.depth_rate.get() - 0.26047).abs() < 1e-4, "{first:?}");
    for _ in 0..1_000 {
        depth += true_rate * DT.get();
        e.update(&p, &sample(depth), DT);
    }
    let s = e.estimate().unwrap_or_default();
    assert!((s.depth_rate.get() - true_rate).abs() < 1e-3, "{s:?}");
    assert!((s.depth.get() - depth).abs() < 1e-3, "{s:?}");
}

#[test]
fn skipped_ticks_are_propagated_with_the_next_sample() {
    // Turning at 10°/s; three ticks without a sample, then the sample of the fourth: the
    // prediction spans 4·10 ms, so the estimate lands on the truth.
    let mut e = Estimator::new();
    let rate = 10.0_f32.to_radians();
    for k in 0..100 {
        e.update(&params(), &level(rate * k as f32 * 0.01, rate, 5.0), DT);
    }
    for _ in 0..3 {
        e.skip(DT);
    }
    let truth = rate * 103.0 * 0.01;
    e.update(&params(), &level(truth, rate, 5.0), DT);
    let heading = e.estimate().map_or(f32::NAN, |s| s.heading.get());
    assert!((heading - truth).abs() < 1e-5, "{heading} vs {truth}");
}

#[test]
fn the_first_samples_are_averaged() {
    // Gain max(l1, 1/(n + 1)): after the reset sample 0.01 rad, the samples 0.02 and 0.03 come
    // in with gains 1/2 and 1/3, so ψ̂ is their mean 0.02 (l1 = 1 − 1.5/1.51·(60/60.01) ≈ 0.0068).
    let mut e = Estimator::new();
    for heading in [0.01, 0.02, 0.03] {
        e.update(&params(), &level(heading, 0.0, 5.0), DT);
    }
    let heading = e.estimate().map_or(f32::NAN, |s| s.heading.get());
    assert!((heading - 0.02).abs() < 1e-6, "{heading}");
}

#[test]
fn speed_low_pass_reaches_63_percent_after_its_time_constant() {
    // τu = 0.5 s: backward Euler gives 1 − p^50 = 1 − (0.5/0.51)^50 = 1 − 0.37153 = 0.62847 of
    // a 1.5 → 1.0 m/s step after 50 steps.
    let p = params();
    assert!((p.speed_time_constant.get() - 0.5).abs() < 1e-6);
    let mut e = Estimator::new();
    e.update(&p, &level(0.0, 0.0, 5.0), DT);
    for _ in 0..50 {
        let slow = NavSample {
            speed: MetersPerSecond::new(1.0),
            ..level(0.0, 0.0, 5.0)
        };
        e.update(&p, &slow, DT);
    }
    let speed = e.estimate().map_or(f32::NAN, |s| s.speed.get());
    assert!((speed - (1.5 - 0.5 * 0.62847)).abs() < 1e-4, "{speed}");
}

#[test]
fn non_finite_input_or_bad_dt_never_reaches_the_state() {
    let mut e = Estimator::new();
    assert!(e.estimate().is_none());
    e.update(&params(), &level(0.1, 0.01, 5.0), DT);
    e.update(&params(), &level(0.11, 0.01, 5.0), DT);
    let before = e;
    for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
        e.update(&params(), &level(bad, 0.01, 5.0), DT);
        e.update(&params(), &level(0.1, bad, 5.0), DT);
        e.update(&params(), &level(0.1, 0.01, bad), DT);
        e.update(&params(), &level(0.1, 0.01, 5.0), Seconds::new(bad));
    }
    e.update(&params(), &level(0.1, 0.01, 5.0), Seconds::ZERO);
    e.update(&params(), &level(0.1, 0.01, 5.0), Seconds::new(-0.01));
    assert_eq!(e, before);
    // A reset from a bad sample leaves it uninitialized rather than holding NaN.
    e.reset(&level(f32::NAN, 0.0, 5.0));
    assert!(e.estimate().is_none());
}

#[test]
fn reset_restarts_at_the_sample_with_no_bias() {
    let (_, learned) = biased_gyro(&params(), 0.5_f32.to_radians(), 60);
    assert!(learned > 0.0);
    let mut e = Estimator::new();
    for _ in 0..6_000 {
        e.update(&params(), &level(0.0, 0.005, 5.0), DT);
    }
    e.reset(&level(1.0, 0.0, 7.0));
    let s = e.estimate().unwrap_or_default();
    assert!((s.heading.get() - 1.0).abs() < 1e-7 && (s.depth.get() - 7.0).abs() < 1e-7);
    assert!(s.gyro_bias.get().abs() < 1e-9 && s.depth_rate.get().abs() < 1e-9);
}

#[test]
#[allow(clippy::float_cmp)] // a refused step leaves the value bit for bit
fn a_low_pass_refuses_a_negative_time_constant_and_a_negative_dt() {
    // τ = −1 s or dt = −10 ms would give a pole above 1 (τ/(τ + dt) = 1.0101): the filter
    // would step away from its input. The step is refused and the value held.
    let mut filter = LowPass::new(1.0);
    assert_eq!(filter.update(2.0, -1.0, 0.01), 1.0);
    assert_eq!(filter.update(2.0, 0.5, -0.01), 1.0);
    assert_eq!(filter.update(2.0, 0.5, 0.0), 1.0);
    // The same filter then steps normally: 1 − p = 0.01/0.51 of the way.
    let stepped = filter.update(2.0, 0.5, 0.01);
    assert!((stepped - (1.0 + 0.01 / 0.51)).abs() < 1e-6, "{stepped}");
}

#[test]
fn an_observer_refuses_a_non_positive_dt_and_a_non_finite_bound() {
    // With dt = 0 the prediction is the last estimate and the innovation would still be
    // added: a repeated sample at the same instant would move the estimate. A non-finite
    // bound would leave the correction unbounded.
    let gains = ObserverGains {
        value: 0.5,
        correction: 0.1,
    };
    let mut observer = AidedObserver::new();
    observer.reset(1.0);
    let before = observer;
    for dt in [0.0, -0.01] {
        observer.update(2.0, 0.0, gains, 1.0, false, dt);
        assert_eq!(observer, before, "dt {dt}");
    }
    for bound in [f32::INFINITY, f32::NAN] {
        observer.update(2.0, 0.0, gains, bound, false, 0.01);
        assert_eq!(observer, before, "bound {bound}");
    }
    // A usable step moves it: half the innovation (gain max(0.5, 1/2)).
    assert!((observer.update(2.0, 0.0, gains, 1.0, false, 0.01) - 1.5).abs() < 1e-6);
}

#[test]
fn an_observer_step_that_overflows_keeps_the_last_estimate() {
    // From −3e38 a measurement of +3e38 is an innovation of 6e38, beyond f32: the value
    // would become +inf while the correction, clamped to its bound, stays finite. The
    // whole step is refused.
    let gains = ObserverGains {
        value: 0.5,
        correction: 0.1,
    };
    let mut observer = AidedObserver::new();
    observer.reset(-3.0e38);
    let before = observer;
    let value = observer.update(3.0e38, 0.0, gains, 1.0, false, 0.01);
    assert_eq!(value.to_bits(), (-3.0e38_f32).to_bits(), "{value}");
    assert_eq!(observer, before);
}

#[test]
fn an_estimate_is_finite_only_when_every_field_is() {
    let mut e = Estimator::new();
    e.update(&params(), &level(0.1, 0.01, 5.0), DT);
    let good = e.estimate().expect("initialized");
    assert!(good.is_finite());
    let bad = NavEstimate {
        gyro_bias: RadiansPerSecond::new(f32::NAN),
        ..good
    };
    assert!(!bad.is_finite());
}

#[test]
fn the_estimator_is_initialized_by_its_first_good_sample_with_a_good_dt_only() {
    let mut e = Estimator::new();
    assert!(!e.is_initialized());
    for bad in [f32::NAN, -0.01, 0.0] {
        e.update(&params(), &level(0.1, 0.01, 5.0), Seconds::new(bad));
        assert!(!e.is_initialized() && e.estimate().is_none(), "dt = {bad}");
    }
    e.update(&params(), &level(f32::NAN, 0.01, 5.0), DT);
    assert!(!e.is_initialized());
    e.update(&params(), &level(0.1, 0.01, 5.0), DT);
    assert!(e.is_initialized() && e.estimate().is_some());
}

#[test]
fn a_skip_of_a_bad_duration_changes_nothing() {
    let start = |e: &mut Estimator| {
        e.update(&params(), &level(0.0, 0.1, 5.0), DT);
        e.update(&params(), &level(0.001, 0.1, 5.0), DT);
    };
    let mut plain = Estimator::new();
    start(&mut plain);
    plain.update(&params(), &level(0.002, 0.1, 5.0), DT);
    for bad in [-0.01, f32::INFINITY, f32::NAN, 0.0] {
        let mut skipped = Estimator::new();
        start(&mut skipped);
        skipped.skip(Seconds::new(bad));
        skipped.update(&params(), &level(0.002, 0.1, 5.0), DT);
        assert_eq!(skipped, plain, "skip({bad})");
    }
}

/// ψ̂ after one 0.1 s step at pitch `pitch` and body yaw rate 0.1 rad/s from a still start
/// at heading 0, with the compass still reading 0.
fn heading_after_a_turn_at_pitch(pitch: f32) -> f32 {
    let pitched = |yaw_rate: f32| NavSample {
        pitch: Radians::new(pitch),
        ..level(0.0, yaw_rate, 5.0)
    };
    let mut e = Estimator::new();
    e.update(&params(), &pitched(0.0), DT);
    e.update(&params(), &pitched(0.1), Seconds::new(0.1));
    e.estimate().map_or(f32::NAN, |s| s.heading.get())
}

#[test]
fn pitched_60_degrees_the_heading_turns_twice_as_fast_as_the_body_yaw_rate() {
    // ψ̇ = (q sin φ + r cos φ)/cos θ: at φ = 0, θ = 60°, ψ̇ = r/0.5 = 2r.
    let level_turn = heading_after_a_turn_at_pitch(0.0);
    let pitched_turn = heading_after_a_turn_at_pitch(60.0_f32.to_radians());
    assert!(level_turn > 0.0, "{level_turn}");
    let ratio = pitched_turn / level_turn;
    assert!((ratio - 2.0).abs() < 1e-3, "{ratio}");
}

#[test]
fn near_vertical_the_heading_rate_is_capped_by_the_cos_pitch_floor() {
    // At θ = 89° cos θ = 0.01745 is below the 0.1 floor: ψ̇ = r/0.1 = 10r, not 57r.
    let level_turn = heading_after_a_turn_at_pitch(0.0);
    let steep_turn = heading_after_a_turn_at_pitch(89.0_f32.to_radians());
    let ratio = steep_turn / level_turn;
    assert!((ratio - 10.0).abs() < 1e-2, "{ratio}");
}

/// The roll and pitch estimates after one 0.1 s step from a still start at `attitude`
/// (roll, pitch) with the body rates `rates` (p, q, r); the attitude sensors still read the
/// start.
fn attitude_after_a_step(attitude: (f32, f32), rates: (f32, f32, f32)) -> (f32, f32) {
    let sample = |(p, q, r): (f32, f32, f32)| NavSample {
        roll: Radians::new(attitude.0),
        pitch: Radians::new(attitude.1),
        roll_rate: RadiansPerSecond::new(p),
        pitch_rate: RadiansPerSecond::new(q),
        ..level(0.0, r, 5.0)
    };
    let mut e = Estimator::new();
    e.update(&params(), &sample((0.0, 0.0, 0.0)), DT);
    e.update(&params(), &sample(rates), Seconds::new(0.1));
    e.estimate()
        .map_or((f32::NAN, f32::NAN), |s| (s.roll.get(), s.pitch.get()))
}

#[test]
fn rolled_30_degrees_the_pitch_rate_is_q_cos_roll_minus_r_sin_roll() {
    // θ̇ = q cos φ − r sin φ = 0.02·0.86603 − 0.1·0.5 = −0.032679: the same pitch as a level
    // vehicle with q = −0.032679.
    let roll = 30.0_f32.to_radians();
    let (_, rolled) = attitude_after_a_step((roll, 0.0), (0.0, 0.02, 0.1));
    let (_, level_pitch) = attitude_after_a_step((0.0, 0.0), (0.0, -0.032_679, 0.0));
    assert!(level_pitch < 0.0, "{level_pitch}");
    assert!(
        (rolled - level_pitch).abs() < 1e-6,
        "{rolled} vs {level_pitch}"
    );
}

#[test]
fn pitched_30_degrees_a_turn_adds_its_heading_rate_times_sin_pitch_to_the_roll_rate() {
    // φ̇ = p + ψ̇ sin θ with ψ̇ = r/cos θ: 0.01 + 0.1/0.86603·0.5 = 0.067735: the same roll as
    // a level vehicle with p = 0.067735.
    let pitch = 30.0_f32.to_radians();
    let (turning, _) = attitude_after_a_step((0.0, pitch), (0.01, 0.0, 0.1));
    let (rolling, _) = attitude_after_a_step((0.0, 0.0), (0.067_735, 0.0, 0.0));
    assert!(rolling > 0.0, "{rolling}");
    assert!((turning - rolling).abs() < 1e-6, "{turning} vs {rolling}");
}

#[test]
fn rolled_60_degrees_the_body_yaw_rate_turns_the_heading_at_half_its_rate() {
    // ψ̇ = (q sin φ + r cos φ)/cos θ = 0.1·0.5 at φ = 60°, θ = 0, q = 0: half the level turn.
    let rolled = |yaw_rate: f32| NavSample {
        roll: Radians::new(60.0_f32.to_radians()),
        ..level(0.0, yaw_rate, 5.0)
    };
    let mut e = Estimator::new();
    e.update(&params(), &rolled(0.0), DT);
    e.update(&params(), &rolled(0.1), Seconds::new(0.1));
    let heading = e.estimate().map_or(f32::NAN, |s| s.heading.get());
    let ratio = heading / heading_after_a_turn_at_pitch(0.0);
    assert!((ratio - 0.5).abs() < 1e-3, "{ratio}");
}

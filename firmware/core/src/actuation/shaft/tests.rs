//! Shaft limiter: range, rate, the range winning over the rate, bad input.

use super::*;

/// 1000 rpm ahead, 600 astern, 500 rpm/s: 10 rpm per 20 ms tick.
fn limits() -> ShaftLimits {
    ShaftLimits::new(Rpm::new(1000.0), Rpm::new(600.0), RpmPerSecond::new(500.0)).unwrap()
}

const DT: Seconds = Seconds::new(0.02);

fn at(rpm: f32) -> ShaftLimiter {
    let mut limiter = ShaftLimiter::new();
    limiter.reset(Rpm::new(rpm), &limits());
    limiter
}

#[test]
fn the_rpm_moves_at_most_rate_times_dt_and_arrives_exactly() {
    let mut limiter = at(0.0);
    let step = limiter.update(Rpm::new(25.0), &limits(), DT);
    assert_eq!(
        step,
        ShaftStep {
            rpm: Rpm::new(10.0),
            limited: true
        }
    );
    assert_eq!(
        limiter.update(Rpm::new(25.0), &limits(), DT).rpm,
        Rpm::new(20.0)
    );
    // Within one step of the command: exactly the command, not limited.
    let step = limiter.update(Rpm::new(25.0), &limits(), DT);
    assert_eq!(
        step,
        ShaftStep {
            rpm: Rpm::new(25.0),
            limited: false
        }
    );
    // Down and through zero into the astern quadrant.
    let mut limiter = at(5.0);
    assert_eq!(
        limiter.update(Rpm::new(-100.0), &limits(), DT).rpm,
        Rpm::new(-5.0)
    );
}

#[test]
fn a_command_beyond_either_end_of_the_range_is_clamped_and_flagged() {
    let mut limiter = at(995.0);
    let step = limiter.update(Rpm::new(5000.0), &limits(), DT);
    assert_eq!(
        step,
        ShaftStep {
            rpm: Rpm::new(1000.0),
            limited: true
        }
    );
    // At the end of the range the flag stays up: the command is still not delivered.
    assert!(limiter.update(Rpm::new(5000.0), &limits(), DT).limited);
    let mut limiter = at(-595.0);
    let step = limiter.update(Rpm::new(-5000.0), &limits(), DT);
    assert_eq!(
        step,
        ShaftStep {
            rpm: Rpm::new(-600.0),
            limited: true
        }
    );
}

#[test]
fn the_range_wins_over_the_rate_when_the_limits_are_tightened() {
    let mut limiter = at(1000.0);
    let tight = ShaftLimits {
        max_rpm: Rpm::new(500.0),
        ..limits()
    };
    let step = limiter.update(Rpm::new(1000.0), &tight, DT);
    assert_eq!(
        step,
        ShaftStep {
            rpm: Rpm::new(500.0),
            limited: true
        }
    );
}

#[test]
fn reset_clamps_to_the_range_and_ignores_the_rate() {
    assert_eq!(at(400.0).rpm(), Rpm::new(400.0));
    assert_eq!(at(2000.0).rpm(), Rpm::new(1000.0));
    assert_eq!(at(-2000.0).rpm(), Rpm::new(-600.0));
    assert_eq!(at(f32::NAN).rpm(), Rpm::ZERO);
}

#[test]
fn bad_input_holds_the_rpm_and_is_flagged() {
    let mut limiter = at(300.0);
    let step = limiter.update(Rpm::new(f32::NAN), &limits(), DT);
    assert_eq!(
        step,
        ShaftStep {
            rpm: Rpm::new(300.0),
            limited: true
        }
    );
    let broken = ShaftLimits {
        max_rate: RpmPerSecond::new(0.0),
        ..limits()
    };
    let step = limiter.update(Rpm::new(0.0), &broken, DT);
    assert_eq!(
        step,
        ShaftStep {
            rpm: Rpm::new(300.0),
            limited: true
        }
    );
    for dt in [0.0, -0.02, f32::NAN, f32::INFINITY] {
        let step = limiter.update(Rpm::new(0.0), &limits(), Seconds::new(dt));
        assert_eq!(
            step,
            ShaftStep {
                rpm: Rpm::new(300.0),
                limited: true
            },
            "dt {dt}"
        );
    }
    // With no movement allowed, a command equal to the rpm is delivered.
    let step = limiter.update(Rpm::new(300.0), &limits(), Seconds::new(0.0));
    assert_eq!(
        step,
        ShaftStep {
            rpm: Rpm::new(300.0),
            limited: false
        }
    );
}

#[test]
fn limits_are_valid_only_when_all_three_are_finite_and_positive() {
    assert!(limits().is_valid());
    let (one, rate) = (Rpm::new(1.0), RpmPerSecond::new(1.0));
    assert!(ShaftLimits::new(Rpm::new(0.0), one, rate).is_none());
    assert!(ShaftLimits::new(one, Rpm::new(-1.0), rate).is_none());
    assert!(ShaftLimits::new(one, one, RpmPerSecond::new(0.0)).is_none());
    assert!(ShaftLimits::new(Rpm::new(f32::INFINITY), one, rate).is_none());
    assert!(ShaftLimits::new(one, one, RpmPerSecond::new(f32::NAN)).is_none());
}

#[test]
fn contains_and_clamp_agree_on_the_range_ends() {
    let limits = limits();
    for (rpm, inside) in [
        (1000.0, true),
        (1000.1, false),
        (-600.0, true),
        (-600.1, false),
    ] {
        assert_eq!(limits.contains(Rpm::new(rpm)), inside, "{rpm}");
        assert_eq!(
            limits.clamp(Rpm::new(rpm)) == Rpm::new(rpm),
            inside,
            "{rpm}"
        );
    }
    assert!(!limits.contains(Rpm::new(f32::NAN)));
    assert_eq!(limits.clamp(Rpm::new(f32::NAN)), Rpm::ZERO);
}

#[test]
fn a_command_of_exactly_either_end_of_the_range_is_reached_unlimited() {
    for (from, end) in [(995.0, 1000.0), (-595.0, -600.0)] {
        let mut limiter = at(from);
        let step = limiter.update(Rpm::new(end), &limits(), DT);
        assert_eq!(
            step,
            ShaftStep {
                rpm: Rpm::new(end),
                limited: false
            }
        );
    }
}

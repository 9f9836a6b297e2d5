//! Rate- and acceleration-limited reference profiles (the heading and depth references).
//!
//! A setpoint step is not a reference a vehicle can follow: it turns (or pitches) at a
//! bounded rate and changes that rate at a bounded acceleration. [`profile_step`] moves a
//! reference toward its target with |rate| ≤ `max_rate` and |Δrate| ≤ `max_acceleration`·dt,
//! braking so that it stops on the target (a trapezoidal velocity profile), and the loops
//! feed its rate forward.

use crate::math::clamp;

/// One step of a profile: how far the reference moves and its new rate.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ProfileStep {
    /// Distance moved this step (toward the target).
    pub travel: f32,
    /// Rate after this step.
    pub rate: f32,
    /// The reference arrives on the target this step (rate exactly zero).
    pub arrived: bool,
}

/// One step of a reference `distance` short of its target, moving at `rate`: the rate moves
/// toward the braking-limited wanted rate by at most `max_acceleration`·dt, with
/// |rate| ≤ `max_rate` and rate ≤ √(2·a·|distance|) in its discrete form, so the reference
/// stops on the target. It arrives (`arrived`, travel = distance, rate 0) when this step would
/// reach or pass the target, or when the distance is below what one step of acceleration can
/// resolve; also when the numbers are not finite.
pub fn profile_step(
    distance: f32,
    rate: f32,
    max_rate: f32,
    max_acceleration: f32,
    dt: f32,
) -> ProfileStep {
    let a = libm::fabsf(max_acceleration);
    // The fastest rate from which steps of −a·dt stop within the distance (semi-implicit
    // steps travel v²/2a + v·dt/2 while stopping from v): v = √((a·dt/2)² + 2a·d) − a·dt/2.
    let half_step = 0.5 * a * dt;
    let braking = libm::sqrtf(half_step * half_step + 2.0 * a * libm::fabsf(distance)) - half_step;
    let wanted = libm::copysignf(libm::fabsf(max_rate).min(braking), distance);
    let next_rate = rate + clamp(wanted - rate, -a * dt, a * dt);
    let travel = next_rate * dt;
    let arrives = (distance != 0.0 && travel * distance >= distance * distance)
        || libm::fabsf(distance) <= 0.5 * a * dt * dt;
    if arrives || !next_rate.is_finite() || !travel.is_finite() {
        ProfileStep {
            travel: distance,
            rate: 0.0,
            arrived: true,
        }
    } else {
        ProfileStep {
            travel,
            rate: next_rate,
            arrived: false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// a = 0.5 units/s², dt = 0.1 s, max rate 2 units/s.
    const A: f32 = 0.5;
    const DT: f32 = 0.1;
    const MAX_RATE: f32 = 2.0;

    fn step(distance: f32, rate: f32) -> ProfileStep {
        profile_step(distance, rate, MAX_RATE, A, DT)
    }

    #[test]
    fn the_rate_changes_by_at_most_one_step_of_acceleration() {
        // From rest 2 units short: +a·dt = 0.05 units/s, travelling 0.005.
        let first = step(2.0, 0.0);
        assert!((first.rate - 0.05).abs() < 1e-7 && (first.travel - 0.005).abs() < 1e-8);
        assert!(!first.arrived);
        // Far too fast for the distance (3 units/s at 2 units): −a·dt, to 2.95.
        let braking = step(2.0, 3.0);
        assert!((braking.rate - 2.95).abs() < 1e-6, "{braking:?}");
    }

    #[test]
    fn near_the_target_the_rate_is_the_discrete_braking_rate() {
        // 2 units short at 1.4 units/s: the braking rate √((a·dt/2)² + 2a·d) − a·dt/2 =
        // √(0.025² + 2) − 0.025 = 1.3894345, within one step of acceleration of 1.4.
        let near = step(2.0, 1.4);
        assert!((near.rate - 1.389_434_5).abs() < 1e-6, "{near:?}");
        assert!((near.travel - 0.138_943_45).abs() < 1e-7, "{near:?}");
        // Far away the rate limit binds instead: 2 units/s, 0.2 per step.
        let far = step(100.0, 2.0);
        assert!((far.rate - 2.0).abs() < 1e-7 && (far.travel - 0.2).abs() < 1e-7);
    }

    #[test]
    fn the_profile_toward_a_target_behind_is_the_mirror_image() {
        // A whole profile over 3 units from rest and its mirror image, step by step; it stops
        // on the target without passing it.
        let (mut distance, mut rate) = (3.0_f32, 0.0_f32);
        for k in 0..200 {
            let ahead = step(distance, rate);
            let behind = step(-distance, -rate);
            // Bit for bit: the arithmetic is symmetric in the sign.
            let mirrored = ProfileStep {
                travel: -ahead.travel,
                rate: -ahead.rate,
                arrived: ahead.arrived,
            };
            assert_eq!(behind, mirrored, "step {k}: {ahead:?} {behind:?}");
            assert!(ahead.travel <= distance, "step {k}: passed the target");
            if ahead.arrived {
                assert_eq!(ahead.rate.to_bits(), 0.0_f32.to_bits());
                assert_eq!(ahead.travel.to_bits(), distance.to_bits());
                assert!(k > 20, "arrived after {k} steps");
                return;
            }
            distance -= ahead.travel;
            rate = ahead.rate;
        }
        panic!("never arrived: {distance} short at {rate}");
    }

    #[test]
    fn a_target_closer_than_half_a_step_of_acceleration_is_arrived_at_whatever_the_rate() {
        // a = 2, dt = 0.1: 0.5·a·dt² = 0.01. Moving away at 1 unit/s, a target 0.009 ahead is
        // arrived at (no step of acceleration can resolve it); one 0.011 ahead is not.
        for sign in [1.0_f32, -1.0] {
            let close = profile_step(sign * 0.009, -sign, 1.0, 2.0, DT);
            let snapped = ProfileStep {
                travel: sign * 0.009,
                rate: 0.0,
                arrived: true,
            };
            assert_eq!(close, snapped);
            let beyond = profile_step(sign * 0.011, -sign, 1.0, 2.0, DT);
            assert!(!beyond.arrived, "{beyond:?}");
            assert!((beyond.rate + sign * 0.8).abs() < 1e-6, "{beyond:?}");
        }
    }

    #[test]
    fn a_step_too_long_to_compute_arrives_instead_of_travelling_an_infinite_distance() {
        // 1e30 units/s away from a target 1 unit behind, no acceleration to brake with, over
        // 1e9 s: the travel (1e39) is not an f32; the reference lands on the target.
        let out = profile_step(-1.0, 1e30, 1.0, 0.0, 1e9);
        assert_eq!(
            out,
            ProfileStep {
                travel: -1.0,
                rate: 0.0,
                arrived: true
            }
        );
    }
}

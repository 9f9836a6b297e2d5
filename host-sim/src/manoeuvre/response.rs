//! Response metrics shared by the manoeuvres' figures: step response (overshoot, rise and
//! settling time), RMS, the unwrapped heading, and the turn relative to the first rudder.

use crate::record::{Mark, MarkKind, Record};

/// Figures of one step response.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepResponse {
    /// Largest excursion beyond the target in the step's direction, in the signal's unit
    /// (0 when it never passes the target).
    pub overshoot: f64,
    /// `overshoot` as a percentage of the step size.
    pub overshoot_percent: f64,
    /// Time from 10 % to 90 % of the step, s (`None` if 90 % is never reached).
    pub rise_time: Option<f64>,
    /// Time from the step until the signal stays within `band` of the target, s (`None` if
    /// it is outside the band at the end).
    pub settling_time: Option<f64>,
    /// Band used for the settling time (same unit as the signal).
    pub band: f64,
    /// Mean of (signal − target) over the last `tail` seconds.
    pub steady_error: f64,
}

/// Analyses `y(t)` stepped at `start` from `from` to `to`. `band_fraction` is the settling
/// band as a fraction of |to − from| (0.02: the 2 % band); `tail` is the length of the final
/// stretch whose mean gives the steady-state error. Samples before `start` are ignored.
/// `None` when the step is zero or no sample follows `start`.
pub fn step_response(
    t: &[f64],
    y: &[f64],
    start: f64,
    from: f64,
    to: f64,
    band_fraction: f64,
    tail: f64,
) -> Option<StepResponse> {
    let size = to - from;
    if size == 0.0 || !size.is_finite() {
        return None;
    }
    let dir = size.signum();
    let pairs: Vec<(f64, f64)> = t
        .iter()
        .zip(y)
        .map(|(&a, &b)| (a, b))
        .filter(|(a, _)| *a >= start)
        .collect();
    let last_t = pairs.last()?.0;
    // Progress in units of the step: 0 at `from`, 1 at `to`.
    let progress = |v: f64| (v - from) / size;
    let overshoot = pairs
        .iter()
        .map(|&(_, v)| dir * (v - to))
        .fold(0.0, f64::max);
    let first = |level: f64| {
        pairs
            .iter()
            .find(|&&(_, v)| progress(v) >= level)
            .map(|p| p.0)
    };
    let rise_time = match (first(0.1), first(0.9)) {
        (Some(a), Some(b)) => Some(b - a),
        _ => None,
    };
    let band = band_fraction * size.abs();
    let settling_time = match pairs.iter().rposition(|&(_, v)| (v - to).abs() > band) {
        None => Some(0.0),
        Some(i) if i + 1 < pairs.len() => pairs.get(i + 1).map(|p| p.0 - start),
        Some(_) => None,
    };
    let tail_part: Vec<f64> = pairs
        .iter()
        .filter(|p| p.0 >= last_t - tail)
        .map(|p| p.1 - to)
        .collect();
    let steady_error = tail_part.iter().sum::<f64>() / tail_part.len().max(1) as f64;
    Some(StepResponse {
        overshoot,
        overshoot_percent: 100.0 * overshoot / size.abs(),
        rise_time,
        settling_time,
        band,
        steady_error,
    })
}

/// Root mean square.
pub fn rms(values: impl IntoIterator<Item = f64>) -> f64 {
    let (sum, n) = values
        .into_iter()
        .fold((0.0, 0usize), |(s, n), v| (s + v * v, n + 1));
    if n == 0 { 0.0 } else { (sum / n as f64).sqrt() }
}

/// The heading made continuous (no ±π jumps), rad.
pub fn unwrap(angles: impl IntoIterator<Item = f64>) -> Vec<f64> {
    let mut out: Vec<f64> = Vec::new();
    for a in angles {
        let next = match out.last() {
            None => a,
            Some(&prev) => prev + auv_core::math::wrap_pi_f64(a - prev),
        };
        out.push(next);
    }
    out
}

/// The track after a manoeuvre's start, relative to where it started.
///
/// The heading change ψ − ψ0 from the true heading at the first rudder (unwrapped) and the
/// lateral deviation from the original track, both signed so that the first turn is positive.
pub struct Turn {
    /// Times, s.
    pub t: Vec<f64>,
    /// Heading change, first turn positive, rad.
    pub change: Vec<f64>,
    /// Lateral deviation from the original track, first turn's side positive, m.
    pub lateral: Vec<f64>,
}

impl Turn {
    /// The turn of `records` from `start`, whose first rudder was `first_rudder` (rad);
    /// `None` when no record follows `start`.
    pub fn new(records: &[Record], start: f64, first_rudder: f64) -> Option<Self> {
        let i0 = records.iter().position(|r| r.time >= start)?;
        let part = records.get(i0..)?;
        let psi = unwrap(part.iter().map(|r| r.euler[2]));
        let first = part.first()?;
        let (n0, e0, h0) = (first.position[0], first.position[1], *psi.first()?);
        // README: positive rudder turns to port (heading decreasing, track to port).
        let sign = -first_rudder.signum();
        let (c, s) = (h0.cos(), h0.sin());
        Some(Self {
            t: part.iter().map(|r| r.time).collect(),
            change: psi.iter().map(|p| sign * (p - h0)).collect(),
            lateral: part
                .iter()
                .map(|r| sign * (-(r.position[0] - n0) * s + (r.position[1] - e0) * c))
                .collect(),
        })
    }

    /// Largest of `f(i)` over the samples with time in [a, b).
    pub fn peak(&self, a: f64, b: f64, f: impl Fn(usize) -> f64) -> Option<f64> {
        self.t
            .iter()
            .enumerate()
            .filter(|(_, t)| **t >= a && **t < b)
            .map(|(i, _)| f(i))
            .fold(None, |m, v| Some(m.map_or(v, |m: f64| m.max(v))))
    }
}

/// Times of the operator's rudder executes.
pub fn executes(marks: &[Mark]) -> Vec<f64> {
    marks
        .iter()
        .filter(|m| matches!(m.kind, MarkKind::Execute { .. }))
        .map(|m| m.time)
        .collect()
}

/// The first virtual rudder the operator ordered (1 if none was).
pub fn first_rudder(marks: &[Mark]) -> f64 {
    marks
        .iter()
        .find_map(|m| match m.kind {
            MarkKind::Start { rudder } => rudder,
            _ => None,
        })
        .unwrap_or(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, TAU};

    /// Unit step response of ω²/(s² + 2ζω s + ω²), ζ < 1.
    fn second_order(t: f64, zeta: f64, omega: f64) -> f64 {
        let wd = omega * (1.0 - zeta * zeta).sqrt();
        let phi = (1.0 - zeta * zeta).sqrt().atan2(zeta);
        1.0 - (-zeta * omega * t).exp() / (1.0 - zeta * zeta).sqrt() * (wd * t + phi).sin()
    }

    #[test]
    fn overshoot_of_a_second_order_step_matches_the_closed_form() {
        // ζ = 0.5: overshoot = exp(−πζ/√(1−ζ²)) = exp(−1.8138) = 16.30 %.
        // The last exit from the 2 % band and the 10 % / 90 % crossings, found by scanning the
        // closed form at 1e-5 s: 8.076 s, 0.4882 s and 2.1258 s (rise 1.6376 s); the envelope
        // estimate 4/(ζω) = 8 s agrees.
        let (zeta, omega) = (0.5, 1.0);
        let t: Vec<f64> = (0..40_000).map(|i| f64::from(i) * 0.001).collect();
        let y: Vec<f64> = t
            .iter()
            .map(|&t| 10.0 + 5.0 * second_order(t, zeta, omega))
            .collect();
        let r = step_response(&t, &y, 0.0, 10.0, 15.0, 0.02, 5.0).unwrap();
        assert!(
            (r.overshoot_percent - 16.303).abs() < 0.01,
            "{}",
            r.overshoot_percent
        );
        assert!((r.overshoot - 5.0 * 0.16303).abs() < 1e-3);
        let ts = r.settling_time.unwrap();
        assert!((ts - 8.076).abs() < 0.002, "{ts}");
        assert!(
            (r.rise_time.unwrap() - 1.6376).abs() < 0.002,
            "{:?}",
            r.rise_time
        );
        assert!(r.steady_error.abs() < 1e-3);
    }

    #[test]
    fn a_downward_step_measures_overshoot_below_the_target() {
        let t: Vec<f64> = (0..20_000).map(|i| f64::from(i) * 0.001).collect();
        let y: Vec<f64> = t
            .iter()
            .map(|&t| 5.0 - 5.0 * second_order(t, 0.5, 1.0))
            .collect();
        let r = step_response(&t, &y, 0.0, 5.0, 0.0, 0.02, 1.0).unwrap();
        assert!((r.overshoot_percent - 16.303).abs() < 0.01);
    }

    #[test]
    fn unwrap_removes_the_jump_through_south() {
        let u = unwrap([3.1, -3.1, -3.0]);
        assert!((u[1] - (std::f64::consts::TAU - 3.1)).abs() < 1e-12);
        assert!((rms([3.0, 4.0]) - 12.5f64.sqrt()).abs() < 1e-12);
        assert!(rms([]).abs() < f64::EPSILON);
    }

    #[test]
    fn the_step_figures_ignore_samples_before_the_start_and_say_what_was_not_reached() {
        // A ramp from 0 to 0.8 of a step of 10 (never 90 %, never in the 2 % band), with
        // samples of 100 before the start at 1 s that would count as reached and overshot.
        let t: Vec<f64> = (0..=20).map(f64::from).collect();
        let y: Vec<f64> = t
            .iter()
            .map(|&t| {
                if t < 1.0 {
                    100.0
                } else {
                    0.4 * (t - 1.0).min(20.0)
                }
            })
            .collect();
        let r = step_response(&t, &y, 1.0, 0.0, 10.0, 0.02, 5.0).expect("a step");
        assert!(r.overshoot.abs() < f64::EPSILON, "{}", r.overshoot);
        assert_eq!(r.rise_time, None);
        assert_eq!(r.settling_time, None);
        assert!((r.band - 0.2).abs() < 1e-12);
        // The last 5 s (15 to 20 s: 5.6 to 7.6) are 3.4 below the target on average.
        assert!((r.steady_error + 3.4).abs() < 1e-12, "{}", r.steady_error);
        // In the band from the first sample: settled at once; no step or no sample: None.
        let flat = [10.0; 21];
        let r = step_response(&t, &flat, 0.0, 0.0, 10.0, 0.02, 5.0).expect("a step");
        assert_eq!(r.settling_time, Some(0.0));
        assert_eq!(r.rise_time, Some(0.0));
        assert_eq!(step_response(&t, &flat, 0.0, 10.0, 10.0, 0.02, 5.0), None);
        assert_eq!(
            step_response(&t, &flat, 0.0, 0.0, f64::NAN, 0.02, 5.0),
            None
        );
        assert_eq!(step_response(&t, &flat, 21.0, 0.0, 10.0, 0.02, 5.0), None);
    }

    #[test]
    fn a_sample_on_the_bands_edge_is_inside_and_one_outside_only_first_settles_next() {
        // Step 0 → 16 with a 25 % band (4): 20 is on its edge, inside; settled at once.
        let t = [0.0, 1.0, 2.0];
        let r = step_response(&t, &[20.0, 16.0, 16.0], 0.0, 0.0, 16.0, 0.25, 1.0);
        assert_eq!(r.and_then(|r| r.settling_time), Some(0.0));
        // Only the first sample outside the band: settled at the second, 1 s after the step.
        let r = step_response(&t, &[0.0, 16.0, 16.0], 0.0, 0.0, 16.0, 0.25, 1.0);
        assert_eq!(r.and_then(|r| r.settling_time), Some(1.0));
    }

    fn record(time: f64, north: f64, east: f64, heading: f64) -> Record {
        Record {
            time,
            position: [north, east, 0.0],
            euler: [0.0, 0.0, heading],
            ..Record::default()
        }
    }

    #[test]
    fn a_turn_is_measured_from_the_start_first_turn_positive_on_either_side() {
        // Heading east (π/2) at the start, 2 s in; the vehicle then goes 1 m south and turns
        // south (heading rising): a starboard turn, which a negative rudder gives.
        let records = [
            record(0.0, 50.0, 50.0, 0.0),
            record(2.0, 10.0, 20.0, std::f64::consts::FRAC_PI_2),
            record(3.0, 9.0, 21.0, 2.0),
            record(4.0, 8.0, 22.0, 3.0),
            record(5.0, 7.0, 22.5, -3.0),
        ];
        let starboard = Turn::new(&records, 2.0, -0.2).expect("records from the start");
        assert_eq!(starboard.t, [2.0, 3.0, 4.0, 5.0]);
        let change = [0.0, 2.0 - FRAC_PI_2, 3.0 - FRAC_PI_2, TAU - 3.0 - FRAC_PI_2];
        let lateral = [0.0, 1.0, 2.0, 3.0];
        for (got, want) in starboard.change.iter().zip(change) {
            assert!((got - want).abs() < 1e-12, "{:?}", starboard.change);
        }
        for (got, want) in starboard.lateral.iter().zip(lateral) {
            assert!((got - want).abs() < 1e-12, "{:?}", starboard.lateral);
        }
        // The same track after a positive (port) rudder counts both negative.
        let port = Turn::new(&records, 2.0, 0.2).expect("records from the start");
        assert!(
            port.change
                .iter()
                .zip(change)
                .all(|(g, w)| (g + w).abs() < 1e-12)
        );
        assert!(
            port.lateral
                .iter()
                .zip(lateral)
                .all(|(g, w)| (g + w).abs() < 1e-12)
        );
        assert!(Turn::new(&records, 6.0, 0.2).is_none());
        // peak: over [a, b), None when no sample is in it.
        assert_eq!(
            starboard.peak(3.0, 5.0, |i| starboard.lateral[i]),
            Some(2.0)
        );
        assert_eq!(
            starboard.peak(2.0, 2.5, |i| -starboard.lateral[i]),
            Some(0.0)
        );
        assert_eq!(starboard.peak(5.5, 9.0, |i| starboard.lateral[i]), None);
    }

    #[test]
    fn the_executes_and_the_first_rudder_are_read_from_the_marks() {
        let mark = |time: f64, kind: MarkKind| Mark {
            tick: 0,
            time,
            kind,
        };
        let marks = [
            mark(1.0, MarkKind::Armed),
            mark(2.0, MarkKind::Start { rudder: None }),
            mark(3.0, MarkKind::Start { rudder: Some(-0.3) }),
            mark(4.0, MarkKind::Execute { rudder: 0.3 }),
            mark(6.0, MarkKind::Execute { rudder: -0.3 }),
        ];
        assert_eq!(executes(&marks), [4.0, 6.0]);
        assert!((first_rudder(&marks) + 0.3).abs() < f64::EPSILON);
        assert!((first_rudder(&marks[..2]) - 1.0).abs() < f64::EPSILON);
    }
}

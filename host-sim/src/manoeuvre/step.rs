//! Setpoint step: the autopilot flies; at `start` the operator sends a new setpoint (the
//! components not given stay as they were).
//!
//! Figures per stepped channel (heading, depth), from the true state: step size, overshoot
//! (also in % of the step), rise time (10-90 %), 2 % settling time, steady error (mean over
//! the last 10 s); for depth also the error RMS after settling; then the largest |pitch| and
//! |roll| after the step.

use super::response::{rms, step_response, unwrap};
use super::{Context, Figures, Orders, Pilot};
use crate::input::FileError;
use crate::record::{MarkKind, Record};
use auv_core::math::wrap_pi_f64;
use serde::Deserialize;

/// Settling band: 2 % of the step.
const BAND: f64 = 0.02;
/// Steady-state error: mean over the last 10 s.
const TAIL: f64 = 10.0;

/// `[manoeuvre]` with `kind = "step"` (at least one of `heading_deg`, `depth`, `speed`).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct File {
    /// When the new setpoint is sent, s.
    #[serde(default)]
    pub start: f64,
    /// New heading, degrees.
    pub heading_deg: Option<f64>,
    /// New depth, m.
    pub depth: Option<f64>,
    /// New speed, m/s.
    pub speed: Option<f64>,
}

impl File {
    pub(super) fn check(&self, cx: &mut Context<'_>) -> Result<Step, FileError> {
        let start = cx.start(self.start)?;
        let c = &cx.checker;
        if self.heading_deg.is_none() && self.depth.is_none() && self.speed.is_none() {
            return Err(c.invalid(
                "manoeuvre",
                "kind = \"step\" needs heading_deg, depth or speed",
            ));
        }
        Ok(Step {
            start,
            heading: self
                .heading_deg
                .map(|d| c.finite("manoeuvre.heading_deg", d))
                .transpose()?
                .map(f64::to_radians),
            depth: self
                .depth
                .map(|d| c.non_negative("manoeuvre.depth", d))
                .transpose()?,
            speed: self
                .speed
                .map(|d| c.non_negative("manoeuvre.speed", d))
                .transpose()?,
        })
    }
}

/// A checked setpoint step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Step {
    /// When, s.
    pub start: f64,
    /// New heading, rad.
    pub heading: Option<f64>,
    /// New depth, m.
    pub depth: Option<f64>,
    /// New speed, m/s.
    pub speed: Option<f64>,
}

// The wire is f32 by definition.
#[allow(clippy::cast_possible_truncation)]
fn f32_of(v: f64) -> f32 {
    v as f32
}

impl Step {
    /// At `start`: the setpoint with the stepped components, held from then on.
    pub(super) fn new_setpoint(&self, orders: &mut Orders<'_>) -> Pilot {
        if let Some(h) = self.heading {
            orders.setpoint.heading = f32_of(h);
        }
        if let Some(d) = self.depth {
            orders.setpoint.depth = f32_of(d);
        }
        if let Some(s) = self.speed {
            orders.setpoint.speed = f32_of(s);
        }
        orders.send_setpoint();
        orders.mark(MarkKind::Start { rudder: None });
        Pilot::Holding
    }

    pub(super) fn figures(&self, s: &mut Figures, records: &[Record]) {
        let start = self.start;
        let Some((before, after)) = setpoints(records, start) else {
            s.warn("no setpoint before and after the step");
            return;
        };
        let t: Vec<f64> = records.iter().map(|r| r.time).collect();
        if before.heading.to_bits() != after.heading.to_bits() {
            let psi = unwrap(records.iter().map(|r| r.euler[2]));
            // Compare with the target on the same branch as the unwrapped heading at the step.
            let i = t.iter().position(|x| *x >= start).unwrap_or(0);
            let at_step = psi.get(i).copied().unwrap_or(0.0);
            let from = at_step + wrap_pi_f64(f64::from(before.heading) - at_step);
            let to = from + wrap_pi_f64(f64::from(after.heading) - f64::from(before.heading));
            let deg: Vec<f64> = psi.iter().map(|p| p.to_degrees()).collect();
            if let Some(r) = step_response(
                &t,
                &deg,
                start,
                from.to_degrees(),
                to.to_degrees(),
                BAND,
                TAIL,
            ) {
                s.push(
                    "heading_step_deg",
                    "heading step",
                    Some((to - from).to_degrees()),
                    "deg",
                );
                s.push(
                    "heading_overshoot_deg",
                    "heading overshoot",
                    Some(r.overshoot),
                    "deg",
                );
                s.push(
                    "heading_overshoot_percent",
                    "heading overshoot",
                    Some(r.overshoot_percent),
                    "%",
                );
                s.push(
                    "heading_rise_time_s",
                    "heading rise time (10-90 %)",
                    r.rise_time,
                    "s",
                );
                s.push(
                    "heading_settling_time_s",
                    "heading settling time (2 %)",
                    r.settling_time,
                    "s",
                );
                s.push(
                    "heading_steady_error_deg",
                    "heading steady error (last 10 s)",
                    Some(r.steady_error),
                    "deg",
                );
            }
        }
        if before.depth.to_bits() != after.depth.to_bits() {
            let z: Vec<f64> = records.iter().map(|r| r.position[2]).collect();
            let (from, to) = (f64::from(before.depth), f64::from(after.depth));
            if let Some(r) = step_response(&t, &z, start, from, to, BAND, TAIL) {
                s.push("depth_step_m", "depth step", Some(to - from), "m");
                s.push(
                    "depth_overshoot_m",
                    "depth overshoot",
                    Some(r.overshoot),
                    "m",
                );
                s.push(
                    "depth_overshoot_percent",
                    "depth overshoot",
                    Some(r.overshoot_percent),
                    "%",
                );
                s.push(
                    "depth_rise_time_s",
                    "depth rise time (10-90 %)",
                    r.rise_time,
                    "s",
                );
                s.push(
                    "depth_settling_time_s",
                    "depth settling time (2 %)",
                    r.settling_time,
                    "s",
                );
                s.push(
                    "depth_steady_error_m",
                    "depth steady error (last 10 s)",
                    Some(r.steady_error),
                    "m",
                );
                let settled = r.settling_time.map(|ts| start + ts);
                let after: Vec<f64> = settled
                    .map(|t0| {
                        records
                            .iter()
                            .filter(|x| x.time >= t0)
                            .map(|x| x.position[2] - to)
                            .collect()
                    })
                    .unwrap_or_default();
                s.push(
                    "depth_error_rms_after_settling_m",
                    "depth error RMS after settling",
                    (!after.is_empty()).then(|| rms(after)),
                    "m",
                );
            }
        }
        let pitch_max = records
            .iter()
            .filter(|r| r.time >= start)
            .map(|r| r.euler[1].abs())
            .fold(0.0, f64::max);
        s.push(
            "max_pitch_deg",
            "largest |pitch| after the step",
            Some(pitch_max.to_degrees()),
            "deg",
        );
        let roll_max = records
            .iter()
            .filter(|r| r.time >= start)
            .map(|r| r.euler[0].abs())
            .fold(0.0, f64::max);
        s.push(
            "max_roll_deg",
            "largest |roll| after the step",
            Some(roll_max.to_degrees()),
            "deg",
        );
    }
}

fn setpoints(records: &[Record], start: f64) -> Option<(protocol::Setpoint, protocol::Setpoint)> {
    let before = records
        .iter()
        .rev()
        .find(|r| r.time < start)
        .and_then(|r| r.setpoint)?;
    let after = records
        .iter()
        .find(|r| r.time >= start)
        .and_then(|r| r.setpoint)?;
    Some((before, after))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::link::OperatorCommand;
    use std::f64::consts::TAU;

    const BEFORE: protocol::Setpoint = protocol::Setpoint {
        heading: 3.0,
        depth: 5.0,
        speed: 1.5,
    };

    /// Heading progress of the step at `t` (0 before 10 s, 1 at the target): up 0.11/s to
    /// 1.1 at 20 s, down 0.03/s to 1.01 (from 23 s on).
    fn heading_progress(t: f64) -> f64 {
        match t {
            t if t < 10.0 => 0.0,
            t if t <= 20.0 => 0.11 * (t - 10.0),
            t => (1.1 - 0.03 * (t - 20.0)).max(1.01),
        }
    }

    /// Depth progress: up 0.11/s to 1.1 at 20 s, held to 25 s, then 1.01.
    fn depth_progress(t: f64) -> f64 {
        match t {
            t if t < 10.0 => 0.0,
            t if t <= 20.0 => 0.11 * (t - 10.0),
            t if t < 25.0 => 1.1,
            _ => 1.01,
        }
    }

    /// 0 to 60 s every 0.1 s, the step at 10 s from `BEFORE` to `after`: the heading from 3.0
    /// rad across π by `heading_step` rad (wrapped as measured), the depth from 5 m by
    /// `depth_step` m. Largest |pitch| and |roll| after the step: 0.2 and 0.1 rad (0.5 and
    /// 0.7 before it). Before the step the vehicle turns a full circle to 2.9 rad at the step
    /// (0.1 rad short of the setpoint), so its unwrapped heading there is 2π above the first
    /// one: the target is taken on the branch of the heading at the step.
    fn records(after: protocol::Setpoint, heading_step: f64, depth_step: f64) -> Vec<Record> {
        (0..=600u32)
            .map(|k| {
                let t = f64::from(k) * 0.1;
                let unwrapped = match k {
                    k if k < 100 => 2.9 - TAU * (1.0 - t / 10.0),
                    100 => 2.9,
                    _ => 3.0 + heading_step * heading_progress(t),
                };
                let mut euler = [0.0, 0.0, wrap_pi_f64(unwrapped)];
                match k {
                    20 => euler[0] = -0.7,
                    50 => euler[1] = 0.5,
                    150 => euler[1] = -0.2,
                    300 => euler[0] = 0.1,
                    _ => {}
                }
                Record {
                    tick: k,
                    time: t,
                    position: [0.0, 0.0, 5.0 + depth_step * depth_progress(t)],
                    euler,
                    setpoint: Some(if t < 10.0 { BEFORE } else { after }),
                    ..Record::default()
                }
            })
            .collect()
    }

    fn step() -> Step {
        Step {
            start: 10.0,
            heading: Some(-3.0),
            depth: Some(8.0),
            speed: None,
        }
    }

    fn value(s: &Figures, key: &str) -> Option<f64> {
        s.figures
            .iter()
            .find(|f| f.key == key)
            .and_then(|f| f.value)
    }

    fn assert_figures(s: &Figures, want: &[(&str, f64)]) {
        for &(key, expected) in want {
            let v = value(s, key).unwrap_or(f64::NAN);
            assert!(
                (v - expected).abs() < 1e-6,
                "{key}: {v}, not {expected}; {s:?}"
            );
        }
    }

    #[test]
    fn a_heading_and_depth_step_gives_overshoot_rise_settling_and_steady_error_of_each() {
        // Heading 3.0 → −3.0 rad: a step of 2π − 6 rad = 16.2254° across π, not −343.8°.
        // Both overshoot by 10 %, rise (10 % at 11.0 s, 90 % at 18.2 s) in 7.2 s and end 1 %
        // beyond the target. The heading leaves the 2 % band for the last time at 22.6 s
        // (settled 12.7 s after the step); the depth at 24.9 s (15 s), and then stays 0.03 m
        // deep: its RMS after settling is 0.03 m.
        let after = protocol::Setpoint {
            heading: -3.0,
            depth: 8.0,
            speed: 1.5,
        };
        let size = TAU - 6.0;
        let mut s = Figures::default();
        step().figures(&mut s, &records(after, size, 3.0));
        assert!(s.warnings.is_empty(), "{s:?}");
        let deg = size.to_degrees();
        assert_figures(
            &s,
            &[
                ("heading_step_deg", deg),
                ("heading_overshoot_deg", 0.1 * deg),
                ("heading_overshoot_percent", 10.0),
                ("heading_rise_time_s", 7.2),
                ("heading_settling_time_s", 12.7),
                ("heading_steady_error_deg", 0.01 * deg),
                ("depth_step_m", 3.0),
                ("depth_overshoot_m", 0.3),
                ("depth_overshoot_percent", 10.0),
                ("depth_rise_time_s", 7.2),
                ("depth_settling_time_s", 15.0),
                ("depth_steady_error_m", 0.03),
                ("depth_error_rms_after_settling_m", 0.03),
                ("max_pitch_deg", 0.2f64.to_degrees()),
                ("max_roll_deg", 0.1f64.to_degrees()),
            ],
        );
    }

    #[test]
    fn only_the_stepped_channel_has_figures() {
        // The depth alone changes: no heading figures (and the reverse).
        let depth_only = protocol::Setpoint {
            depth: 8.0,
            ..BEFORE
        };
        let mut s = Figures::default();
        step().figures(&mut s, &records(depth_only, 0.0, 3.0));
        assert!(value(&s, "depth_step_m").is_some(), "{s:?}");
        assert!(
            s.figures.iter().all(|f| !f.key.starts_with("heading")),
            "{s:?}"
        );
        let heading_only = protocol::Setpoint {
            heading: -3.0,
            ..BEFORE
        };
        let mut s = Figures::default();
        step().figures(&mut s, &records(heading_only, TAU - 6.0, 0.0));
        assert!(value(&s, "heading_step_deg").is_some(), "{s:?}");
        assert!(
            s.figures.iter().all(|f| !f.key.starts_with("depth")),
            "{s:?}"
        );
    }

    #[test]
    fn a_depth_that_never_settles_has_no_settling_time_and_no_rms_after_it() {
        // The depth ends 10 % beyond the target, outside the 2 % band.
        let after = protocol::Setpoint {
            depth: 8.0,
            ..BEFORE
        };
        let mut records = records(after, 0.0, 3.0);
        for r in records.iter_mut().filter(|r| r.time >= 25.0) {
            r.position[2] = 8.3;
        }
        let mut s = Figures::default();
        step().figures(&mut s, &records);
        assert_eq!(value(&s, "depth_settling_time_s"), None, "{s:?}");
        assert_eq!(value(&s, "depth_error_rms_after_settling_m"), None, "{s:?}");
        assert!(
            s.figures
                .iter()
                .any(|f| f.key == "depth_error_rms_after_settling_m")
        );
    }

    #[test]
    fn a_run_without_a_setpoint_on_both_sides_of_the_step_is_warned_of() {
        let after = protocol::Setpoint {
            depth: 8.0,
            ..BEFORE
        };
        for cut in [|r: &Record| r.time < 10.0, |r: &Record| r.time >= 10.0] {
            let mut records = records(after, 0.0, 3.0);
            for r in records.iter_mut().filter(|r| cut(r)) {
                r.setpoint = None;
            }
            let mut s = Figures::default();
            step().figures(&mut s, &records);
            assert_eq!(s.warnings, ["no setpoint before and after the step"]);
            assert!(s.figures.is_empty(), "{s:?}");
        }
    }

    #[test]
    fn the_new_setpoint_changes_only_the_stepped_components_and_is_sent_and_marked() {
        let mut setpoint = BEFORE;
        let (mut commands, mut marks) = (Vec::new(), Vec::new());
        let mut orders = Orders {
            tick: 100,
            period: 0.1,
            rpm: 1000.0,
            setpoint: &mut setpoint,
            commands: &mut commands,
            marks: &mut marks,
        };
        let step = Step {
            start: 10.0,
            heading: Some(1.0),
            depth: None,
            speed: Some(2.0),
        };
        assert_eq!(step.new_setpoint(&mut orders), Pilot::Holding);
        let want = protocol::Setpoint {
            heading: 1.0,
            depth: 5.0,
            speed: 2.0,
        };
        assert_eq!(setpoint, want);
        assert_eq!(commands, [OperatorCommand::Setpoint(want)]);
        assert_eq!(marks.len(), 1);
        assert_eq!(
            marks.first().map(|m| m.kind),
            Some(MarkKind::Start { rudder: None })
        );
        // A depth step alone keeps heading and speed.
        let mut setpoint = BEFORE;
        let mut orders = Orders {
            tick: 100,
            period: 0.1,
            rpm: 1000.0,
            setpoint: &mut setpoint,
            commands: &mut commands,
            marks: &mut marks,
        };
        let depth = Step {
            start: 10.0,
            heading: None,
            depth: Some(7.5),
            speed: None,
        };
        depth.new_setpoint(&mut orders);
        assert_eq!(
            setpoint,
            protocol::Setpoint {
                depth: 7.5,
                ..BEFORE
            }
        );
    }
}

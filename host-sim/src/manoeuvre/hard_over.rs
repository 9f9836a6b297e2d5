//! Hard-over to hard-over (seed 000 Fig 1): the rudder to δ at a rate, held until the heading
//! change equals the deflection, then to −δ at the same rate.
//!
//! The operator ramps the ordered rudder by `rate` per second and decides on the measured
//! heading. Figures, from the true track relative to the start (first turn positive): time to
//! the second execute, the yaw-angle and lateral overshoot after it, the largest lateral
//! deviation.

use super::response::{Turn, executes, first_rudder};
use super::{Context, Figures, Orders, Pilot, RpmFile};
use crate::input::FileError;
use crate::record::{Mark, MarkKind, Record};
use auv_core::actuation::allocation::Axis;
use auv_core::math::wrap_pi_f64;
use serde::Deserialize;

/// `[manoeuvre]` with `kind = "hard_over"`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct File {
    /// First rudder, s.
    #[serde(default)]
    pub start: f64,
    /// Shaft speed in Manual mode (default: the initial rpm).
    pub rpm: Option<RpmFile>,
    /// Virtual rudder, degrees (default: the preset's rudder limit).
    pub rudder_deg: Option<f64>,
    /// Rudder rate, degrees/s (default: the preset's rudder rate).
    pub rate_deg_s: Option<f64>,
}

impl File {
    pub(super) fn check(&self, cx: &mut Context<'_>) -> Result<HardOver, FileError> {
        let start = cx.start(self.start)?;
        let rudder = match self.rudder_deg {
            Some(_) => cx.rudder("hard_over", "manoeuvre.rudder_deg", self.rudder_deg)?,
            None => cx.yaw_limit(),
        };
        let rate = match self.rate_deg_s {
            Some(d) => cx.checker.positive("manoeuvre.rate_deg_s", d)?.to_radians(),
            None => f64::from(cx.limits.axis(Axis::Yaw).1.get()),
        };
        Ok(HardOver {
            start,
            rudder,
            rate,
        })
    }
}

/// A checked hard-over manoeuvre.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HardOver {
    /// First rudder, s.
    pub start: f64,
    /// Virtual rudder, rad (sign: README).
    pub rudder: f64,
    /// Rudder rate, rad/s.
    pub rate: f64,
}

/// Where the hard-over is: the rudder ordered so far and the one it ramps toward.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Progress {
    /// Initial heading (measured at the start), rad.
    origin: f64,
    /// Virtual rudder ordered, rad.
    ordered: f64,
    /// Virtual rudder ramped toward, rad.
    target: f64,
    /// After the second execute.
    reversed: bool,
}

impl HardOver {
    /// At `start`, with the measured `heading`: the ramp toward δ begins on the next frame.
    pub(super) fn first_rudder(&self, heading: f64, orders: &mut Orders<'_>) -> Pilot {
        orders.mark(MarkKind::Start {
            rudder: Some(self.rudder),
        });
        Pilot::HardOver(Progress {
            origin: heading,
            ordered: 0.0,
            target: self.rudder,
            reversed: false,
        })
    }

    /// Reverses the target once the heading change equals the deflection, and ramps the
    /// ordered rudder toward the target.
    pub(super) fn fly(
        &self,
        p: &mut Progress,
        frame: &protocol::SensorFrame,
        orders: &mut Orders<'_>,
    ) {
        let heading = f64::from(frame.heading);
        let turned = -p.target.signum() * wrap_pi_f64(heading - p.origin);
        if !p.reversed && p.ordered.to_bits() == p.target.to_bits() && turned >= self.rudder.abs() {
            p.target = -p.target;
            p.reversed = true;
            orders.mark(MarkKind::Execute { rudder: p.target });
        }
        let step = self.rate * orders.period;
        let before = p.ordered;
        p.ordered = if (p.target - p.ordered).abs() <= step {
            p.target
        } else {
            p.ordered + step.copysign(p.target - p.ordered)
        };
        if before.to_bits() != p.ordered.to_bits() {
            orders.rudder(p.ordered);
        }
    }

    pub(super) fn figures(&self, s: &mut Figures, records: &[Record], marks: &[Mark]) {
        let start = self.start;
        let ex = executes(marks);
        let Some(tr) = Turn::new(records, start, first_rudder(marks)) else {
            return;
        };
        let end = tr.t.last().copied().unwrap_or(start) + 1.0;
        let second = ex.first().copied();
        s.push(
            "time_to_second_execute_s",
            "time to second rudder execute",
            second.map(|t| t - start),
            "s",
        );
        let index = |t: f64| tr.t.iter().position(|x| *x >= t);
        let yaw = second.and_then(|t| {
            let i = index(t)?;
            tr.peak(t, end, |j| tr.change[j] - tr.change[i])
        });
        let lateral = second.and_then(|t| {
            let i = index(t)?;
            tr.peak(t, end, |j| tr.lateral[j] - tr.lateral[i])
        });
        s.push(
            "yaw_overshoot_deg",
            "yaw-angle overshoot",
            yaw.map(f64::to_degrees),
            "deg",
        );
        s.push("lateral_overshoot_m", "lateral overshoot", lateral, "m");
        s.push(
            "max_lateral_deviation_m",
            "largest lateral deviation",
            tr.peak(start, end, |j| tr.lateral[j]),
            "m",
        );
        if second.is_none() {
            s.warn("the heading change never reached the rudder deflection: no second execute");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::Surfaces;
    use super::super::value;
    use super::*;
    use crate::link::OperatorCommand;
    use protocol::VirtualAxes;

    /// Flies `hard_over` from heading `origin` over the measured `headings`, one per tick of
    /// 0.1 s; gives the virtual rudder ordered on each tick (`None`: no order) and the marks.
    fn fly(hard_over: &HardOver, origin: f64, headings: &[f32]) -> (Vec<Option<f32>>, Vec<Mark>) {
        let mut setpoint = protocol::Setpoint::default();
        let (mut commands, mut marks) = (Vec::new(), Vec::new());
        let mut orders = Orders {
            tick: 0,
            period: 0.1,
            rpm: 1000.0,
            setpoint: &mut setpoint,
            commands: &mut commands,
            marks: &mut marks,
        };
        let Pilot::HardOver(mut progress) = hard_over.first_rudder(origin, &mut orders) else {
            panic!("a hard-over flies a hard-over");
        };
        let mut ordered = Vec::new();
        for (tick, &heading) in (1..).zip(headings) {
            orders.tick = tick;
            orders.commands.clear();
            let frame = protocol::SensorFrame {
                heading,
                ..protocol::SensorFrame::default()
            };
            hard_over.fly(&mut progress, &frame, &mut orders);
            ordered.push(match orders.commands.as_slice() {
                [] => None,
                [OperatorCommand::Manual(m)] => match m.demand {
                    Surfaces::Axes(VirtualAxes { yaw, .. }) => Some(yaw),
                    other => panic!("{other:?}"),
                },
                other => panic!("{other:?}"),
            });
        }
        (ordered, marks)
    }

    fn assert_orders(got: &[Option<f32>], want: &[Option<f32>]) {
        assert_eq!(got.len(), want.len(), "{got:?}");
        for (g, w) in got.iter().zip(want) {
            match (g, w) {
                (Some(g), Some(w)) => assert!((g - w).abs() < 1e-6, "{got:?} against {want:?}"),
                (None, None) => {}
                _ => panic!("{got:?} against {want:?}"),
            }
        }
    }

    #[test]
    fn the_rudder_ramps_to_hard_over_and_reverses_once_the_heading_has_changed_by_as_much() {
        // δ = 0.25 rad at 1.25 rad/s: 0.125 rad per 0.1 s tick. Positive rudder turns to port:
        // the reversal waits for the rudder to be at δ and the heading 0.25 rad below the
        // start (−0.5 on the first tick is too early, −0.2499 too little), then ramps to −δ
        // and holds; a later heading change (+0.5) reverses nothing.
        let hard_over = HardOver {
            start: 0.0,
            rudder: 0.25,
            rate: 1.25,
        };
        let headings = [-0.5, -0.24, -0.2499, -0.25, -0.5, -0.5, -0.5, -0.5, 0.5];
        let (ordered, marks) = fly(&hard_over, 0.0, &headings);
        assert_orders(
            &ordered,
            &[
                Some(0.125),
                Some(0.25),
                None,
                Some(0.125),
                Some(0.0),
                Some(-0.125),
                Some(-0.25),
                None,
                None,
            ],
        );
        let kinds: Vec<MarkKind> = marks.iter().map(|m| m.kind).collect();
        assert_eq!(
            kinds,
            [
                MarkKind::Start { rudder: Some(0.25) },
                MarkKind::Execute { rudder: -0.25 }
            ]
        );
        // The execute is marked at its tick, 4 ticks of 0.1 s after the start at tick 0.
        assert_eq!(marks.get(1).map(|m| m.tick), Some(4));
        let time = marks.get(1).map_or(f64::NAN, |m| m.time);
        assert!((time - 0.4).abs() < 1e-12, "{time}");
    }

    #[test]
    fn a_starboard_hard_over_ramps_toward_negative_and_waits_for_the_heading_to_rise_across_pi() {
        // Start at 3.0 rad, δ = −0.3 rad (starboard, heading rising) at 0.1 rad per tick:
        // −0.1, −0.2, −0.3. 3.15 rad is measured as 3.15 − 2π, a change of 0.15; 3.35 − 2π is
        // 0.35, past 0.3: back through zero to +0.3 in six ticks.
        let hard_over = HardOver {
            start: 0.0,
            rudder: -0.3,
            rate: 1.0,
        };
        let turn = |h: f64| super::super::f32_of(h - std::f64::consts::TAU);
        let mut headings = vec![3.0, 3.0, 3.0, turn(3.15), turn(3.35)];
        headings.extend([2.0; 7]);
        let (ordered, _) = fly(&hard_over, 3.0, &headings);
        assert_orders(
            &ordered,
            &[
                Some(-0.1),
                Some(-0.2),
                Some(-0.3),
                None,
                Some(-0.2),
                Some(-0.1),
                Some(0.0),
                Some(0.1),
                Some(0.2),
                Some(0.3),
                None,
                None,
            ],
        );
    }

    fn record(time: f64, heading: f64, east: f64) -> Record {
        Record {
            time,
            position: [1.5 * time, east, 10.0],
            euler: [0.0, 0.0, heading],
            ..Record::default()
        }
    }

    /// Port turn (positive rudder) from 10 s: the heading falls 0.02 rad/s to −0.2 rad at the
    /// execute (20 s), 0.01 rad/s on to −0.25 rad at 25 s, back to 0 at 35 s; the track goes to port by
    /// 0.1 m/s to the last record (50 s). Before 10 s: heading 0.3, east 5 (not analysed).
    fn records() -> Vec<Record> {
        (0..=50)
            .map(|k| {
                let t = f64::from(k);
                let heading = match t {
                    t if t < 10.0 => 0.3,
                    t if t <= 20.0 => -0.02 * (t - 10.0),
                    t if t <= 25.0 => -0.2 - 0.01 * (t - 20.0),
                    t if t <= 35.0 => -0.25 + 0.025 * (t - 25.0),
                    _ => 0.0,
                };
                let east = if t < 10.0 { 5.0 } else { -0.1 * (t - 10.0) };
                record(t, heading, east)
            })
            .collect()
    }

    fn marks(execute: bool) -> Vec<Mark> {
        let mut marks = vec![Mark {
            tick: 1000,
            time: 10.0,
            kind: MarkKind::Start { rudder: Some(0.2) },
        }];
        if execute {
            marks.push(Mark {
                tick: 2000,
                time: 20.0,
                kind: MarkKind::Execute { rudder: -0.2 },
            });
        }
        marks
    }

    #[test]
    fn the_overshoots_are_measured_from_the_second_execute_and_the_deviation_from_the_start() {
        let hard_over = HardOver {
            start: 10.0,
            rudder: 0.2,
            rate: 0.1,
        };
        let mut s = Figures::default();
        hard_over.figures(&mut s, &records(), &marks(true));
        assert!(s.warnings.is_empty(), "{s:?}");
        let close = |key: &str, want: f64| {
            let v = value(&s, key).unwrap_or(f64::NAN);
            assert!((v - want).abs() < 1e-9, "{key}: {v}, not {want}");
        };
        close("time_to_second_execute_s", 10.0);
        // Heading change −0.2 at the execute, −0.25 at most after it: 0.05 rad.
        close("yaw_overshoot_deg", 0.05f64.to_degrees());
        // 1 m to port at the execute, 4 m at the last record.
        close("lateral_overshoot_m", 3.0);
        close("max_lateral_deviation_m", 4.0);
    }

    #[test]
    fn a_hard_over_without_a_second_execute_is_warned_of_and_has_no_overshoots() {
        let hard_over = HardOver {
            start: 10.0,
            rudder: 0.2,
            rate: 0.1,
        };
        let mut s = Figures::default();
        hard_over.figures(&mut s, &records(), &marks(false));
        assert_eq!(value(&s, "time_to_second_execute_s"), None);
        assert_eq!(value(&s, "yaw_overshoot_deg"), None);
        assert_eq!(value(&s, "lateral_overshoot_m"), None);
        assert!((value(&s, "max_lateral_deviation_m").unwrap_or(0.0) - 4.0).abs() < 1e-9);
        assert_eq!(
            s.warnings,
            ["the heading change never reached the rudder deflection: no second execute"]
        );
        // No record from the start: no figures at all.
        let mut s = Figures::default();
        hard_over.figures(&mut s, &records()[..10], &marks(true));
        assert_eq!(s, Figures::default());
    }

    #[test]
    fn an_unset_rudder_and_rate_are_the_presets_and_given_ones_are_in_radians() {
        let hard_over = |table: &str| match super::super::load(table) {
            Ok(super::super::Manoeuvre::HardOver(h)) => h,
            other => panic!("{other:?}"),
        };
        let (limit, rate) = super::super::remus_rudder();
        let unset = hard_over("kind = \"hard_over\"\nstart = 2.0");
        assert_eq!(
            unset,
            HardOver {
                start: 2.0,
                rudder: limit,
                rate
            }
        );
        let given = hard_over("kind = \"hard_over\"\nrudder_deg = -5.0\nrate_deg_s = 4.0");
        assert!(
            (given.rudder + 5f64.to_radians()).abs() < 1e-12,
            "{given:?}"
        );
        assert!((given.rate - 4f64.to_radians()).abs() < 1e-12, "{given:?}");
    }
}

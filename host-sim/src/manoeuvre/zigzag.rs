//! Zig-zag: rudder ±δ, reversed each time the heading has changed by ψ_c from the initial
//! heading in the direction of the turn (10/10, 20/20, ...).
//!
//! The operator decides on the measured heading of the sensor frame. Figures, from the true
//! heading change ψ − ψ0 (first turn positive): time to the first execute, first and second
//! overshoot angles (how far the heading goes beyond ψ_c after an execute, before the next),
//! period (execute 1 to 3).

use super::response::{Turn, executes, first_rudder};
use super::{Context, Figures, Orders, Pilot, RpmFile};
use crate::input::FileError;
use crate::record::{Mark, MarkKind, Record};
use auv_core::math::wrap_pi_f64;
use serde::Deserialize;

/// `[manoeuvre]` with `kind = "zigzag"`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct File {
    /// First rudder, s.
    #[serde(default)]
    pub start: f64,
    /// Shaft speed in Manual mode (default: the initial rpm).
    pub rpm: Option<RpmFile>,
    /// Virtual rudder of the first leg, degrees (README: > 0 turns to port); required.
    pub rudder_deg: Option<f64>,
    /// Heading change at which the rudder is reversed, degrees (default: the rudder angle,
    /// e.g. 20/20).
    pub heading_change_deg: Option<f64>,
}

impl File {
    pub(super) fn check(&self, cx: &mut Context<'_>) -> Result<ZigZag, FileError> {
        let start = cx.start(self.start)?;
        let rudder = cx.rudder("zigzag", "manoeuvre.rudder_deg", self.rudder_deg)?;
        let heading_change = match self.heading_change_deg {
            Some(d) => cx
                .checker
                .positive("manoeuvre.heading_change_deg", d)?
                .to_radians(),
            None => rudder.abs(),
        };
        Ok(ZigZag {
            start,
            rudder,
            heading_change,
        })
    }
}

/// A checked zig-zag.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ZigZag {
    /// First rudder, s.
    pub start: f64,
    /// Virtual rudder of the first leg, rad (sign: README).
    pub rudder: f64,
    /// Heading change that triggers a reversal, rad (> 0).
    pub heading_change: f64,
}

/// A zig-zag leg: the rudder held, and the heading the changes are measured from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Leg {
    /// Initial heading (measured at the start), rad.
    origin: f64,
    /// Virtual rudder of this leg, rad.
    rudder: f64,
}

impl ZigZag {
    /// At `start`, with the measured `heading`: the first leg's rudder.
    pub(super) fn first_leg(&self, heading: f64, orders: &mut Orders<'_>) -> Pilot {
        orders.rudder(self.rudder);
        orders.mark(MarkKind::Start {
            rudder: Some(self.rudder),
        });
        Pilot::ZigZag(Leg {
            origin: heading,
            rudder: self.rudder,
        })
    }

    /// Reverses the rudder when the leg's heading change is reached.
    pub(super) fn fly(
        &self,
        leg: &mut Leg,
        frame: &protocol::SensorFrame,
        orders: &mut Orders<'_>,
    ) {
        let heading = f64::from(frame.heading);
        // README: positive rudder turns to port (heading decreasing).
        let turned = -leg.rudder.signum() * wrap_pi_f64(heading - leg.origin);
        if turned >= self.heading_change {
            leg.rudder = -leg.rudder;
            orders.mark(MarkKind::Execute { rudder: leg.rudder });
            orders.rudder(leg.rudder);
        }
    }

    pub(super) fn figures(&self, s: &mut Figures, records: &[Record], marks: &[Mark]) {
        let (start, heading_change) = (self.start, self.heading_change);
        let ex = executes(marks);
        let Some(tr) = Turn::new(records, start, first_rudder(marks)) else {
            return;
        };
        let end = tr.t.last().copied().unwrap_or(start) + 1.0;
        let at = |i: usize| ex.get(i).copied();
        s.push(
            "time_to_first_execute_s",
            "time to first execute",
            at(0).map(|t| t - start),
            "s",
        );
        // Overshoot after execute k: the heading keeps going beyond the execute heading, first
        // in the first turn's direction (k = 0), then in the opposite one (k = 1), until the
        // next execute.
        let over = |k: usize| -> Option<f64> {
            let a = at(k)?;
            let b = at(k + 1).unwrap_or(end);
            let dir = if k.is_multiple_of(2) { 1.0 } else { -1.0 };
            tr.peak(a, b, |i| dir * tr.change[i] - heading_change)
                .map(f64::to_degrees)
        };
        s.push(
            "first_overshoot_deg",
            "first overshoot angle",
            over(0),
            "deg",
        );
        s.push(
            "second_overshoot_deg",
            "second overshoot angle",
            over(1),
            "deg",
        );
        s.push(
            "period_s",
            "period (execute 1 to 3)",
            at(2).zip(at(0)).map(|(b, a)| b - a),
            "s",
        );
        s.push("executes", "rudder executes", Some(ex.len() as f64), "");
        if ex.len() < 3 {
            s.warn(format!(
                "only {} rudder executes: the run ends before a full zig-zag period",
                ex.len()
            ));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::value;
    use super::super::{Surfaces, f32_of};
    use super::*;
    use crate::link::OperatorCommand;
    use protocol::VirtualAxes;

    /// Flies `zigzag` over the measured `headings`, one per tick from the first leg (ordered
    /// at heading `origin`); gives the virtual rudder ordered on each tick (`None`: no order).
    fn fly(zigzag: &ZigZag, origin: f64, headings: &[f32]) -> Vec<Option<f32>> {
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
        let Pilot::ZigZag(mut leg) = zigzag.first_leg(origin, &mut orders) else {
            panic!("a zig-zag flies zig-zag legs");
        };
        let mut ordered = Vec::new();
        for (tick, &heading) in (1..).zip(headings) {
            orders.tick = tick;
            orders.commands.clear();
            let frame = protocol::SensorFrame {
                heading,
                ..protocol::SensorFrame::default()
            };
            zigzag.fly(&mut leg, &frame, &mut orders);
            ordered.push(match orders.commands.as_slice() {
                [] => None,
                [OperatorCommand::Manual(m)] => match m.demand {
                    Surfaces::Axes(VirtualAxes { yaw, .. }) => Some(yaw),
                    other => panic!("{other:?}"),
                },
                other => panic!("{other:?}"),
            });
            // One start mark, then one execute mark per reversal.
            assert_eq!(orders.marks.len(), 1 + ordered.iter().flatten().count());
        }
        ordered
    }

    #[test]
    fn the_rudder_reverses_when_the_heading_has_changed_by_the_trigger_each_way() {
        // Positive rudder turns to port: the first leg waits for the heading to fall by 0.25
        // rad from the start, the second for it to rise 0.25 rad above the start.
        let zigzag = ZigZag {
            start: 0.0,
            rudder: 0.35,
            heading_change: 0.25,
        };
        let headings = [-0.1, 0.3, -0.25, -0.3, 0.2, 0.25, 0.3, -0.24, -0.25];
        assert_eq!(
            fly(&zigzag, 0.0, &headings),
            [
                None,
                None,
                Some(-0.35),
                None,
                None,
                Some(0.35),
                None,
                None,
                Some(-0.35)
            ]
        );
    }

    #[test]
    fn a_starboard_first_leg_waits_for_the_heading_to_rise() {
        let zigzag = ZigZag {
            start: 0.0,
            rudder: -0.2,
            heading_change: 0.2,
        };
        let headings = [-0.3, 0.1, 0.2, -0.1, -0.2];
        assert_eq!(
            fly(&zigzag, 0.0, &headings),
            [None, None, Some(0.2), None, Some(-0.2)]
        );
    }

    #[test]
    fn the_heading_change_is_measured_from_the_start_heading_across_pi() {
        // Start at 3.0 rad, starboard first (heading rises): 3.2 rad is measured as
        // 3.2 - 2π; the change is 0.2 rad all the same.
        let zigzag = ZigZag {
            start: 0.0,
            rudder: -0.2,
            heading_change: 0.2,
        };
        let wrapped = f32_of(3.2 - std::f64::consts::TAU);
        let headings = [3.1, wrapped, 2.9, 2.8];
        assert_eq!(
            fly(&zigzag, 3.0, &headings),
            [None, Some(0.2), None, Some(-0.2)]
        );
    }

    /// Records every 1 s to 60 s: heading 1.0 rad, then from the start at 10 s a heading
    /// change (first turn positive: a port turn, the heading falling) through `knots`
    /// (time, change), linear in between, held after the last.
    fn records(knots: &[(f64, f64)]) -> Vec<Record> {
        let change = |t: f64| {
            let mut c = 0.0;
            for pair in knots.windows(2) {
                if let [(t0, c0), (t1, c1)] = pair {
                    if t >= *t0 && t <= *t1 {
                        c = c0 + (c1 - c0) * (t - t0) / (t1 - t0);
                    } else if t > *t1 {
                        c = *c1;
                    }
                }
            }
            c
        };
        (0..=60u32)
            .map(|k| {
                let t = f64::from(k);
                Record {
                    time: t,
                    euler: [0.0, 0.0, 1.0 - change(t)],
                    ..Record::default()
                }
            })
            .collect()
    }

    fn marks(executes: &[f64]) -> Vec<Mark> {
        let start = Mark {
            tick: 1000,
            time: 10.0,
            kind: MarkKind::Start { rudder: Some(0.35) },
        };
        let executes = executes.iter().map(|&time| Mark {
            tick: 0,
            time,
            kind: MarkKind::Execute { rudder: 0.0 },
        });
        std::iter::once(start).chain(executes).collect()
    }

    const ZIGZAG: ZigZag = ZigZag {
        start: 10.0,
        rudder: 0.35,
        heading_change: 0.35,
    };

    #[test]
    fn the_overshoots_are_the_heading_beyond_the_trigger_after_each_execute() {
        // 20/20: executes at 17 s (change 0.35), 30 s (−0.35) and 43 s; the change peaks at
        // 0.45 (20 s) and −0.5 (33 s): overshoots 0.1 and 0.15 rad; period 43 − 17 = 26 s.
        let knots = [
            (10.0, 0.0),
            (17.0, 0.35),
            (20.0, 0.45),
            (30.0, -0.35),
            (33.0, -0.5),
            (43.0, 0.35),
            (46.0, 0.4),
            (60.0, 0.0),
        ];
        let mut s = Figures::default();
        ZIGZAG.figures(&mut s, &records(&knots), &marks(&[17.0, 30.0, 43.0]));
        let close = |key: &str, want: f64| {
            let v = value(&s, key).unwrap_or(f64::NAN);
            assert!((v - want).abs() < 1e-9, "{key}: {v}, not {want}");
        };
        close("time_to_first_execute_s", 7.0);
        close("first_overshoot_deg", 0.1f64.to_degrees());
        close("second_overshoot_deg", 0.15f64.to_degrees());
        close("period_s", 26.0);
        close("executes", 3.0);
        assert!(s.warnings.is_empty(), "{s:?}");
    }

    #[test]
    fn with_two_executes_the_second_overshoot_runs_to_the_last_record_and_is_warned_of() {
        // The change falls on to −0.6 at the last record (60 s): second overshoot 0.25 rad.
        let knots = [(10.0, 0.0), (17.0, 0.35), (20.0, 0.45), (60.0, -0.6)];
        let mut s = Figures::default();
        ZIGZAG.figures(&mut s, &records(&knots), &marks(&[17.0, 30.0]));
        let second = value(&s, "second_overshoot_deg").unwrap_or(f64::NAN);
        assert!((second - 0.25f64.to_degrees()).abs() < 1e-9, "{second}");
        assert_eq!(value(&s, "period_s"), None);
        assert_eq!(
            s.warnings,
            ["only 2 rudder executes: the run ends before a full zig-zag period"]
        );
    }
}

//! Dieudonné spiral: each rudder of a sequence held until the yaw rate is steady.
//!
//! A step ends once it has been held `min_hold` and the mean measured yaw rate over the last
//! `window` differs from the window before by less than the tolerance, or at `max_hold`
//! (marked not steady). Figures, from the operator's marks: the steady yaw rate per rudder
//! step, the number of steps and of steady ones, the largest hysteresis (two visits of the
//! same rudder) and the yaw rate left at zero rudder.

use super::{Context, Figures, Orders, Pilot, RpmFile, SpiralPoint};
use crate::input::FileError;
use crate::record::{Mark, MarkKind};
use serde::Deserialize;

/// `[manoeuvre]` with `kind = "spiral"`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct File {
    /// First step, s.
    #[serde(default)]
    pub start: f64,
    /// Shaft speed in Manual mode (default: the initial rpm).
    pub rpm: Option<RpmFile>,
    /// The rudder sequence, degrees; required.
    pub rudder_steps_deg: Option<Vec<f64>>,
    /// Least time on each step, s (default 30).
    pub min_hold: Option<f64>,
    /// Most time on each step, s (default 120).
    pub max_hold: Option<f64>,
    /// Steady when the mean yaw rate over two consecutive windows differs by less than this,
    /// degrees/s (default 0.05).
    pub steady_tolerance_deg_s: Option<f64>,
    /// Averaging window, s (default 5).
    pub window: Option<f64>,
}

impl File {
    pub(super) fn check(&self, cx: &mut Context<'_>) -> Result<Spiral, FileError> {
        let start = cx.start(self.start)?;
        let c = &cx.checker;
        let yaw_limit = cx.yaw_limit();
        let field = "manoeuvre.rudder_steps_deg";
        let list = self
            .rudder_steps_deg
            .as_ref()
            .ok_or_else(|| c.invalid(field, "required for kind = \"spiral\""))?;
        if list.is_empty() {
            return Err(c.invalid(field, "needs at least one step"));
        }
        let mut steps = Vec::with_capacity(list.len());
        for &d in list {
            let r = c.finite(field, d)?.to_radians();
            if r.abs() > yaw_limit * (1.0 + 1e-6) {
                return Err(c.invalid(
                    field,
                    format!(
                        "{d}° is beyond the preset's rudder range ±{:.2}°",
                        yaw_limit.to_degrees()
                    ),
                ));
            }
            steps.push(r.clamp(-yaw_limit, yaw_limit));
        }
        let min_hold = c.positive("manoeuvre.min_hold", self.min_hold.unwrap_or(30.0))?;
        let max_hold = c.positive("manoeuvre.max_hold", self.max_hold.unwrap_or(120.0))?;
        if max_hold < min_hold {
            return Err(c.invalid("manoeuvre.max_hold", "must be ≥ min_hold"));
        }
        let window = c.positive("manoeuvre.window", self.window.unwrap_or(5.0))?;
        if 2.0 * window > min_hold {
            return Err(c.invalid("manoeuvre.window", "two windows must fit in min_hold"));
        }
        let tolerance = c
            .positive(
                "manoeuvre.steady_tolerance_deg_s",
                self.steady_tolerance_deg_s.unwrap_or(0.05),
            )?
            .to_radians();
        Ok(Spiral {
            start,
            steps,
            min_hold,
            max_hold,
            tolerance,
            window,
        })
    }
}

/// A checked spiral.
#[derive(Clone, Debug, PartialEq)]
pub struct Spiral {
    /// First step, s.
    pub start: f64,
    /// Virtual rudder sequence, rad (at least one).
    pub steps: Vec<f64>,
    /// Least hold per step, s.
    pub min_hold: f64,
    /// Most hold per step, s.
    pub max_hold: f64,
    /// Steadiness tolerance on the windowed mean yaw rate, rad/s.
    pub tolerance: f64,
    /// Averaging window, s.
    pub window: f64,
}

/// The step being held: its index, its first tick and the yaw rates measured since.
#[derive(Clone, Debug, PartialEq)]
pub struct Progress {
    index: usize,
    since: u32,
    rates: Vec<f64>,
}

impl Spiral {
    /// At `start`: the first step's rudder.
    pub(super) fn first_step(&self, orders: &mut Orders<'_>) -> Pilot {
        let first = self.steps.first().copied().unwrap_or(0.0);
        orders.rudder(first);
        orders.mark(MarkKind::Start {
            rudder: Some(first),
        });
        Pilot::Spiral(Progress {
            index: 0,
            since: orders.tick,
            rates: Vec::new(),
        })
    }

    /// Holds the step until it is steady (or held `max_hold`), then orders the next; true
    /// once the last step has ended.
    pub(super) fn fly(
        &self,
        p: &mut Progress,
        frame: &protocol::SensorFrame,
        orders: &mut Orders<'_>,
    ) -> bool {
        let tick = orders.tick;
        let period = orders.period;
        p.rates.push(f64::from(frame.yaw_rate));
        let held = f64::from(tick - p.since) * period;
        // Window length in samples (rounded; ≥ 1).
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let w = ((self.window / period).round() as usize).max(1);
        let mut change = None;
        if held >= self.min_hold && p.rates.len() >= 2 * w {
            let n = p.rates.len();
            let mean = |s: &[f64]| s.iter().sum::<f64>() / s.len() as f64;
            let last = mean(&p.rates[n - w..]);
            let before = mean(&p.rates[n - 2 * w..n - w]);
            let steady = (last - before).abs() < self.tolerance;
            if steady || held >= self.max_hold {
                let rudder = self.steps.get(p.index).copied().unwrap_or(0.0);
                orders.mark(MarkKind::SpiralStep {
                    rudder,
                    yaw_rate: last,
                    steady,
                });
                p.index += 1;
                p.since = tick;
                p.rates.clear();
                change = self.steps.get(p.index).copied();
            }
        }
        if let Some(r) = change {
            orders.rudder(r);
        }
        p.index >= self.steps.len()
    }
}

/// The spiral's figures from the operator's step marks.
pub(super) fn figures(s: &mut Figures, marks: &[Mark]) {
    for m in marks {
        if let MarkKind::SpiralStep {
            rudder,
            yaw_rate,
            steady,
        } = m.kind
        {
            s.spiral.push(SpiralPoint {
                rudder_deg: rudder.to_degrees(),
                yaw_rate_deg_s: yaw_rate.to_degrees(),
                steady,
            });
        }
    }
    // Hysteresis: the largest difference between two visits of the same rudder angle.
    let mut loop_width: Option<f64> = None;
    for (i, a) in s.spiral.iter().enumerate() {
        for b in s.spiral.iter().skip(i + 1) {
            if (a.rudder_deg - b.rudder_deg).abs() < 1e-6 {
                let d = (a.yaw_rate_deg_s - b.yaw_rate_deg_s).abs();
                loop_width = Some(loop_width.map_or(d, |w| w.max(d)));
            }
        }
    }
    let steady = s.spiral.iter().filter(|p| p.steady).count();
    s.push(
        "spiral_steps",
        "spiral steps completed",
        Some(s.spiral.len() as f64),
        "",
    );
    s.push(
        "spiral_steps_steady",
        "steps that reached steady yaw",
        Some(steady as f64),
        "",
    );
    s.push(
        "spiral_hysteresis_deg_s",
        "largest yaw-rate hysteresis",
        loop_width,
        "deg/s",
    );
    let near_zero = s
        .spiral
        .iter()
        .filter(|p| p.rudder_deg.abs() < 1e-6)
        .map(|p| p.yaw_rate_deg_s.abs())
        .fold(None, |m: Option<f64>, v| Some(m.map_or(v, |m| m.max(v))));
    s.push(
        "spiral_yaw_rate_at_zero_rudder_deg_s",
        "|yaw rate| at zero rudder (memory)",
        near_zero,
        "deg/s",
    );
}

#[cfg(test)]
mod tests {
    use super::super::value;
    use super::*;
    use crate::link::OperatorCommand;
    use protocol::VirtualAxes;

    /// What one tick of the operator did.
    #[derive(Debug, PartialEq)]
    struct Tick {
        /// The rudder ordered (`None`: no order).
        rudder: Option<f32>,
        /// The step mark left, as (rudder, yaw rate, steady).
        step: Option<(f64, f64, bool)>,
        /// The spiral has ended.
        done: bool,
    }

    /// Flies `spiral` from tick 0 over the measured yaw `rates`, one per tick of 0.1 s.
    fn fly(spiral: &Spiral, rates: &[f32]) -> (Option<f32>, Vec<Tick>) {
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
        let Pilot::Spiral(mut progress) = spiral.first_step(&mut orders) else {
            panic!("a spiral flies spiral steps");
        };
        let rudder = |commands: &[OperatorCommand]| match commands {
            [] => None,
            [OperatorCommand::Manual(m)] => match m.demand {
                super::super::Surfaces::Axes(VirtualAxes { yaw, .. }) => Some(yaw),
                other => panic!("{other:?}"),
            },
            other => panic!("{other:?}"),
        };
        let first = rudder(orders.commands);
        assert_eq!(
            orders.marks.first().map(|m| m.kind),
            Some(MarkKind::Start {
                rudder: spiral.steps.first().copied()
            })
        );
        let mut ticks = Vec::new();
        for (tick, &yaw_rate) in (1..).zip(rates) {
            orders.tick = tick;
            orders.commands.clear();
            orders.marks.clear();
            let frame = protocol::SensorFrame {
                yaw_rate,
                ..protocol::SensorFrame::default()
            };
            let done = spiral.fly(&mut progress, &frame, &mut orders);
            let step = match orders.marks.as_slice() {
                [] => None,
                [
                    Mark {
                        kind:
                            MarkKind::SpiralStep {
                                rudder,
                                yaw_rate,
                                steady,
                            },
                        ..
                    },
                ] => Some((*rudder, *yaw_rate, *steady)),
                other => panic!("{other:?}"),
            };
            ticks.push(Tick {
                rudder: rudder(orders.commands),
                step,
                done,
            });
        }
        (first, ticks)
    }

    #[test]
    fn each_step_is_held_until_steady_or_max_hold_and_then_the_next_is_ordered() {
        // Window 0.3 s (3 samples), min hold 1 s, max hold 2 s. Step 1 (0.1 rad) is steady
        // from the start but held to 1 s (tick 10); step 2 (−0.1 rad) never steadies (the
        // rate ramps 0.1 per tick) and ends at 2 s (tick 30), not steady, its rate the mean
        // of the last window (1.8, 1.9, 2.0); then the spiral is done.
        let spiral = Spiral {
            start: 0.0,
            steps: vec![0.1, -0.1],
            min_hold: 1.0,
            max_hold: 2.0,
            tolerance: 0.01,
            window: 0.3,
        };
        let mut rates = vec![0.5f32; 10];
        rates.extend((1..=21u8).map(|k| 0.1 * f32::from(k)));
        let (first, ticks) = fly(&spiral, &rates);
        assert_eq!(first, Some(0.1));
        let steps: Vec<(usize, (f64, f64, bool))> = (1..)
            .zip(&ticks)
            .filter_map(|(tick, t)| t.step.map(|s| (tick, s)))
            .collect();
        assert_eq!(steps.len(), 2, "{steps:?}");
        let [(t1, (r1, w1, s1)), (t2, (r2, w2, s2))] = [steps[0], steps[1]];
        assert_eq!((t1, r1, s1), (10, 0.1, true));
        assert!((w1 - 0.5).abs() < 1e-9);
        assert_eq!((t2, r2, s2), (30, -0.1, false));
        assert!((w2 - 1.9).abs() < 1e-6, "{w2}");
        let orders: Vec<(usize, f32)> = (1..)
            .zip(&ticks)
            .filter_map(|(tick, t)| t.rudder.map(|r| (tick, r)))
            .collect();
        assert_eq!(orders, [(10, -0.1)]);
        let done: Vec<bool> = ticks.iter().map(|t| t.done).collect();
        assert!(
            done[..29].iter().all(|d| !d) && done[29..].iter().all(|d| *d),
            "{done:?}"
        );
    }

    #[test]
    fn a_window_rounded_past_min_hold_is_waited_for() {
        // Window 0.25 s is 3 samples of 0.1 s: two windows need 6 samples, more than the
        // 0.5 s min hold gives; the steady step ends at tick 6, not 5.
        let spiral = Spiral {
            start: 0.0,
            steps: vec![0.1],
            min_hold: 0.5,
            max_hold: 10.0,
            tolerance: 0.01,
            window: 0.25,
        };
        let (_, ticks) = fly(&spiral, &[0.2; 8]);
        let ended: Vec<usize> = (1..)
            .zip(&ticks)
            .filter_map(|(tick, t)| t.step.map(|_| tick))
            .collect();
        assert_eq!(ended, [6]);
    }

    #[test]
    fn a_change_of_exactly_the_tolerance_is_not_yet_steady() {
        // One-sample windows: 1.0 then 1.5 rad/s differ by the tolerance 0.5 (not steady);
        // 1.5 and 1.5 are steady, at tick 3.
        let spiral = Spiral {
            start: 0.0,
            steps: vec![0.1],
            min_hold: 0.2,
            max_hold: 10.0,
            tolerance: 0.5,
            window: 0.1,
        };
        let (_, ticks) = fly(&spiral, &[1.0, 1.5, 1.5, 1.5]);
        let ended: Vec<usize> = (1..)
            .zip(&ticks)
            .filter_map(|(tick, t)| t.step.map(|_| tick))
            .collect();
        assert_eq!(ended, [3]);
    }

    fn step(rudder: f64, yaw_rate: f64, steady: bool) -> Mark {
        Mark {
            tick: 0,
            time: 0.0,
            kind: MarkKind::SpiralStep {
                rudder,
                yaw_rate,
                steady,
            },
        }
    }

    #[test]
    fn the_figures_count_the_steps_and_measure_hysteresis_and_the_rate_at_zero_rudder() {
        // Rudder 0.1 visited at 0.5 and 0.45 rad/s (0.05 apart), zero rudder at 0.02 and
        // −0.08 (0.1 apart: the hysteresis); one step not steady.
        let marks = [
            Mark {
                tick: 0,
                time: 0.0,
                kind: MarkKind::Armed,
            },
            step(0.1, 0.5, true),
            step(0.0, 0.02, true),
            step(-0.1, -0.5, false),
            step(0.0, -0.08, true),
            step(0.1, 0.45, true),
        ];
        let mut s = Figures::default();
        figures(&mut s, &marks);
        assert_eq!(s.spiral.len(), 5);
        assert_eq!(
            s.spiral.get(2),
            Some(&SpiralPoint {
                rudder_deg: (-0.1f64).to_degrees(),
                yaw_rate_deg_s: (-0.5f64).to_degrees(),
                steady: false,
            })
        );
        assert_eq!(value(&s, "spiral_steps"), Some(5.0));
        assert_eq!(value(&s, "spiral_steps_steady"), Some(4.0));
        let hysteresis = value(&s, "spiral_hysteresis_deg_s").unwrap_or(f64::NAN);
        assert!(
            (hysteresis - 0.1f64.to_degrees()).abs() < 1e-9,
            "{hysteresis}"
        );
        let at_zero = value(&s, "spiral_yaw_rate_at_zero_rudder_deg_s").unwrap_or(f64::NAN);
        assert!((at_zero - 0.08f64.to_degrees()).abs() < 1e-9, "{at_zero}");
    }

    #[test]
    fn without_repeated_or_zero_rudders_there_is_no_hysteresis_nor_rate_at_zero() {
        let mut s = Figures::default();
        figures(&mut s, &[step(0.1, 0.5, true), step(-0.1, -0.5, true)]);
        assert_eq!(value(&s, "spiral_steps"), Some(2.0));
        assert_eq!(value(&s, "spiral_hysteresis_deg_s"), None);
        assert_eq!(value(&s, "spiral_yaw_rate_at_zero_rudder_deg_s"), None);
    }

    #[test]
    fn unset_holds_window_and_tolerance_take_their_defaults_and_steps_are_in_radians() {
        let spiral = match super::super::load("kind = \"spiral\"\nrudder_steps_deg = [5.0, -10.0]")
        {
            Ok(super::super::Manoeuvre::Spiral(s)) => s,
            other => panic!("{other:?}"),
        };
        let want = Spiral {
            start: 0.0,
            steps: vec![5f64.to_radians(), (-10f64).to_radians()],
            min_hold: 30.0,
            max_hold: 120.0,
            tolerance: 0.05f64.to_radians(),
            window: 5.0,
        };
        assert_eq!(spiral, want);
    }

    #[test]
    fn a_spiral_with_holds_or_windows_that_do_not_fit_is_refused() {
        let error = |extra: &str| {
            let table = format!("kind = \"spiral\"\nrudder_steps_deg = [5.0]\n{extra}");
            match super::super::load(&table) {
                Err(e) => e.to_string(),
                Ok(m) => panic!("{extra}: accepted as {m:?}"),
            }
        };
        assert!(error("min_hold = 40.0\nmax_hold = 39.0").contains("manoeuvre.max_hold"));
        assert!(error("min_hold = 10.0\nwindow = 5.5").contains("manoeuvre.window"));
        let empty = super::super::load("kind = \"spiral\"\nrudder_steps_deg = []");
        assert!(
            empty
                .as_ref()
                .is_err_and(|e| e.to_string().contains("at least one step")),
            "{empty:?}"
        );
        // A step beyond the preset's rudder range (REMUS 100: its virtual yaw limit).
        let (limit, _) = super::super::remus_rudder();
        let beyond = format!("rudder_steps_deg = [{}]", 1.5 * limit.to_degrees());
        let table = format!("kind = \"spiral\"\n{beyond}");
        let refused = super::super::load(&table);
        assert!(
            refused
                .as_ref()
                .is_err_and(|e| e.to_string().contains("rudder range")),
            "{refused:?}"
        );
        // At the limit (as written in degrees, to its last bit or not): accepted, clamped.
        let table = format!(
            "kind = \"spiral\"\nrudder_steps_deg = [{}]",
            limit.to_degrees()
        );
        match super::super::load(&table) {
            Ok(super::super::Manoeuvre::Spiral(s)) => {
                assert!(s.steps.iter().all(|r| r.abs() <= limit), "{s:?}");
            }
            other => panic!("{other:?}"),
        }
        // At the limits: max_hold = min_hold and two windows filling min_hold are accepted.
        let table = "kind = \"spiral\"\nrudder_steps_deg = [5.0]\nmin_hold = 10.0\nmax_hold = 10.0\nwindow = 5.0";
        assert!(super::super::load(table).is_ok());
    }
}

//! The summary of a run: the scenario, the flight computer, and the figures of its manoeuvre.
//!
//! Each manoeuvre kind computes its own figures ([`crate::manoeuvre`], which documents them);
//! [`summarize`] puts them under the run's header and adds what every run can go wrong by
//! (faults latched at the end, the surface broken, never armed).

pub use crate::manoeuvre::response;
pub use crate::manoeuvre::{Figure, SpiralPoint};

use crate::runner::{MarkKind, RunOutput};
use crate::scenario::Scenario;
use serde::Serialize;

/// What a run showed.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// Scenario title.
    pub name: String,
    /// Scenario file.
    pub scenario: String,
    /// Vehicle name.
    pub vehicle: String,
    /// Preset.
    pub preset: String,
    /// Flight computer.
    pub link: String,
    /// Manoeuvre kind.
    pub manoeuvre: String,
    /// Simulated time, s.
    pub duration_s: f64,
    /// Control ticks.
    pub ticks: u32,
    /// The figures.
    pub figures: Vec<Figure>,
    /// Spiral steps (spiral only).
    pub spiral: Vec<SpiralPoint>,
    /// Things a reader should know (faults latched, unfinished manoeuvre, ...).
    pub warnings: Vec<String>,
}

impl Summary {
    /// The value of figure `key`.
    pub fn get(&self, key: &str) -> Option<f64> {
        self.figures
            .iter()
            .find(|f| f.key == key)
            .and_then(|f| f.value)
    }

    /// The summary as an aligned text table.
    pub fn table(&self) -> String {
        let mut s = format!(
            "{}\n  {} | preset {} | {}\n",
            self.name, self.vehicle, self.preset, self.link
        );
        let width = self
            .figures
            .iter()
            .map(|f| f.label.chars().count())
            .max()
            .unwrap_or(0);
        for f in &self.figures {
            let v = f
                .value
                .map_or_else(|| "n/a".to_owned(), |v| format!("{v:.3}"));
            s.push_str(&format!("  {:<width$}  {:>10} {}\n", f.label, v, f.unit));
        }
        if !self.spiral.is_empty() {
            s.push_str("  spiral: rudder deg -> steady yaw rate deg/s\n");
            for p in &self.spiral {
                s.push_str(&format!(
                    "    {:>7.2} -> {:>8.3}{}\n",
                    p.rudder_deg,
                    p.yaw_rate_deg_s,
                    if p.steady {
                        ""
                    } else {
                        "  (not steady at max_hold)"
                    }
                ));
            }
        }
        for w in &self.warnings {
            s.push_str(&format!("  warning: {w}\n"));
        }
        s
    }
}

/// The summary of `run` of `scenario`.
pub fn summarize(scenario: &Scenario, run: &RunOutput) -> Summary {
    let mut s = Summary {
        name: scenario.name.clone(),
        scenario: scenario.path.display().to_string(),
        vehicle: scenario.vehicle.name.clone(),
        preset: scenario.preset.name().to_owned(),
        link: run.link.clone(),
        manoeuvre: scenario.manoeuvre.kind().to_owned(),
        duration_s: scenario.duration(),
        ticks: scenario.ticks,
        figures: Vec::new(),
        spiral: Vec::new(),
        warnings: Vec::new(),
    };
    let r = &run.records;
    let figures = scenario.manoeuvre.figures(r, &run.marks);
    s.figures = figures.figures;
    s.spiral = figures.spiral;
    s.warnings = scenario.warnings.clone();
    if run.stride > 1 {
        s.warnings.push(format!(
            "{} ticks are more than the {} kept in memory: the figures and plots are read \
             from one tick in {} and the last (the log has every tick)",
            scenario.ticks,
            r.len(),
            run.stride
        ));
    }
    s.warnings.extend(figures.warnings);
    if let Some(last) = r.last() {
        if last.faults != 0 {
            s.warnings.push(format!(
                "faults latched at the end: {:#06x} (mode {:?})",
                last.faults, last.mode
            ));
        }
        let depth_min = r
            .iter()
            .map(|x| x.position[2])
            .fold(f64::INFINITY, f64::min);
        if depth_min < 0.0 {
            s.warnings.push(format!("the vehicle broke the surface (least depth {depth_min:.2} m): the plant does not model broaching"));
        }
    }
    if !run.marks.iter().any(|m| m.kind == MarkKind::Armed) {
        s.warnings
            .push("the flight computer never armed".to_owned());
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn figure(key: &str, label: &str, value: Option<f64>, unit: &str) -> Figure {
        Figure {
            key: key.to_owned(),
            label: label.to_owned(),
            value,
            unit: unit.to_owned(),
        }
    }

    #[test]
    fn the_table_aligns_labels_shows_missing_values_spiral_steps_and_warnings() {
        let summary = Summary {
            name: "REMUS spiral".to_owned(),
            scenario: "scenarios/x.toml".to_owned(),
            vehicle: "REMUS 100".to_owned(),
            preset: "remus".to_owned(),
            link: "in-process".to_owned(),
            manoeuvre: "spiral".to_owned(),
            duration_s: 10.0,
            ticks: 1000,
            figures: vec![
                figure("steady_radius_m", "steady radius", Some(8.0), "m"),
                figure("settling_time_s", "settling", None, "s"),
            ],
            spiral: vec![
                SpiralPoint {
                    rudder_deg: -5.0,
                    yaw_rate_deg_s: 3.25,
                    steady: true,
                },
                SpiralPoint {
                    rudder_deg: 10.5,
                    yaw_rate_deg_s: -7.125,
                    steady: false,
                },
            ],
            warnings: vec!["the flight computer never armed".to_owned()],
        };
        // Labels padded to the longest (13), values right-aligned in 10, spiral steps in 7.2
        // and 8.3.
        let expected = [
            "REMUS spiral",
            "  REMUS 100 | preset remus | in-process",
            "  steady radius       8.000 m",
            "  settling              n/a s",
            "  spiral: rudder deg -> steady yaw rate deg/s",
            "      -5.00 ->    3.250",
            "      10.50 ->   -7.125  (not steady at max_hold)",
            "  warning: the flight computer never armed",
            "",
        ]
        .join("\n");
        assert_eq!(summary.table(), expected);
        assert_eq!(summary.get("steady_radius_m"), Some(8.0));
        assert_eq!(summary.get("settling_time_s"), None);
        assert_eq!(summary.get("unknown"), None);
    }

    #[test]
    fn the_run_warnings_say_what_a_reader_should_know_and_only_then() {
        use crate::record::{Mark, Record};
        let scenario =
            crate::manoeuvre::test_scenario("kind = \"depth_keeping\"").expect("a scenario");
        let record = |depth: f64, faults: u16| Record {
            time: 10.0,
            position: [0.0, 0.0, depth],
            faults,
            setpoint: Some(protocol::Setpoint {
                heading: 0.0,
                depth: 10.0,
                speed: 1.5,
            }),
            ..Record::default()
        };
        let armed = Mark {
            tick: 3,
            time: 0.03,
            kind: MarkKind::Armed,
        };
        // Armed, every tick kept, no fault, at the surface (depth 0, not above it): nothing.
        let quiet = RunOutput {
            records: vec![record(0.0, 0)],
            stride: 1,
            marks: vec![armed],
            ..RunOutput::default()
        };
        let warnings = summarize(&scenario, &quiet).warnings;
        assert!(warnings.is_empty(), "{warnings:?}");
        // Never armed, one tick in 2 kept, a fault latched, 0.5 m above the surface.
        let loud = RunOutput {
            records: vec![record(-0.5, 0x0004)],
            stride: 2,
            marks: Vec::new(),
            ..RunOutput::default()
        };
        let warnings = summarize(&scenario, &loud).warnings;
        let has = |text: &str| warnings.iter().any(|w| w.contains(text));
        assert!(has("read from one tick in 2"), "{warnings:?}");
        assert!(has("faults latched at the end: 0x0004"), "{warnings:?}");
        assert!(
            has("broke the surface (least depth -0.50 m)"),
            "{warnings:?}"
        );
        assert!(has("the flight computer never armed"), "{warnings:?}");
    }
}

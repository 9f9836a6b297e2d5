//! What the figure of each manoeuvre holds, and that its font can draw all of it.

use super::spec::Panel;
use super::{Figure, Panels, Standard, font};
use crate::analysis::Summary;
use crate::manoeuvre::SpiralPoint;
use crate::record::{Mark, MarkKind, Record};
use crate::scenario::Scenario;
use std::path::Path;

fn records(n: u32, yaw_rate: f64) -> Vec<Record> {
    (0..n)
        .map(|tick| {
            let time = f64::from(tick) * 0.1;
            let mut r = Record {
                tick,
                time,
                position: [time, 0.0, 10.0],
                euler: [0.0, 0.0, yaw_rate * time],
                mode: if tick < 3 {
                    protocol::Mode::Idle
                } else {
                    protocol::Mode::Manual
                },
                setpoint: Some(protocol::Setpoint::default()),
                ..Record::default()
            };
            r.velocity[5] = yaw_rate;
            r.command.rpm = if tick < 3 { 0.0 } else { 750.0 };
            r.rpm = 750.0;
            r.virtual_command = [0.01, 0.02, if time < 5.0 { 0.1 } else { -0.1 }];
            r
        })
        .collect()
}

fn marks() -> Vec<Mark> {
    let mark = |time: f64, kind| Mark {
        tick: 0,
        time,
        kind,
    };
    vec![
        mark(0.5, MarkKind::Armed),
        mark(1.0, MarkKind::Start { rudder: Some(0.1) }),
        mark(5.0, MarkKind::Execute { rudder: -0.1 }),
        mark(9.0, MarkKind::Execute { rudder: 0.1 }),
        mark(
            9.5,
            MarkKind::SpiralStep {
                rudder: 0.1,
                yaw_rate: 0.1,
                steady: false,
            },
        ),
    ]
}

fn summary(scenario: &Scenario) -> Summary {
    Summary {
        name: scenario.name.clone(),
        scenario: String::new(),
        vehicle: String::new(),
        preset: String::new(),
        link: String::new(),
        manoeuvre: String::new(),
        duration_s: 10.0,
        ticks: 100,
        figures: Vec::new(),
        spiral: [(10.0, -2.0, true), (0.0, 0.0, true), (10.0, -2.1, false)]
            .map(|(rudder_deg, yaw_rate_deg_s, steady)| SpiralPoint {
                rudder_deg,
                yaw_rate_deg_s,
                steady,
            })
            .to_vec(),
        warnings: Vec::new(),
    }
}

fn shipped() -> Vec<Scenario> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
        .iter()
        .map(|p| Scenario::from_file(p).unwrap())
        .collect()
}

fn figure(scenario: &Scenario) -> Figure {
    Figure::of(scenario, &marks(), &summary(scenario))
}

#[test]
fn every_title_and_legend_of_every_shipped_scenario_is_in_the_embedded_font() {
    let scenarios = shipped();
    assert!(scenarios.len() >= 10);
    for s in &scenarios {
        let f = figure(s);
        let panels = Panels::new(&records(100, 0.5), &f);
        let texts = std::iter::once(f.title.as_str()).chain(panels.all().flat_map(Panel::texts));
        for text in texts {
            assert_eq!(font::missing(text), [], "{:?} in {}", text, s.name);
        }
    }
    assert!(scenarios.iter().any(|s| s.name.contains('é')));
}

fn find(scenarios: &[Scenario], kind: fn(&Standard) -> bool) -> &Scenario {
    scenarios
        .iter()
        .find(|s| kind(&figure(s).standard))
        .unwrap()
}

#[test]
fn the_zig_zag_overlays_heading_and_rudder_with_the_execute_lines() {
    let scenarios = shipped();
    let zigzag = find(&scenarios, |s| matches!(s, Standard::ZigZag { .. }));
    let mut f = figure(zigzag);
    let Standard::ZigZag { start, .. } = f.standard else {
        unreachable!()
    };
    for m in &mut f.marks {
        m.time += start;
    }
    let panels = Panels::new(&records(400, 0.05), &f);
    let p = panels.standard.unwrap();
    let labels: Vec<&str> = p.lines.iter().map(|l| l.label.as_str()).collect();
    assert_eq!(labels, ["heading change ψ − ψ0", "rudder δr"]);
    let executes: Vec<f64> = p
        .rules
        .iter()
        .filter(|r| r.vertical)
        .map(|r| r.at)
        .collect();
    assert_eq!(executes, [start + 5.0, start + 9.0]);
    assert_eq!(p.rules.iter().filter(|r| !r.vertical).count(), 2, "±ψc");
}

#[test]
fn the_spiral_plots_yaw_rate_against_rudder_one_marker_per_step() {
    let scenarios = shipped();
    let spiral = find(&scenarios, |s| matches!(s, Standard::Spiral { .. }));
    let panels = Panels::new(&records(100, 0.5), &figure(spiral));
    let p = panels.standard.unwrap();
    let at: Vec<(f64, f64)> = p.markers.iter().map(|m| m.at).collect();
    assert_eq!(at, [(10.0, -2.0), (0.0, 0.0), (10.0, -2.1)]);
    assert_eq!(p.x_label, "rudder δr (deg)");
    // The return branch is ringed, the unsteady step labelled.
    assert!(p.markers[0].filled && !p.markers[2].filled);
    assert_eq!(p.markers[2].label.as_deref(), Some("not steady"));
}

#[test]
fn a_heading_that_turns_many_times_is_drawn_wrapped() {
    let scenarios = shipped();
    let f = figure(&scenarios[0]);
    // 0.5 rad/s for 100 s: about 8 turns.
    let panels = Panels::new(&records(1000, 0.5), &f);
    let heading = &panels.history[0];
    assert_eq!(heading.title, "heading (wrapped)");
    let finite = heading.lines[0].points.iter().filter(|p| p.1.is_finite());
    assert!(finite.clone().all(|p| (0.0..360.0).contains(&p.1)));
    assert!(
        heading.lines[0].points.iter().any(|p| p.1.is_nan()),
        "broken at the wraps"
    );
    let calm = Panels::new(&records(1000, 0.001), &f);
    assert_eq!(calm.history[0].title, "heading");
}

#[test]
fn the_commanded_rpm_leaves_out_the_idle_ticks() {
    let scenarios = shipped();
    let panels = Panels::new(&records(100, 0.0), &figure(&scenarios[0]));
    let rpm = panels
        .history
        .iter()
        .find(|p| p.title == "propeller")
        .unwrap();
    let commanded = rpm.lines.iter().find(|l| l.label == "commanded").unwrap();
    assert_eq!(commanded.points.len(), 97);
    assert!(commanded.points.iter().all(|p| (p.1 - 750.0).abs() < 1e-9));
}

#[test]
fn the_waves_plot_shows_the_wave_surface_above_the_depth() {
    let scenarios = shipped();
    let waves = scenarios
        .iter()
        .find(|s| !s.environment.waves.components.is_empty())
        .unwrap();
    let depth = |s: &Scenario| {
        let panels = Panels::new(&records(100, 0.0), &figure(s));
        panels
            .history
            .into_iter()
            .find(|p| p.title == "depth")
            .unwrap()
    };
    let p = depth(waves);
    let surface = p
        .lines
        .iter()
        .find(|l| l.label.starts_with("wave surface"))
        .unwrap();
    assert!(
        surface.points.iter().any(|q| q.1.abs() > 0.01),
        "the sea moves"
    );
    assert!(
        p.rules.iter().any(|r| !r.vertical && r.at == 0.0),
        "calm surface"
    );
    let calm = scenarios
        .iter()
        .find(|s| s.environment.waves.components.is_empty())
        .unwrap();
    assert!(
        depth(calm)
            .lines
            .iter()
            .all(|l| !l.label.starts_with("wave"))
    );
}

#[test]
fn each_fin_has_its_own_colour_apart_from_the_commands() {
    let scenarios = shipped();
    for s in &scenarios {
        let panels = Panels::new(&records(10, 0.0), &figure(s));
        let colours: Vec<_> = panels.history[6..]
            .iter()
            .flat_map(|p| p.lines.iter().map(|l| l.color))
            .collect();
        for (i, c) in colours.iter().enumerate() {
            assert!(!colours[..i].contains(c), "{} reuses a colour", s.name);
        }
    }
}

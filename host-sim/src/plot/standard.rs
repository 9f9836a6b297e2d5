//! The plot each manoeuvre's standard shows (ITTC 7.5-04-02-01, full-scale manoeuvring
//! trials; the same plots serve model and simulated trials), drawn beside the track:
//!
//! - turning circle: the track, with the points where the heading has changed by 90°
//!   (advance, transfer) and 180° (tactical diameter) marked;
//! - zig-zag and hard-over: heading change ψ − ψ0 and rudder δr on one time axis, the
//!   execute instants as vertical lines and the check heading ±ψc (zig-zag) or ±δ
//!   (hard-over) as horizontal ones, the first turn positive;
//! - spiral: steady yaw rate r against rudder δr (the r–δ curve), steps joined in the
//!   order flown so a hysteresis loop shows, unsteady steps hollow;
//! - steps, depth keeping, open loop: no standard plot; the track only.

use super::spec::{GREY, Marker, PALETTE, Panel, Stroke};
use super::{Figure, Standard};
use crate::manoeuvre::SpiralPoint;
use crate::manoeuvre::response::{Turn, executes, first_rudder};
use crate::record::Record;

/// The track (north up, east right, equal scales), start and end marked.
pub fn track(records: &[Record], figure: &Figure) -> Panel {
    let points: Vec<(f64, f64)> = records
        .iter()
        .map(|r| (r.position[1], r.position[0]))
        .collect();
    let mut p = Panel {
        title: "track".to_owned(),
        x_label: "east (m)".to_owned(),
        y_label: "north (m)".to_owned(),
        min_span: 1.0,
        equal_scales: true,
        ..Panel::default()
    };
    p.line("track", &points, PALETTE[0], Stroke::Solid);
    let mark = |at, label: &str, color| Marker {
        at,
        label: Some(label.to_owned()),
        color,
        filled: true,
        radius: 5,
    };
    p.markers
        .extend(points.first().map(|&a| mark(a, "start", PALETTE[2])));
    p.markers
        .extend(points.last().map(|&a| mark(a, "end", PALETTE[1])));
    if let Standard::TurningCircle { start } = figure.standard {
        turning_marks(&mut p, records, figure, start);
    }
    p
}

fn turning_marks(p: &mut Panel, records: &[Record], figure: &Figure, start: f64) {
    let Some(turn) = Turn::new(records, start, first_rudder(&figure.marks)) else {
        return;
    };
    let offset = records.len() - turn.t.len();
    let value = |key: &str| {
        figure
            .figure(key)
            .map_or("—".to_owned(), |v| format!("{v:.1} m"))
    };
    let labels = [
        (
            90.0_f64,
            format!(
                "90°: advance {}, transfer {}",
                value("advance_m"),
                value("transfer_m")
            ),
        ),
        (
            180.0,
            format!("180°: tactical diameter {}", value("tactical_diameter_m")),
        ),
    ];
    for (angle, label) in labels {
        let at = turn.change.iter().position(|c| *c >= angle.to_radians());
        if let Some(r) = at.and_then(|i| records.get(offset + i)) {
            p.markers.push(Marker {
                at: (r.position[1], r.position[0]),
                label: Some(label),
                color: PALETTE[3],
                filled: true,
                radius: 5,
            });
        }
    }
}

/// After the last execute, the overlay shows this many times the time from the start to it.
pub const AFTER_LAST_EXECUTE: f64 = 4.0;
/// The overlay ends at this execute (the first four legs, where the overshoots are read).
pub const LAST_EXECUTE_SHOWN: usize = 5;

/// Heading change and rudder on one time axis, executes and check lines drawn, up to the
/// [`LAST_EXECUTE_SHOWN`]-th execute, or [`AFTER_LAST_EXECUTE`] × (last execute − start)
/// after the last one when there are fewer.
fn overlay(
    records: &[Record],
    figure: &Figure,
    start: f64,
    check: f64,
    check_label: &str,
) -> Panel {
    let first = first_rudder(&figure.marks);
    let mut executes = executes(&figure.marks);
    let end = match executes.get(LAST_EXECUTE_SHOWN - 1) {
        Some(&t) => t,
        None => executes
            .last()
            .map_or(f64::INFINITY, |&t| t + AFTER_LAST_EXECUTE * (t - start)),
    };
    executes.retain(|&t| t <= end);
    let shown = records
        .iter()
        .position(|r| r.time > end)
        .unwrap_or(records.len());
    let records = records.get(..shown).unwrap_or(records);
    let mut p = Panel::history("heading and rudder (first turn +)", "deg", 2.0);
    if let Some(turn) = Turn::new(records, start, first) {
        let change: Vec<(f64, f64)> = turn
            .t
            .iter()
            .zip(&turn.change)
            .map(|(&t, &c)| (t, c.to_degrees()))
            .collect();
        p.line("heading change ψ − ψ0", &change, PALETTE[0], Stroke::Solid);
    }
    let sign = first.signum();
    let rudder: Vec<(f64, f64)> = records
        .iter()
        .map(|r| (r.time, sign * f64::from(r.virtual_command[2]).to_degrees()))
        .collect();
    p.line("rudder δr", &rudder, PALETTE[1], Stroke::Dashed);
    let check = check.to_degrees();
    p.rule(check, false, Some(format!("+{check_label}")), GREY);
    p.rule(-check, false, Some(format!("−{check_label}")), GREY);
    // Every execute drawn; the first two (which the overshoot angles follow) labelled.
    for (n, t) in executes.into_iter().enumerate() {
        p.rule(
            t,
            true,
            (n < 2).then(|| format!("execute {}", n + 1)),
            PALETTE[2],
        );
    }
    p.keys.push(("⋮ executes".to_owned(), PALETTE[2]));
    p
}

fn spiral(points: &[SpiralPoint]) -> Panel {
    let mut p = Panel {
        title: format!(
            "spiral: steady yaw rate against rudder ({} steps)",
            points.len()
        ),
        x_label: "rudder δr (deg)".to_owned(),
        y_label: "yaw rate r (deg/s)".to_owned(),
        min_span: 0.5,
        ..Panel::default()
    };
    let curve: Vec<(f64, f64)> = points
        .iter()
        .map(|s| (s.rudder_deg, s.yaw_rate_deg_s))
        .collect();
    p.line("in the order flown", &curve, PALETTE[0], Stroke::Dotted);
    // The branch a step is on: the way δ went to reach it (the first step: the way it goes
    // next). Rings round the return branch, so a step flown twice shows both.
    let decreasing = |i: usize| {
        let (a, b) = if i == 0 { (0, 1) } else { (i - 1, i) };
        match (points.get(a), points.get(b)) {
            (Some(a), Some(b)) => b.rudder_deg < a.rudder_deg,
            _ => true,
        }
    };
    let first = decreasing(0);
    p.markers.extend(points.iter().enumerate().map(|(i, s)| {
        let down = decreasing(i);
        Marker {
            at: (s.rudder_deg, s.yaw_rate_deg_s),
            label: (!s.steady).then(|| "not steady".to_owned()),
            color: if down { PALETTE[0] } else { PALETTE[3] },
            filled: down == first,
            radius: if down == first { 4 } else { 8 },
        }
    }));
    p.rule(0.0, false, None, GREY);
    p.rule(0.0, true, None, GREY);
    let (a, b) = if first {
        ("decreasing", "increasing")
    } else {
        ("increasing", "decreasing")
    };
    let (ca, cb) = if first {
        (PALETTE[0], PALETTE[3])
    } else {
        (PALETTE[3], PALETTE[0])
    };
    p.keys.push((format!("● δ {a} (first branch)"), ca));
    p.keys.push((format!("○ δ {b} (return branch)"), cb));
    p
}

/// The manoeuvre's own plot, if its standard has one besides the track.
pub fn panel(records: &[Record], figure: &Figure) -> Option<Panel> {
    match &figure.standard {
        Standard::Track | Standard::TurningCircle { .. } => None,
        Standard::ZigZag {
            start,
            heading_change,
        } => Some(overlay(records, figure, *start, *heading_change, "ψc")),
        Standard::HardOver { start, rudder } => {
            Some(overlay(records, figure, *start, *rudder, "δ"))
        }
        Standard::Spiral { points } => Some(spiral(points)),
    }
}

//! The time histories beside the manoeuvre's own plot: heading, yaw rate, depth (with the
//! wave surface), attitude, speed, propeller, the virtual surface commands and each fin.

use super::Figure;
use super::spec::{GREY, Line, PALETTE, Panel, Stroke};
use crate::manoeuvre::response::unwrap;
use crate::record::Record;

/// A heading that turns through more than this is drawn wrapped (0–360°), deg.
pub const WRAP_SPAN_DEG: f64 = 360.0;

fn series(records: &[Record], f: impl Fn(&Record) -> f64) -> Vec<(f64, f64)> {
    records.iter().map(|r| (r.time, f(r))).collect()
}

fn optional(records: &[Record], f: impl Fn(&Record) -> Option<f64>) -> Vec<(f64, f64)> {
    records
        .iter()
        .filter_map(|r| f(r).map(|v| (r.time, v)))
        .collect()
}

/// `line` wrapped to [0, 360), broken (a NaN point) where it jumps across 0/360.
fn wrap(mut line: Line) -> Line {
    let mut out = Vec::with_capacity(line.points.len() + 16);
    let mut last: Option<f64> = None;
    for &(t, v) in &line.points {
        let w = v.rem_euclid(360.0);
        if last.is_some_and(|l| (w - l).abs() > 180.0) {
            out.push((t, f64::NAN));
        }
        out.push((t, w));
        last = Some(w);
    }
    line.points = out;
    line
}

fn heading(records: &[Record]) -> Panel {
    let psi: Vec<f64> = unwrap(records.iter().map(|r| r.euler[2]))
        .into_iter()
        .map(f64::to_degrees)
        .collect();
    let points: Vec<(f64, f64)> = records
        .iter()
        .map(|r| r.time)
        .zip(psi.iter().copied())
        .collect();
    // The setpoint on the branch of the unwrapped heading.
    let setpoint: Vec<(f64, f64)> = records
        .iter()
        .zip(&psi)
        .filter_map(|(r, &p)| {
            let s = f64::from(r.setpoint?.heading).to_degrees();
            Some((r.time, p + (s - p + 180.0).rem_euclid(360.0) - 180.0))
        })
        .collect();
    let (lo, hi) = psi
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let turns = hi - lo > WRAP_SPAN_DEG;
    let title = if turns {
        "heading (wrapped)"
    } else {
        "heading"
    };
    let mut p = Panel::history(title, "deg", 2.0);
    let measured = Line::new("ψ", &points, PALETTE[0], Stroke::Solid);
    let ordered = (!setpoint.is_empty())
        .then(|| Line::new("setpoint", &setpoint, PALETTE[1], Stroke::Dashed));
    if turns {
        p.lines.push(wrap(measured));
        p.lines.extend(ordered.map(wrap));
    } else {
        p.lines.push(measured);
        p.lines.extend(ordered);
    }
    p
}

fn depth(records: &[Record], figure: &Figure) -> Panel {
    let mut p = Panel::history("depth", "m (down)", 0.5);
    p.y_down = true;
    p.line(
        "depth",
        &series(records, |r| r.position[2]),
        PALETTE[0],
        Stroke::Solid,
    );
    let sp = optional(records, |r| r.setpoint.map(|s| f64::from(s.depth)));
    if !sp.is_empty() {
        p.line("setpoint", &sp, PALETTE[1], Stroke::Dashed);
    }
    if !figure.waves.components.is_empty() {
        // ζ is up; on a depth axis the crest (ζ > 0) is above the calm surface.
        let zeta = series(records, |r| {
            -figure.waves.elevation(r.position[0], r.position[1], r.time)
        });
        p.line(
            "wave surface above the vehicle",
            &zeta,
            PALETTE[7],
            Stroke::Solid,
        );
        p.rule(0.0, false, None, GREY);
        p.keys.push(("⋯ calm surface at 0".to_owned(), GREY));
    }
    p
}

fn commands(records: &[Record]) -> Panel {
    let mut p = Panel::history("virtual surface commands", "deg", 1.0);
    let axis = |k: usize| {
        series(records, move |r| {
            f64::from(r.virtual_command[k]).to_degrees()
        })
    };
    p.line("δr rudder", &axis(2), PALETTE[0], Stroke::Solid);
    p.line("δs stern plane", &axis(1), PALETTE[1], Stroke::Solid);
    let aileron = axis(0);
    // Drawn where the tail rolls at all (more than 0.01°).
    if aileron.iter().any(|v| v.1.abs() > 0.01) {
        p.line("δa aileron", &aileron, PALETTE[2], Stroke::Solid);
    }
    p
}

fn fins(records: &[Record], figure: &Figure) -> Panel {
    let mut p = Panel::history("fin angles (actual)", "deg", 1.0);
    let strokes = [Stroke::Solid, Stroke::Dashed, Stroke::Dotted];
    let present = figure
        .surfaces
        .iter()
        .enumerate()
        .filter_map(|(k, n)| Some((k, n.as_ref()?)));
    for (n, (k, name)) in present.enumerate() {
        let v = series(records, |r| {
            r.surfaces.get(k).copied().unwrap_or(0.0).to_degrees()
        });
        let color = PALETTE[(3 + n) % PALETTE.len()];
        p.line(name, &v, color, strokes[n % strokes.len()]);
    }
    p
}

/// The eight time-history panels, in reading order (left to right, top to bottom).
pub fn panels(records: &[Record], figure: &Figure) -> Vec<Panel> {
    let deg = f64::to_degrees;
    let mut yaw = Panel::history("yaw rate", "deg/s", 0.5);
    yaw.line(
        "r",
        &series(records, |r| deg(r.velocity[5])),
        PALETTE[0],
        Stroke::Solid,
    );
    let mut attitude = Panel::history("pitch and roll", "deg", 1.0);
    attitude.line(
        "pitch θ",
        &series(records, |r| deg(r.euler[1])),
        PALETTE[0],
        Stroke::Solid,
    );
    attitude.line(
        "roll φ",
        &series(records, |r| deg(r.euler[0])),
        PALETTE[1],
        Stroke::Solid,
    );
    let mut speed = Panel::history("speed", "m/s", 0.1);
    speed.line(
        "through water",
        &series(records, Record::speed),
        PALETTE[0],
        Stroke::Solid,
    );
    let sp = optional(records, |r| r.setpoint.map(|s| f64::from(s.speed)));
    if !sp.is_empty() {
        speed.line("setpoint", &sp, PALETTE[1], Stroke::Dashed);
    }
    let mut rpm = Panel::history("propeller", "rpm", 10.0);
    rpm.line(
        "shaft",
        &series(records, |r| r.rpm),
        PALETTE[0],
        Stroke::Solid,
    );
    // An idle node commands nothing: its zero is not an order and is not drawn.
    let ordered = optional(records, |r| {
        (r.mode != protocol::Mode::Idle).then_some(f64::from(r.command.rpm))
    });
    rpm.line("commanded", &ordered, PALETTE[1], Stroke::Dashed);
    vec![
        heading(records),
        yaw,
        depth(records, figure),
        attitude,
        speed,
        rpm,
        commands(records),
        fins(records, figure),
    ]
}

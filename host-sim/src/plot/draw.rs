//! Draws a [`Panel`] on any plotters backend: a header row with the title and the legend
//! (never over the data), then the chart with its lines, rules and markers.

use super::font::{FAMILY, drawable};
use super::spec::{Line, Panel, Stroke};
use plotters::coord::Shift;
use plotters::prelude::*;

type Result<T> = std::result::Result<T, String>;

fn err<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

const TITLE: u32 = 16;
const LEGEND: u32 = 12;
const ROW: u32 = 20;
const SAMPLE: i32 = 22;

/// Tick labels without trailing zeros ("20", "0.25").
pub(crate) fn tick(v: &f64) -> String {
    let s = format!("{v:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_owned()
    } else {
        s.to_owned()
    }
}

/// Lowest and highest finite value, padded; at least `min_span` wide.
fn span(values: impl Iterator<Item = f64>, pad: f64, min_span: f64) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let mid = 0.5 * (lo + hi);
    let width = (hi - lo).max(min_span) * (1.0 + 2.0 * pad);
    (mid - 0.5 * width, mid + 0.5 * width)
}

fn stroke_segments(l: &Line) -> impl Iterator<Item = Vec<(f64, f64)>> + '_ {
    l.points
        .split(|p| !p.1.is_finite() || !p.0.is_finite())
        .filter(|s| !s.is_empty())
        .map(<[(f64, f64)]>::to_vec)
}

/// True when the line turns back on itself at more than a fifth of its points (noise, or
/// a min/max envelope): drawn one pixel wide, as a thicker stroke draws it as an outline.
fn noisy(l: &Line) -> bool {
    let turns = l
        .points
        .windows(3)
        .filter(|w| match w {
            [a, b, c] => (b.1 - a.1) * (c.1 - b.1) < 0.0,
            _ => false,
        })
        .count();
    turns * 5 > l.points.len()
}

/// Legend entries: (sample line, text, colour); a key has no sample.
fn entries(p: &Panel) -> Vec<(Option<Stroke>, String, RGBColor)> {
    let lines = p
        .lines
        .iter()
        .map(|l| (Some(l.stroke), drawable(&l.label).into_owned(), l.color));
    let keys = p
        .keys
        .iter()
        .map(|k| (None, drawable(&k.0).into_owned(), k.1));
    lines.chain(keys).collect()
}

fn sample<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (x, y): (i32, i32),
    stroke: Stroke,
    color: RGBColor,
) -> Result<()> {
    let (on, off) = match stroke {
        Stroke::Solid => (SAMPLE, 0),
        Stroke::Dashed => (6, 4),
        Stroke::Dotted => (2, 3),
    };
    let mut a = x;
    while a < x + SAMPLE {
        let b = (a + on).min(x + SAMPLE);
        area.draw(&PathElement::new(
            vec![(a, y), (b, y)],
            color.stroke_width(2),
        ))
        .map_err(err)?;
        a = b + off.max(1);
    }
    Ok(())
}

/// Title and legend, wrapped into as many rows as they need; returns the rows used.
fn header<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, p: &Panel, dry: bool) -> Result<u32> {
    let (w, _) = area.dim_in_pixel();
    let width = i32::try_from(w).unwrap_or(i32::MAX);
    let title_font = (FAMILY, TITLE).into_font();
    let legend_font = (FAMILY, LEGEND).into_font();
    let title = drawable(&p.title);
    let (tw, _) = area
        .estimate_text_size(&title, &title_font.clone().into())
        .map_err(err)?;
    if !dry {
        area.draw(&Text::new(
            title.as_ref(),
            (56, 2),
            title_font.color(&BLACK),
        ))
        .map_err(err)?;
    }
    let (mut x, mut row) = (56 + i32::try_from(tw).unwrap_or(0) + 18, 0_u32);
    for (stroke, text, color) in entries(p) {
        let (lw, _) = area
            .estimate_text_size(&text, &legend_font.clone().into())
            .map_err(err)?;
        let need = i32::try_from(lw).unwrap_or(0) + if stroke.is_some() { SAMPLE + 6 } else { 0 };
        if x + need > width - 8 && x > 56 {
            row += 1;
            x = 56;
        }
        let y = i32::try_from(row * ROW).unwrap_or(0) + 4;
        if !dry {
            let mut tx = x;
            if let Some(s) = stroke {
                sample(area, (x, y + 7), s, color)?;
                tx += SAMPLE + 6;
            }
            let style = legend_font.color(if stroke.is_some() { &BLACK } else { &color });
            area.draw(&Text::new(text.as_str(), (tx, y), style))
                .map_err(err)?;
        }
        x += need + 14;
    }
    Ok(row + 1)
}

/// The x and y ranges: every line, marker and rule inside.
fn ranges(p: &Panel) -> ((f64, f64), (f64, f64)) {
    let xs = p.lines.iter().flat_map(|l| l.points.iter().map(|q| q.0));
    let xs = xs.chain(p.markers.iter().map(|m| m.at.0));
    let ys = p.lines.iter().flat_map(|l| l.points.iter().map(|q| q.1));
    let ys = ys.chain(p.markers.iter().map(|m| m.at.1));
    let rules = |vertical: bool| {
        p.rules
            .iter()
            .filter(move |r| r.vertical == vertical)
            .map(|r| r.at)
    };
    let x_pad = if p.x_label == "time (s)" { 0.0 } else { 0.06 };
    let x = span(xs.chain(rules(true)), x_pad, p.min_span.max(1e-6));
    let y = span(ys.chain(rules(false)), 0.08, p.min_span);
    (x, y)
}

/// Widens the shorter of the two ranges so one unit is as long on both axes.
fn equalise(x: (f64, f64), y: (f64, f64), (w, h): (u32, u32)) -> ((f64, f64), (f64, f64)) {
    let (pw, ph) = (
        f64::from(w.saturating_sub(70).max(1)),
        f64::from(h.saturating_sub(50).max(1)),
    );
    let per_px = ((x.1 - x.0) / pw).max((y.1 - y.0) / ph);
    let (xm, ym) = (0.5 * (x.0 + x.1), 0.5 * (y.0 + y.1));
    (
        (xm - 0.5 * per_px * pw, xm + 0.5 * per_px * pw),
        (ym - 0.5 * per_px * ph, ym + 0.5 * per_px * ph),
    )
}

/// Draws `p` on `area`.
pub fn panel<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, p: &Panel) -> Result<()> {
    let rows = header(area, p, true)?;
    let (top, body) = area.split_vertically(rows * ROW + 6);
    header(&top, p, false)?;
    let ((x0, x1), (y0, y1)) = {
        let (x, y) = ranges(p);
        if p.equal_scales {
            equalise(x, y, body.dim_in_pixel())
        } else {
            (x, y)
        }
    };
    let y_range = if p.y_down { y1..y0 } else { y0..y1 };
    let mut chart = ChartBuilder::on(&body)
        .margin(6)
        .x_label_area_size(34)
        .y_label_area_size(52)
        .build_cartesian_2d(x0..x1, y_range)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(drawable(&p.x_label))
        .y_desc(drawable(&p.y_label))
        .x_labels(8)
        .y_labels(7)
        .x_label_formatter(&tick)
        .y_label_formatter(&tick)
        .label_style((FAMILY, 12))
        .axis_desc_style((FAMILY, 13))
        .light_line_style(RGBColor(238, 238, 238))
        .draw()
        .map_err(err)?;
    let label_font = (FAMILY, 11).into_font();
    for r in &p.rules {
        let ends = if r.vertical {
            [(r.at, y0), (r.at, y1)]
        } else {
            [(x0, r.at), (x1, r.at)]
        };
        let style = r.color.mix(0.8).stroke_width(1);
        chart
            .draw_series(DashedLineSeries::new(ends, 4, 4, style))
            .map_err(err)?;
        if let Some(label) = &r.label {
            let at = if r.vertical {
                (r.at, if p.y_down { y0 } else { y1 })
            } else {
                (x0, r.at)
            };
            let offset = if r.vertical { (3, 2) } else { (4, -13) };
            let text = Text::new(
                drawable(label).into_owned(),
                offset,
                label_font.color(&r.color),
            );
            chart
                .draw_series(std::iter::once(EmptyElement::at(at) + text))
                .map_err(err)?;
        }
    }
    for l in &p.lines {
        let style = l.color.stroke_width(if noisy(l) { 1 } else { 2 });
        for seg in stroke_segments(l) {
            match l.stroke {
                Stroke::Solid => chart.draw_series(LineSeries::new(seg, style)).map(|_| ()),
                Stroke::Dashed => chart
                    .draw_series(DashedLineSeries::new(seg, 7, 4, style))
                    .map(|_| ()),
                Stroke::Dotted => chart
                    .draw_series(DashedLineSeries::new(seg, 2, 4, style))
                    .map(|_| ()),
            }
            .map_err(err)?;
        }
    }
    let marker_font = (FAMILY, 12).into_font();
    for m in &p.markers {
        let style = if m.filled {
            m.color.filled()
        } else {
            m.color.stroke_width(2)
        };
        chart
            .draw_series(std::iter::once(Circle::new(m.at, m.radius, style)))
            .map_err(err)?;
        if let Some(label) = &m.label {
            // Right of the marker, or left of it in the right half.
            let label = drawable(label).into_owned();
            let width = 7 * i32::try_from(label.chars().count()).unwrap_or(0);
            let dx = if m.at.0 > 0.5 * (x0 + x1) {
                -width - 8
            } else {
                8
            };
            let text = Text::new(label, (dx, -16), marker_font.color(&BLACK));
            chart
                .draw_series(std::iter::once(EmptyElement::at(m.at) + text))
                .map_err(err)?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::spec::GREY;
    use super::*;

    #[test]
    fn tick_labels_drop_trailing_zeros() {
        assert_eq!(tick(&20.0), "20");
        assert_eq!(tick(&0.25), "0.25");
        assert_eq!(tick(&-0.0), "0");
        assert_eq!(tick(&10.05), "10.05");
    }

    #[test]
    fn a_range_holds_every_line_rule_and_marker() {
        let mut p = Panel::history("t", "deg", 1.0);
        p.line("a", &[(0.0, 1.0), (10.0, 3.0)], GREY, Stroke::Solid);
        p.rule(-5.0, false, None, GREY);
        let ((x0, x1), (y0, y1)) = ranges(&p);
        assert!(x0 <= 0.0 && x1 >= 10.0);
        assert!(y0 < -5.0 && y1 > 3.0);
    }
}

//! A campaign's plots, SVG and PNG: `figures.*` (per key figure, a histogram with the
//! empirical CDF over it) and `scatter.*` (the ranking figure against each varied input
//! that is a number, one panel per input; seeds have none). Failed runs, which have no
//! figures, are left out.

use super::Campaign;
use super::table::Table;
use crate::plot::font::drawable;
use crate::plot::{PlotError, register_font, tick};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

const BLUE: RGBColor = RGBColor(31, 119, 180);
const RED: RGBColor = RGBColor(214, 39, 40);
/// Histogram bins.
pub const BINS: usize = 30;

fn range(xs: &[f64]) -> (f64, f64) {
    let lo = xs.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if !lo.is_finite() || !hi.is_finite() {
        return (0.0, 1.0);
    }
    if hi > lo {
        let pad = (hi - lo) * 0.02;
        (lo - pad, hi + pad)
    } else {
        (lo - 0.5, hi + 0.5)
    }
}

fn histogram<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    key: &str,
    xs: &[f64],
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let (x0, x1) = range(xs);
    let width = (x1 - x0) / BINS as f64;
    let mut counts = [0_u32; BINS];
    for x in xs {
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let bin = (((x - x0) / width) as usize).min(BINS - 1);
        if let Some(c) = counts.get_mut(bin) {
            *c += 1;
        }
    }
    let top = f64::from(counts.iter().copied().max().unwrap_or(1).max(1)) * 1.1;
    let mut chart = ChartBuilder::on(area)
        .caption(
            drawable(&format!("{key} ({} runs)", xs.len())),
            ("sans-serif", 16),
        )
        .margin(8)
        .x_label_area_size(36)
        .y_label_area_size(48)
        .right_y_label_area_size(40)
        .build_cartesian_2d(x0..x1, 0.0..top)
        .map_err(err)?
        .set_secondary_coord(x0..x1, 0.0..1.0);
    chart
        .configure_mesh()
        .x_desc(drawable(key))
        .y_desc("runs")
        .x_label_formatter(&tick)
        .y_label_formatter(&tick)
        .label_style(("sans-serif", 12))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(err)?;
    chart
        .configure_secondary_axes()
        .y_desc("CDF")
        .y_label_formatter(&tick)
        .label_style(("sans-serif", 12))
        .draw()
        .map_err(err)?;
    chart
        .draw_series(counts.iter().enumerate().map(|(i, c)| {
            let a = x0 + width * i as f64;
            Rectangle::new(
                [(a, 0.0), (a + width, f64::from(*c))],
                BLUE.mix(0.6).filled(),
            )
        }))
        .map_err(err)?;
    let mut sorted = xs.to_vec();
    sorted.sort_by(f64::total_cmp);
    let n = sorted.len() as f64;
    let cdf = sorted
        .iter()
        .enumerate()
        .map(|(i, x)| (*x, (i + 1) as f64 / n));
    chart
        .draw_secondary_series(LineSeries::new(cdf, RED.stroke_width(2)))
        .map_err(err)?;
    Ok(())
}

fn scatter<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    input: &str,
    figure: &str,
    points: &[(f64, f64)],
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let xs: Vec<f64> = points.iter().map(|p| p.0).collect();
    let ys: Vec<f64> = points.iter().map(|p| p.1).collect();
    let mut chart = ChartBuilder::on(area)
        .caption(drawable(input), ("sans-serif", 15))
        .margin(8)
        .x_label_area_size(36)
        .y_label_area_size(56)
        .build_cartesian_2d(range(&xs).0..range(&xs).1, range(&ys).0..range(&ys).1)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(drawable(input))
        .y_desc(drawable(figure))
        .x_label_formatter(&tick)
        .y_label_formatter(&tick)
        .label_style(("sans-serif", 12))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(err)?;
    chart
        .draw_series(
            points
                .iter()
                .map(|p| Circle::new(*p, 2, BLUE.mix(0.7).filled())),
        )
        .map_err(err)?;
    Ok(())
}

fn grid(n: usize) -> (usize, usize) {
    let cols = if n <= 1 {
        1
    } else if n <= 4 {
        2
    } else {
        3
    };
    (n.div_ceil(cols).max(1), cols)
}

fn numbers(table: &Table, key: &str) -> Vec<f64> {
    table
        .rows
        .iter()
        .filter_map(|r| r.figure(key))
        .filter(|v| v.is_finite())
        .collect()
}

fn draw_figures<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    keys: &[String],
    table: &Table,
) -> Result<(), String> {
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let (rows, cols) = grid(keys.len());
    for (area, key) in root.split_evenly((rows, cols)).iter().zip(keys) {
        histogram(area, key, &numbers(table, key))?;
    }
    Ok(())
}

fn draw_scatter<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    figure: &str,
    panels: &[(String, Vec<(f64, f64)>)],
) -> Result<(), String> {
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let (rows, cols) = grid(panels.len());
    for (area, (input, points)) in root.split_evenly((rows, cols)).iter().zip(panels) {
        scatter(area, input, figure, points)?;
    }
    Ok(())
}

/// Draws one figure on an SVG root area.
type SvgDraw<'f> = &'f dyn for<'b> Fn(&DrawingArea<SVGBackend<'b>, Shift>) -> Result<(), String>;
/// Draws one figure on a bitmap root area.
type PngDraw<'f> = &'f dyn for<'b> Fn(&DrawingArea<BitMapBackend<'b>, Shift>) -> Result<(), String>;

fn both(
    dir: &Path,
    stem: &str,
    size: (u32, u32),
    draw_svg: SvgDraw<'_>,
    draw_png: PngDraw<'_>,
) -> Result<(), PlotError> {
    let fail = |file: &Path| {
        let file = file.display().to_string();
        move |message: String| PlotError {
            file: file.clone(),
            message,
        }
    };
    let svg = dir.join(format!("{stem}.svg"));
    let png = dir.join(format!("{stem}.png"));
    {
        let root = SVGBackend::new(&svg, size).into_drawing_area();
        draw_svg(&root).map_err(fail(&svg))?;
        root.present().map_err(|e| fail(&svg)(e.to_string()))?;
    }
    let root = BitMapBackend::new(&png, size).into_drawing_area();
    draw_png(&root).map_err(fail(&png))?;
    root.present().map_err(|e| fail(&png)(e.to_string()))
}

/// Panel size, pixels.
const PANEL: (u32, u32) = (560, 380);

fn size(n: usize) -> (u32, u32) {
    let (rows, cols) = grid(n);
    let r = u32::try_from(rows).unwrap_or(1);
    let c = u32::try_from(cols).unwrap_or(1);
    (PANEL.0 * c, PANEL.1 * r)
}

/// Writes `figures.svg/png` and `scatter.svg/png` into `dir`.
///
/// # Errors
/// A file that cannot be drawn or written.
pub fn write(campaign: &Campaign, table: &Table, dir: &Path) -> Result<(), PlotError> {
    register_font().map_err(|message| PlotError {
        file: dir.display().to_string(),
        message,
    })?;
    let keys = if campaign.figures.is_empty() {
        table.figure_keys()
    } else {
        campaign.figures.clone()
    };
    if keys.is_empty() {
        return Ok(());
    }
    both(
        dir,
        "figures",
        size(keys.len()),
        &|a| draw_figures(a, &keys, table),
        &|a| draw_figures(a, &keys, table),
    )?;
    let (Some(figure), _) = super::summary::worst(campaign, table) else {
        return Ok(());
    };
    let columns = super::sweep::input_columns(campaign);
    let panels: Vec<(String, Vec<(f64, f64)>)> = columns
        .iter()
        .zip(&campaign.vary)
        .enumerate()
        // A seed is a label, not a quantity: no axis for it.
        .filter(|(_, (_, v))| v.dist != super::vary::Dist::Seed)
        .filter_map(|(i, (name, _))| {
            let points: Vec<(f64, f64)> = table
                .rows
                .iter()
                .filter_map(|r| {
                    let x: f64 = r.inputs.get(i)?.parse().ok()?;
                    let y = r.figure(&figure)?;
                    (x.is_finite() && y.is_finite()).then_some((x, y))
                })
                .collect();
            (!points.is_empty()).then(|| (name.clone(), points))
        })
        .collect();
    if panels.is_empty() {
        return Ok(());
    }
    both(
        dir,
        "scatter",
        size(panels.len()),
        &|a| draw_scatter(a, &figure, &panels),
        &|a| draw_scatter(a, &figure, &panels),
    )
}

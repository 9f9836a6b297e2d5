//! Plots of a run: one figure, as SVG and PNG, drawn after the run from its records (never
//! in the tick loop).
//!
//! Left column: the manoeuvre's standard plot (`standard`: the zig-zag's heading and
//! rudder overlay, the spiral's r–δ curve, ...) above the track, or the track alone. Right:
//! eight time histories (`history`). Each panel's legend sits in its header row, never
//! over the data; every line is min/max decimated ([`decimate`]) so peaks survive; text is
//! drawn with the embedded font ([`font`]). Panels are built as data ([`spec`]) and then
//! drawn (`draw`).

pub mod decimate;
mod draw;
mod figure;
pub mod font;
mod history;
pub mod spec;
mod standard;
#[cfg(test)]
mod tests;

pub(crate) use draw::tick;
pub use figure::{Figure, Standard};
pub(crate) use font::register_font;
pub use spec::MAX_POINTS;

use crate::record::Record;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use spec::Panel;
use std::path::Path;

/// Figure size, pixels.
pub const SIZE: (u32, u32) = (1600, 1200);
/// Width of the left column, pixels.
const LEFT: u32 = 560;

/// Why a plot could not be drawn or written.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("plot {file}: {message}")]
pub struct PlotError {
    /// Output file.
    pub file: String,
    /// What failed.
    pub message: String,
}

/// The figure's panels: the standard plot (if any) and the track, then the time histories.
pub struct Panels {
    /// The manoeuvre's own plot, if its standard has one besides the track.
    pub standard: Option<Panel>,
    /// The track.
    pub track: Panel,
    /// The time histories, in reading order.
    pub history: Vec<Panel>,
}

impl Panels {
    /// The panels of `records` for `figure`.
    pub fn new(records: &[Record], figure: &Figure) -> Self {
        Self {
            standard: standard::panel(records, figure),
            track: standard::track(records, figure),
            history: history::panels(records, figure),
        }
    }

    /// Every panel, the standard plot first.
    pub fn all(&self) -> impl Iterator<Item = &Panel> {
        self.standard
            .iter()
            .chain(std::iter::once(&self.track))
            .chain(&self.history)
    }
}

fn draw_all<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    panels: &Panels,
) -> Result<(), String> {
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let (head, body) = root.split_vertically(40);
    let style =
        TextStyle::from((font::FAMILY, 24).into_font()).pos(Pos::new(HPos::Center, VPos::Center));
    let (w, _) = head.dim_in_pixel();
    head.draw_text(
        &font::drawable(title),
        &style,
        (i32::try_from(w / 2).unwrap_or(0), 20),
    )
    .map_err(|e| e.to_string())?;
    let (left, right) = body.split_horizontally(LEFT);
    match &panels.standard {
        Some(p) => {
            let (_, h) = left.dim_in_pixel();
            let (top, bottom) = left.split_vertically(h * 11 / 20);
            draw::panel(&top, p)?;
            draw::panel(&bottom, &panels.track)?;
        }
        None => draw::panel(&left, &panels.track)?,
    }
    let areas = right.split_evenly((4, 2));
    for (area, p) in areas.iter().zip(&panels.history) {
        draw::panel(area, p)?;
    }
    Ok(())
}

/// Writes `<stem>.svg` and `<stem>.png` of `records` into `dir`.
pub fn write(records: &[Record], figure: &Figure, dir: &Path, stem: &str) -> Result<(), PlotError> {
    let svg = dir.join(format!("{stem}.svg"));
    let png = dir.join(format!("{stem}.png"));
    let fail = |file: &Path| {
        let file = file.display().to_string();
        move |message: String| PlotError {
            file: file.clone(),
            message,
        }
    };
    register_font().map_err(fail(&png))?;
    let panels = Panels::new(records, figure);
    {
        let root = SVGBackend::new(&svg, SIZE).into_drawing_area();
        draw_all(&root, &figure.title, &panels).map_err(fail(&svg))?;
        root.present().map_err(|e| fail(&svg)(e.to_string()))?;
    }
    {
        let root = BitMapBackend::new(&png, SIZE).into_drawing_area();
        draw_all(&root, &figure.title, &panels).map_err(fail(&png))?;
        root.present().map_err(|e| fail(&png)(e.to_string()))?;
    }
    Ok(())
}

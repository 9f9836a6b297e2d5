//! What a panel shows, as plain data: lines, reference rules, markers, labels. The panels
//! are built from the records first (`history`, `standard`) and drawn
//! afterwards (`draw`), so what a figure holds can be tested without pixels.

use super::decimate;
use plotters::style::RGBColor;

/// Colours: the Tableau 10 palette (distinct hues, readable on white), in order of use.
pub const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),  // blue
    RGBColor(214, 39, 40),   // red
    RGBColor(44, 160, 44),   // green
    RGBColor(255, 127, 14),  // orange
    RGBColor(148, 103, 189), // purple
    RGBColor(140, 86, 75),   // brown
    RGBColor(227, 119, 194), // pink
    RGBColor(23, 190, 207),  // cyan
    RGBColor(188, 189, 34),  // olive
    RGBColor(127, 127, 127), // grey
];
/// Reference rules and the calm surface.
pub const GREY: RGBColor = RGBColor(120, 120, 120);
/// Points per line, at most (min/max decimation above it).
pub const MAX_POINTS: usize = 2500;

/// How a line is stroked.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stroke {
    /// Solid, 2 px: what was measured.
    Solid,
    /// Dashed, 2 px: what was commanded or asked for.
    Dashed,
    /// Dotted, 2 px: a second kind of reference.
    Dotted,
}

/// One line of a panel; a non-finite y breaks it (a wrapped heading).
#[derive(Clone, Debug, PartialEq)]
pub struct Line {
    /// Legend entry.
    pub label: String,
    /// Points, in x order for a time history.
    pub points: Vec<(f64, f64)>,
    /// Colour.
    pub color: RGBColor,
    /// Stroke.
    pub stroke: Stroke,
}

impl Line {
    /// A line through `points`, min/max decimated to [`MAX_POINTS`].
    pub fn new(label: &str, points: &[(f64, f64)], color: RGBColor, stroke: Stroke) -> Self {
        Self {
            label: label.to_owned(),
            points: decimate::min_max(points, MAX_POINTS),
            color,
            stroke,
        }
    }
}

/// A horizontal or vertical reference line across the panel.
#[derive(Clone, Debug, PartialEq)]
pub struct Rule {
    /// x (vertical rule) or y (horizontal rule).
    pub at: f64,
    /// Vertical (at an x) or horizontal (at a y).
    pub vertical: bool,
    /// Text drawn next to it, if any.
    pub label: Option<String>,
    /// Colour.
    pub color: RGBColor,
}

/// A point drawn as a circle, filled or a ring, with an optional label.
#[derive(Clone, Debug, PartialEq)]
pub struct Marker {
    /// Where.
    pub at: (f64, f64),
    /// Text beside it.
    pub label: Option<String>,
    /// Colour.
    pub color: RGBColor,
    /// Filled (or a ring).
    pub filled: bool,
    /// Radius, pixels.
    pub radius: u32,
}

/// One panel.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Panel {
    /// Title, drawn left of the legend above the plot.
    pub title: String,
    /// x axis description.
    pub x_label: String,
    /// y axis description.
    pub y_label: String,
    /// Lines, each with a legend entry.
    pub lines: Vec<Line>,
    /// Reference rules.
    pub rules: Vec<Rule>,
    /// Markers.
    pub markers: Vec<Marker>,
    /// Legend entries without a line of their own (what the markers mean), with colours.
    pub keys: Vec<(String, RGBColor)>,
    /// y grows downwards (depth).
    pub y_down: bool,
    /// Smallest y span shown, in y units.
    pub min_span: f64,
    /// Same scale on both axes (a track).
    pub equal_scales: bool,
}

impl Panel {
    /// A time history titled `title`, y in `y_label`.
    pub fn history(title: &str, y_label: &str, min_span: f64) -> Self {
        Self {
            title: title.to_owned(),
            x_label: "time (s)".to_owned(),
            y_label: y_label.to_owned(),
            min_span,
            ..Self::default()
        }
    }

    /// Adds a line.
    pub fn line(&mut self, label: &str, points: &[(f64, f64)], color: RGBColor, stroke: Stroke) {
        self.lines.push(Line::new(label, points, color, stroke));
    }

    /// Adds a rule.
    pub fn rule(&mut self, at: f64, vertical: bool, label: Option<String>, color: RGBColor) {
        self.rules.push(Rule {
            at,
            vertical,
            label,
            color,
        });
    }

    /// Every text the panel draws (title, axis descriptions, legend, rule and marker labels).
    pub fn texts(&self) -> impl Iterator<Item = &str> {
        [&self.title, &self.x_label, &self.y_label]
            .into_iter()
            .map(String::as_str)
            .chain(self.lines.iter().map(|l| l.label.as_str()))
            .chain(self.rules.iter().filter_map(|r| r.label.as_deref()))
            .chain(self.markers.iter().filter_map(|m| m.label.as_deref()))
            .chain(self.keys.iter().map(|k| k.0.as_str()))
    }
}

//! What a run's figure shows besides its records: the title, the fins' names, the sea, and
//! the manoeuvre's own plot with what it needs (marks, parameters, reported figures).

use crate::analysis::Summary;
use crate::environment::waves::Waves;
use crate::manoeuvre::{Manoeuvre, SpiralPoint};
use crate::record::Mark;
use crate::scenario::Scenario;
use crate::vehicle::MAX_SURFACES;

/// The manoeuvre's standard plot, with its parameters.
#[derive(Clone, Debug, PartialEq)]
pub enum Standard {
    /// No standard plot besides the track (steps, depth keeping, open loop).
    Track,
    /// The track with advance, transfer and tactical diameter marked.
    TurningCircle {
        /// Start of the turn, s.
        start: f64,
    },
    /// Heading and rudder overlay with the executes and the check heading ±ψc.
    ZigZag {
        /// First rudder, s.
        start: f64,
        /// Check heading change ψc, rad.
        heading_change: f64,
    },
    /// Heading and rudder overlay with the executes and ±δ.
    HardOver {
        /// First rudder, s.
        start: f64,
        /// Rudder δ, rad.
        rudder: f64,
    },
    /// Steady yaw rate against rudder.
    Spiral {
        /// The steps, in the order flown.
        points: Vec<SpiralPoint>,
    },
}

/// What the figure shows besides the records.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// Title.
    pub title: String,
    /// Names of the surfaces present (per index; `None` = absent).
    pub surfaces: [Option<String>; MAX_SURFACES],
    /// The sea (its elevation is drawn above the vehicle's depth).
    pub waves: Waves,
    /// The manoeuvre's own plot.
    pub standard: Standard,
    /// The operator's marks (executes).
    pub marks: Vec<Mark>,
    /// The figures the analysis reported (key, value).
    pub figures: Vec<(String, Option<f64>)>,
}

impl Figure {
    /// The figure of a run of `scenario` with its marks and summary.
    pub fn of(scenario: &Scenario, marks: &[Mark], summary: &Summary) -> Self {
        let vehicle = &scenario.vehicle;
        let surfaces = std::array::from_fn(|k| {
            vehicle
                .surfaces_present
                .get(k)
                .copied()
                .unwrap_or(false)
                .then(|| {
                    vehicle
                        .fins
                        .iter()
                        .find(|f| f.surface == k)
                        .map_or_else(|| format!("surface {k}"), |f| short(&f.name))
                })
        });
        let standard = match &scenario.manoeuvre {
            Manoeuvre::TurningCircle(m) => Standard::TurningCircle { start: m.start },
            Manoeuvre::ZigZag(m) => Standard::ZigZag {
                start: m.start,
                heading_change: m.heading_change,
            },
            Manoeuvre::HardOver(m) => Standard::HardOver {
                start: m.start,
                rudder: m.rudder.abs(),
            },
            Manoeuvre::Spiral(_) => Standard::Spiral {
                points: summary.spiral.clone(),
            },
            Manoeuvre::OpenLoop | Manoeuvre::Step(_) | Manoeuvre::DepthKeeping(_) => {
                Standard::Track
            }
        };
        Self {
            title: scenario.name.clone(),
            surfaces,
            waves: scenario.environment.waves.clone(),
            standard,
            marks: marks.to_vec(),
            figures: summary
                .figures
                .iter()
                .map(|f| (f.key.clone(), f.value))
                .collect(),
        }
    }

    /// The reported value of figure `key`.
    pub fn figure(&self, key: &str) -> Option<f64> {
        self.figures.iter().find(|f| f.0 == key).and_then(|f| f.1)
    }
}

/// A fin's name without its parenthesised note ("upper port (seed plane 3)" → "upper port").
fn short(name: &str) -> String {
    name.split(" (").next().unwrap_or(name).to_owned()
}

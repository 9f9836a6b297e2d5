//! Scenarios: a vehicle, an autopilot preset, an environment and a manoeuvre, from a TOML file.
//!
//! [`Scenario::from_file`] parses the file ([`mod@file`]), loads the vehicle file it names
//! (relative to the scenario file), and checks every value against the vehicle and the
//! preset (the private `check` module; the manoeuvre's own fields in its module of
//! [`crate::manoeuvre`]); an error ([`FileError`]) names the file, the field and what is
//! wrong. The result is in SI units and radians, with times turned into control ticks.
//!
//! A scenario's TOML (every field is documented in [`mod@file`]):
//!
//! ```toml
//! name = "REMUS 100 turning circle"
//! vehicle = "../vehicles/remus100.toml"   # relative to this file
//! preset = "remus100"                     # remus100 | mun_explorer | generic_torpedo
//! # heading_design = "remus_heading.toml"  # optional: `host-sim design --heading-file`
//! duration = 120.0                        # s
//! control_rate = 100.0                    # Hz
//! plant_step = 0.01                       # s, divides the control period
//!
//! [initial]
//! depth = 10.0
//! speed = 1.5
//! rpm = "trim"                            # or a number
//!
//! [environment]                           # optional
//! current = { speed = 0.2, toward_deg = 90.0 }
//! waves = { kind = "regular", height = 0.5, period = 5.0 }
//! suction = true
//!
//! [sensors]                               # optional: typical | ideal, plus overrides
//! model = "typical"
//! seed = 7
//!
//! [manoeuvre]
//! kind = "turning_circle"                 # zigzag | spiral | hard_over | step | depth_keeping | open_loop
//!                                         # (each kind has its own fields: crate::manoeuvre)
//! start = 10.0
//! rudder_deg = 4.0
//! ```

mod check;
pub mod file;
pub mod onboard;

pub use auv_core::presets::Preset;

use crate::actuators::Jam;
use crate::environment::Environment;
use crate::input::{self, FileError, Ticks};
use crate::link::OperatorCommand;
use crate::plant::{InitialState, PlantOptions};
use crate::sensors::SensorConfig;
use crate::vehicle::Vehicle;
use std::path::{Path, PathBuf};

pub use crate::manoeuvre::{Manoeuvre, Surfaces};

/// Operator commands due at one tick.
#[derive(Clone, Debug, PartialEq)]
pub struct Event {
    /// Control tick.
    pub tick: u32,
    /// Commands, in delivery order.
    pub commands: Vec<OperatorCommand>,
}

/// Where the run starts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Initial {
    /// The plant's initial state (level, at the heading, depth, speed and rpm below).
    pub state: InitialState,
    /// Depth, m.
    pub depth: f64,
    /// Surge speed, m/s.
    pub speed: f64,
    /// Heading, rad.
    pub heading: f64,
    /// Shaft speed, rpm.
    pub rpm: f64,
}

/// A checked scenario.
#[derive(Clone, Debug)]
pub struct Scenario {
    /// The scenario file.
    pub path: PathBuf,
    /// Title.
    pub name: String,
    /// Description.
    pub description: String,
    /// The vehicle (loaded from `vehicle_path`).
    pub vehicle: Vehicle,
    /// The vehicle file.
    pub vehicle_path: PathBuf,
    /// The autopilot preset.
    pub preset: Preset,
    /// The heading design flown instead of the preset's (`heading_design`), and the
    /// configuration it makes.
    pub heading_design: Option<(crate::design::heading_file::HeadingDesign, auv_core::Config)>,
    /// Number of control ticks (duration / period).
    pub ticks: u32,
    /// Control period, s.
    pub period: f64,
    /// Plant steps per control tick.
    pub substeps: u32,
    /// Plant step, s (= period / substeps).
    pub plant_step: f64,
    /// Degrees of freedom (all six, or the horizontal plane).
    pub plant_options: PlantOptions,
    /// Environment.
    pub environment: Environment,
    /// Sensors.
    pub sensors: SensorConfig,
    /// Initial state.
    pub initial: Initial,
    /// rpm in Manual mode.
    pub manual_rpm: f64,
    /// The manoeuvre.
    pub manoeuvre: Manoeuvre,
    /// Extra events, by tick.
    pub events: Vec<Event>,
    /// Injected actuator faults, by tick.
    pub actuator_faults: Vec<ActuatorFault>,
    /// The autopilot's own depth sensor and leak probe, when simulated.
    pub onboard: Option<onboard::Onboard>,
    /// What the check let through but a reader should know (a time between two ticks,
    /// applied at the next), each naming its field.
    pub warnings: Vec<String>,
}

/// An actuator that jams at a tick (before that tick's plant steps).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ActuatorFault {
    /// Control tick.
    pub tick: u32,
    /// Which actuator.
    pub jam: Jam,
}

impl Scenario {
    /// Reads, parses and checks a scenario file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, FileError> {
        let path = path.as_ref();
        let text = input::read(path)?;
        Self::from_toml_str(&text, path)
    }

    /// Parses and checks scenario text; `path` names the file in errors and is the base for
    /// the relative vehicle path.
    pub fn from_toml_str(text: &str, path: &Path) -> Result<Self, FileError> {
        let raw: file::ScenarioFile = input::parse(text, &path.display().to_string())?;
        check::scenario(raw, path, None)
    }

    /// Checks a scenario given as parsed TOML, with its vehicle file's TOML (both possibly
    /// edited: [`crate::campaign::overrides`]); `path` names the scenario in errors and is
    /// the base of its `vehicle` path, which names the vehicle in errors.
    pub fn from_tables(
        scenario: toml::Table,
        path: &Path,
        vehicle: toml::Table,
    ) -> Result<Self, FileError> {
        let raw: file::ScenarioFile = input::from_table(scenario, &path.display().to_string())?;
        check::scenario(raw, path, Some(vehicle))
    }

    /// Simulated duration, s.
    pub fn duration(&self) -> f64 {
        f64::from(self.ticks) * self.period
    }

    /// Time of tick `tick`, s.
    pub fn time(&self, tick: u32) -> f64 {
        f64::from(tick) * self.period
    }

    /// The first tick at or after time `t` (clamped to the run).
    pub fn tick_at(&self, t: f64) -> u32 {
        let ticks = Ticks {
            period: self.period,
            count: self.ticks,
        };
        ticks.at(t).index.min(self.ticks)
    }
}

//! The scenario file as it is written: serde types, degrees where a person types angles.
//!
//! Unknown fields are errors (a typo must not silently fall back to a default); the
//! `[manoeuvre]` table's fields are those of its `kind` ([`ManoeuvreFile`]). Angles are in
//! degrees (`*_deg`, `*_deg_s`), everything else SI; [`super::Scenario::from_file`] converts
//! once and checks every value.

pub use crate::manoeuvre::{ManoeuvreFile, RpmFile};

use crate::manoeuvre::SurfacesFile;
use serde::Deserialize;

/// Top level.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// Title for the summary and the plots.
    pub name: String,
    /// Free text: what the scenario shows and where its numbers come from.
    #[serde(default)]
    pub description: String,
    /// Vehicle file, relative to the scenario file.
    pub vehicle: String,
    /// Autopilot preset: `remus100`, `mun_explorer` or `generic_torpedo`.
    pub preset: String,
    /// A heading design written by `host-sim design --heading-file`, relative to the
    /// scenario file: the preset flies with its R, J and Ω_n range (in-process link only).
    pub heading_design: Option<String>,
    /// Simulated time, s.
    pub duration: f64,
    /// Control rate, Hz (one sensor/actuator exchange per tick).
    pub control_rate: f64,
    /// Plant integration step, s; the control period must be an integer multiple of it.
    pub plant_step: f64,
    /// `six` (default) or `horizontal_plane` (heave, roll and pitch locked: the planar
    /// model of seed 002 eq 3.13 / seed 001 eqs 4-6).
    pub degrees_of_freedom: Option<String>,
    /// Where the run starts.
    pub initial: InitialFile,
    /// Currents, waves, suction (default: calm deep water).
    #[serde(default)]
    pub environment: EnvironmentFile,
    /// Sensor models (default: typical, seed 1).
    #[serde(default)]
    pub sensors: SensorsFile,
    /// The manoeuvre.
    pub manoeuvre: ManoeuvreFile,
    /// Extra operator commands at given times.
    #[serde(default)]
    pub events: Vec<EventFile>,
    /// Actuators that jam at given times (injected plant faults).
    #[serde(default)]
    pub actuator_faults: Vec<ActuatorFaultFile>,
    /// The autopilot's own depth sensor and leak probe (`[onboard]`): depth read through
    /// the MS5837 driver on the node's I²C instead of from the sensor frame.
    #[serde(default)]
    pub onboard: Option<super::onboard::OnboardFile>,
}

/// `[[actuator_faults]]`: from `time` on, an actuator holds where it is.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActuatorFaultFile {
    /// When, s.
    pub time: f64,
    /// `surface` (with `surface`, its index in the vehicle file's fin order) or `shaft`.
    pub jam: String,
    /// The surface that jams (with `jam = "surface"`).
    pub surface: Option<usize>,
}

/// `[initial]`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialFile {
    /// Depth, m.
    pub depth: f64,
    /// Surge speed, m/s.
    pub speed: f64,
    /// Heading, degrees.
    #[serde(default)]
    pub heading_deg: f64,
    /// Shaft speed (default `"trim"`).
    pub rpm: Option<RpmFile>,
}

/// `[environment]`.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnvironmentFile {
    /// Current.
    pub current: Option<CurrentFile>,
    /// Waves.
    pub waves: Option<WavesFile>,
    /// Near-surface suction (seed 004 Table 2) on or off.
    #[serde(default)]
    pub suction: bool,
}

/// `current = { speed = 0.2, toward_deg = 90 }`, optionally with a depth profile.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CurrentFile {
    /// Speed of the uniform part, m/s.
    #[serde(default)]
    pub speed: f64,
    /// Direction it flows toward, degrees from north.
    #[serde(default)]
    pub toward_deg: f64,
    /// Extra horizontal current by depth: `[[depth m, north m/s, east m/s], ...]`.
    #[serde(default)]
    pub profile: Vec<[f64; 3]>,
}

/// `waves = { kind = "regular", ... }` or `{ kind = "irregular", ... }`.
#[derive(Clone, Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum WavesFile {
    /// One regular wave.
    Regular {
        /// Height H = 2a, m.
        height: f64,
        /// Period, s.
        period: f64,
        /// Direction of travel, degrees from north.
        #[serde(default)]
        toward_deg: f64,
    },
    /// Pierson-Moskowitz sea.
    Irregular {
        /// Significant height, m.
        significant_height: f64,
        /// Peak period, s.
        peak_period: f64,
        /// Direction of travel, degrees from north.
        #[serde(default)]
        toward_deg: f64,
        /// Number of components.
        #[serde(default = "default_components")]
        components: usize,
        /// Phase/frequency seed.
        #[serde(default = "default_seed")]
        seed: u64,
    },
}

fn default_components() -> usize {
    30
}

fn default_seed() -> u64 {
    1
}

/// `{ bias = .., std_dev = .. }` in the channel's unit (degrees for angles and rates).
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoiseFile {
    /// Constant bias.
    #[serde(default)]
    pub bias: f64,
    /// Standard deviation.
    #[serde(default)]
    pub std_dev: f64,
}

/// `[sensors]`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorsFile {
    /// `typical` (a small-AUV suite) or `ideal` (perfect, immediate).
    #[serde(default = "default_model")]
    pub model: String,
    /// RNG seed.
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// Latency, s.
    pub latency: Option<f64>,
    /// Probability that a group misses one sample.
    pub dropout_probability: Option<f64>,
    /// Roll/pitch noise, degrees.
    pub roll_pitch: Option<NoiseFile>,
    /// Heading noise, degrees.
    pub heading: Option<NoiseFile>,
    /// Rate-gyro noise, degrees/s.
    pub rates: Option<NoiseFile>,
    /// Pressure noise, Pa.
    pub pressure: Option<NoiseFile>,
    /// Speed noise, m/s.
    pub speed: Option<NoiseFile>,
    /// Surface feedback noise, degrees.
    pub surfaces: Option<NoiseFile>,
    /// Shaft feedback noise, rpm.
    pub rpm: Option<NoiseFile>,
}

impl Default for SensorsFile {
    fn default() -> Self {
        Self {
            model: default_model(),
            seed: default_seed(),
            latency: None,
            dropout_probability: None,
            roll_pitch: None,
            heading: None,
            rates: None,
            pressure: None,
            speed: None,
            surfaces: None,
            rpm: None,
        }
    }
}

fn default_model() -> String {
    "typical".to_owned()
}

/// `[[events]]`: commands at a time, delivered in the order `setpoint`, `manual`, `mode`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EventFile {
    /// When, s.
    pub time: f64,
    /// New setpoint.
    pub setpoint: Option<SetpointFile>,
    /// New Manual command.
    pub manual: Option<ManualFile>,
    /// Mode request: `idle`, `manual`, `autopilot`, `surface`, `reset_faults`.
    pub mode: Option<String>,
}

/// A setpoint in an event.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SetpointFile {
    /// Heading, degrees.
    pub heading_deg: f64,
    /// Depth, m.
    pub depth: f64,
    /// Speed, m/s.
    pub speed: f64,
}

/// A Manual command in an event.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ManualFile {
    /// Virtual rudder δr, degrees (README: > 0 turns to port).
    pub rudder_deg: Option<f64>,
    /// Virtual stern plane δs, degrees (README: > 0 dives).
    pub stern_deg: Option<f64>,
    /// Virtual aileron δa, degrees.
    pub aileron_deg: Option<f64>,
    /// Raw angles per surface (4 tail fins in the vehicle file's order, then the sail/bow
    /// pair), degrees; excludes the virtual fields.
    pub fins_deg: Option<Vec<f64>>,
    /// rpm (default: the initial rpm).
    pub rpm: Option<RpmFile>,
}

impl ManualFile {
    /// The surface fields.
    pub fn surfaces(&self) -> SurfacesFile {
        SurfacesFile {
            rudder_deg: self.rudder_deg,
            stern_deg: self.stern_deg,
            aileron_deg: self.aileron_deg,
            fins_deg: self.fins_deg.clone(),
        }
    }
}

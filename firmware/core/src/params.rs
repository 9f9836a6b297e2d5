//! The parameter table: the tunables a field engineer changes over the bus, declared once.
//!
//! Each [`Param`] of [`TABLE`] has a stable numeric key (what the bus carries), a short name,
//! a type, a unit, a minimum and a maximum, the rule for changing it while armed, and the
//! [`Config`] field it reads and writes. Its default is that field in the active preset
//! ([`crate::presets`]): the table holds no second copy of the tuning. PX4's parameter
//! definitions are the model; `docs/parameters.md` is generated from this table (a test
//! compares the two).
//!
//! [`apply`] changes one value: the key must exist, the value must be finite, of its type
//! and within [min, max]; an [`ArmedRule::Disarmed`] parameter is refused while armed; and
//! the whole changed configuration must pass [`Config::validate`] (a value within its own
//! bounds can still break a relation, e.g. a Surface pitch above the pitch envelope). Only
//! then is the new configuration returned. [`restore`] applies a stored table on top of a
//! preset at boot, the same way.

mod table;
#[cfg(test)]
mod tests;

pub use table::TABLE;

use crate::config::{Config, ConfigError};

/// Number of parameters in [`TABLE`].
pub const COUNT: usize = TABLE.len();

/// The type a parameter's value has on the bus (always sent as an f32).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum ParamType {
    /// Any finite value in [min, max].
    F32,
    /// A whole number in [min, max] (stored as u16).
    U16,
    /// 0 (off) or 1 (on).
    Bool,
}

impl ParamType {
    /// The name used in the documentation.
    pub const fn name(self) -> &'static str {
        match self {
            Self::F32 => "f32",
            Self::U16 => "u16",
            Self::Bool => "bool",
        }
    }

    /// True when `value` is of this type (finite; whole for U16 and Bool).
    #[allow(clippy::float_cmp)] // a whole number is exactly its truncation
    pub fn admits(self, value: f32) -> bool {
        match self {
            Self::F32 => value.is_finite(),
            Self::U16 | Self::Bool => value.is_finite() && libm::truncf(value) == value,
        }
    }
}

/// When a parameter may change.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum ArmedRule {
    /// Any time: a gain the loops read afresh each step.
    InFlight,
    /// Only while disarmed (Idle or Failsafe): a limit, a fault threshold, a switch.
    Disarmed,
}

impl ArmedRule {
    /// The name used in the documentation.
    pub const fn name(self) -> &'static str {
        match self {
            Self::InFlight => "any time",
            Self::Disarmed => "disarmed only",
        }
    }
}

/// One parameter.
#[derive(Clone, Copy, Debug)]
pub struct Param {
    /// Stable key on the bus and in storage (never reused for another meaning).
    pub key: u16,
    /// Short name (upper case, at most 16 characters).
    pub name: &'static str,
    /// Value type.
    pub kind: ParamType,
    /// SI unit of the value ("1" for a plain number).
    pub unit: &'static str,
    /// Least allowed value.
    pub min: f32,
    /// Largest allowed value.
    pub max: f32,
    /// When it may change.
    pub armed: ArmedRule,
    /// What it means.
    pub description: &'static str,
    /// Reads it from a configuration.
    pub get: fn(&Config) -> f32,
    /// Writes it into a configuration (the value already checked against type and bounds).
    pub set: fn(&mut Config, f32),
}

impl Param {
    /// True when `value` is of the parameter's type and within [min, max].
    pub fn admits(&self, value: f32) -> bool {
        self.kind.admits(value) && value >= self.min && value <= self.max
    }
}

/// Why a parameter change was refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum ParamError {
    /// No parameter has this key.
    UnknownKey(u16),
    /// Non-finite, not of the parameter's type, or outside [min, max].
    OutOfRange(u16),
    /// A disarmed-only parameter while armed.
    Armed(u16),
    /// Within its own bounds, but the changed configuration fails its check.
    Config(u16, ConfigError),
}

impl core::fmt::Display for ParamError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::UnknownKey(key) => write!(f, "no parameter has key {key}"),
            Self::OutOfRange(key) => write!(f, "parameter {key}: value out of its range"),
            Self::Armed(key) => write!(f, "parameter {key} cannot change while armed"),
            Self::Config(key, error) => write!(f, "parameter {key}: {error}"),
        }
    }
}

impl core::error::Error for ParamError {}

/// The parameter with `key`.
pub fn find(key: u16) -> Option<&'static Param> {
    TABLE.iter().find(|param| param.key == key)
}

/// The value of parameter `key` in `config`.
///
/// # Errors
/// [`ParamError::UnknownKey`].
pub fn get(config: &Config, key: u16) -> Result<f32, ParamError> {
    find(key)
        .map(|param| (param.get)(config))
        .ok_or(ParamError::UnknownKey(key))
}

/// `config` with parameter `key` set to `value`, checked as the module says; `armed`: the
/// autopilot's mode is armed.
///
/// # Errors
/// The first check that failed, as a [`ParamError`].
pub fn apply(config: &Config, key: u16, value: f32, armed: bool) -> Result<Config, ParamError> {
    let param = find(key).ok_or(ParamError::UnknownKey(key))?;
    if !param.admits(value) {
        return Err(ParamError::OutOfRange(key));
    }
    if armed && param.armed == ArmedRule::Disarmed {
        return Err(ParamError::Armed(key));
    }
    let mut changed = *config;
    (param.set)(&mut changed, value);
    changed
        .validate()
        .map_err(|error| ParamError::Config(key, error))?;
    Ok(changed)
}

/// Every parameter's (key, value) in `config`, in table order (what a save writes).
pub fn values(config: &Config) -> [(u16, f32); COUNT] {
    core::array::from_fn(|index| {
        TABLE
            .get(index)
            .map_or((0, f32::NAN), |param| (param.key, (param.get)(config)))
    })
}

/// What [`restore`] did with a stored table.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Restored {
    /// Stored values now in effect.
    pub applied: u16,
    /// Stored values refused (unknown key from another firmware, out of range, or the
    /// configuration check): the preset's value stays.
    pub refused: u16,
}

/// `base` (the preset) with the stored `(key, value)` pairs applied, disarmed.
///
/// A table saved from a valid configuration is taken whole: every pair set, then one
/// [`Config::validate`] (its relations may only hold all together). When that fails (a table
/// of another preset or firmware), the pairs are applied one by one with [`apply`] and a
/// refused one is skipped and counted, never fatal: the preset's value stays.
pub fn restore(base: &Config, stored: &[(u16, f32)]) -> (Config, Restored) {
    let mut whole = *base;
    let mut report = Restored::default();
    for &(key, value) in stored {
        match find(key).filter(|param| param.admits(value)) {
            Some(param) => {
                (param.set)(&mut whole, value);
                report.applied = report.applied.saturating_add(1);
            }
            None => report.refused = report.refused.saturating_add(1),
        }
    }
    if whole.validate().is_ok() {
        return (whole, report);
    }
    let mut config = *base;
    report = Restored::default();
    for &(key, value) in stored {
        match apply(&config, key, value, false) {
            Ok(changed) => {
                config = changed;
                report.applied = report.applied.saturating_add(1);
            }
            Err(_) => report.refused = report.refused.saturating_add(1),
        }
    }
    (config, report)
}

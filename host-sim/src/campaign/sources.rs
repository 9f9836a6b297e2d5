//! A scenario and its vehicle file as parsed TOML, to be edited by overrides and checked.

use super::overrides::{Key, Override, OverrideError};
use crate::input::{self, FileError};
use crate::scenario::Scenario;
use std::path::{Path, PathBuf};
use toml::{Table, Value};

/// The base documents of a run.
#[derive(Clone, Debug)]
pub struct Sources {
    /// The scenario file.
    pub scenario_path: PathBuf,
    /// Its text.
    pub scenario_text: String,
    /// The vehicle file it names.
    pub vehicle_path: PathBuf,
    /// Its text.
    pub vehicle_text: String,
    scenario: Table,
    vehicle: Table,
}

impl Sources {
    /// Reads a scenario file and the vehicle file it names.
    ///
    /// # Errors
    /// Either file unreadable or not TOML, or no `vehicle` string in the scenario.
    pub fn load(path: &Path) -> Result<Self, FileError> {
        let file = path.display().to_string();
        let scenario_text = input::read(path)?;
        let scenario: Table = input::parse(&scenario_text, &file)?;
        let Some(Value::String(vehicle)) = scenario.get("vehicle") else {
            return Err(input::Checker::new(&file).invalid("vehicle", "missing (a path)"));
        };
        let vehicle_path = path
            .parent()
            .unwrap_or_else(|| Path::new("."))
            .join(vehicle);
        let named = |source| FileError::Named {
            file: file.clone(),
            field: "vehicle".to_owned(),
            source: Box::new(source),
        };
        let vehicle_text = input::read(&vehicle_path).map_err(named)?;
        let vehicle: Table =
            input::parse(&vehicle_text, &vehicle_path.display().to_string()).map_err(named)?;
        Ok(Self {
            scenario_path: path.to_path_buf(),
            scenario_text,
            vehicle_path,
            vehicle_text,
            scenario,
            vehicle,
        })
    }

    /// The base documents (scenario, vehicle) with `overrides` applied and the values at
    /// each `scaled` key multiplied by its number.
    ///
    /// # Errors
    /// An override that cannot be applied (named), or one that changes the vehicle file.
    pub fn documents(
        &self,
        overrides: &[Override],
        scaled: &[(Key, Value)],
    ) -> Result<(Table, Table), FileError> {
        let mut scenario = self.scenario.clone();
        let mut vehicle = self.vehicle.clone();
        super::overrides::apply(overrides, &mut scenario, &mut vehicle)
            .map_err(|e| self.invalid(e))?;
        for (key, factor) in scaled {
            let doc = if key.vehicle {
                &mut vehicle
            } else {
                &mut scenario
            };
            let f = number(factor).unwrap_or(f64::NAN);
            key.update(doc, &mut |old| match old.and_then(number) {
                Some(x) => Ok(Value::Float(x * f)),
                None => Err("`scale` needs a number in the file to multiply".to_owned()),
            })
            .map_err(|e| self.invalid(e))?;
        }
        if scenario.get("vehicle") != self.scenario.get("vehicle") {
            return Err(self.invalid(OverrideError {
                key: "vehicle".to_owned(),
                problem: "the vehicle file cannot be overridden (name it in a scenario)".to_owned(),
            }));
        }
        Ok((scenario, vehicle))
    }

    /// The checked scenario of [`Sources::documents`].
    ///
    /// # Errors
    /// As [`Sources::documents`], or the scenario's check.
    pub fn scenario(
        &self,
        overrides: &[Override],
        scaled: &[(Key, Value)],
    ) -> Result<Scenario, FileError> {
        let (scenario, vehicle) = self.documents(overrides, scaled)?;
        Scenario::from_tables(scenario, &self.scenario_path, vehicle)
    }

    /// Checks that `key` is one the scenario's (or vehicle's) schema knows, by setting it
    /// alone to `value` (or, with `scale`, multiplying the file's value by 1) and parsing.
    ///
    /// # Errors
    /// A [`FileError::Invalid`] naming the key, with the parser's reason.
    pub fn check_key(&self, key: &Key, value: &Value, scale: bool) -> Result<(), FileError> {
        let (s, v) = if scale {
            self.documents(&[], &[(key.clone(), Value::Float(1.0))])?
        } else {
            let o = Override {
                key: key.clone(),
                value: value.clone(),
            };
            self.documents(&[o], &[])?
        };
        let parsed = if key.vehicle {
            input::from_table::<crate::vehicle::file::VehicleFile>(
                v,
                &self.vehicle_path.display().to_string(),
            )
            .map(|_| ())
        } else {
            input::from_table::<crate::scenario::file::ScenarioFile>(
                s,
                &self.scenario_path.display().to_string(),
            )
            .map(|_| ())
        };
        parsed.map_err(|e| match e {
            FileError::Parse { file, message } => FileError::Invalid {
                file,
                field: key.text.clone(),
                problem: format!("not a key this file takes, or the wrong type: {message}"),
            },
            other => other,
        })
    }

    fn invalid(&self, e: OverrideError) -> FileError {
        FileError::Invalid {
            file: self.scenario_path.display().to_string(),
            field: e.key,
            problem: e.problem,
        }
    }
}

/// A TOML number as f64.
pub fn number(v: &Value) -> Option<f64> {
    match v {
        Value::Float(x) => Some(*x),
        #[allow(clippy::cast_precision_loss)]
        Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

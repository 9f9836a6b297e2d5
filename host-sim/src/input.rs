//! The input files (scenarios, vehicles): one error type, and the checker that names the file
//! and the field.
//!
//! Values are judged by the control core's own bound checks ([`auv_core::check`]: the same
//! "positive", "fraction", ... as the autopilot's configuration), in f64, and a failure
//! becomes a [`FileError::Invalid`] naming the file and the dotted field path
//! (`fins[2].area`). A file that another names (a scenario's vehicle) reports its own error
//! as the cause of the naming field's ([`FileError::Named`]); [`chain`] prints the whole
//! chain, as `host-sim` does.

use auv_core::check::Bound;
use std::path::Path;

/// Why an input file was refused. Every variant names the file (or the name the text was
/// given); the cause, where there is one, is the error's [`std::error::Error::source`], not
/// repeated in its message.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FileError {
    /// The file could not be read.
    #[error("{file}: cannot read the file")]
    Io {
        /// File name.
        file: String,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// TOML syntax error, unknown or missing field, wrong type.
    #[error("{file}: {message}")]
    Parse {
        /// File name.
        file: String,
        /// The parser's message (names the field and the line).
        message: String,
    },
    /// A field parsed but its value is not acceptable.
    #[error("{file}: field `{field}`: {problem}")]
    Invalid {
        /// File name.
        file: String,
        /// Dotted path of the field.
        field: String,
        /// What is wrong.
        problem: String,
    },
    /// The file that a field names (a scenario's `vehicle`) was refused.
    #[error("{file}: field `{field}`")]
    Named {
        /// File name.
        file: String,
        /// The field that names the other file.
        field: String,
        /// The other file's error (it names that file and its field).
        #[source]
        source: Box<FileError>,
    },
}

impl FileError {
    /// The offending field, when the error is about one.
    pub fn field(&self) -> Option<&str> {
        match self {
            Self::Invalid { field, .. } | Self::Named { field, .. } => Some(field),
            Self::Io { .. } | Self::Parse { .. } => None,
        }
    }

    /// The error with its causes, `a: b: c` (what `host-sim` prints).
    pub fn chain(&self) -> String {
        chain(self)
    }
}

/// An error and its causes, joined by `": "`.
pub fn chain(error: &dyn std::error::Error) -> String {
    let mut text = error.to_string();
    let mut cause = error.source();
    while let Some(c) = cause {
        text.push_str(": ");
        text.push_str(&c.to_string());
        cause = c.source();
    }
    text
}

/// Reads `path` to a string.
///
/// # Errors
/// [`FileError::Io`] naming the file.
pub fn read(path: &Path) -> Result<String, FileError> {
    std::fs::read_to_string(path).map_err(|source| FileError::Io {
        file: path.display().to_string(),
        source,
    })
}

/// Parses TOML `text` of the file `file`.
///
/// # Errors
/// [`FileError::Parse`] with the parser's message.
pub fn parse<T: serde::de::DeserializeOwned>(text: &str, file: &str) -> Result<T, FileError> {
    toml::from_str(text).map_err(|e| FileError::Parse {
        file: file.to_owned(),
        message: e.to_string().trim_end().to_owned(),
    })
}

/// Deserializes a parsed TOML table of the file `file` (unknown fields are refused as in
/// [`parse`]).
///
/// # Errors
/// [`FileError::Parse`] with the deserializer's message (it names the field).
pub fn from_table<T: serde::de::DeserializeOwned>(
    table: toml::Table,
    file: &str,
) -> Result<T, FileError> {
    toml::Value::Table(table)
        .try_into()
        .map_err(|e: toml::de::Error| FileError::Parse {
            file: file.to_owned(),
            message: e.to_string().trim_end().to_owned(),
        })
}

/// Checks the fields of one file.
#[derive(Clone, Copy, Debug)]
pub struct Checker<'a> {
    file: &'a str,
}

impl<'a> Checker<'a> {
    /// A checker for the file named `file` in messages.
    pub const fn new(file: &'a str) -> Self {
        Self { file }
    }

    /// The file's name.
    pub const fn file(&self) -> &str {
        self.file
    }

    /// `field` is wrong: `problem`.
    pub fn invalid(&self, field: &str, problem: impl Into<String>) -> FileError {
        FileError::Invalid {
            file: self.file.to_owned(),
            field: field.to_owned(),
            problem: problem.into(),
        }
    }

    /// `value` of `field` meets `bound` (which includes "finite").
    ///
    /// # Errors
    /// [`FileError::Invalid`]: "must be ..., got ...".
    pub fn bound(&self, field: &str, value: f64, bound: Bound<f64>) -> Result<f64, FileError> {
        bound
            .check(value)
            .map_err(|e| self.invalid(field, e.to_string()))
    }

    /// Finite.
    ///
    /// # Errors
    /// [`FileError::Invalid`] naming the field.
    pub fn finite(&self, field: &str, value: f64) -> Result<f64, FileError> {
        self.bound(field, value, Bound::Finite)
    }

    /// > 0.
    ///
    /// # Errors
    /// [`FileError::Invalid`] naming the field.
    pub fn positive(&self, field: &str, value: f64) -> Result<f64, FileError> {
        self.bound(field, value, Bound::Positive)
    }

    /// ≥ 0.
    ///
    /// # Errors
    /// [`FileError::Invalid`] naming the field.
    pub fn non_negative(&self, field: &str, value: f64) -> Result<f64, FileError> {
        self.bound(field, value, Bound::NonNegative)
    }

    /// ≤ 0 (a damping derivative).
    ///
    /// # Errors
    /// [`FileError::Invalid`] naming the field.
    pub fn non_positive(&self, field: &str, value: f64) -> Result<f64, FileError> {
        self.bound(field, value, Bound::NonPositive)
    }

    /// In [0, 1): a part taken from a whole that leaves something.
    ///
    /// # Errors
    /// [`FileError::Invalid`] naming the field.
    pub fn deduction(&self, field: &str, value: f64) -> Result<f64, FileError> {
        self.bound(field, value, Bound::Deduction)
    }

    /// In [0, 1].
    ///
    /// # Errors
    /// [`FileError::Invalid`] naming the field.
    pub fn probability(&self, field: &str, value: f64) -> Result<f64, FileError> {
        self.bound(field, value, Bound::Probability)
    }

    /// The control tick at which something given at `time` (field `field`) happens: the
    /// first tick at or after it. Refused when that tick is past the run's last one (it would
    /// never happen); [`Tick::exact`] tells whether the time is on the tick.
    ///
    /// # Errors
    /// [`FileError::Invalid`] naming the field.
    pub fn tick(&self, field: &str, time: f64, ticks: Ticks) -> Result<Tick, FileError> {
        let t = self.non_negative(field, time)?;
        let tick = ticks.at(t);
        if tick.index >= ticks.count {
            let last = ticks.time(ticks.count.saturating_sub(1));
            return Err(self.invalid(
                field,
                format!(
                    "{t} s comes after the last control tick ({last} s): it would never happen"
                ),
            ));
        }
        Ok(tick)
    }

    /// In [`min`, `max`].
    ///
    /// # Errors
    /// [`FileError::Invalid`] naming the field.
    pub fn within(&self, field: &str, value: f64, min: f64, max: f64) -> Result<f64, FileError> {
        self.bound(field, value, Bound::Within { min, max })
    }
}

/// The control ticks of a run, against which the times in a file are checked.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ticks {
    /// Control period, s.
    pub period: f64,
    /// Number of ticks (0 .. count − 1, at k · period).
    pub count: u32,
}

/// A time turned into a control tick.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Tick {
    /// The tick.
    pub index: u32,
    /// True when the time is on the tick (within a millionth of a period), false when it
    /// falls between ticks and was moved to the next one.
    pub exact: bool,
}

impl Tick {
    /// For a time between ticks, the warning that says so: `field` (`time` s) happens at
    /// the next tick.
    pub fn warning(&self, field: &str, time: f64, ticks: Ticks) -> Option<String> {
        (!self.exact).then(|| {
            format!(
                "{field}: {time} s falls between control ticks; it happens at the next one, {} s",
                ticks.time(self.index)
            )
        })
    }
}

impl Ticks {
    /// Time of tick `k`, s.
    pub fn time(&self, k: u32) -> f64 {
        f64::from(k) * self.period
    }

    /// The first tick at or after `t` (a time within a millionth of a period of a tick is on
    /// it); `u32::MAX` for times beyond the counter, 0 for NaN and negative times.
    pub fn at(&self, t: f64) -> Tick {
        let x = t / self.period;
        let nearest = x.round();
        let exact = (x - nearest).abs() <= 1e-6 * nearest.abs().max(1.0);
        let k = if exact { nearest } else { x.ceil() };
        // In [0, u32::MAX] after the clamp (a NaN clamps to NaN and casts to 0).
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let index = k.clamp(0.0, f64::from(u32::MAX)) as u32;
        Tick { index, exact }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_named_file_error_prints_each_cause_once() {
        let io = std::io::Error::new(std::io::ErrorKind::NotFound, "no such file");
        let inner = FileError::Io {
            file: "v.toml".to_owned(),
            source: io,
        };
        let outer = FileError::Named {
            file: "s.toml".to_owned(),
            field: "vehicle".to_owned(),
            source: Box::new(inner),
        };
        let text = outer.chain();
        assert_eq!(
            text,
            "s.toml: field `vehicle`: v.toml: cannot read the file: no such file"
        );
        assert_eq!(text.matches("no such file").count(), 1);
        assert_eq!(outer.field(), Some("vehicle"));
    }
}

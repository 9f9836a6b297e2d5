//! The board's build configuration: which vehicle and how fast, checked as the host checks it.
//!
//! A board has no simulator to configure it at boot: the preset and the control period
//! are given when the image is built (`AUV_BOARD_PRESET`, `AUV_BOARD_PERIOD_US`; defaults in
//! the image's `.cargo/config.toml`) and go through the same `Preset::from_name` and
//! `NodeConfig::new` as the `autopilot` binary's options. An image whose configuration is
//! refused stays disarmed and says why.

use auv_core::presets::Preset;
use auv_node::{NodeConfig, NodeConfigError};

/// Why a build configuration was refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum BoardConfigError {
    /// No preset of that name.
    UnknownPreset,
    /// The period is not a whole number of microseconds.
    PeriodNotANumber,
    /// The node refused the period.
    Node(NodeConfigError),
}

impl core::fmt::Display for BoardConfigError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::UnknownPreset => f.write_str("no vehicle preset of that name"),
            Self::PeriodNotANumber => f.write_str("the control period is not a number of µs"),
            Self::Node(error) => write!(f, "{error}"),
        }
    }
}

impl core::error::Error for BoardConfigError {}

/// A checked board configuration.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct BoardConfig {
    /// The vehicle.
    pub preset: Preset,
    /// The node on the bus, its period included.
    pub node: NodeConfig,
}

impl BoardConfig {
    /// The configuration named by `preset` and `period_us` (decimal µs).
    ///
    /// # Errors
    /// [`BoardConfigError`] for an unknown preset, a period that is not a number, or one the
    /// node refuses.
    pub fn parse(preset: &str, period_us: &str) -> Result<Self, BoardConfigError> {
        let preset = Preset::from_name(preset).ok_or(BoardConfigError::UnknownPreset)?;
        let period_us: u32 = period_us
            .trim()
            .parse()
            .map_err(|_| BoardConfigError::PeriodNotANumber)?;
        let node = NodeConfig::new(period_us).map_err(BoardConfigError::Node)?;
        Ok(Self { preset, node })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_known_preset_and_period_configure_the_node() {
        let config = BoardConfig::parse("remus100", "10000").unwrap();
        assert_eq!(config.preset, Preset::Remus100);
        assert_eq!(config.node.period_us(), 10_000);
        assert_eq!(config.node, NodeConfig::new(10_000).unwrap());
    }

    #[test]
    fn bad_names_and_periods_are_refused_with_a_reason() {
        assert_eq!(
            BoardConfig::parse("remus", "10000"),
            Err(BoardConfigError::UnknownPreset)
        );
        assert_eq!(
            BoardConfig::parse("remus100", "10 ms"),
            Err(BoardConfigError::PeriodNotANumber)
        );
        assert_eq!(
            BoardConfig::parse("remus100", "0"),
            Err(BoardConfigError::Node(NodeConfigError::Period))
        );
        assert_eq!(
            BoardConfig::parse("remus100", "2000000"),
            Err(BoardConfigError::Node(NodeConfigError::Period))
        );
        assert_eq!(
            BoardConfigError::UnknownPreset.to_string(),
            "no vehicle preset of that name"
        );
        assert!(
            BoardConfigError::PeriodNotANumber
                .to_string()
                .contains("not a number")
        );
        assert!(
            BoardConfigError::Node(NodeConfigError::Period)
                .to_string()
                .contains("period")
        );
    }
}

#![doc = include_str!("../README.md")]
#![warn(missing_docs)]
#![cfg_attr(not(test), no_std)]
#![cfg_attr(
    not(test),
    deny(
        clippy::unwrap_used,
        clippy::expect_used,
        clippy::panic,
        clippy::indexing_slicing
    )
)]

pub mod actuation;
pub mod autopilot;
pub mod check;
pub mod config;
pub mod control;
pub mod design;
pub mod estimator;
pub mod fault;
pub mod math;
pub mod mode;
pub mod params;
pub mod presets;
pub mod sample;
pub mod units;

pub use autopilot::{Autopilot, Outputs, VirtualLimits};
pub use config::{Config, ConfigError};
pub use fault::FaultFlags;
pub use mode::{CommandError, ManualCommand, ManualDemand, Mode, ModeRequest, Setpoint};
pub use sample::{Inputs, NavSample};

#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

pub mod hil;
pub mod mcu;
pub mod netem;
pub mod peers;
pub mod scenarios;

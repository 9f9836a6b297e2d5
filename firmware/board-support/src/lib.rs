//! # auv-board-support: what a vehicle board decides without its hardware
//!
//! The board image (`firmware/stm32g474`) is glue between embassy-stm32 and the node; what
//! in it is a decision, not a register write, lives here, `no_std` and tested on the host:
//!
//! - [`bit_timing`]: CAN FD prescaler and segments for a bit rate and sample point from the
//!   FDCAN kernel clock, with the transmitter delay compensation offset;
//! - [`filters`]: the hardware acceptance filters, built from the protocol's ID table;
//! - [`header`]: the transmit header (always FD with bit-rate switch);
//! - [`schedule`]: the control loop's deadlines and overrun rule, as on the host;
//! - [`config`]: the build configuration (preset, period), checked as the host checks it.
#![cfg_attr(not(test), no_std)]
#![warn(missing_docs)]
#![cfg_attr(
    not(test),
    deny(
        clippy::unwrap_used,
        clippy::expect_used,
        clippy::panic,
        clippy::indexing_slicing
    )
)]

pub mod bit_timing;
pub mod config;
pub mod filters;
pub mod header;
pub mod schedule;

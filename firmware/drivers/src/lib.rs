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

#[cfg(all(feature = "mock", not(test)))]
extern crate std;

pub mod depth;
pub mod leak;
#[cfg(any(test, feature = "mock"))]
pub mod mock;
pub mod ms5837;
pub mod servo;

pub use depth::DepthConversion;
pub use leak::{ActiveLevel, Leak, LeakDetector};
pub use ms5837::{Ms5837, Osr};
pub use servo::{FinServo, ServoCalibration, ServoSpec};

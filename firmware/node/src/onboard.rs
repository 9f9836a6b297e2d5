//! The node's own peripherals: what the board's drivers read in a step, and how it enters
//! the step.
//!
//! The bus brings the navigation sample; a board may also carry its own depth sensor (an
//! MS5837 on the autopilot's I²C) and a leak detector. [`Peripherals::read`] is called once
//! per step, before the core steps: an on-board depth replaces the depth of the sensor
//! frame's sample (a failed reading drops the sample, which the core counts towards
//! `SENSOR_STALE`), and a wet leak detector raises `FaultFlags::LEAK` on that step.
//! [`Peripherals::actuate`] is called once per step, after the core stepped, with the
//! surface commands: a board with PWM fin servos ([`fins`]) drives them there.

pub mod fins;

pub use fins::{FinPwm, WithFins};

use auv_core::actuation::allocation::MAX_SURFACES;
use auv_core::sample::NavSample;
use auv_core::units::{Meters, Radians};
use auv_drivers::depth::DepthConversion;
use auv_drivers::leak::{Leak, LeakDetector};
use auv_drivers::ms5837::Ms5837;
use embedded_hal::delay::DelayNs;
use embedded_hal::digital::InputPin;
use embedded_hal::i2c::I2c;

/// The depth the board measured this step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum OnboardDepth {
    /// No on-board depth sensor: the sensor frame's depth is used.
    #[default]
    NotFitted,
    /// The on-board sensor's depth.
    Reading(Meters),
    /// The on-board sensor is fitted but its reading failed: this step has no valid depth.
    Failed,
}

/// What the board's peripherals read in one step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Onboard {
    /// The on-board depth.
    pub depth: OnboardDepth,
    /// The leak detector's debounced state (dry when there is none).
    pub leak: Leak,
}

impl Onboard {
    /// No on-board peripheral.
    pub const NONE: Self = Self {
        depth: OnboardDepth::NotFitted,
        leak: Leak::Dry,
    };
}

/// The sample the core sees: the frame's, with its depth replaced by the on-board one
/// (none when the on-board reading failed).
pub fn apply(nav: Option<NavSample>, depth: OnboardDepth) -> Option<NavSample> {
    match depth {
        OnboardDepth::NotFitted => nav,
        OnboardDepth::Reading(depth) => nav.map(|s| NavSample { depth, ..s }),
        OnboardDepth::Failed => None,
    }
}

/// The board's peripherals, read once per step before the core steps and given the
/// surface commands once after it.
pub trait Peripherals {
    /// Reads every peripheral.
    fn read(&mut self) -> Onboard;

    /// Drives the board's own actuators (PWM fin servos) to this step's surface commands;
    /// a board without any ignores them.
    fn actuate(&mut self, surfaces: &[Radians; MAX_SURFACES]) {
        let _ = surfaces;
    }
}

/// A board without peripherals of its own.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoPeripherals;

impl Peripherals for NoPeripherals {
    fn read(&mut self) -> Onboard {
        Onboard::NONE
    }
}

/// An MS5837 depth sensor and an optional leak detector, through the drivers.
#[derive(Debug)]
pub struct DepthAndLeak<I, D, P> {
    sensor: Ms5837<I, D>,
    conversion: DepthConversion,
    leak: Option<LeakDetector<P>>,
    failures: u32,
}

impl<I: I2c, D: DelayNs, P: InputPin> DepthAndLeak<I, D, P> {
    /// The peripherals; `sensor` is initialised (reset, PROM, CRC) on the first read, and
    /// on every read after that until an initialisation succeeds.
    pub const fn new(
        sensor: Ms5837<I, D>,
        conversion: DepthConversion,
        leak: Option<LeakDetector<P>>,
    ) -> Self {
        Self {
            sensor,
            conversion,
            leak,
            failures: 0,
        }
    }

    /// Readings that failed (bus error, CRC, out of range) since start-up.
    pub const fn failures(&self) -> u32 {
        self.failures
    }

    fn depth(&mut self) -> OnboardDepth {
        let calibrated = self.sensor.prom().is_some() || self.sensor.init().is_ok();
        let reading = if calibrated {
            self.sensor.read().ok()
        } else {
            None
        };
        match reading {
            Some(reading) => OnboardDepth::Reading(reading.depth(&self.conversion)),
            None => {
                self.failures = self.failures.saturating_add(1);
                OnboardDepth::Failed
            }
        }
    }
}

impl<I: I2c, D: DelayNs, P: InputPin> Peripherals for DepthAndLeak<I, D, P> {
    fn read(&mut self) -> Onboard {
        Onboard {
            depth: self.depth(),
            leak: self.leak.as_mut().map_or(Leak::Dry, LeakDetector::poll),
        }
    }
}

#[cfg(test)]
mod tests;

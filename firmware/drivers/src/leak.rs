//! A leak detector on a digital input (a water-sensing probe such as Blue Robotics' SOS
//! leak sensor, whose output goes high when a probe is wet), debounced over N samples.
//!
//! The detector turns wet after `samples` consecutive wet readings and dry again after as
//! many dry ones, so a single splash of noise on the line changes nothing. A pin that
//! cannot be read counts as a wet sample: a detector that cannot be trusted must not keep
//! the vehicle diving. What a leak does is the core's `FaultFlags::LEAK` (docs/faults.md).

use embedded_hal::digital::InputPin;

/// Which level of the pin means water.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum ActiveLevel {
    /// High means wet (the SOS sensor's output).
    High,
    /// Low means wet (a probe pulling an input with a pull-up to ground).
    Low,
}

/// Why a [`LeakDetector`] was refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum LeakConfigError {
    /// The debounce needs at least one sample.
    ZeroSamples,
}

/// The debounced state of the probe.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Leak {
    /// No water.
    #[default]
    Dry,
    /// Water in the hull (or a probe that cannot be read).
    Wet,
}

/// Debounced leak detection on one input pin.
#[derive(Debug)]
pub struct LeakDetector<P> {
    pin: P,
    active: ActiveLevel,
    samples: u8,
    run: u8,
    state: Leak,
    read_errors: u32,
}

impl<P: InputPin> LeakDetector<P> {
    /// A detector that changes state after `samples` consecutive agreeing readings; it
    /// starts dry.
    pub fn new(pin: P, active: ActiveLevel, samples: u8) -> Result<Self, LeakConfigError> {
        if samples == 0 {
            return Err(LeakConfigError::ZeroSamples);
        }
        Ok(Self {
            pin,
            active,
            samples,
            run: 0,
            state: Leak::Dry,
            read_errors: 0,
        })
    }

    /// Reads the pin once and returns the debounced state.
    pub fn poll(&mut self) -> Leak {
        let level = match self.active {
            ActiveLevel::High => self.pin.is_high(),
            ActiveLevel::Low => self.pin.is_low(),
        };
        let wet = level.unwrap_or_else(|_| {
            self.read_errors = self.read_errors.saturating_add(1);
            true
        });
        let sample = if wet { Leak::Wet } else { Leak::Dry };
        if sample == self.state {
            self.run = 0;
        } else {
            self.run = self.run.saturating_add(1);
            if self.run >= self.samples {
                self.state = sample;
                self.run = 0;
            }
        }
        self.state
    }

    /// The debounced state after the last poll.
    pub const fn state(&self) -> Leak {
        self.state
    }

    /// Readings the pin failed (each counted as wet).
    pub const fn read_errors(&self) -> u32 {
        self.read_errors
    }

    /// Gives the pin back.
    pub fn release(self) -> P {
        self.pin
    }
}

#[cfg(test)]
mod tests;

//! One simulated autopilot board: an MS5837 on its I²C, a leak probe on an input, fin
//! servos on PWM outputs when fitted, one virtual clock; the plant's end sets the water and
//! reads the servos, the firmware's end is the node's [`DepthAndLeak`] peripherals and
//! [`FinPwm`] servos over the real drivers.

use auv_core::units::{DegreesCelsius, Meters};
use auv_drivers::depth::DepthConversion;
use auv_drivers::leak::{ActiveLevel, LeakConfigError, LeakDetector};
use auv_drivers::ms5837::{Ms5837, Osr};
use auv_node::onboard::{DepthAndLeak, FinPwm, WithFins};

use super::fins::{FinSpec, SimFins};
use super::ms5837::WaterError;
use super::{SimClock, SimDelay, SimLeakPin, SimMs5837, SimPwm};

/// What the board carries and how it is set up.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoardSpec {
    /// The MS5837's oversampling ratio.
    pub osr: Osr,
    /// Water density and surface pressure, for the plant's pressure and the driver's depth.
    pub conversion: DepthConversion,
    /// The water's temperature around the sensor.
    pub water_temperature: DegreesCelsius,
    /// The leak detector's debounce, polls.
    pub leak_samples: u8,
    /// The leak probe's wet level.
    pub leak_active: ActiveLevel,
    /// Fin servos on PWM outputs (`None`: the fins take their commands from the actuator
    /// frame, on the bus).
    pub fins: Option<FinSpec>,
}

/// The node's peripherals on this board (the fin servos are all absent without PWM fins).
pub type BoardPeripherals = WithFins<DepthAndLeak<SimMs5837, SimDelay, SimLeakPin>, SimPwm>;

/// Both ends of the board's devices (clones share them).
#[derive(Clone, Debug)]
pub struct SimBoard {
    spec: BoardSpec,
    clock: SimClock,
    sensor: SimMs5837,
    leak: SimLeakPin,
    fins: Option<SimFins>,
}

impl SimBoard {
    /// A board in air, dry.
    pub fn new(spec: BoardSpec) -> Self {
        let clock = SimClock::new();
        Self {
            spec,
            sensor: SimMs5837::new(clock.clone()),
            leak: SimLeakPin::new(spec.leak_active),
            fins: spec.fins.map(SimFins::new),
            clock,
        }
    }

    /// The set-up.
    pub const fn spec(&self) -> &BoardSpec {
        &self.spec
    }

    /// The plant's end: the sensor is at `depth` in the water (hydrostatic pressure with the
    /// spec's density and surface pressure, the spec's water temperature).
    ///
    /// # Errors
    /// [`WaterError`] when that is outside the part's range.
    pub fn set_depth(&self, depth: Meters) -> Result<(), WaterError> {
        let pressure = self.spec.conversion.pressure(depth);
        self.sensor.set_water(pressure, self.spec.water_temperature)
    }

    /// The plant's end: water at the leak probe, or not.
    pub fn set_leak(&self, wet: bool) {
        self.leak.set_wet(wet);
    }

    /// The plant's end of the PWM fin servos, when fitted.
    pub const fn fins(&self) -> Option<&SimFins> {
        self.fins.as_ref()
    }

    /// The firmware's end: the node's peripherals through the drivers.
    ///
    /// # Errors
    /// [`LeakConfigError`] for a debounce of 0 samples.
    pub fn peripherals(&self) -> Result<BoardPeripherals, LeakConfigError> {
        let sensor = Ms5837::new(
            self.sensor.clone(),
            SimDelay::new(self.clock.clone()),
            self.spec.osr,
        );
        let leak = LeakDetector::new(
            self.leak.clone(),
            self.spec.leak_active,
            self.spec.leak_samples,
        )?;
        Ok(WithFins {
            sensors: DepthAndLeak::new(sensor, self.spec.conversion, Some(leak)),
            fins: self
                .fins
                .as_ref()
                .map_or_else(|| FinPwm::new(Default::default()), SimFins::servos),
        })
    }
}

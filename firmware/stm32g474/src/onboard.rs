//! The board's own peripherals through `auv-drivers` (embedded-hal 1.0 over embassy-stm32):
//! the MS5837 depth sensor on I2C1, the leak detector on PC0, the fin servos on TIM3/TIM4.
//!
//! The control task reads the sensor and the leak pin once per step (`Node::step_with`)
//! and commands the servos with the step's surface angles. The MS5837 read is blocking:
//! two conversions at OSR 256 (0.6 ms each, datasheet maximum) inside the step, so the
//! control period must leave ~1.5 ms for it.

use auv_core::actuation::allocation::MAX_SURFACES;
use auv_core::units::Radians;
use auv_drivers::depth::DepthConversion;
use auv_drivers::leak::{ActiveLevel, LeakConfigError, LeakDetector};
use auv_drivers::ms5837::{Ms5837, Osr};
use auv_drivers::servo::{CalibrationError, FinServo, ServoCalibration, ServoSpec};
use auv_node::onboard::DepthAndLeak;
use embassy_stm32::gpio::{Input, OutputType, Pull};
use embassy_stm32::i2c::{self, I2c, Master};
use embassy_stm32::mode::Blocking;
use embassy_stm32::peripherals::{TIM3, TIM4};
use embassy_stm32::time::Hertz;
use embassy_stm32::timer::low_level::CountingMode;
use embassy_stm32::timer::simple_pwm::{PwmPin, SimplePwm, SimplePwmChannel};
use embassy_stm32::{Peri, peripherals};
use embassy_time::Delay;

/// The depth sensor and the leak detector, read by the node in each step.
pub type Sensors = DepthAndLeak<I2c<'static, Blocking, Master>, Delay, Input<'static>>;

/// Leak pin samples that must agree before the state changes (debounce).
const LEAK_SAMPLES: u8 = 3;

/// Every fin servo's calibration: a standard 50 Hz hobby servo, 1500 µs at 0°, 1000-2000 µs
/// for ±45°, end stops at ±35° of surface. A vehicle's measured calibration (its host-sim
/// vehicle file's `[[servo]]` tables) replaces it here.
pub const FIN_SERVO: ServoSpec = ServoSpec {
    period_us: 20_000.0,
    centre_us: 1_500.0,
    us_per_degree: 500.0 / 45.0,
    inverted: false,
    min_angle_deg: -35.0,
    max_angle_deg: 35.0,
    min_pulse_us: 1_000.0,
    max_pulse_us: 2_000.0,
};

/// Why the peripherals were not set up.
#[derive(Clone, Copy, Debug, PartialEq, Eq, defmt::Format)]
pub enum OnboardError {
    /// The servo calibration was refused.
    Calibration(CalibrationError),
    /// The leak detector's configuration was refused.
    Leak(LeakConfigError),
}

/// The MS5837 on I2C1 (PB8 SCL, PB9 SDA, 400 kHz) and the leak detector on PC0 (wet =
/// high, pulled down: a dry probe or a cut wire reads dry).
///
/// # Errors
/// [`OnboardError::Leak`] for a refused debounce count.
pub fn sensors(
    i2c1: Peri<'static, peripherals::I2C1>,
    scl: Peri<'static, peripherals::PB8>,
    sda: Peri<'static, peripherals::PB9>,
    leak: Peri<'static, peripherals::PC0>,
) -> Result<Sensors, OnboardError> {
    let mut config = i2c::Config::default();
    config.frequency = Hertz(400_000);
    let bus = I2c::new_blocking(i2c1, scl, sda, config);
    let sensor = Ms5837::new(bus, Delay, Osr::Osr256);
    let leak = LeakDetector::new(
        Input::new(leak, Pull::Down),
        ActiveLevel::High,
        LEAK_SAMPLES,
    )
    .map_err(OnboardError::Leak)?;
    Ok(DepthAndLeak::new(
        sensor,
        DepthConversion::SEA_WATER,
        Some(leak),
    ))
}

/// The surfaces' servos: tail fins 0-3 on TIM3 CH1-CH4 (PA6, PA7, PB0, PB1), surface 4
/// (a sail plane, where the vehicle has one) on TIM4 CH1 (PB6); 50 Hz.
pub struct Fins {
    tail: [FinServo<SimplePwmChannel<'static, TIM3>>; 4],
    sail: FinServo<SimplePwmChannel<'static, TIM4>>,
    /// Commands the PWM refused.
    pub errors: u32,
}

/// The timers and pins of the servos.
pub struct FinPins {
    /// Tail fin timer.
    pub tim3: Peri<'static, TIM3>,
    /// Sail plane timer.
    pub tim4: Peri<'static, TIM4>,
    /// TIM3 CH1.
    pub pa6: Peri<'static, peripherals::PA6>,
    /// TIM3 CH2.
    pub pa7: Peri<'static, peripherals::PA7>,
    /// TIM3 CH3.
    pub pb0: Peri<'static, peripherals::PB0>,
    /// TIM3 CH4.
    pub pb1: Peri<'static, peripherals::PB1>,
    /// TIM4 CH1.
    pub pb6: Peri<'static, peripherals::PB6>,
}

impl Fins {
    /// The servos at 50 Hz, every one at its neutral pulse.
    ///
    /// # Errors
    /// [`OnboardError::Calibration`] when [`FIN_SERVO`] is refused.
    pub fn new(pins: FinPins) -> Result<Self, OnboardError> {
        let calibration = ServoCalibration::new(&FIN_SERVO).map_err(OnboardError::Calibration)?;
        let rate = Hertz(50);
        let tail = SimplePwm::new(
            pins.tim3,
            Some(PwmPin::new(pins.pa6, OutputType::PushPull)),
            Some(PwmPin::new(pins.pa7, OutputType::PushPull)),
            Some(PwmPin::new(pins.pb0, OutputType::PushPull)),
            Some(PwmPin::new(pins.pb1, OutputType::PushPull)),
            rate,
            CountingMode::EdgeAlignedUp,
        )
        .split();
        let sail = SimplePwm::new(
            pins.tim4,
            Some(PwmPin::new(pins.pb6, OutputType::PushPull)),
            None,
            None,
            None,
            rate,
            CountingMode::EdgeAlignedUp,
        )
        .split();
        let servo = |mut channel: SimplePwmChannel<'static, TIM3>| {
            channel.enable();
            FinServo::new(channel, calibration)
        };
        let mut sail_channel = sail.ch1;
        sail_channel.enable();
        let mut fins = Self {
            tail: [
                servo(tail.ch1),
                servo(tail.ch2),
                servo(tail.ch3),
                servo(tail.ch4),
            ],
            sail: FinServo::new(sail_channel, calibration),
            errors: 0,
        };
        fins.command(&[Radians::new(0.0); MAX_SURFACES]);
        Ok(fins)
    }

    /// Drives every servo to its surface's angle (clamped to the calibration's limits).
    pub fn command(&mut self, surfaces: &[Radians; MAX_SURFACES]) {
        let [s0, s1, s2, s3, s4] = *surfaces;
        let results = [
            self.tail[0].command(s0).is_ok(),
            self.tail[1].command(s1).is_ok(),
            self.tail[2].command(s2).is_ok(),
            self.tail[3].command(s3).is_ok(),
            self.sail.command(s4).is_ok(),
        ];
        let failed = results.iter().filter(|ok| !**ok).count();
        self.errors = self
            .errors
            .saturating_add(u32::try_from(failed).unwrap_or(u32::MAX));
    }
}

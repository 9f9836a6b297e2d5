//! The TE MS5837-30BA pressure and temperature sensor (Blue Robotics' Bar30) on I²C.
//!
//! Sequence (MS5837-30BA datasheet): `Reset` (0x1E), then the PROM words at 0xA0..=0xAC
//! checked with CRC-4; each reading starts a D1 (pressure) conversion, waits the OSR's
//! conversion time through [`DelayNs`], reads the 24-bit result with `ADC read` (0x00), and
//! does the same for D2 (temperature); [`compensate()`] turns the pair into 0.01 °C and
//! 0.1 mbar with the datasheet's first- and second-order terms.

use auv_core::units::{DegreesCelsius, Meters, Pascals};
use embedded_hal::delay::DelayNs;
use embedded_hal::i2c::{ErrorKind, I2c};

use crate::depth::DepthConversion;

pub use compensate::{Compensated, compensate};
pub use prom::{PROM_WORDS, Prom, crc4};

pub mod compensate;
pub mod prom;

/// The sensor's 7-bit I²C address (fixed; the part has no address pin).
pub const ADDRESS: u8 = 0x76;
/// Reset command.
pub const CMD_RESET: u8 = 0x1E;
/// ADC read command (the 24-bit result of the last conversion, MSB first).
pub const CMD_ADC_READ: u8 = 0x00;
/// PROM read command of word 0; word n is at `CMD_PROM_READ + 2·n`.
pub const CMD_PROM_READ: u8 = 0xA0;
/// Convert D1 (pressure) at OSR 256; each OSR step adds 2.
pub const CMD_CONVERT_D1: u8 = 0x40;
/// Convert D2 (temperature) at OSR 256; each OSR step adds 2.
pub const CMD_CONVERT_D2: u8 = 0x50;
/// Wait after the reset command before the PROM is read, µs (a margin over the reload).
pub const RESET_DELAY_US: u32 = 10_000;

/// Oversampling ratio of a conversion: more samples, less noise, a longer conversion.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Osr {
    /// 256 samples.
    Osr256,
    /// 512 samples.
    Osr512,
    /// 1024 samples.
    Osr1024,
    /// 2048 samples.
    Osr2048,
    /// 4096 samples.
    Osr4096,
    /// 8192 samples.
    Osr8192,
}

impl Osr {
    /// Every OSR, fastest first.
    pub const ALL: [Self; 6] = [
        Self::Osr256,
        Self::Osr512,
        Self::Osr1024,
        Self::Osr2048,
        Self::Osr4096,
        Self::Osr8192,
    ];

    const fn step(self) -> u8 {
        match self {
            Self::Osr256 => 0,
            Self::Osr512 => 1,
            Self::Osr1024 => 2,
            Self::Osr2048 => 3,
            Self::Osr4096 => 4,
            Self::Osr8192 => 5,
        }
    }

    /// The number of samples (256 … 8192).
    pub const fn ratio(self) -> u32 {
        256 << self.step()
    }

    /// The datasheet's maximum conversion time, µs (the driver waits this long).
    pub const fn conversion_us(self) -> u32 {
        match self {
            Self::Osr256 => 600,
            Self::Osr512 => 1_170,
            Self::Osr1024 => 2_280,
            Self::Osr2048 => 4_540,
            Self::Osr4096 => 9_040,
            Self::Osr8192 => 18_080,
        }
    }

    /// The command that starts a D1 (pressure) conversion.
    pub const fn d1_command(self) -> u8 {
        CMD_CONVERT_D1 + 2 * self.step()
    }

    /// The command that starts a D2 (temperature) conversion.
    pub const fn d2_command(self) -> u8 {
        CMD_CONVERT_D2 + 2 * self.step()
    }
}

/// What went wrong talking to the sensor. Small and `Copy`: it can be counted, logged or
/// turned into a fault without allocation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Error {
    /// The I²C transfer failed (NACK, arbitration loss, bus error, ...).
    Bus(ErrorKind),
    /// The PROM's stored CRC-4 does not match the words read.
    Crc {
        /// CRC in C0's top four bits.
        stored: u8,
        /// CRC-4 of the words read.
        computed: u8,
    },
    /// A conversion read 0 (not finished or not started) or gave a temperature or pressure
    /// outside the sensor's range.
    OutOfRange,
    /// [`Ms5837::init`] has not succeeded yet, so there is no calibration to convert with.
    NotInitialised,
}

/// One reading.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Reading {
    /// The compensated values in the sensor's integer units.
    pub raw: Compensated,
    /// Absolute pressure.
    pub pressure: Pascals,
    /// Temperature of the sensor (the water around it, once settled).
    pub temperature: DegreesCelsius,
}

impl Reading {
    /// From the sensor's integer units.
    pub fn from_compensated(raw: Compensated) -> Self {
        // 0.1 mbar = 10 Pa, exact in f32 over the 30BA's range (≤ 3·10⁶ Pa < 2²⁴).
        #[allow(clippy::cast_precision_loss)]
        let pressure = Pascals::new(raw.deci_millibar as f32 * 10.0);
        #[allow(clippy::cast_precision_loss)]
        let temperature = DegreesCelsius::new(raw.centi_celsius as f32 / 100.0);
        Self {
            raw,
            pressure,
            temperature,
        }
    }

    /// Depth under `conversion`.
    pub fn depth(&self, conversion: &DepthConversion) -> Meters {
        conversion.depth(self.pressure)
    }
}

/// The driver: owns an I²C device and a delay.
#[derive(Debug)]
pub struct Ms5837<I, D> {
    i2c: I,
    delay: D,
    osr: Osr,
    prom: Option<Prom>,
}

impl<I: I2c, D: DelayNs> Ms5837<I, D> {
    /// A driver at `osr`; nothing is sent until [`Self::init`].
    pub const fn new(i2c: I, delay: D, osr: Osr) -> Self {
        Self {
            i2c,
            delay,
            osr,
            prom: None,
        }
    }

    /// Resets the sensor and reads and checks its PROM; may be repeated after an error.
    pub fn init(&mut self) -> Result<Prom, Error> {
        self.prom = None;
        self.i2c.write(ADDRESS, &[CMD_RESET]).map_err(bus)?;
        self.delay.delay_us(RESET_DELAY_US);
        let mut words = [0u16; PROM_WORDS];
        for (address, word) in (CMD_PROM_READ..).step_by(2).zip(words.iter_mut()) {
            let mut bytes = [0u8; 2];
            self.i2c
                .write_read(ADDRESS, &[address], &mut bytes)
                .map_err(bus)?;
            *word = u16::from_be_bytes(bytes);
        }
        let prom = Prom::from_words(words)
            .map_err(|(stored, computed)| Error::Crc { stored, computed })?;
        self.prom = Some(prom);
        Ok(prom)
    }

    /// One pressure and temperature reading: two conversions, each waited for.
    pub fn read(&mut self) -> Result<Reading, Error> {
        let prom = self.prom.ok_or(Error::NotInitialised)?;
        let d1 = self.convert(self.osr.d1_command())?;
        let d2 = self.convert(self.osr.d2_command())?;
        compensate(&prom, d1, d2)
            .map(Reading::from_compensated)
            .ok_or(Error::OutOfRange)
    }

    /// The OSR of every conversion.
    pub const fn osr(&self) -> Osr {
        self.osr
    }

    /// The calibration, once [`Self::init`] succeeded.
    pub const fn prom(&self) -> Option<Prom> {
        self.prom
    }

    /// Gives the bus and the delay back.
    pub fn release(self) -> (I, D) {
        (self.i2c, self.delay)
    }

    fn convert(&mut self, command: u8) -> Result<u32, Error> {
        self.i2c.write(ADDRESS, &[command]).map_err(bus)?;
        self.delay.delay_us(self.osr.conversion_us());
        let mut bytes = [0u8; 3];
        self.i2c
            .write_read(ADDRESS, &[CMD_ADC_READ], &mut bytes)
            .map_err(bus)?;
        let [high, middle, low] = bytes;
        Ok(u32::from_be_bytes([0, high, middle, low]))
    }
}

fn bus<E: embedded_hal::i2c::Error>(error: E) -> Error {
    Error::Bus(error.kind())
}

#[cfg(test)]
mod tests;

//! A simulated MS5837-30BA on I²C: its registers answer from the water's pressure and
//! temperature through the datasheet's conversion inverted.
//!
//! The PROM is the datasheet's worked-example calibration (C1..C6 = 34982, 36352, 20328,
//! 22354, 26646, 26146; C0 = 0x9340, whose CRC-4 nibble 0x9 is right). When the simulator
//! sets the water, the device finds the D2 whose compensated temperature (first and second
//! order) is the water's temperature rounded to 0.01 °C, then the D1 whose compensated
//! pressure is the pressure rounded to 0.1 mbar; the driver, converting D1 and D2 back,
//! reads exactly those. Commands follow the part: reset, PROM read, convert D1/D2 at any
//! OSR, ADC read; an ADC read before the conversion time has passed on the [`SimClock`],
//! or a second ADC read, gives 0, as the part does.

use std::sync::{Arc, Mutex, PoisonError};

use auv_core::units::{DegreesCelsius, Pascals};
use auv_drivers::ms5837::compensate::{compensate, first_order, second_order};
use auv_drivers::ms5837::{
    ADDRESS, CMD_ADC_READ, CMD_CONVERT_D1, CMD_CONVERT_D2, CMD_PROM_READ, CMD_RESET, Osr,
    PROM_WORDS, Prom,
};
use embedded_hal::i2c::{ErrorKind, ErrorType, I2c, NoAcknowledgeSource, Operation};

use super::SimClock;

/// The datasheet's worked-example PROM (valid CRC-4).
pub const PROM: [u16; PROM_WORDS] = [0x9340, 34982, 36352, 20328, 22354, 26646, 26146];

/// Largest value of the 24-bit ADC.
const ADC_MAX: u32 = 0x00FF_FFFF;

#[derive(Clone, Copy, Debug)]
struct Conversion {
    pressure: bool,
    osr: Osr,
    started_ns: u64,
}

#[derive(Debug)]
struct State {
    d1: u32,
    d2: u32,
    conversion: Option<Conversion>,
    resets: u32,
}

/// Both ends of the device: the firmware's `I2c` and the simulator's `set_water`.
#[derive(Clone, Debug)]
pub struct SimMs5837 {
    state: Arc<Mutex<State>>,
    clock: SimClock,
}

/// Why the water could not be set.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum WaterError {
    /// The temperature is outside −40…85 °C or not finite.
    #[error("water temperature outside the MS5837's −40…85 °C")]
    Temperature,
    /// The pressure is outside 0…30 bar, not finite, or beyond what the 24-bit ADC reaches
    /// at this temperature with this calibration.
    #[error("pressure outside the MS5837-30BA's 0…30 bar")]
    Pressure,
}

fn prom() -> Prom {
    // PROM's CRC is right by construction (checked by a test below).
    Prom::from_words(PROM).unwrap_or_else(|_| unreachable!("the fixed PROM passes CRC-4"))
}

/// Smallest x in 1..=ADC_MAX with f(x) ≥ target (f non-decreasing), or ADC_MAX.
fn search(target: i64, f: impl Fn(u32) -> i64) -> u32 {
    let (mut low, mut high) = (1u32, ADC_MAX);
    while low < high {
        let mid = low + (high - low) / 2;
        if f(mid) >= target {
            high = mid;
        } else {
            low = mid + 1;
        }
    }
    low
}

/// The raw D1, D2 the part gives in water at `pressure` and `temperature`.
pub fn raw_values(
    pressure: Pascals,
    temperature: DegreesCelsius,
) -> Result<(u32, u32), WaterError> {
    let t = f64::from(temperature.get());
    if !(t.is_finite() && (-40.0..=85.0).contains(&t)) {
        return Err(WaterError::Temperature);
    }
    let p = f64::from(pressure.get());
    if !(p.is_finite() && (0.0..=3.0e6).contains(&p)) {
        return Err(WaterError::Pressure);
    }
    let prom = prom();
    // Within ±8500 and 0..=300 000 after the checks above.
    #[allow(clippy::cast_possible_truncation)]
    let (centi, deci) = ((t * 100.0).round() as i64, (p / 10.0).round() as i64);
    let d2 = search(centi, |d2| {
        let first = first_order(&prom, d2);
        first.temp - second_order(&first).0
    });
    let d1 = search(deci, |d1| {
        compensate(&prom, d1, d2).map_or(i64::MIN, |c| i64::from(c.deci_millibar))
    });
    let read = compensate(&prom, d1, d2);
    if read.map(|c| i64::from(c.deci_millibar)) != Some(deci) {
        return Err(WaterError::Pressure);
    }
    Ok((d1, d2))
}

impl SimMs5837 {
    /// A sensor in air at the standard atmosphere and 15 °C, on `clock`.
    pub fn new(clock: SimClock) -> Self {
        let (d1, d2) =
            raw_values(Pascals::new(101_325.0), DegreesCelsius::new(15.0)).unwrap_or((0, 0));
        Self {
            state: Arc::new(Mutex::new(State {
                d1,
                d2,
                conversion: None,
                resets: 0,
            })),
            clock,
        }
    }

    /// The simulator's end: the water around the sensor now.
    ///
    /// # Errors
    /// [`WaterError`] when a value is outside the part's range (the registers keep the last
    /// good values).
    pub fn set_water(
        &self,
        pressure: Pascals,
        temperature: DegreesCelsius,
    ) -> Result<(), WaterError> {
        let (d1, d2) = raw_values(pressure, temperature)?;
        let mut state = self.lock();
        state.d1 = d1;
        state.d2 = d2;
        Ok(())
    }

    /// Reset commands received.
    pub fn resets(&self) -> u32 {
        self.lock().resets
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, State> {
        self.state.lock().unwrap_or_else(PoisonError::into_inner)
    }

    fn command(&self, byte: u8) -> Result<(), ErrorKind> {
        let mut state = self.lock();
        if byte == CMD_RESET {
            state.conversion = None;
            state.resets += 1;
            return Ok(());
        }
        let osr = |base: u8| {
            Osr::ALL
                .into_iter()
                .find(|o| o.d1_command() - CMD_CONVERT_D1 + base == byte)
        };
        let (pressure, osr) = match (osr(CMD_CONVERT_D1), osr(CMD_CONVERT_D2)) {
            (Some(o), _) => (true, o),
            (_, Some(o)) => (false, o),
            _ => return Err(ErrorKind::NoAcknowledge(NoAcknowledgeSource::Data)),
        };
        state.conversion = Some(Conversion {
            pressure,
            osr,
            started_ns: self.clock.now_ns(),
        });
        Ok(())
    }

    fn read_register(&self, byte: u8, out: &mut [u8]) -> Result<(), ErrorKind> {
        if byte == CMD_ADC_READ {
            let mut state = self.lock();
            let value = match state.conversion.take() {
                Some(c)
                    if self.clock.now_ns().saturating_sub(c.started_ns)
                        >= u64::from(c.osr.conversion_us()) * 1000 =>
                {
                    if c.pressure {
                        state.d1
                    } else {
                        state.d2
                    }
                }
                _ => 0,
            };
            let [_, high, middle, low] = value.to_be_bytes();
            copy(&[high, middle, low], out);
            return Ok(());
        }
        let index = byte.wrapping_sub(CMD_PROM_READ);
        match PROM.get(usize::from(index / 2)) {
            Some(word) if index.is_multiple_of(2) => {
                copy(&word.to_be_bytes(), out);
                Ok(())
            }
            _ => Err(ErrorKind::NoAcknowledge(NoAcknowledgeSource::Data)),
        }
    }
}

fn copy(from: &[u8], to: &mut [u8]) {
    for (slot, byte) in to
        .iter_mut()
        .zip(from.iter().chain(std::iter::repeat(&0xFF)))
    {
        *slot = *byte;
    }
}

impl ErrorType for SimMs5837 {
    type Error = ErrorKind;
}

impl I2c for SimMs5837 {
    fn transaction(
        &mut self,
        address: u8,
        operations: &mut [Operation<'_>],
    ) -> Result<(), Self::Error> {
        if address != ADDRESS {
            return Err(ErrorKind::NoAcknowledge(NoAcknowledgeSource::Address));
        }
        let mut last_command = None;
        for operation in operations {
            match operation {
                Operation::Write(bytes) => {
                    // A register address followed by a read, or a command on its own.
                    if let [byte] = bytes {
                        last_command = Some(*byte);
                    } else {
                        return Err(ErrorKind::NoAcknowledge(NoAcknowledgeSource::Data));
                    }
                }
                Operation::Read(buffer) => {
                    let byte = last_command
                        .take()
                        .ok_or(ErrorKind::NoAcknowledge(NoAcknowledgeSource::Data))?;
                    self.read_register(byte, buffer)?;
                }
            }
        }
        if let Some(byte) = last_command {
            self.command(byte)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests;

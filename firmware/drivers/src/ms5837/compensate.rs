//! The MS5837-30BA's conversion of the raw ADC values D1 (pressure) and D2 (temperature)
//! into temperature and pressure, with the datasheet's second-order compensation. Integer
//! arithmetic exactly as the datasheet's flow chart; its divisions by 2ⁿ are arithmetic
//! shifts (they round towards −∞, which is what reproduces the datasheet's worked example,
//! TEMP = 1981 from dT·C6 = −155 882 452).

use super::prom::Prom;

/// A compensated reading in the sensor's own integer units.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Compensated {
    /// Temperature, 0.01 °C.
    pub centi_celsius: i32,
    /// Absolute pressure, 0.1 mbar (10 Pa).
    pub deci_millibar: i32,
}

/// The sensor's specified temperature range, 0.01 °C (−40 to +85 °C).
pub const TEMPERATURE_RANGE: core::ops::RangeInclusive<i32> = -4000..=8500;
/// The 30BA's pressure range, 0.1 mbar (0 to 30 bar).
pub const PRESSURE_RANGE: core::ops::RangeInclusive<i32> = 0..=300_000;

/// First-order values of the datasheet's flow chart (before the second-order terms).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FirstOrder {
    /// dT = D2 − C5·2⁸.
    pub dt: i64,
    /// TEMP = 2000 + dT·C6/2²³, 0.01 °C.
    pub temp: i64,
    /// OFF = C2·2¹⁶ + C4·dT/2⁷.
    pub off: i64,
    /// SENS = C1·2¹⁵ + C3·dT/2⁸.
    pub sens: i64,
}

/// The first-order terms.
pub fn first_order(prom: &Prom, d2: u32) -> FirstOrder {
    let dt = i64::from(d2) - (prom.coefficient(5) << 8);
    let temp = 2000 + ((dt * prom.coefficient(6)) >> 23);
    let off = (prom.coefficient(2) << 16) + ((prom.coefficient(4) * dt) >> 7);
    let sens = (prom.coefficient(1) << 15) + ((prom.coefficient(3) * dt) >> 8);
    FirstOrder {
        dt,
        temp,
        off,
        sens,
    }
}

/// The extra OFFi and SENSi terms below −15 °C: 7·(TEMP + 1500)² and 4·(TEMP + 1500)².
fn very_cold(temp: i64) -> (i64, i64) {
    if temp < -1500 {
        let very = temp + 1500;
        (7 * very * very, 4 * very * very)
    } else {
        (0, 0)
    }
}

/// The second-order corrections (Ti, OFFi, SENSi) of the datasheet for the 30BA.
pub fn second_order(first: &FirstOrder) -> (i64, i64, i64) {
    let cold = first.temp - 2000;
    if first.temp < 2000 {
        let ti = (3 * first.dt * first.dt) >> 33;
        let (off_very, sens_very) = very_cold(first.temp);
        let offi = ((3 * cold * cold) >> 1) + off_very;
        let sensi = ((5 * cold * cold) >> 3) + sens_very;
        (ti, offi, sensi)
    } else {
        let ti = (2 * first.dt * first.dt) >> 37;
        let offi = (cold * cold) >> 4;
        (ti, offi, 0)
    }
}

/// D1 and D2 to temperature and pressure (first and second order); `None` when a raw
/// value is 0 (the sensor answers 0 to an ADC read without a finished conversion) or the
/// result is outside the sensor's range.
pub fn compensate(prom: &Prom, d1: u32, d2: u32) -> Option<Compensated> {
    if d1 == 0 || d2 == 0 {
        return None;
    }
    let first = first_order(prom, d2);
    let (ti, offi, sensi) = second_order(&first);
    let off = first.off - offi;
    let sens = first.sens - sensi;
    let pressure = (((i64::from(d1) * sens) >> 21) - off) >> 13;
    let temperature = first.temp - ti;
    let centi_celsius = i32::try_from(temperature).ok()?;
    let deci_millibar = i32::try_from(pressure).ok()?;
    (TEMPERATURE_RANGE.contains(&centi_celsius) && PRESSURE_RANGE.contains(&deci_millibar))
        .then_some(Compensated {
            centi_celsius,
            deci_millibar,
        })
}

//! Driver tests against embedded-hal-mock transaction lists.
//!
//! Reference values: the worked example of TE Connectivity's MS5837-30BA datasheet
//! ("Pressure and temperature calculation", typical values): C1..C6 = 34982, 36352, 20328,
//! 22354, 26646, 26146, D1 = 4 958 179, D2 = 6 815 414 give dT = −5962, TEMP = 1981
//! (19.81 °C) and P = 39 998 (3999.8 mbar). The stored CRC of that PROM is 0x9 (C0 = 0x9340
//! here, as in the sensor's 30BA26 product version). The second-order and out-of-range
//! cases use values worked by hand with the datasheet's formulas (shown in each test).
#![allow(clippy::float_cmp)] // exact values (10 Pa steps, the period) are the point

use embedded_hal::i2c::ErrorKind;
use embedded_hal_mock::eh1::delay::{CheckedDelay, Transaction as Delay};
use embedded_hal_mock::eh1::i2c::{Mock as I2cMock, Transaction as I2c};

use super::*;
use crate::depth::DepthConversion;

use crate::mock::{
    EXAMPLE_D1, EXAMPLE_D2, EXAMPLE_PROM, conversion_transactions as conversion,
    init_transactions as prom_transactions,
};

fn example_prom() -> Prom {
    Prom::from_words(EXAMPLE_PROM).unwrap()
}

#[test]
fn datasheet_example_prom_passes_crc4() {
    assert_eq!(crc4(&EXAMPLE_PROM), 0x9);
    assert!(Prom::from_words(EXAMPLE_PROM).is_ok());
}

#[test]
fn crc4_matches_the_datasheets_routine_on_other_proms() {
    // CRCs of random PROMs computed with the datasheet's C routine, transliterated.
    let cases: [([u16; PROM_WORDS], u8); 5] = [
        (
            [0x15c1, 0x7a8b, 0x4561, 0xe220, 0xf49f, 0x378d, 0xb60b],
            0x6,
        ),
        (
            [0x968d, 0xb264, 0xefe9, 0xb725, 0x69dd, 0x3254, 0x1cc1],
            0x2,
        ),
        (
            [0x22b6, 0x3afd, 0xcb2e, 0x08d6, 0x9414, 0x6485, 0xdeb2],
            0x7,
        ),
        (
            [0x6961, 0x30b4, 0xd614, 0xe4d5, 0xcdf7, 0xe933, 0x0fa5],
            0x2,
        ),
        ([0, 0, 0, 0, 10_000, 65_535, 0], 0xe),
    ];
    for (words, crc) in cases {
        assert_eq!(crc4(&words), crc, "{words:04x?}");
    }
}

#[test]
fn the_prom_keeps_the_words_read() {
    assert_eq!(example_prom().words(), EXAMPLE_PROM);
    assert_eq!(example_prom().coefficient(6), 26146);
    assert_eq!(example_prom().coefficient(7), 0);
}

#[test]
fn a_flipped_bit_anywhere_in_the_prom_fails_crc4() {
    for word in 0..PROM_WORDS {
        for bit in 0..16 {
            let mut words = EXAMPLE_PROM;
            words[word] ^= 1 << bit;
            assert!(
                Prom::from_words(words).is_err(),
                "word {word} bit {bit} went unnoticed"
            );
        }
    }
}

#[test]
fn datasheet_example_first_order_terms() {
    let first = compensate::first_order(&example_prom(), EXAMPLE_D2);
    assert_eq!(first.dt, -5962);
    assert_eq!(first.temp, 1981);
    // OFF = 36352·2¹⁶ + ⌊22354·(−5962)/2⁷⌋, SENS = 34982·2¹⁵ + ⌊20328·(−5962)/2⁸⌋.
    assert_eq!(first.off, 2_381_323_464);
    assert_eq!(first.sens, 1_145_816_755);
}

#[test]
fn datasheet_example_compensates_to_19_81_c_and_3999_8_mbar() {
    let out = compensate(&example_prom(), EXAMPLE_D1, EXAMPLE_D2).unwrap();
    // TEMP < 20 °C: Ti = ⌊3·5962²/2³³⌋ = 0, OFFi = ⌊3·19²/2⌋ = 541, SENSi = ⌊5·19²/8⌋ = 225:
    // neither changes the datasheet's rounded result.
    assert_eq!(
        compensate::second_order(&compensate::first_order(&example_prom(), EXAMPLE_D2)),
        (0, 541, 225)
    );
    assert_eq!(out.centi_celsius, 1981);
    assert_eq!(out.deci_millibar, 39_998);
}

#[test]
fn warm_water_uses_the_high_temperature_second_order_terms() {
    // D2 = 7 200 000: dT = 378 624, TEMP = 2000 + ⌊378624·26146/2²³⌋ = 3180 (31.80 °C);
    // Ti = ⌊2·dT²/2³⁷⌋ = 2, OFFi = ⌊1180²/16⌋ = 87 025, SENSi = 0.
    let first = compensate::first_order(&example_prom(), 7_200_000);
    assert_eq!(first.temp, 3180);
    assert_eq!(compensate::second_order(&first), (2, 87_025, 0));
    let out = compensate(&example_prom(), EXAMPLE_D1, 7_200_000).unwrap();
    assert_eq!(out.centi_celsius, 3178);
    // OFF2 = 2 381 323 464 + ⌊22354·378624/2⁷⌋ − 87 025, SENS2 = 34982·2¹⁵ + ⌊20328·378624/2⁸⌋;
    // P = ⌊(⌊D1·SENS2/2²¹⌋ − OFF2)/2¹³⌋.
    let off2: i64 = 36352 * 65536 + ((22354 * 378_624) >> 7) - 87_025;
    let sens2: i64 = 34982 * 32768 + ((20328 * 378_624) >> 8);
    let p = (((4_958_179 * sens2) >> 21) - off2) >> 13;
    assert_eq!(i64::from(out.deci_millibar), p);
}

#[test]
fn very_cold_water_adds_the_below_minus_15_c_terms() {
    // D2 = 5 000 000: dT = −1 821 376, TEMP = 2000 + ⌊−1821376·26146/2²³⌋ = −3677 (−36.77 °C),
    // below −15 °C: OFFi = ⌊3·5677²/2⌋ + 7·2177², SENSi = ⌊5·5677²/8⌋ + 4·2177².
    let first = compensate::first_order(&example_prom(), 5_000_000);
    assert_eq!(first.temp, -3677);
    let (ti, offi, sensi) = compensate::second_order(&first);
    assert_eq!(ti, (3 * 1_821_376_i64 * 1_821_376) >> 33);
    assert_eq!(offi, ((3 * 5677 * 5677) >> 1) + 7 * 2177 * 2177);
    assert_eq!(sensi, ((5 * 5677 * 5677) >> 3) + 4 * 2177 * 2177);
}

#[test]
fn cold_water_between_minus_15_and_20_c_skips_the_very_cold_terms() {
    // D2 = 6 500 000: dT = −321 376, TEMP = 2000 + ⌊−321376·26146/2²³⌋ = 998 (9.98 °C).
    let first = compensate::first_order(&example_prom(), 6_500_000);
    assert_eq!(first.temp, 998);
    let (ti, offi, sensi) = compensate::second_order(&first);
    assert_eq!(ti, (3 * 321_376_i64 * 321_376) >> 33);
    assert_eq!(offi, (3 * 1002 * 1002) >> 1);
    assert_eq!(sensi, (5 * 1002 * 1002) >> 3);
}

#[test]
fn cold_water_pressure_uses_the_second_order_sensitivity() {
    // D2 = 6 500 000 (9.98 °C): OFF2 = OFF − ⌊3·1002²/2⌋, SENS2 = SENS − ⌊5·1002²/8⌋,
    // P = ⌊(⌊D1·SENS2/2²¹⌋ − OFF2)/2¹³⌋.
    let first = compensate::first_order(&example_prom(), 6_500_000);
    let off2 = first.off - ((3 * 1002 * 1002) >> 1);
    let sens2 = first.sens - ((5 * 1002 * 1002) >> 3);
    let p = (((i64::from(EXAMPLE_D1) * sens2) >> 21) - off2) >> 13;
    let out = compensate(&example_prom(), EXAMPLE_D1, 6_500_000).unwrap();
    assert_eq!(i64::from(out.deci_millibar), p);
    let ti = (3 * first.dt * first.dt) >> 33;
    assert_eq!(i64::from(out.centi_celsius), first.temp - ti);
}

#[test]
fn a_zero_d1_is_refused_even_where_the_formula_would_give_a_pressure() {
    // C4 = 10 000, C5 = 65 535, everything else 0: with D2 = 1, OFF < 0 and SENS = 0, so the
    // formula gives the same in-range pressure for any D1; only the zero check refuses D1 = 0.
    let mut words = [0, 0, 0, 0, 10_000, 65_535, 0];
    words[0] = u16::from(crc4(&words)) << 12;
    let prom = Prom::from_words(words).unwrap();
    assert!(compensate(&prom, 1, 1).is_some());
    assert_eq!(compensate(&prom, 0, 1), None);
}

#[test]
fn minus_15_c_exactly_is_not_very_cold() {
    let first = compensate::FirstOrder {
        dt: 0,
        temp: -1500,
        off: 0,
        sens: 0,
    };
    assert_eq!(
        compensate::second_order(&first),
        (0, (3 * 3500 * 3500) >> 1, (5 * 3500 * 3500) >> 3)
    );
    let twenty = compensate::FirstOrder {
        temp: 2000,
        ..first
    };
    assert_eq!(compensate::second_order(&twenty), (0, 0, 0));
}

#[test]
fn zero_adc_results_and_out_of_range_values_are_refused() {
    let prom = example_prom();
    assert_eq!(compensate(&prom, 0, EXAMPLE_D2), None);
    assert_eq!(compensate(&prom, EXAMPLE_D1, 0), None);
    // D2 = 16 777 215 (full scale): TEMP = 2000 + ⌊(16777215 − 6821376)·26146/2²³⌋ ≈ 330 °C.
    assert_eq!(compensate(&prom, EXAMPLE_D1, 0x00FF_FFFF), None);
    // D1 = 1: far below 0 bar.
    assert_eq!(compensate(&prom, 1, EXAMPLE_D2), None);
}

#[test]
fn the_range_limits_themselves_are_accepted() {
    assert!(compensate::TEMPERATURE_RANGE.contains(&-4000));
    assert!(compensate::TEMPERATURE_RANGE.contains(&8500));
    assert!(!compensate::TEMPERATURE_RANGE.contains(&8501));
    assert!(compensate::PRESSURE_RANGE.contains(&0));
    assert!(compensate::PRESSURE_RANGE.contains(&300_000));
    assert!(!compensate::PRESSURE_RANGE.contains(&300_001));
}

#[test]
fn init_resets_reads_the_prom_and_checks_it() {
    let i2c = I2cMock::new(&prom_transactions(&EXAMPLE_PROM));
    let delay = CheckedDelay::new(&[Delay::delay_us(RESET_DELAY_US)]);
    let mut sensor = Ms5837::new(i2c, delay, Osr::Osr1024);
    assert_eq!(sensor.prom(), None);
    assert_eq!(sensor.init(), Ok(example_prom()));
    assert_eq!(sensor.prom(), Some(example_prom()));
    let (mut i2c, mut delay) = sensor.release();
    i2c.done();
    delay.done();
}

#[test]
fn init_with_a_corrupt_prom_reports_the_crc_mismatch() {
    let mut words = EXAMPLE_PROM;
    words[3] ^= 0x0100;
    let computed = crc4(&words);
    let i2c = I2cMock::new(&prom_transactions(&words));
    let delay = CheckedDelay::new(&[Delay::delay_us(RESET_DELAY_US)]);
    let mut sensor = Ms5837::new(i2c, delay, Osr::Osr1024);
    assert_eq!(
        sensor.init(),
        Err(Error::Crc {
            stored: 0x9,
            computed
        })
    );
    assert_eq!(sensor.read(), Err(Error::NotInitialised));
    let (mut i2c, mut delay) = sensor.release();
    i2c.done();
    delay.done();
}

#[test]
fn a_nack_during_init_is_a_bus_error() {
    let i2c = I2cMock::new(&[I2c::write(ADDRESS, vec![CMD_RESET]).with_error(ErrorKind::Other)]);
    let delay = CheckedDelay::new(&[]);
    let mut sensor = Ms5837::new(i2c, delay, Osr::Osr256);
    assert_eq!(sensor.init(), Err(Error::Bus(ErrorKind::Other)));
    let (mut i2c, mut delay) = sensor.release();
    i2c.done();
    delay.done();
}

#[test]
fn read_converts_d1_then_d2_waiting_the_osr_time() {
    for osr in Osr::ALL {
        let mut list = prom_transactions(&EXAMPLE_PROM);
        list.extend(conversion(osr.d1_command(), EXAMPLE_D1));
        list.extend(conversion(osr.d2_command(), EXAMPLE_D2));
        let i2c = I2cMock::new(&list);
        let delay = CheckedDelay::new(&[
            Delay::delay_us(RESET_DELAY_US),
            Delay::delay_us(osr.conversion_us()),
            Delay::delay_us(osr.conversion_us()),
        ]);
        let mut sensor = Ms5837::new(i2c, delay, osr);
        assert_eq!(sensor.osr(), osr);
        sensor.init().unwrap();
        let reading = sensor.read().unwrap();
        assert_eq!(reading.raw.deci_millibar, 39_998);
        assert_eq!(reading.pressure.get(), 399_980.0);
        assert!((reading.temperature.get() - 19.81).abs() < 1e-5);
        let (mut i2c, mut delay) = sensor.release();
        i2c.done();
        delay.done();
    }
}

#[test]
fn osr_commands_and_times_follow_the_datasheet_table() {
    let d1: Vec<u8> = Osr::ALL.iter().map(|o| o.d1_command()).collect();
    let d2: Vec<u8> = Osr::ALL.iter().map(|o| o.d2_command()).collect();
    let us: Vec<u32> = Osr::ALL.iter().map(|o| o.conversion_us()).collect();
    let ratio: Vec<u32> = Osr::ALL.iter().map(|o| o.ratio()).collect();
    assert_eq!(ratio, [256, 512, 1024, 2048, 4096, 8192]);
    assert_eq!(d1, [0x40, 0x42, 0x44, 0x46, 0x48, 0x4A]);
    assert_eq!(d2, [0x50, 0x52, 0x54, 0x56, 0x58, 0x5A]);
    assert_eq!(us, [600, 1_170, 2_280, 4_540, 9_040, 18_080]);
}

#[test]
fn an_unfinished_conversion_reading_zero_is_out_of_range() {
    let mut list = prom_transactions(&EXAMPLE_PROM);
    list.extend(conversion(Osr::Osr256.d1_command(), 0));
    list.extend(conversion(Osr::Osr256.d2_command(), EXAMPLE_D2));
    let i2c = I2cMock::new(&list);
    let delay = CheckedDelay::new(&[
        Delay::delay_us(RESET_DELAY_US),
        Delay::delay_us(600),
        Delay::delay_us(600),
    ]);
    let mut sensor = Ms5837::new(i2c, delay, Osr::Osr256);
    sensor.init().unwrap();
    assert_eq!(sensor.read(), Err(Error::OutOfRange));
    let (mut i2c, mut delay) = sensor.release();
    i2c.done();
    delay.done();
}

#[test]
fn a_bus_error_on_the_adc_read_is_reported() {
    let mut list = prom_transactions(&EXAMPLE_PROM);
    list.push(I2c::write(ADDRESS, vec![Osr::Osr512.d1_command()]));
    list.push(
        I2c::write_read(ADDRESS, vec![CMD_ADC_READ], vec![0, 0, 0])
            .with_error(ErrorKind::ArbitrationLoss),
    );
    let i2c = I2cMock::new(&list);
    let delay = CheckedDelay::new(&[Delay::delay_us(RESET_DELAY_US), Delay::delay_us(1_170)]);
    let mut sensor = Ms5837::new(i2c, delay, Osr::Osr512);
    sensor.init().unwrap();
    assert_eq!(sensor.read(), Err(Error::Bus(ErrorKind::ArbitrationLoss)));
    let (mut i2c, mut delay) = sensor.release();
    i2c.done();
    delay.done();
}

#[test]
fn the_example_reading_is_29_metres_of_sea_water() {
    let reading = Reading::from_compensated(Compensated {
        centi_celsius: 1981,
        deci_millibar: 39_998,
    });
    // (399 980 − 101 325) Pa / (1025 kg/m³ · 9.80665 m/s²) = 29.711 m.
    let depth = reading.depth(&DepthConversion::SEA_WATER).get();
    assert!((depth - 29.711).abs() < 1e-3, "{depth}");
}

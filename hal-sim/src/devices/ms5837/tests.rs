//! The simulated devices read back through the real drivers.

use super::*;
use crate::devices::{SimDelay, SimLeakPin, SimPwm};
use auv_core::units::Meters;
use auv_drivers::depth::DepthConversion;
use auv_drivers::leak::{ActiveLevel, Leak, LeakDetector};
use auv_drivers::ms5837::{Error, Ms5837, crc4, prom::stored_crc};
use auv_drivers::servo::{FinServo, ServoCalibration, ServoSpec};

fn sensor(osr: Osr) -> (SimMs5837, Ms5837<SimMs5837, SimDelay>) {
    let clock = SimClock::new();
    let device = SimMs5837::new(clock.clone());
    let driver = Ms5837::new(device.clone(), SimDelay::new(clock), osr);
    (device, driver)
}

#[test]
fn the_fixed_prom_passes_crc4() {
    assert_eq!(crc4(&PROM), stored_crc(&PROM));
}

#[test]
fn the_driver_reads_back_the_depth_within_half_a_count() {
    let conversion = DepthConversion::SEA_WATER;
    let (device, mut driver) = sensor(Osr::Osr1024);
    driver.init().unwrap();
    assert_eq!(device.resets(), 1);
    // Half a count of 10 Pa in sea water: 0.50 mm (plus f32 rounding of the pressure).
    let half_count = 5.0 / (1025.0 * 9.806_65) + 1e-5;
    for depth in [0.0_f32, 0.3, 1.0, 9.87, 15.0, 42.42, 100.0, 250.0] {
        let pressure = conversion.pressure(Meters::new(depth));
        device
            .set_water(pressure, DegreesCelsius::new(12.5))
            .unwrap();
        let reading = driver.read().unwrap();
        let error = (reading.depth(&conversion).get() - depth).abs();
        assert!(error <= half_count, "{depth} m read as {:?}", reading);
        assert!((reading.temperature.get() - 12.5).abs() < 0.006);
    }
}

#[test]
fn every_temperature_compensation_branch_reads_back() {
    let (device, mut driver) = sensor(Osr::Osr256);
    driver.init().unwrap();
    for celsius in [-39.0_f32, -20.0, -15.0, 0.0, 19.99, 20.0, 35.0, 45.0] {
        device
            .set_water(Pascals::new(200_000.0), DegreesCelsius::new(celsius))
            .unwrap();
        let reading = driver.read().unwrap();
        assert!(
            (reading.temperature.get() - celsius).abs() < 0.006,
            "{celsius}"
        );
        assert_eq!(reading.raw.deci_millibar, 20_000, "{celsius}");
    }
}

#[test]
fn water_outside_the_parts_range_is_refused() {
    let (device, _) = sensor(Osr::Osr256);
    let t = DegreesCelsius::new(10.0);
    assert_eq!(
        device.set_water(Pascals::new(f32::NAN), t),
        Err(WaterError::Pressure)
    );
    assert_eq!(
        device.set_water(Pascals::new(3.1e6), t),
        Err(WaterError::Pressure)
    );
    assert_eq!(
        device.set_water(Pascals::new(1e5), DegreesCelsius::new(90.0)),
        Err(WaterError::Temperature)
    );
    // This calibration's 24-bit D1 cannot reach 2 bar at 84 °C.
    assert_eq!(
        device.set_water(Pascals::new(2e5), DegreesCelsius::new(84.0)),
        Err(WaterError::Pressure)
    );
}

/// A driver that does not wait the conversion out reads 0, which it must refuse.
#[test]
fn an_adc_read_before_the_conversion_ends_reads_zero() {
    struct NoDelay;
    impl embedded_hal::delay::DelayNs for NoDelay {
        fn delay_ns(&mut self, _ns: u32) {}
    }
    let device = SimMs5837::new(SimClock::new());
    let mut driver = Ms5837::new(device, NoDelay, Osr::Osr8192);
    driver.init().unwrap();
    assert_eq!(driver.read(), Err(Error::OutOfRange));
}

#[test]
fn another_address_is_not_acknowledged() {
    let mut device = SimMs5837::new(SimClock::new());
    assert_eq!(
        device.write(0x77, &[CMD_RESET]),
        Err(ErrorKind::NoAcknowledge(NoAcknowledgeSource::Address))
    );
    assert!(device.write(ADDRESS, &[0x33]).is_err());
}

#[test]
fn a_servo_on_a_sim_pwm_is_read_back_as_its_angle() {
    let calibration = ServoCalibration::new(&ServoSpec {
        period_us: 20_000.0,
        centre_us: 1500.0,
        us_per_degree: 10.0,
        inverted: true,
        min_angle_deg: -25.0,
        max_angle_deg: 25.0,
        min_pulse_us: 1000.0,
        max_pulse_us: 2000.0,
    })
    .unwrap();
    let pwm = SimPwm::new(u16::MAX);
    assert_eq!(pwm.angle(&calibration), None);
    let mut servo = FinServo::new(pwm.clone(), calibration);
    for degrees in [-25.0_f32, -3.0, 0.0, 11.0, 25.0] {
        servo
            .command(auv_core::units::Radians::from_degrees(degrees))
            .unwrap();
        // One count of 65 535 per 20 ms is 0.31 µs, 0.031° at 10 µs/°.
        let read = pwm.angle(&calibration).unwrap().to_degrees();
        assert!((read - degrees).abs() < 0.02, "{degrees}° read as {read}°");
    }
}

#[test]
fn a_tripped_leak_pin_is_seen_after_the_debounce() {
    for active in [ActiveLevel::High, ActiveLevel::Low] {
        let pin = SimLeakPin::new(active);
        let mut detector = LeakDetector::new(pin.clone(), active, 3).unwrap();
        assert_eq!(detector.poll(), Leak::Dry);
        pin.set_wet(true);
        assert_eq!(detector.poll(), Leak::Dry);
        assert_eq!(detector.poll(), Leak::Dry);
        assert_eq!(detector.poll(), Leak::Wet);
    }
}

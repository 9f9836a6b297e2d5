//! `[[fin_pwm]]` read from a vehicle file, and the calibrations it refuses.

use crate::vehicle::Vehicle;
use auv_core::units::Radians;

/// remus100.toml without its `[[fin_pwm]]` entries, followed by `entries`.
fn vehicle(entries: &str) -> Result<Vehicle, String> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/vehicles/remus100.toml");
    let text = std::fs::read_to_string(path).unwrap();
    let base = text.split("[[fin_pwm]]").next().unwrap();
    Vehicle::from_toml_str(&format!("{base}\n{entries}"), "remus100.toml")
        .map_err(|e| e.to_string())
}

const GOOD: &str = "[[fin_pwm]]\nsurface = 0\ncentre_us = 1500.0\nus_per_degree = 10.0\nmin_pulse_us = 1100.0\nmax_pulse_us = 1900.0\n";

fn refused(entry: &str, expected: &str) {
    let error = vehicle(entry).expect_err(entry);
    assert!(error.contains(expected), "{error}\n(wanted: {expected})");
}

#[test]
fn the_remus_file_calibrates_its_four_fins() {
    let v = Vehicle::from_toml_file(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/vehicles/remus100.toml"
    ))
    .unwrap();
    let [top, starboard, bottom, port, sail] = v.fin_pwm;
    assert!(sail.is_none());
    let (top, starboard, bottom, port) = (
        top.unwrap(),
        starboard.unwrap(),
        bottom.unwrap(),
        port.unwrap(),
    );
    let ten = Radians::from_degrees(10.0);
    assert!((top.pulse_us(ten) - 1600.0).abs() < 1e-3);
    // Reversed: a positive angle is a shorter pulse.
    assert!((starboard.pulse_us(ten) - 1400.0).abs() < 1e-3);
    // Two points 1362/1634 µs at ∓13.6°: 10 µs/°, centre 1498.
    assert!((bottom.pulse_us(Radians::ZERO) - 1498.0).abs() < 1e-2);
    assert!((bottom.pulse_us(ten) - 1598.0).abs() < 1e-2);
    assert!((port.pulse_us(ten) - 1617.0).abs() < 1e-3);
    // The angle limits are the servo's ±13.6°.
    assert!((top.limit(Radians::from_degrees(20.0)).to_degrees() - 13.6).abs() < 1e-4);
}

#[test]
fn a_file_without_calibrations_has_none() {
    assert_eq!(vehicle("").unwrap().fin_pwm, [None; 5]);
}

#[test]
fn bad_calibrations_are_refused_naming_the_field() {
    let with = |from: &str, to: &str| GOOD.replace(from, to);
    refused(
        &with("centre_us = 1500.0", "centre_us = nan"),
        "fin_pwm[0].centre_us",
    );
    refused(
        &with("us_per_degree = 10.0", "us_per_degree = 0.0"),
        "fin_pwm[0].us_per_degree",
    );
    refused(
        &with("us_per_degree = 10.0", "us_per_degree = -10.0"),
        "fin_pwm[0].us_per_degree",
    );
    refused(&format!("{GOOD}period_us = 1e9\n"), "fin_pwm[0].period_us");
    refused(
        &with("max_pulse_us = 1900.0", "max_pulse_us = 1e7"),
        "fin_pwm[0].max_pulse_us",
    );
    refused(
        &with("max_pulse_us = 1900.0", "max_pulse_us = 1000.0"),
        "min_pulse_us < max_pulse_us",
    );
    refused(
        &with("centre_us = 1500.0", "centre_us = 1000.0"),
        "neutral pulse",
    );
    refused(&with("surface = 0", "surface = 4"), "no fin uses surface 4");
    refused(&with("surface = 0", "surface = 9"), "no fin uses surface 9");
    refused(&format!("{GOOD}\n{GOOD}"), "calibrated twice");
    refused(
        &with("min_pulse_us = 1100.0", "min_pulse_us = 1400.0"),
        "beyond the end stops",
    );
    refused(
        &format!("{GOOD}max_angle_deg = 5.0\n"),
        "beyond the end stops",
    );
    refused(&format!("{GOOD}min_angle_deg = 5.0\n"), "min < 0 < max");
    refused(&format!("{GOOD}pulse_at_min_us = 1300.0\n"), "give either");
    refused(&with("us_per_degree = 10.0\n", ""), "give either");
}

#[test]
fn two_point_calibrations_are_checked_too() {
    let two = "[[fin_pwm]]\nsurface = 1\npulse_at_min_us = 1636.0\npulse_at_max_us = 1364.0\nmin_pulse_us = 1100.0\nmax_pulse_us = 1900.0\n";
    let v = vehicle(two).unwrap();
    // A falling line: reversed, 10 µs/°.
    let c = v.fin_pwm[1].unwrap();
    assert!((c.pulse_us(Radians::from_degrees(10.0)) - 1400.0).abs() < 1e-2);
    refused(&two.replace("1364.0", "1636.0"), "slope is zero");
    refused(&two.replace("1364.0", "inf"), "fin_pwm[0].pulse_at_max_us");
    refused(&format!("{two}reversed = true\n"), "fin_pwm[0].reversed");
}

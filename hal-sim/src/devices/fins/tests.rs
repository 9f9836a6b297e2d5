//! The node's fin servos on the simulated PWM outputs, read back by the plant.

use super::*;
use auv_drivers::servo::ServoSpec;

fn calibration(inverted: bool, centre_us: f32) -> ServoCalibration {
    ServoCalibration::new(&ServoSpec {
        period_us: 20_000.0,
        centre_us,
        us_per_degree: 10.0,
        inverted,
        min_angle_deg: -20.0,
        max_angle_deg: 20.0,
        min_pulse_us: 1100.0,
        max_pulse_us: 1900.0,
    })
    .unwrap()
}

fn four(c: ServoCalibration) -> [Option<ServoCalibration>; MAX_SURFACES] {
    [Some(c), Some(c), Some(c), Some(c), None]
}

#[test]
fn the_plant_reads_the_commanded_angles_within_half_a_count() {
    let spec = FinSpec::new(u16::MAX, four(calibration(false, 1490.0))).unwrap();
    let fins = SimFins::new(spec);
    // Half a count of 65 535 over 20 ms is 0.153 µs, 0.0153° at 10 µs/°.
    let quantum = spec.quantum(0);
    assert!((quantum.to_degrees() - 0.015_259).abs() < 1e-5, "{quantum}");
    assert!(spec.quantum(4).abs() < f64::MIN_POSITIVE);
    let mut servos = fins.servos();
    assert_eq!(fins.angles(), [None; MAX_SURFACES]);
    let mut worst = 0.0_f64;
    for step in -400..=400 {
        let degrees = 0.05 * step as f32 + 0.0123;
        let commanded = [Radians::from_degrees(degrees); MAX_SURFACES];
        let _ = servos.command(&commanded);
        let angles = fins.angles();
        assert_eq!(angles[4], None);
        for angle in angles.iter().take(4) {
            let error = f64::from((angle.unwrap().get() - commanded[0].get()).abs());
            worst = worst.max(error);
        }
    }
    assert!(worst <= quantum * 1.001, "{worst} > {quantum}");
    assert!(worst > quantum * 0.5, "the duty is not quantised: {worst}");
}

#[test]
fn a_reversed_fin_in_the_configuration_drives_the_servo_the_other_way() {
    let real = calibration(false, 1500.0);
    let mut configured = four(real);
    configured[1] = Some(calibration(true, 1500.0));
    let spec = FinSpec::new(10_000, four(real))
        .unwrap()
        .with_configured(configured);
    let fins = SimFins::new(spec);
    let _ = fins
        .servos()
        .command(&[Radians::from_degrees(10.0); MAX_SURFACES]);
    let angles = fins.angles().map(|a| a.map(Radians::to_degrees));
    assert!((angles[0].unwrap() - 10.0).abs() < 0.01);
    assert!((angles[1].unwrap() + 10.0).abs() < 0.01);
    assert_eq!(spec.servos(), &four(real));
    assert_eq!(spec.max_duty(), 10_000);
}

#[test]
fn a_spec_without_resolution_or_servos_is_refused() {
    let c = calibration(false, 1500.0);
    assert_eq!(FinSpec::new(0, four(c)), Err(FinSpecError::NoResolution));
    assert_eq!(
        FinSpec::new(1000, [None; MAX_SURFACES]),
        Err(FinSpecError::NoServo)
    );
}

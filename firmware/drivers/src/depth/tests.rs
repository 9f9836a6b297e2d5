//! Hydrostatic depth: values, inverse, and the constructor's bounds.

use super::*;

fn close(a: f32, b: f32, tolerance: f32) -> bool {
    (a - b).abs() <= tolerance
}

#[test]
fn ten_metres_of_sea_water_is_100_518_pascals_over_the_surface() {
    let sea = DepthConversion::SEA_WATER;
    // 1025 kg/m³ · 9.80665 m/s² · 10 m = 100 518.16 Pa.
    let p = sea.pressure(Meters::new(10.0)).get();
    assert!(close(p, 101_325.0 + 100_518.16, 0.02), "{p}");
    assert!(close(sea.depth(Pascals::new(p)).get(), 10.0, 1e-5));
    assert!(close(sea.depth(Pascals::new(101_325.0)).get(), 0.0, 1e-7));
    // Above the surface (air pressure higher than the zero): negative depth.
    assert!(sea.depth(Pascals::new(101_000.0)).get() < 0.0);
}

#[test]
fn fresh_water_under_a_low_pressure_reads_deeper_for_the_same_pressure() {
    let fresh =
        DepthConversion::new(KilogramsPerCubicMeter::new(1000.0), Pascals::new(95_000.0)).unwrap();
    assert_eq!(fresh.density(), KilogramsPerCubicMeter::new(1000.0));
    assert_eq!(fresh.surface_pressure(), Pascals::new(95_000.0));
    // (195 000 − 95 000) / (1000 · 9.80665) = 10.197 m.
    let d = fresh.depth(Pascals::new(195_000.0)).get();
    assert!(close(d, 10.197_16, 1e-4), "{d}");
    assert!(close(fresh.pressure(Meters::new(d)).get(), 195_000.0, 0.02));
}

#[test]
fn the_sea_water_constant_is_1025_under_the_standard_atmosphere() {
    let sea = DepthConversion::SEA_WATER;
    assert_eq!(sea.density(), KilogramsPerCubicMeter::new(1025.0));
    assert_eq!(sea.surface_pressure(), Pascals::new(101_325.0));
    assert_eq!(
        DepthConversion::new(sea.density(), sea.surface_pressure()),
        Ok(sea)
    );
}

#[test]
fn densities_and_surface_pressures_out_of_bounds_are_refused() {
    let p0 = Pascals::new(101_325.0);
    let rho = KilogramsPerCubicMeter::new(1025.0);
    for bad in [899.9, 1100.1, f32::NAN, f32::INFINITY, 0.0, -1025.0] {
        assert_eq!(
            DepthConversion::new(KilogramsPerCubicMeter::new(bad), p0),
            Err(DepthConversionError::Density),
            "{bad}"
        );
    }
    for bad in [49_999.0, 150_001.0, f32::NAN, f32::NEG_INFINITY, 0.0] {
        assert_eq!(
            DepthConversion::new(rho, Pascals::new(bad)),
            Err(DepthConversionError::SurfacePressure),
            "{bad}"
        );
    }
    for good in [900.0, 1100.0] {
        assert!(DepthConversion::new(KilogramsPerCubicMeter::new(good), p0).is_ok());
    }
    for good in [50_000.0, 150_000.0] {
        assert!(DepthConversion::new(rho, Pascals::new(good)).is_ok());
    }
}

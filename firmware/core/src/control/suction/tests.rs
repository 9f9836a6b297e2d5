//! Suction table and bias tests: grid points, interpolation, edges, the 2×2 solve.

use super::*;
use crate::presets::SEED_004_TABLE_2;

/// Thresholds of these tests.
struct Options {
    /// Table lookups are exact up to f32 rounding of the stored coefficients.
    coefficient: f32,
    /// Residual of the 2×2 solve, N/(m/s)² or N·m/(m/s)².
    residual: f32,
}

const OPTIONS: Options = Options {
    coefficient: 1e-9,
    residual: 1e-4,
};

/// REMUS heave/pitch derivatives (axial symmetry of seed 002 Table A.1).
const REMUS: PlaneDerivatives = PlaneDerivatives {
    plane_heave: -20.5391,
    plane_pitch: -12.9651,
    body_heave: -42.3714,
    body_pitch: 8.3723,
};

#[test]
fn the_seed_table_validates() {
    assert_eq!(SEED_004_TABLE_2.validate(), Ok(()));
    let mut bad = SEED_004_TABLE_2;
    bad.speeds = [1.0, 1.3, 1.3, 1.9];
    assert_eq!(bad.validate(), Err(SuctionTableError::NotIncreasing));
    bad = SEED_004_TABLE_2;
    bad.heave[2][1] = f32::NAN;
    assert_eq!(bad.validate(), Err(SuctionTableError::NonFinite));
    bad = SEED_004_TABLE_2;
    bad.depth_scale = 0.0;
    assert_eq!(bad.validate(), Err(SuctionTableError::NonPositive));
}

#[test]
fn every_table_error_says_what_is_wrong() {
    for (error, words) in [
        (SuctionTableError::NonFinite, "not finite"),
        (SuctionTableError::NotIncreasing, "do not increase"),
        (SuctionTableError::NonPositive, "not > 0"),
    ] {
        let text = format!("{error}");
        assert!(text.contains(words), "{error:?}: {text:?}");
    }
}

#[test]
fn grid_point_is_the_table_value_minus_deep() {
    // d = 0.7466 m, u = 1.0 m/s: Z' = -1.97823e-3 - (-1.75782e-3) = -2.2041e-4,
    // M' = -1.06988e-3 - (-9.54306e-4) = -1.15574e-4.
    let (z, m) = SEED_004_TABLE_2.suction(0.7466, 1.0);
    assert!((z + 2.2041e-4).abs() < OPTIONS.coefficient, "{z}");
    assert!((m + 1.15574e-4).abs() < OPTIONS.coefficient, "{m}");
}

#[test]
fn bilinear_between_rows_and_columns() {
    // Midway between d = 0.7466/0.7966 and u = 1.0/1.3: the mean of the four Z' entries,
    // (-1.97823 - 2.10861 - 1.85913 - 1.92149)e-3/4 = -1.966865e-3, minus deep
    // -1.75782e-3 = -2.09045e-4.
    let (z, _) = SEED_004_TABLE_2.suction(0.7716, 1.15);
    assert!((z + 2.09045e-4).abs() < 1e-8, "{z}");
}

#[test]
fn lookup_is_clamped_at_the_edges() {
    // Shallower than the first row: the first row. Faster than 1.9 m/s: the last column.
    let first = SEED_004_TABLE_2.suction(0.7466, 1.9);
    let beyond = SEED_004_TABLE_2.suction(0.1, 5.0);
    assert!((first.0 - beyond.0).abs() < OPTIONS.coefficient);
    assert!((first.1 - beyond.1).abs() < OPTIONS.coefficient);
    // At and below "Deep" the suction is zero.
    for depth in [3.0, 10.0, 1e6] {
        let (z, m) = SEED_004_TABLE_2.suction(depth, 1.3);
        assert!(z.abs() < OPTIONS.coefficient && m.abs() < OPTIONS.coefficient);
    }
    assert_eq!(SEED_004_TABLE_2.suction(f32::NAN, 1.0), (0.0, 0.0));
}

#[test]
fn a_non_finite_depth_or_speed_alone_gives_no_suction() {
    // Each alone, next to a valid value that has suction (the first row, 1.3 m/s).
    assert!(SEED_004_TABLE_2.suction(0.7466, 1.3).0.abs() > 1e-4);
    for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
        assert_eq!(
            SEED_004_TABLE_2.suction(bad, 1.3),
            (0.0, 0.0),
            "depth {bad}"
        );
        assert_eq!(
            SEED_004_TABLE_2.suction(0.7466, bad),
            (0.0, 0.0),
            "speed {bad}"
        );
    }
}

#[test]
fn bias_cancels_the_suction_force_and_moment() {
    // On the BB2 itself (L = 3.826 m, ρ = 1025) at d = 0.7466 m, u = 1.0 m/s:
    // ΔZ/u² = ½ρL²·Z' = 512.5·14.6383·(-2.2041e-4) = -1.65352,
    // ΔM/u² = ½ρL³·M' = 512.5·56.0060·(-1.15574e-4) = -3.31736.
    // With REMUS derivatives det = (-20.5391)(8.3723) - (-42.3714)(-12.9651) = -721.31, and
    // δs = (-ΔZ·M_uw + Z_uw·ΔM)/det = (13.8436 + 140.5612)/(-721.31) = -0.21406 rad,
    // α = (-Z_uuδs·ΔM + M_uuδs·ΔZ)/det = (-68.135 + 21.438)/(-721.31) = 0.06474 rad.
    let bias = suction_bias(
        &SEED_004_TABLE_2,
        &REMUS,
        KilogramsPerCubicMeter::new(1025.0),
        Meters::new(0.7466),
        MetersPerSecond::new(1.0),
    );
    assert!(
        (bias.plane.get() + 0.21406).abs() < 1e-4,
        "δs = {:?}",
        bias.plane
    );
    assert!(
        (bias.pitch.get() - 0.06474).abs() < 1e-4,
        "α = {:?}",
        bias.pitch
    );
    // Residual: the biased planes and body cancel ΔZ and ΔM.
    let (z, m) = (-1.65352_f32, -3.31736_f32);
    let heave = REMUS.plane_heave * bias.plane.get() + REMUS.body_heave * bias.pitch.get() + z;
    let pitch = REMUS.plane_pitch * bias.plane.get() + REMUS.body_pitch * bias.pitch.get() + m;
    assert!(heave.abs() < OPTIONS.residual && pitch.abs() < OPTIONS.residual);
}

#[test]
fn scaling_maps_vehicle_depth_to_table_depth() {
    // A hull half the BB2's diameter at 0.3733 m looks up the table at 0.7466 m.
    let half = SuctionTable {
        depth_scale: 2.0,
        ..SEED_004_TABLE_2
    };
    let a = half.suction(0.3733, 1.0);
    let b = SEED_004_TABLE_2.suction(0.7466, 1.0);
    assert!((a.0 - b.0).abs() < OPTIONS.coefficient);
    // And at 0.3983 m the second row (0.7966 m), which differs from the first.
    let a = half.suction(0.3983, 1.0);
    let b = SEED_004_TABLE_2.suction(0.7966, 1.0);
    assert!((a.0 - b.0).abs() < OPTIONS.coefficient && (a.1 - b.1).abs() < OPTIONS.coefficient);
    // Z'(0.7966) − Z'(deep) = -1.85913e-3 + 1.75782e-3 = -1.0131e-4.
    assert!((a.0 + 1.0131e-4).abs() < OPTIONS.coefficient, "{a:?}");
}

#[test]
fn froude_scaling_maps_vehicle_speed_to_table_speed() {
    // A hull a quarter of the BB2's length (√4 = 2) at 0.65 m/s looks up 1.3 m/s, ahead or
    // astern: Z'(0.7966, 1.3) − Z'(deep) = -1.92149e-3 + 1.75782e-3 = -1.6367e-4 and
    // M' = -1.03217e-3 + 9.54306e-4 = -7.7864e-5.
    let quarter = SuctionTable {
        speed_scale: 2.0,
        ..SEED_004_TABLE_2
    };
    for speed in [0.65, -0.65] {
        let (z, m) = quarter.suction(0.7966, speed);
        assert!((z + 1.6367e-4).abs() < OPTIONS.coefficient, "{speed}: {z}");
        assert!((m + 7.7864e-5).abs() < OPTIONS.coefficient, "{speed}: {m}");
    }
}

#[test]
fn singular_derivatives_give_no_bias() {
    let singular = PlaneDerivatives {
        plane_heave: 1.0,
        plane_pitch: 2.0,
        body_heave: 1.0,
        body_pitch: 2.0,
    };
    let bias = suction_bias(
        &SEED_004_TABLE_2,
        &singular,
        KilogramsPerCubicMeter::new(1025.0),
        Meters::new(0.7466),
        MetersPerSecond::new(1.0),
    );
    assert_eq!(bias, SuctionBias::default());
}

#[test]
fn a_bias_too_large_for_an_f32_is_no_bias() {
    // A finite determinant (−1) but an α numerator that overflows: −Z_uuδs·ΔM with
    // Z_uuδs = 3e38 and ΔM/u² = -3.31736 is 1e39. The plane part alone (ΔM/det = 3.317 rad)
    // would be finite; neither half of a failed solve is applied.
    let overflowing = PlaneDerivatives {
        plane_heave: 3e38,
        plane_pitch: 1.0,
        body_heave: 1.0,
        body_pitch: 0.0,
    };
    assert_eq!(overflowing.determinant().to_bits(), (-1.0_f32).to_bits());
    let bias = suction_bias(
        &SEED_004_TABLE_2,
        &overflowing,
        KilogramsPerCubicMeter::new(1025.0),
        Meters::new(0.7466),
        MetersPerSecond::new(1.0),
    );
    assert_eq!(bias, SuctionBias::default());
}

//! The derivations in the preset doc comments, re-computed.

use super::*;
use crate::Autopilot;
use crate::actuation::propeller;
use crate::control::heading::OPTIMAL_NORMALIZED_RATE;
use crate::design::turning::YawCoefficients;

/// Thresholds of these tests.
struct Options {
    /// Relative tolerance of re-computed hand numbers (5 significant digits are shown).
    relative: f32,
}

const OPTIONS: Options = Options { relative: 2e-4 };

fn close(value: f32, expected: f32) -> bool {
    (value - expected).abs() <= OPTIONS.relative * expected.abs()
}

#[test]
fn every_preset_validates_and_builds_an_autopilot() {
    for config in [remus100(), mun_explorer(), generic_torpedo()] {
        assert_eq!(config.validate(), Ok(()));
        assert!(Autopilot::new(config).is_ok());
    }
}

#[test]
fn the_preset_table_names_each_configuration_once() {
    assert_eq!(Preset::Remus100.config(), remus100());
    assert_eq!(Preset::MunExplorer.config(), mun_explorer());
    assert_eq!(Preset::GenericTorpedo.config(), generic_torpedo());
    for preset in Preset::ALL {
        assert_eq!(Preset::from_name(preset.name()), Some(preset));
    }
    assert_eq!(Preset::from_name("titanic"), None);
    assert_eq!(Preset::from_name("REMUS100"), None);
}

#[test]
fn remus_effective_inertia_from_seed_002_table_a1() {
    // Seed 002 Table A.1 into seed 000 Table 1 (½ρA = 1, l = 1.33 m):
    //   N'δ = -12.9651/1.33 = -9.74820, I'zz = (3.45 + 4.385)/1.33³ = 7.835/2.352637 = 3.33031
    //   Kψ = -2.92711
    //   a  = (42.3714 + (-20.5391)(6.29496)/(-9.74820))/47.3985 = 55.6346/47.3985 = 1.17376
    //   A1 = 42.3714/47.3985 + 5.54124/3.33031 = 0.89394 + 1.66388 = 2.55782
    //   A2 = ((-5.54124)(-42.3714) - 6.29496·14.3303)/(47.3985·3.33031) = 144.581/157.852
    //      = 0.91593
    //   a1 = 1.27891 + √(1.63561 - 0.91593) = 2.12725, ε = 0.91593/2.12725 = 0.43057
    //   J  = 2.12725/(2.92711·1.17376) = 0.61915 (eq 18).
    let c = YawCoefficients::from_horizontal_plane(&REMUS100_HORIZONTAL_PLANE, 1.33);
    let tf = c.transfer_function().expect("REMUS has real yaw poles");
    assert!(close(tf.gain, -2.92711), "Kψ = {}", tf.gain);
    assert!(close(tf.zero, 1.17376), "a = {}", tf.zero);
    assert!(close(tf.a1_sum, 2.55782));
    assert!(close(tf.a2_product, 0.91593));
    assert!(close(tf.fast_pole, 2.12725));
    assert!(close(tf.stability, 0.43057));
    assert!(close(tf.effective_inertia(), 0.61915));
    assert!((remus100().vehicle.effective_inertia - tf.effective_inertia()).abs() < 1e-3);
}

#[test]
fn remus_linear_turn_rate_matches_seed_002_steady_state() {
    // Seed 002 eqs 3.14-3.15 at steady state with x_G = 0 give
    // r = Uδ·(N_uv·Y_δ/Y_uv − N_δ)/(N_ur − N_uv(Y_ur − m)/Y_uv) = -2.8203·U·δ; in seed 000's
    // normalized form the same steady rate is l·r/(Uδ) = Kψ·a/A2 = -1/(J·ε): 2.8203·1.33 =
    // 3.7510 = 1/(0.61915·0.43057).
    let h = REMUS100_HORIZONTAL_PLANE;
    let ratio = h.n_uv / h.y_uv;
    let numerator = ratio * h.y_uu_rudder - h.n_uu_rudder;
    let denominator = h.n_ur - ratio * (h.y_ur - h.mass);
    let per_u_delta = numerator / denominator;
    assert!(close(per_u_delta, -2.8203), "{per_u_delta}");
    let tf = YawCoefficients::from_horizontal_plane(&h, 1.33)
        .transfer_function()
        .expect("real poles");
    let normalized = -1.0 / (tf.effective_inertia() * tf.stability);
    assert!(close(per_u_delta * 1.33, normalized), "{normalized}");
}

#[test]
fn remus_heading_design_numbers() {
    // η = (Δ/J)(R/l) = (0.237365/0.619)(4.7/1.33) = 0.383465·3.533835 = 1.35510;
    // Ωn at 1.5 m/s = (60/13.6)(1.33/1.5)/1.35510 = 4.41176·0.886667/1.35510 = 2.8867, in
    // the preset's design range [1.5, 20]: c2 = eq 37b = -2·2.8867·RΔ/l with RΔ/l =
    // 4.7·0.237365/1.33 = 0.838826, c2 = -4.8429, c1 = 2.5·1.35510·c2 = -16.406 (eq 38).
    let config = remus100();
    let autopilot = Autopilot::new(config).expect("valid");
    let (delta, omega) = autopilot
        .virtual_limits()
        .axis(crate::actuation::allocation::Axis::Yaw);
    let c = config.yaw_constants(delta, omega);
    assert!(close(c.eta(), 1.35510), "η = {}", c.eta());
    let speed = MetersPerSecond::new(1.5);
    assert!(close(c.normalized_rudder_rate(speed), 2.8867));
    let g = crate::control::heading::heading_gains(&c, speed, config.heading.design_range, 1.0);
    assert!(close(g.design_rate, 2.8867));
    assert!(g.design_rate < OPTIMAL_NORMALIZED_RATE);
    assert!(close(g.rate, -4.8429), "c2 = {}", g.rate);
    assert!(close(g.position, -16.406), "c1 = {}", g.position);
}

#[test]
fn mun_plane_lift_and_derivatives_from_seed_001_eqs_21_24() {
    // C_Lα(AR 1) = 0.05/deg·(8/6)·(1/3) = 0.022222/deg = 1.27324/rad (eq 24); one plane
    // L = ½·1025·0.1225·1.27324 = 79.936 N per rad per (m/s)²; a virtual δr (±δr·cos 45° per
    // plane, sway share cos 45°) gives 4·L/2 = 159.87 N and, 1.30 m aft, 207.83 N·m.
    assert!(
        close(MUN_PLANE_LIFT_SLOPE, 1.27324),
        "{MUN_PLANE_LIFT_SLOPE}"
    );
    assert!(close(MUN_PLANE_LIFT, 79.936), "{MUN_PLANE_LIFT}");
    let c = mun_explorer();
    let p = c.vehicle.planes;
    assert!(close(p.plane_heave, -159.87), "{p:?}");
    assert!(close(p.plane_pitch, -207.83), "{p:?}");
    // Z_uw = −421.35 − 159.87 = −581.22; M_uw = −(−513.7 + 1.30·159.87) = 305.87.
    assert!(close(p.body_heave, -581.22), "{p:?}");
    assert!(close(p.body_pitch, 305.87), "{p:?}");
    // Roll: 4·79.936·0.45 = 143.88 N·m per rad of δa per (m/s)².
    assert!(close(c.vehicle.tail.roll_moment_coefficient, 143.88));
    // The allocator agrees that a virtual δr puts δr·cos 45° on every plane.
    let allocator =
        crate::actuation::allocation::Allocator::new(&c.vehicle.tail).expect("X tail allocates");
    let demand = crate::actuation::allocation::VirtualDemand {
        yaw: Radians::new(0.1),
        ..Default::default()
    };
    let a = allocator.allocate(
        &demand,
        crate::units::NewtonMeters::ZERO,
        MetersPerSecond::new(1.5),
    );
    for angle in &a.surfaces[..4] {
        assert!((angle.get().abs() - 0.1 * core::f32::consts::FRAC_1_SQRT_2).abs() < 1e-6);
    }
}

#[test]
fn mun_effective_inertia_derivation() {
    // I'zz = (2475 + 844 + 1191 + 90)/(512.5·4.5⁵) = 4600/945706.6 = 4.86409e-3;
    // N'δ = 207.83/(512.5·4.5³ = 46702.7) = 4.45013e-3 per virtual radian;
    // I'zz/|N'δ| = 1.09302; × REMUS a1/a = 2.12725/1.17376 = 1.81234 gives J = 1.98092.
    let l3 = 4.5_f32 * 4.5 * 4.5;
    let izz = 4600.0 / (512.5 * l3 * 4.5 * 4.5);
    assert!(close(izz, 4.86409e-3));
    let n_delta = MUN_TAIL_ARM * 2.0 * MUN_PLANE_LIFT / (512.5 * l3);
    assert!(close(n_delta, 4.45013e-3), "{n_delta}");
    let remus = YawCoefficients::from_horizontal_plane(&REMUS100_HORIZONTAL_PLANE, 1.33)
        .transfer_function()
        .expect("real poles");
    let a1_over_a = remus.fast_pole / remus.zero;
    assert!(close(a1_over_a, 1.81234));
    let j = izz / n_delta * a1_over_a;
    assert!(close(j, 1.98092), "J = {j}");
    assert!((mun_explorer().vehicle.effective_inertia - j).abs() < 1e-3);
}

#[test]
fn mun_propeller_and_drag_are_eqs_33_34() {
    // S = 0.384845·0.11405 + 0.1225·0.01 = 0.045117 m²; X_u|u| = −½·1025·S = −23.122 kg/m.
    // Kt = ½(60/109)²·S/(0.9·0.65⁴) = 0.5·0.303005·0.045117/(0.9·0.178506) = 0.042546;
    // Kq = J0·Kt/(2π·0.60827) = 0.84687·0.042546/3.82189 = 0.0094274.
    assert!(
        close(MUN_RESISTANCE_AREA, 0.045117),
        "{MUN_RESISTANCE_AREA}"
    );
    let c = mun_explorer();
    assert!(
        close(c.vehicle.axial_drag, -23.122),
        "{}",
        c.vehicle.axial_drag
    );
    let p = mun_explorer_propeller();
    assert!(close(p.kt_forward.c0, 0.042546), "Kt = {}", p.kt_forward.c0);
    assert!(
        close(p.kq_forward.c0, 0.0094274),
        "Kq = {}",
        p.kq_forward.c0
    );
    assert_eq!(p.validate(), Ok(()));
    // At every speed, eq 33's rpm delivers exactly the drag feed-forward: 120 rpm ↔
    // 1.10092 m/s, (1 − t)·T = 23.122·1.10092² = 28.025 N (T = 31.14 N, not §6's "71 N").
    for rpm in [120.0_f32, 163.5, 290.0] {
        let u = rpm / 109.0;
        let delivered = propeller::thrust(&p, Rpm::new(rpm), MetersPerSecond::new(u)).get();
        let drag = -c.vehicle.axial_drag * u * u;
        assert!(
            (delivered - drag).abs() < 2e-3 * drag,
            "{rpm} rpm: {delivered} vs {drag}"
        );
    }
    let at_120 = propeller::thrust(&p, Rpm::new(120.0), MetersPerSecond::new(120.0 / 109.0));
    assert!((at_120.get() - 28.025).abs() < 0.02, "{at_120:?}");
}

#[test]
fn remus_propeller_is_fossens_linear_wageningen_fit() {
    // KT(J) = 0.4566 - 0.41737·J: at Ja_max = 0.6632, 0.1798; KQ(0.6632) = 0.0312.
    let p = REMUS100_PROPELLER;
    let at = |q: &crate::actuation::propeller::Quadratic, j: f32| q.c0 + q.c1 * j + q.c2 * j * j;
    assert!((at(&p.kt_forward, 0.6632) - 0.1798).abs() < 1e-6);
    assert!((at(&p.kq_forward, 0.6632) - 0.0312).abs() < 1e-6);
    assert!(close(p.kt_forward.c1, -0.41737));
    assert_eq!(p.validate(), Ok(()));
}

#[test]
fn torpedo_preset_has_normalized_rate_above_5_at_20_knots() {
    // Ω = 175°/s at 20 kn: Ωn = 5·175/166.77 = 5.2468 (see control::heading tests).
    let config = generic_torpedo();
    let autopilot = Autopilot::new(config).expect("valid");
    let (delta, omega) = autopilot
        .virtual_limits()
        .axis(crate::actuation::allocation::Axis::Yaw);
    let c = config.yaw_constants(delta, omega);
    let rate = c.normalized_rudder_rate(MetersPerSecond::new(20.0 * 1852.0 / 3600.0));
    assert!((rate - 5.2468).abs() < 1e-3, "Ωn = {rate}");
}

#[test]
fn scaled_suction_table_uses_diameter_and_froude_ratios() {
    // REMUS: depth scale 0.523/0.191 = 2.7382, speed scale √(3.826/1.33) = 1.69608.
    let t = scaled_suction_table(1.33, 0.191);
    assert!(close(t.depth_scale, 2.7382));
    assert!(close(t.speed_scale, 1.69608));
    assert!((t.reference_length.get() - 1.33).abs() < 1e-6);
}

#[test]
#[allow(clippy::float_cmp)] // preset values are written, not computed, or the same expression
fn the_plausibility_ranges_allow_two_turns_of_heading_and_twice_the_rated_rpm() {
    for config in [remus100(), mun_explorer(), generic_torpedo()] {
        let sensors = config.sensors;
        assert_eq!(sensors.max_heading.get(), 4.0 * core::f32::consts::PI);
        assert_eq!(
            sensors.max_rpm.get(),
            2.0 * config.vehicle.propeller.shaft.max_rpm.get()
        );
        assert_eq!(sensors.max_rate.get(), 5.0);
    }
    // The torpedo flies at 20 kn (10.3 m/s): its speed range is wider than the others' 10.
    assert_eq!(generic_torpedo().sensors.max_speed.get(), 15.0);
    assert_eq!(remus100().sensors.max_speed.get(), 10.0);
}

#[test]
#[allow(clippy::float_cmp)] // preset values are written, not computed, or the same expression
fn remus_heave_and_pitch_derivatives_mirror_sway_and_yaw_with_a_destabilising_munk_moment() {
    // Axial symmetry of seed 002 Table A.1: Z_uuδs = −Y_uuδr, M_uuδs = N_uuδr, Z_uw = Y_uv,
    // M_uw = −N_uv. The body's pitch moment per heave velocity is the Munk moment: nose-up
    // for a downward velocity, destabilising (M_uw > 0, as N_uv < 0 is in yaw).
    let h = REMUS100_HORIZONTAL_PLANE;
    let planes = remus100().vehicle.planes;
    assert_eq!(planes.plane_heave, -h.y_uu_rudder);
    assert_eq!(planes.plane_pitch, h.n_uu_rudder);
    assert_eq!(planes.body_heave, h.y_uv);
    assert_eq!(planes.body_pitch, -h.n_uv);
    assert!(planes.body_pitch > 0.0 && planes.body_heave < 0.0);
    assert!(planes.plane_heave < 0.0 && planes.plane_pitch < 0.0);
}

#[test]
#[allow(clippy::float_cmp)] // preset values are written, not computed, or the same expression
fn the_generic_torpedo_is_seed_000_table_2s_vehicle_at_20_knots() {
    // l = 18.5 ft = 5.6388 m, R/l = 5, 20 kn = 10.2889 m/s.
    let config = generic_torpedo();
    let vehicle = config.vehicle;
    let length = vehicle.length.get();
    assert!(close(length, 5.6388));
    assert!(close(vehicle.turning_radius.get(), 5.0 * length));
    let top_speed = vehicle.envelope.max_speed.get();
    assert!(close(top_speed, 10.2889), "{top_speed}");
    // Table 2's nondimensional coefficients with ½ρA = ½·1025·2.4 ft² = 114.27 kg/m and
    // ½ρAl = 644.4 kg: Z_uuδs = Y'δr·½ρA, M_uuδs = N'δr·½ρAl, Z_uw = Y'β·½ρA, M_uw = N'β·½ρAl.
    let propeller = vehicle.propeller;
    let half_rho_area = 0.5 * propeller.water_density.get() * 2.4 * 0.3048 * 0.3048;
    assert!(close(half_rho_area, 114.27), "{half_rho_area}");
    let half_rho_area_length = half_rho_area * length;
    let planes = vehicle.planes;
    let coefficient = |value: f32, scale: f32| value / scale;
    assert!((coefficient(planes.plane_heave, half_rho_area) - -0.27).abs() < 1e-3);
    assert!((coefficient(planes.plane_pitch, half_rho_area_length) - -0.13).abs() < 1e-3);
    assert!((coefficient(planes.body_heave, half_rho_area) - -2.0).abs() < 1e-3);
    assert!((coefficient(planes.body_pitch, half_rho_area_length) - 0.6).abs() < 1e-3);
    // The REMUS propeller shape at D = 0.35 m: at the REMUS self-propulsion advance ratio
    // J = 0.6632, 20 kn needs n = V(1 − w)/(J·D) = 2511 rpm, within the shaft's 2600 rpm.
    let rpm =
        top_speed * (1.0 - propeller.wake_fraction) / (0.6632 * propeller.diameter.get()) * 60.0;
    assert!((rpm - 2511.0).abs() < 1.0, "{rpm} rpm");
    let shaft = propeller.shaft;
    assert_eq!(shaft.max_rpm.get(), 2600.0);
    assert_eq!(shaft.max_astern_rpm.get(), 2600.0);
    assert_eq!(shaft.max_rate.get(), 2600.0);
}

#[test]
#[allow(clippy::float_cmp)] // preset values are written, not computed, or the same expression
fn the_generic_torpedo_flies_its_own_speed_range_and_diameter() {
    // Its own, not the REMUS values it otherwise inherits: the heading law's speed floor, the
    // depth loop's reference speed, the suction table of its 0.533 m hull.
    let torpedo = generic_torpedo();
    let remus = remus100();
    assert_eq!(torpedo.heading.speed_floor.get(), 2.0);
    assert_eq!(torpedo.depth.reference_speed.get(), 10.0);
    assert_eq!(
        torpedo.depth.suction,
        scaled_suction_table(torpedo.vehicle.length.get(), 0.533)
    );
    assert_ne!(torpedo.depth.suction, remus.depth.suction);
    assert_eq!(torpedo.heading.gain_scale, remus.heading.gain_scale);
}

#[test]
#[allow(clippy::float_cmp)] // preset values are written, not computed
fn mun_explorer_tuning_is_its_own_where_its_comments_say() {
    // Three times REMUS's time scales: compass averaged over 3 s, gyro low-passed at 0.5 s;
    // a depth reference that changes rate by at most 0.01 m/s²; the gain schedule's floor
    // and the suction table of its 0.7 m hull.
    let mun = mun_explorer();
    assert_eq!(mun.estimator.heading_time_constant.get(), 3.0);
    assert_eq!(mun.estimator.rate_time_constant.get(), 0.5);
    assert_eq!(
        mun.estimator.speed_time_constant,
        REMUS100_ESTIMATOR.speed_time_constant
    );
    assert_eq!(mun.depth.max_depth_acceleration.get(), 0.01);
    assert_eq!(mun.depth.schedule_floor, 0.36);
    assert_eq!(
        mun.depth.suction,
        scaled_suction_table(mun.vehicle.length.get(), 0.7)
    );
    assert_eq!(mun.depth.reference_speed, remus100().depth.reference_speed);
}

#[test]
#[allow(clippy::float_cmp)] // the table's entries are written, not computed
fn seed_004_table_2_is_suction_everywhere_and_reads_as_printed() {
    // Every heave force and pitch moment near the surface pulls up and pitches the bow down
    // (negative Z' and M' in the seed's axes), including the entry read without its
    // printed minus sign (d = 1.1466 m, u = 1.9 m/s: −9.089 22×10⁻⁴).
    let table = SEED_004_TABLE_2;
    for row in table.heave.iter().chain(table.pitch.iter()) {
        assert!(row.iter().all(|&value| value < 0.0), "{row:?}");
    }
    assert_eq!(table.heave[0][0], -1.978_23e-3);
    assert_eq!(table.pitch[4][3], -9.089_22e-4);
    // Deep: the same at every speed.
    assert!(table.heave[6].iter().all(|&z| z == table.heave[6][0]));
    assert!(table.pitch[6].iter().all(|&m| m == table.pitch[6][0]));
}

//! The MUN Explorer preset (seed 001), X tail at 45°.
//!
//! The feed-forwards (propeller, drag, roll moment of the planes) are the best estimates the
//! seed gives, taken from its model equations, not from the one number its text reports
//! that the equations do not reproduce (the "thrust of about 71 N" at 120 rpm, §6; eqs
//! 33-34 give 31 N). Derivations are re-computed in `presets/tests.rs`.

use super::{failsafe, limits, remus100, scaled_suction_table, sensors};
use crate::actuation::allocation::TailGeometry;
use crate::actuation::propeller::{PropellerParams, Quadratic};
use crate::actuation::shaft::ShaftLimits;
use crate::config::{Config, VehicleParams};
use crate::control::depth::DepthParams;
use crate::control::heading::HeadingParams;
use crate::control::pi::PiGains;
use crate::control::speed::SpeedParams;
use crate::control::suction::PlaneDerivatives;
use crate::estimator::EstimatorParams;
use crate::fault::Envelope;
use crate::units::{
    KilogramsPerCubicMeter, Meters, MetersPerSecond, MetersPerSecondSquared, Newtons, Radians,
    RadiansPerSecond, Rpm, RpmPerSecond, Seconds,
};

/// ρ = 1025 kg/m³: seed 001 §5 (the added masses are derived for sea water; the sea trials
/// were in Holyrood Harbour).
pub const MUN_WATER_DENSITY: f32 = 1025.0;

/// Lift slope of one X plane, per radian: seed 001 eqs 21-24, C_L(AR = 1) =
/// C_L(AR = 6)·(8/6)·(1/3), on NACA 0025 at AR 6 (NACA report 708 via §4.1: C_L,max ≈ 1 at
/// about 20°, read as the linear slope 0.05/deg): 0.05·(4/9) = 0.02222/deg = 1.27324/rad.
/// (The plane forces of seed 001 Table 2 need about 0.023/deg; the steady-turn "N'δ" of the
/// same table, 1.79e-3, is the plane moment per degree *in the turn*, where the plane's
/// angle of attack is far below its deflection, and is not the control derivative.)
pub const MUN_PLANE_LIFT_SLOPE: f32 =
    0.05 * (8.0 / 6.0) * (1.0 / 3.0) * (180.0 / core::f32::consts::PI);

/// Lift of one plane per radian per (m/s)²: ½ρ·b·c·C_Lα = 0.5·1025·0.1225·1.27324 = 79.936
/// N (b = c = 0.35 m, seed 001 §4.1).
pub const MUN_PLANE_LIFT: f32 = 0.5 * MUN_WATER_DENSITY * 0.1225 * MUN_PLANE_LIFT_SLOPE;

/// Tail arm of the X planes, m: seed 001 Table 2's plane moment over plane force is
/// 1.301-1.303 m at every deflection.
pub const MUN_TAIL_ARM: f32 = 1.30;

/// Resistance area of eq 34, A_f·C_D,hull + b·c·C_D,planes, m²: A_f = π·0.7²/4 = 0.384845,
/// C_D,hull = (11.7·LDR + 38)/1000 = 0.11405 at LDR = 6.5 (eq 16, β = 0), C_D,planes = 0.01:
/// 0.043892 + 0.001225 = 0.045117.
pub const MUN_RESISTANCE_AREA: f32 =
    core::f32::consts::PI * 0.7 * 0.7 / 4.0 * ((11.7 * 6.5 + 38.0) / 1000.0) + 0.1225 * 0.01;

/// MUN Explorer estimator: the vehicle's time scales are three times REMUS's (l/V = 3 s at
/// 1.5 m/s; 10°/s planes), so the compass is averaged longer (τψ = 3 s) and the gyro
/// low-passed at 0.5 s: the yaw damping term c2·(l/V)·scale = −7.1 s and the pitch damping
/// k_q = 8 s would make the gyro's 0.2°/s white noise 1.4° of rudder and 1.6° of plane per
/// sample, against planes that move 0.1° per 10 ms; 0.5 s cuts that tenfold (the gyro noise
/// is what drives the planes' residual activity in `mun_heading_depth_step`).
pub const MUN_EXPLORER_ESTIMATOR: EstimatorParams = EstimatorParams {
    heading_time_constant: Seconds::new(3.0),
    rate_time_constant: Seconds::new(0.5),
    ..super::REMUS100_ESTIMATOR
};

/// MUN Explorer, X tail at 45° (seed 001 §4.1: four aft planes in X, "0.7 m" diameter,
/// l = 4.5 m; planes ±25°).
///
/// - R = 4.7 m: seed 001 §6.2, "a minimum radius of turn about 4.7 m" (R/l = 1.04: outside
///   seed 000's R/l > 3, so the heading design is an extrapolation for this vehicle).
/// - J = 1.981 per virtual rudder radian: **derived** with seed 000's J = (I'zz/|N'δ|)·(a1/a).
///   I'zz from seed 001 §5 (I_z = 2475 + 844 kg·m², added 1191 + 90 kg·m², over
///   ½ρl⁵ = 512.5·4.5⁵) = 4.8641e-3. N'δ per virtual radian from the planes' lift
///   ([`MUN_PLANE_LIFT`]): a virtual δr puts ±δr·cos 45° on each X plane, whose sway share is
///   cos 45°, so Y_uuδr = 4·79.936·½ = 159.87 N and N_uuδr = −1.30·159.87 = −207.83 N·m
///   ([`MUN_TAIL_ARM`]), N'δ = 207.83/(½ρl³ = 46 702.7) = 4.4502e-3. Seed 001 lacks Y_r and
///   the total N_v, so a1/a = 1.812 is taken from REMUS (seed 002): J = 1.0930·1.8123 =
///   1.981. (The earlier J = 6.96 used Table 2's steady-turn N'δ; see
///   [`MUN_PLANE_LIFT_SLOPE`].)
/// - Plane slew rate 10°/s: **assumed** (the seed's manoeuvres deflect at a programmed 1°/s).
/// - Roll moment per radian of δa per (m/s)²: 4 planes × 79.936 N × 0.45 m = 143.88 N·m,
///   with the plane's mid-span radius 0.45 m (**estimated**: hull radius 0.25 m at the
///   planes + 3 cm root + half the 35 cm span).
/// - Propeller: D_p = 0.65 m, t ≈ 0.1 (seed 001 §4.2), Kt and Kq from eqs 33-34, see
///   [`mun_explorer_propeller`].
/// - X_u|u| = −23.12 kg/m: eq 34's resistance ½ρ·U²·[`MUN_RESISTANCE_AREA`] =
///   0.5·1025·0.045117 = 23.122·U².
/// - Heave/pitch derivatives by axial symmetry, per virtual radian: Z_uuδs = −159.87,
///   M_uuδs = −207.83 (the same planes as Y_uuδr, N_uuδr); Z_uw = −581.22 = the bare hull's
///   Y'v·½ρl² (−421.35) plus the planes' −159.87; M_uw = 305.87 = −(the Phoenix bare-hull
///   N'v·½ρl³, −0.011·46 703 = −513.7 (seed 001 §7), plus the planes' (−1.30)·(−159.87)).
/// - Envelope 300 m, 2.5 m/s (seed 001 §4.2 maximum speed); the depth is **assumed**.
/// - Loop tuning: on host-sim's 6-DOF MUN (`mun_heading_depth_step`, typical sensors), see
///   the comments at each gain.
pub fn mun_explorer() -> Config {
    let length = 4.5;
    let remus = remus100();
    let plane_force = 2.0 * MUN_PLANE_LIFT;
    Config {
        estimator: MUN_EXPLORER_ESTIMATOR,
        vehicle: VehicleParams {
            length: Meters::new(length),
            turning_radius: Meters::new(4.7),
            effective_inertia: 1.981,
            tail: TailGeometry::x_tail(limits(25.0, 10.0), 4.0 * MUN_PLANE_LIFT * 0.45),
            propeller: mun_explorer_propeller(),
            axial_drag: -0.5 * MUN_WATER_DENSITY * MUN_RESISTANCE_AREA,
            planes: PlaneDerivatives {
                plane_heave: -plane_force,
                plane_pitch: -MUN_TAIL_ARM * plane_force,
                body_heave: -421.35 - plane_force,
                body_pitch: -(-513.7 + MUN_TAIL_ARM * plane_force),
            },
            envelope: Envelope {
                max_depth: Meters::new(300.0),
                max_pitch: Radians::from_degrees(45.0),
                max_speed: MetersPerSecond::new(2.5),
            },
        },
        heading: HeadingParams {
            max_turn_rate: RadiansPerSecond::from_degrees(5.0),
            ..remus.heading
        },
        depth: DepthParams {
            // The pitch loop of a 1445 kg vehicle on 10°/s planes is slow: M_uuδs·u² =
            // 207.8·2.25 = 468 N·m/rad against I_y + M_q̇ ≈ 4600 kg·m² and W·BG = 283 N·m/rad.
            // k_θ = 3 gives ω ≈ √((3·468 + 283)/4600) = 0.60 rad/s, k_q = 8 s ζ ≈ 0.68, and the
            // integral (0.5 1/s) holds the restoring moment's share. The depth-rate and depth
            // stages are kept well below it (k_w = 1.5 with k_wi = 0.1 1/s; k_z = 0.1 1/s; the
            // reference changes rate by ≤ 0.01 m/s², so the pitch can follow its
            // feed-forward); with k_z = 0.2 and the inner loop at 0.4 rad/s the depth
            // oscillated with a 19 s period.
            depth_gain: 0.1,
            max_depth_rate: MetersPerSecond::new(0.3),
            max_depth_acceleration: MetersPerSecondSquared::new(0.01),
            depth_rate_gain: 1.5,
            depth_rate_integral_gain: 0.1,
            max_pitch_command: Radians::from_degrees(15.0),
            pitch_gain: 3.0,
            pitch_rate_gain: 8.0,
            pitch_integral_gain: 0.5,
            schedule_floor: 0.36,
            suction: scaled_suction_table(length, 0.7),
            ..remus.depth
        },
        speed: SpeedParams {
            // (m − X_u̇)/5.3 s = 1589.5/5.3 ≈ 300 N·s/m (seed 001 §5: flooded mass 1445 kg,
            // X_u̇ = −0.1 m), integral time 15 s: the plant's drag beyond eq 34 (fins, the
            // turn) is taken up within the manoeuvre.
            gains: PiGains {
                proportional: 300.0,
                integral: 20.0,
                integral_limit: 50.0,
            },
            // The propeller gives 0.9·ρD⁴n²Kt = 163.6 N at 290 rpm.
            max_thrust: Newtons::new(200.0),
            max_astern_thrust: Newtons::new(100.0),
            drag_feedforward: true,
        },
        roll: remus.roll,
        failsafe: failsafe(10.0, 1.0, 290.0),
        sensors: sensors(290.0),
    }
}

/// MUN Explorer propeller from seed 001 eqs 33-34 (see `presets/tests.rs`).
///
/// Eq 33 (n = 109·U rpm, straight-ahead sea trials) and eq 34 (the thrust equals the
/// zero-incidence resistance over 1 − t) make the thrust a function of rpm alone:
/// T(1 − t) = ½ρ(60n/109)²·S with S = [`MUN_RESISTANCE_AREA`], so ρD⁴n²Kt(1 − t) = ½ρ
/// (60n/109)²S gives a J-independent Kt = ½(60/109)²·S/((1 − t)·D⁴) = 0.5·0.303005·0.045117/
/// (0.9·0.178506) = 0.042546 (no wake fraction: eq 33 relates rpm to the vehicle's own speed).
/// At 120 rpm that is 31 N; §6 says "about 71 N", which the equations as extracted do not
/// give: the equations are taken (they also put 120 rpm at 1.10 m/s where §6 reports
/// 1.03 m/s). Kq from an open-water efficiency η0 = J0·Kt/(2π·Kq) at the self-propulsion
/// advance ratio J0 = 60/(109·0.65) = 0.84687, with η0 = 0.6083 of the REMUS Wageningen fit at
/// its own (0.6632·0.1798/(2π·0.0312)): Kq = 0.84687·0.042546/(2π·0.6083) = 0.0094274.
/// Astern the same (**assumed**). Max 290 rpm (the seed's 290-rpm runs); astern 150 rpm and
/// 100 rpm/s are **assumed**.
pub fn mun_explorer_propeller() -> PropellerParams {
    let thrust_deduction = 0.1;
    let diameter = 0.65_f32;
    let d4 = diameter * diameter * diameter * diameter;
    let rps_per_speed = 109.0 / 60.0;
    let kt =
        0.5 * MUN_RESISTANCE_AREA / (rps_per_speed * rps_per_speed * (1.0 - thrust_deduction) * d4);
    let j0 = 1.0 / (rps_per_speed * diameter);
    let remus_efficiency = 0.6632 * 0.1798 / (2.0 * core::f32::consts::PI * 0.0312);
    let kq = j0 * kt / (2.0 * core::f32::consts::PI * remus_efficiency);
    let constant = |c0| Quadratic {
        c0,
        c1: 0.0,
        c2: 0.0,
    };
    PropellerParams {
        diameter: Meters::new(diameter),
        wake_fraction: 0.0,
        thrust_deduction,
        water_density: KilogramsPerCubicMeter::new(MUN_WATER_DENSITY),
        kt_forward: constant(kt),
        kq_forward: constant(kq),
        kt_astern: constant(kt),
        kq_astern: constant(kq),
        shaft: ShaftLimits {
            max_rpm: Rpm::new(290.0),
            max_astern_rpm: Rpm::new(150.0),
            max_rate: RpmPerSecond::new(100.0),
        },
    }
}

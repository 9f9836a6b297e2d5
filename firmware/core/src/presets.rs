//! Vehicle presets with their sources: REMUS 100, MUN Explorer, and seed 000's generic torpedo.
//!
//! Every number is either taken from a source (cited next to it) or derived from sourced
//! numbers (the derivation is in the comment and re-computed in `presets/tests.rs`), or it is
//! an assumption, marked **assumed**, where no source gives it (servo slew rates, astern rpm,
//! operating envelopes, loop tuning). The loop gains are starting values for the simulator,
//! not flight-tested tuning. They are tuned for the project's 100 Hz control rate (the
//! simulator and the MCU image); the gains and time constants are in seconds, the fault tick
//! counts in control periods.

use crate::actuation::allocation::TailGeometry;
use crate::actuation::propeller::{PropellerParams, Quadratic};
use crate::actuation::shaft::ShaftLimits;
use crate::actuation::slew::SurfaceLimits;
use crate::config::{Config, VehicleParams};
use crate::control::depth::DepthParams;
use crate::control::heading::{DesignRange, HeadingParams};
use crate::control::pi::PiGains;
use crate::control::roll::RollParams;
use crate::control::speed::SpeedParams;
use crate::control::suction::{PlaneDerivatives, SuctionTable};
use crate::design::turning::HorizontalPlaneCoefficients;
use crate::estimator::EstimatorParams;
use crate::fault::{ActuatorCheck, Envelope, FailsafeParams, SensorRanges};
use crate::units::{
    KilogramsPerCubicMeter, Meters, MetersPerSecond, MetersPerSecondSquared, Newtons, Radians,
    RadiansPerSecond, Rpm, RpmPerSecond, Seconds,
};

mod mun;
mod tables;
pub use mun::{
    MUN_EXPLORER_ESTIMATOR, MUN_PLANE_LIFT, MUN_PLANE_LIFT_SLOPE, MUN_RESISTANCE_AREA,
    MUN_TAIL_ARM, MUN_WATER_DENSITY, mun_explorer, mun_explorer_propeller,
};
pub use tables::{BB2_DIAMETER, BB2_LENGTH, SEED_004_TABLE_2};

/// Seed 002 Table A.1 (REMUS 100 horizontal plane) with m = 30.5 kg and I_zz = 3.45 kg·m²
/// (seed 002 §2.1.1).
pub const REMUS100_HORIZONTAL_PLANE: HorizontalPlaneCoefficients = HorizontalPlaneCoefficients {
    mass: 30.5,
    yaw_inertia: 3.45,
    y_vdot: -32.54,
    n_rdot: -4.3850,
    y_ur: 11.4407,
    y_uv: -42.3714,
    y_uu_rudder: 20.5391,
    n_ur: -9.8019,
    n_uv: -8.3723,
    n_uu_rudder: -12.9651,
};

/// The suction table of seed 004 scaled to a geometrically similar hull of `length` and
/// `diameter` (see [`crate::control::suction`]): depth by the diameter ratio, speed by the
/// Froude ratio √(L_BB2/L).
pub fn scaled_suction_table(length: f32, diameter: f32) -> SuctionTable {
    SuctionTable {
        reference_length: Meters::new(length),
        depth_scale: BB2_DIAMETER / diameter,
        speed_scale: libm::sqrtf(BB2_LENGTH / length),
        ..SEED_004_TABLE_2
    }
}

/// Fault thresholds shared by the presets, for the project's 100 Hz control rate (the tick
/// counts are in control periods T and hold at any rate): stale after 3 missing ticks (a gap
/// of 2 does not trip: docs/faults.md, test matrix rows 2 and 5; 30 ms at 100 Hz), boot
/// deadline 1 s (row 3), frozen after 5 identical samples and envelope after 3 samples
/// beyond (row 10: within 5 T), arming after 3 valid samples, dt above 0.5 s rejected.
///
/// Actuator feedback (**assumed**, sized against the simulator's actuators): a surface more
/// than 5° from its command for 1 s, or the shaft more than 20 % of `max_rpm` from its command
/// for 3 s, is `ACTUATOR_MISMATCH`. A healthy REMUS fin lags its 60°/s slew by about 3.6°
/// (50 ms servo lag and 10 ms latency) and a hard-over to hard-over slew lasts 0.45 s; a
/// healthy REMUS shaft (1 s lag) spinning up to 1200 rpm at 1525 rpm/s is back within 20 %
/// after about 1.8 s.
fn failsafe(surface_pitch_deg: f32, surface_speed: f32, max_rpm: f32) -> FailsafeParams {
    FailsafeParams {
        stale_ticks: 3,
        boot_deadline: Seconds::new(1.0),
        frozen_ticks: 5,
        envelope_ticks: 3,
        arm_valid_ticks: 3,
        max_dt: Seconds::new(0.5),
        surface_pitch: Radians::from_degrees(surface_pitch_deg),
        surface_speed: MetersPerSecond::new(surface_speed),
        surfaced_depth: Meters::new(0.5),
        actuator: ActuatorCheck {
            surface_tolerance: Radians::from_degrees(5.0),
            surface_time: Seconds::new(1.0),
            rpm_tolerance: Rpm::new(0.2 * max_rpm),
            rpm_time: Seconds::new(3.0),
        },
    }
}

/// Plausibility ranges shared by the presets (**assumed**: physical bounds, not envelopes).
fn sensors(max_rpm: f32) -> SensorRanges {
    SensorRanges {
        max_rate: RadiansPerSecond::new(5.0),
        max_heading: Radians::new(4.0 * core::f32::consts::PI),
        min_depth: Meters::new(-5.0),
        max_depth: Meters::new(11_000.0),
        max_speed: MetersPerSecond::new(10.0),
        max_rpm: Rpm::new(2.0 * max_rpm),
    }
}

fn limits(max_deflection_deg: f32, max_rate_deg: f32) -> SurfaceLimits {
    SurfaceLimits {
        max_deflection: Radians::from_degrees(max_deflection_deg),
        max_rate: RadiansPerSecond::from_degrees(max_rate_deg),
    }
}

/// The REMUS propeller of Fossen's Python Vehicle Simulator `remus100.py` (after Allen,
/// Vorus and Prestero 2000): D = 0.14 m, wake 1 − 0.944 = 0.056, t = 0.1, a 3-blade
/// Wageningen B fit linear in the advance ratio, KT = 0.4566 + (0.1798 − 0.4566)/0.6632·J and
/// KQ = 0.0700 + (0.0312 − 0.0700)/0.6632·J; astern (braking) it uses the J = 0 values;
/// n_max = 1525 rpm either way, ρ = 1026 kg/m³. The rpm rate is **assumed** (the simulator
/// models a 1 s first-order lag instead): 1525 rpm/s.
pub const REMUS100_PROPELLER: PropellerParams = PropellerParams {
    diameter: Meters::new(0.14),
    wake_fraction: 0.056,
    thrust_deduction: 0.1,
    water_density: KilogramsPerCubicMeter::new(1026.0),
    kt_forward: Quadratic {
        c0: 0.4566,
        c1: (0.1798 - 0.4566) / 0.6632,
        c2: 0.0,
    },
    kq_forward: Quadratic {
        c0: 0.0700,
        c1: (0.0312 - 0.0700) / 0.6632,
        c2: 0.0,
    },
    kt_astern: Quadratic {
        c0: 0.4566,
        c1: 0.0,
        c2: 0.0,
    },
    kq_astern: Quadratic {
        c0: 0.0700,
        c1: 0.0,
        c2: 0.0,
    },
    shaft: ShaftLimits {
        max_rpm: Rpm::new(1525.0),
        max_astern_rpm: Rpm::new(1525.0),
        max_rate: RpmPerSecond::new(1525.0),
    },
};

/// REMUS 100 estimator time constants (see [`crate::estimator`]).
///
/// - τψ = 1.5 s: the heading gain c1 = −8.2 (eq 37a at 1.5 m/s, × the preset's gain scale
///   0.5) turns compass noise into rudder 8× over; a 0.5° compass (`SensorConfig::typical`
///   in host-sim) filtered to 0.5°·√(dt/2τψ) ≈ 0.03° is 0.25° of rudder noise, at
///   frequencies below 1/τψ. The gyro carries the turns, so τψ adds no lag to real motion.
/// - τb = 60 s, |bias| ≤ 1°/s: a MEMS-grade gyro bias is learned over a minute (40 τψ, so
///   the two poles stay apart); without it a 0.1°/s bias would leave 0.15° of heading error.
/// - τ_att = 0.5 s: roll and pitch (0.1° noise) enter the plane loops at gains near 1.
/// - τ_rate = 0.1 s: the yaw damping term c2·(l/V) = −2.15 s turns the gyro's 0.2°/s
///   (white, per 10 ms sample) into 0.43° of rudder per sample, more than a 60°/s rudder
///   moves in one (0.6°); 0.1 s cuts it to 0.09° for 6° of phase at the heading loop's
///   1 rad/s. The heading loop has the margin: it still settles with 0.2 s (closed-loop test
///   `slow_rudder_settles_with_gains_that_follow_the_normalized_rate`).
/// - τu = 0.5 s: 0.02 m/s of speed noise to 0.003 m/s; the surge time constant
///   (m − X_u̇)/(2·2.87·1.5) = 3.7 s is far slower.
/// - τz = 1 s: the depth rate learns the heave velocity that the pitch kinematics miss
///   within ~2 s, faster than the depth loop's descent transients (several seconds).
pub const REMUS100_ESTIMATOR: EstimatorParams = EstimatorParams {
    heading_time_constant: Seconds::new(1.5),
    gyro_bias_time_constant: Seconds::new(60.0),
    max_gyro_bias: RadiansPerSecond::from_degrees(1.0),
    attitude_time_constant: Seconds::new(0.5),
    rate_time_constant: Seconds::new(0.1),
    speed_time_constant: Seconds::new(0.5),
    depth_time_constant: Seconds::new(1.0),
};

/// REMUS 100, cruciform tail.
///
/// - l = 1.33 m, d = 0.191 m: seed 002 Table 2.1.
/// - J = 0.619: seed 000 Table 1 and eq 18 applied to seed 002 Table A.1
///   ([`REMUS100_HORIZONTAL_PLANE`], derivation in `presets/tests.rs`).
/// - R = 4.7 m: **estimated** from seed 002's 4°-rudder circle at 1.5 m/s (yaw rate just below
///   10°/s, radius about 8 m) assuming the steady turn is dominated by quadratic cross-flow
///   drag, r ∝ √δ: r(13.6°) ≈ 10°/s·√(13.6/4) = 18.4°/s, R = 1.5/0.322 = 4.7 m (R/l = 3.5,
///   inside seed 000's R/l > 3).
/// - Fins ±13.6°: Prestero 2001 (seed 002's source \[13\]) Table 2.2, δmax = 13.6°. Slew rate
///   60°/s: **assumed**.
/// - Roll moment per radian of δa per (m/s)²: 4 fins × Y_uuδr/2 × r_cp = 4·10.27·0.0883 =
///   3.63 N·m, with r_cp the fin's mid-span radius, a_rud − b_r/4 = 0.131 − 0.0428 m (seed 002
///   Table 2.3).
/// - X_u|u| = −2.8652 kg/m: seed 002 Table A.1.
/// - Heave/pitch derivatives by axial symmetry of seed 002 Table A.1: Z_uuδs = −Y_uuδr,
///   M_uuδs = N_uuδr, Z_uw = Y_uv, M_uw = −N_uv.
/// - Propeller: [`REMUS100_PROPELLER`]. Depth rating 100 m (the "100"), speed 2.5 m/s
///   (Fossen's remus100.py).
pub fn remus100() -> Config {
    let length = 1.33;
    let planes = PlaneDerivatives {
        plane_heave: -REMUS100_HORIZONTAL_PLANE.y_uu_rudder,
        plane_pitch: REMUS100_HORIZONTAL_PLANE.n_uu_rudder,
        body_heave: REMUS100_HORIZONTAL_PLANE.y_uv,
        body_pitch: -REMUS100_HORIZONTAL_PLANE.n_uv,
    };
    Config {
        estimator: REMUS100_ESTIMATOR,
        vehicle: VehicleParams {
            length: Meters::new(length),
            turning_radius: Meters::new(4.7),
            effective_inertia: 0.619,
            tail: TailGeometry::cruciform(limits(13.6, 60.0), 3.63),
            propeller: REMUS100_PROPELLER,
            axial_drag: -2.8652,
            planes,
            envelope: Envelope {
                max_depth: Meters::new(100.0),
                max_pitch: Radians::from_degrees(45.0),
                max_speed: MetersPerSecond::new(2.5),
            },
        },
        heading: HeadingParams {
            speed_floor: MetersPerSecond::new(0.5),
            // Follow eq 36 from the seed's lowest simulated Ωn (1.5, Fig 14) to its highest (20).
            design_range: DesignRange {
                min: 1.5,
                max: 20.0,
            },
            // Seed 000: "c2 is then adjusted on the basis of the linear (coursekeeping)
            // model". On the linear REMUS the full eq 37 gains at Ωn = 2.9 fall into a limit
            // cycle with as little as 30 ms of lag in the yaw-rate path (the estimator's
            // filter, a servo lag); at half gain they tolerate 0.2 s and pass half the sensor
            // noise, and the 45° step keeps its shape (the reference's turn-rate limit sets it).
            gain_scale: 0.5,
            integral_lengths: 30.0,
            integral_limit: Radians::from_degrees(5.0),
            max_turn_rate: RadiansPerSecond::from_degrees(15.0),
            turn_rate_fraction: 0.8,
            turn_acceleration_fraction: 0.5,
        },
        depth: DepthParams {
            // Tuned on host-sim's 6-DOF REMUS (`remus_depth_step`, `remus_depth_keeping_waves`,
            // typical sensors): the reference dives at ≤ 0.6·u·sin 20° = 0.31 m/s (the REMUS
            // flies ~4° nose-down of its path, so a full-pitch rate would saturate θc) and
            // changes rate by ≤ 0.05 m/s² (0.3 m/s in 6 s, about what the pitch loop can do);
            // k_z = 0.4 1/s closes 2.5 s around it; k_w = 2 and k_wi = 0.2 1/s take up the
            // heave velocity and the trim (about −3° of pitch level).
            depth_gain: 0.4,
            max_depth_rate: MetersPerSecond::new(0.5),
            depth_rate_fraction: 0.6,
            max_depth_acceleration: MetersPerSecondSquared::new(0.05),
            depth_rate_gain: 2.0,
            depth_rate_integral_gain: 0.2,
            depth_rate_integral_limit: Radians::from_degrees(10.0),
            max_pitch_command: Radians::from_degrees(20.0),
            pitch_gain: 1.0,
            pitch_rate_gain: 0.7,
            // The restoring moment W·BG·θ (5.9 N·m/rad) takes 17 % of the plane's pitch
            // stiffness at 1.5 m/s (29 N·m/rad): the integral holds the dive pitch within a
            // second or two.
            pitch_integral_gain: 1.0,
            pitch_integral_limit: Radians::from_degrees(5.0),
            reference_speed: MetersPerSecond::new(1.5),
            schedule_floor: 0.25,
            schedule_cap: 4.0,
            suction_enabled: true,
            suction: scaled_suction_table(length, 0.191),
        },
        speed: SpeedParams {
            // (m − X_u̇)/5 s = 32.0/5 ≈ 6.4 N·s/m.
            gains: PiGains {
                proportional: 6.4,
                integral: 1.0,
                integral_limit: 10.0,
            },
            max_thrust: Newtons::new(40.0),
            max_astern_thrust: Newtons::new(20.0),
            drag_feedforward: true,
        },
        roll: RollParams {
            roll_gain: 0.5,
            roll_rate_gain: 0.1,
            max_demand: Radians::from_degrees(5.0),
        },
        failsafe: failsafe(15.0, 1.0, 1525.0),
        sensors: sensors(1525.0),
    }
}

/// Seed 000 Table 2's "typical submerged (symmetric, tail-controlled) vehicle", for design
/// tests: l = 18.5 ft, A = 2.4 ft², Δ = 30°, R/l = 5 and 20 kn (text after eq 31),
/// J = 2.65/(0.693·0.89) = 4.2966 (eq 18), Ω = 175°/s (the seed's required rate for Ωn = 5).
///
/// Heave/pitch derivatives from Table 2 by axial symmetry (½ρA = 114.27 kg/m,
/// ½ρAl = 644.4 kg, and seed 000's sway equation written for β, see
/// [`crate::design::turning::YawCoefficients::from_horizontal_plane`]):
/// Z_uuδs = Y'δr·½ρA = −30.85, M_uuδs = N'δr·½ρAl = −83.77, Z_uw = Y'β·½ρA = −228.5,
/// M_uw = N'β·½ρAl = 386.6. **Assumed**: drag C_D = 0.3 on A (X_u|u| = −34.28 kg/m), the
/// REMUS propeller shape at D = 0.35 m and 2600 rpm (20 kn at the REMUS self-propulsion
/// J = 0.6632 needs 2511 rpm), the envelope and the tuning.
pub fn generic_torpedo() -> Config {
    let foot = 0.3048;
    let length = 18.5 * foot;
    let remus = remus100();
    let knot = 1852.0 / 3600.0;
    Config {
        estimator: remus.estimator,
        vehicle: VehicleParams {
            length: Meters::new(length),
            turning_radius: Meters::new(5.0 * length),
            effective_inertia: 2.65 / (0.693 * 0.89),
            tail: TailGeometry::cruciform(limits(30.0, 175.0), 100.0),
            propeller: PropellerParams {
                diameter: Meters::new(0.35),
                water_density: KilogramsPerCubicMeter::new(1025.0),
                shaft: ShaftLimits {
                    max_rpm: Rpm::new(2600.0),
                    max_astern_rpm: Rpm::new(2600.0),
                    max_rate: RpmPerSecond::new(2600.0),
                },
                ..REMUS100_PROPELLER
            },
            axial_drag: -34.28,
            planes: PlaneDerivatives {
                plane_heave: -30.85,
                plane_pitch: -83.77,
                body_heave: -228.5,
                body_pitch: 386.6,
            },
            envelope: Envelope {
                max_depth: Meters::new(300.0),
                max_pitch: Radians::from_degrees(45.0),
                max_speed: MetersPerSecond::new(20.0 * knot),
            },
        },
        heading: HeadingParams {
            speed_floor: MetersPerSecond::new(2.0),
            ..remus.heading
        },
        depth: DepthParams {
            reference_speed: MetersPerSecond::new(10.0),
            suction: scaled_suction_table(length, 0.533),
            ..remus.depth
        },
        speed: SpeedParams {
            gains: PiGains {
                proportional: 200.0,
                integral: 20.0,
                integral_limit: 500.0,
            },
            max_thrust: Newtons::new(4000.0),
            max_astern_thrust: Newtons::new(1000.0),
            drag_feedforward: true,
        },
        roll: remus.roll,
        failsafe: failsafe(15.0, 3.0, 2600.0),
        sensors: SensorRanges {
            max_speed: MetersPerSecond::new(15.0),
            ..sensors(2600.0)
        },
    }
}

/// The presets by name: the one table the host binary, the simulator's scenarios and the
/// MCU images choose a configuration from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Preset {
    /// [`remus100`]: REMUS 100, cruciform tail.
    Remus100,
    /// [`mun_explorer`]: MUN Explorer, X tail with bow planes.
    MunExplorer,
    /// [`generic_torpedo`]: seed 000 Table 2's torpedo, cruciform tail.
    GenericTorpedo,
}

impl Preset {
    /// Every preset.
    pub const ALL: [Self; 3] = [Self::Remus100, Self::MunExplorer, Self::GenericTorpedo];

    /// The preset named `name` (`remus100`, `mun_explorer`, `generic_torpedo`).
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|preset| preset.name() == name)
    }

    /// Its name, as scenario files and the `autopilot` binary's `--preset` write it.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Remus100 => "remus100",
            Self::MunExplorer => "mun_explorer",
            Self::GenericTorpedo => "generic_torpedo",
        }
    }

    /// Its configuration.
    pub fn config(self) -> Config {
        match self {
            Self::Remus100 => remus100(),
            Self::MunExplorer => mun_explorer(),
            Self::GenericTorpedo => generic_torpedo(),
        }
    }
}

#[cfg(test)]
mod tests;

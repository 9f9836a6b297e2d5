//! The TOML vehicle file: serde types, then validation into a [`Vehicle`].
//!
//! Angles in the file carry a `_deg` suffix and are converted once, here. Unknown fields are
//! rejected (a typo must not silently fall back to a default). After parsing, every number
//! is checked; a failure is a [`FileError::Invalid`] naming the file and the dotted field.

use super::fin::{Fin, LiftCurve};
use super::hull::{CrossflowDrag, EmpiricalHull, Hull, LinearHull, TailQuadratic};
use super::myring::MyringProfile;
use super::propeller::{Polynomial, Propeller};
use super::{MAX_SURFACES, ServoSpec, Vehicle};
use crate::input::{self, Checker, FileError};
use nalgebra::{Matrix3, Matrix6, Vector3};
use serde::Deserialize;
use std::path::Path;

/// Whole file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleFile {
    /// Vehicle name.
    pub name: String,
    /// ρ, kg/m³.
    pub water_density: f64,
    /// g, m/s² (default 9.81).
    #[serde(default = "default_gravity")]
    pub gravity: f64,
    /// Overall length, m.
    pub length: f64,
    /// Maximum diameter, m.
    pub diameter: f64,
    /// Mass properties.
    pub mass: MassFile,
    /// Added mass.
    pub added_mass: AddedMassFile,
    /// Hull.
    pub hull: HullFile,
    /// Fins.
    pub fins: Vec<FinFile>,
    /// Propeller.
    pub propeller: PropellerFile,
    /// Servo of the tail fins (surfaces 0-3) and, unless `sail_servo` is given, surface 4.
    pub servo: ServoFile,
    /// Servo of surface 4 (sail/bow-plane pair).
    pub sail_servo: Option<ServoFile>,
    /// Pulse-width calibration of the fin servos driven through PWM ([`super::pwm`]).
    #[serde(default)]
    pub fin_pwm: Vec<super::pwm::FinPwmFile>,
}

fn default_gravity() -> f64 {
    9.81
}

/// `[mass]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MassFile {
    /// m, kg.
    pub mass: f64,
    /// B, N.
    pub buoyancy: f64,
    /// r_G, m.
    pub cg: [f64; 3],
    /// r_B, m.
    pub cb: [f64; 3],
    /// (I_x, I_y, I_z) about the body origin, kg·m².
    pub inertia: [f64; 3],
    /// (I_xy, I_xz, I_yz), kg·m² (default 0).
    #[serde(default)]
    pub products_of_inertia: [f64; 3],
}

/// `[added_mass]`: hydrodynamic derivatives (negative numbers for a normal hull).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AddedMassFile {
    /// X_u̇, kg.
    pub x_udot: f64,
    /// Y_v̇, kg.
    pub y_vdot: f64,
    /// Y_ṙ, kg·m.
    #[serde(default)]
    pub y_rdot: f64,
    /// N_v̇, kg·m (must equal Y_ṙ).
    #[serde(default)]
    pub n_vdot: f64,
    /// N_ṙ, kg·m².
    pub n_rdot: f64,
    /// K_ṗ, kg·m².
    #[serde(default)]
    pub k_pdot: f64,
    /// Vertical plane by axial symmetry: Z_ẇ = Y_v̇, Z_q̇ = −Y_ṙ, M_ẇ = −N_v̇, M_q̇ = N_ṙ.
    pub axisymmetric: bool,
    /// Z_ẇ (only when not axisymmetric).
    pub z_wdot: Option<f64>,
    /// Z_q̇.
    pub z_qdot: Option<f64>,
    /// M_ẇ.
    pub m_wdot: Option<f64>,
    /// M_q̇.
    pub m_qdot: Option<f64>,
    /// See [`Vehicle::hull_includes_munk`].
    #[serde(default)]
    pub hull_includes_munk: bool,
}

/// `[hull]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HullFile {
    /// X_u|u|, kg/m.
    #[serde(default)]
    pub axial_drag: f64,
    /// K_p, N·m·s/rad.
    #[serde(default)]
    pub roll_damping_linear: f64,
    /// K_p|p|, N·m·s²/rad².
    #[serde(default)]
    pub roll_damping_quadratic: f64,
    /// Linear terms.
    pub linear: Option<LinearHullFile>,
    /// Cross-flow integral over a Myring profile.
    pub crossflow: Option<CrossflowFile>,
    /// Quadratic tail lift.
    pub tail_quadratic: Option<TailQuadraticFile>,
    /// Empirical bare-hull fits.
    pub empirical: Option<EmpiricalFile>,
}

/// `[hull.linear]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinearHullFile {
    /// Y_uv.
    pub y_uv: f64,
    /// Y_ur.
    pub y_ur: f64,
    /// N_uv.
    pub n_uv: f64,
    /// N_ur.
    pub n_ur: f64,
}

/// `[hull.crossflow]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CrossflowFile {
    /// c_dc.
    pub drag_coefficient: f64,
    /// Hull profile.
    pub myring: MyringProfile,
}

/// `[hull.tail_quadratic]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TailQuadraticFile {
    /// x_T, m.
    pub x: f64,
    /// Y'_{|β_T|β_T} (normalized on ½ρA V²).
    pub coefficient_prime: f64,
    /// Reference area A, m².
    pub reference_area: f64,
}

/// `[hull.empirical]`: seed 001 eqs 16, 19, 20 in their own form (coefficients ×1000).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EmpiricalFile {
    /// Length-to-diameter ratio used in the fits.
    pub ldr: f64,
    /// 1000 C_D = drag_beta2·β² + drag_ldr·LDR + drag_const.
    pub drag_beta2: f64,
    /// See `drag_beta2`.
    pub drag_ldr: f64,
    /// See `drag_beta2`.
    pub drag_const: f64,
    /// 1000 C_L = (`lift3[0]`·LDR + `lift3[1]`) β³ + (`lift1[0]`·LDR + `lift1[1]`) β.
    pub lift3: [f64; 2],
    /// See `lift3`.
    pub lift1: [f64; 2],
    /// 1000 C_M = moment3·β³ + moment1·β.
    pub moment3: f64,
    /// See `moment3`.
    pub moment1: f64,
    /// Clamp on β fed to the fits, degrees.
    pub max_incidence_deg: f64,
}

/// `[[fins]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FinFile {
    /// Name.
    pub name: String,
    /// Surface index 0..5.
    pub surface: usize,
    /// ±1.
    #[serde(default = "one")]
    pub sign: f64,
    /// x, m.
    pub x: f64,
    /// Radius of the centre of pressure, m.
    pub radius: f64,
    /// Hull angle φ, degrees.
    pub hull_angle_deg: f64,
    /// Area, m².
    pub area: f64,
    /// c_df.
    #[serde(default)]
    pub crossflow_drag: f64,
    /// Lift curve.
    pub lift: LiftFile,
}

fn one() -> f64 {
    1.0
}

/// A fin's lift curve.
#[derive(Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum LiftFile {
    /// Linear with stall.
    Linear {
        /// dC_L/dα, 1/rad.
        slope: f64,
        /// Stall angle, degrees.
        stall_angle_deg: f64,
        /// Stall blend width, degrees.
        stall_width_deg: f64,
        /// C_D0.
        #[serde(default)]
        zero_lift_drag: f64,
        /// k.
        #[serde(default)]
        induced_drag_factor: f64,
    },
    /// Section data measured at one aspect ratio, corrected to the fin's (seed 001 eqs
    /// 21-24): C_L(AR) = C_L(AR_m)·((AR_m + 2)/AR_m)·(AR/(AR + 2)) at the same α;
    /// C_D(AR) = C_D(AR_m) + C_L,2D²·(1/(π AR) − 1/(π AR_m)) with C_L,2D = C_L(AR_m)(AR_m+2)/AR_m.
    Table {
        /// α, degrees, from 0, increasing.
        alpha_deg: Vec<f64>,
        /// C_L at the measured aspect ratio.
        lift: Vec<f64>,
        /// C_D at the measured aspect ratio.
        drag: Vec<f64>,
        /// Aspect ratio of the measurements.
        measured_aspect_ratio: f64,
        /// Aspect ratio of this fin.
        aspect_ratio: f64,
    },
}

/// `[propeller]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PropellerFile {
    /// D, m.
    pub diameter: f64,
    /// w_t.
    pub wake_fraction: f64,
    /// t_p.
    pub thrust_deduction: f64,
    /// Kt forward.
    pub kt_forward: Polynomial,
    /// Kq forward.
    pub kq_forward: Polynomial,
    /// Kt astern.
    pub kt_astern: Polynomial,
    /// Kq astern.
    pub kq_astern: Polynomial,
    /// |J| clamp (default 2).
    #[serde(default = "two")]
    pub max_advance_ratio: f64,
    /// x of the thrust line, m.
    pub x: f64,
    /// rpm limits and dynamics.
    pub max_rpm: f64,
    /// Astern limit (positive).
    pub max_astern_rpm: f64,
    /// rpm/s.
    pub max_rpm_rate: f64,
    /// s.
    pub time_constant: f64,
}

fn two() -> f64 {
    2.0
}

/// A servo.
#[derive(Debug, Deserialize, Clone, Copy)]
#[serde(deny_unknown_fields)]
pub struct ServoFile {
    /// Position limit, degrees.
    pub limit_deg: f64,
    /// Rate limit, degrees/s.
    pub rate_deg_s: f64,
    /// Lag, s.
    pub time_constant: f64,
}

/// `[x, y, z]` of `field`, each finite.
fn vec3(c: &Checker<'_>, field: &str, a: [f64; 3]) -> Result<Vector3<f64>, FileError> {
    for (i, x) in a.iter().enumerate() {
        c.finite(&format!("{field}[{i}]"), *x)?;
    }
    Ok(Vector3::from(a))
}

impl Vehicle {
    /// Reads and validates a vehicle file.
    pub fn from_toml_file(path: impl AsRef<Path>) -> Result<Self, FileError> {
        let path = path.as_ref();
        let name = path.display().to_string();
        let text = input::read(path)?;
        let mut v = Self::from_toml_str(&text, &name)?;
        v.source = Some(path.to_path_buf());
        Ok(v)
    }

    /// Validates a vehicle file given as parsed TOML (possibly edited:
    /// [`crate::campaign::overrides`]); `path` names it in errors and in [`Vehicle::source`].
    pub fn from_toml_table(table: toml::Table, path: &Path) -> Result<Self, FileError> {
        let name = path.display().to_string();
        let raw: VehicleFile = input::from_table(table, &name)?;
        let mut v = raw.validate(&name)?;
        v.source = Some(path.to_path_buf());
        Ok(v)
    }

    /// Parses and validates vehicle TOML; `file` is the name used in error messages.
    pub fn from_toml_str(text: &str, file: &str) -> Result<Self, FileError> {
        let raw: VehicleFile = input::parse(text, file)?;
        raw.validate(file)
    }
}

impl VehicleFile {
    /// Checks every field and builds the runtime [`Vehicle`].
    pub fn validate(self, file: &str) -> Result<Vehicle, FileError> {
        let c = Checker::new(file);
        let rho = c.positive("water_density", self.water_density)?;
        let gravity = c.positive("gravity", self.gravity)?;
        let length = c.positive("length", self.length)?;
        let diameter = c.positive("diameter", self.diameter)?;
        let mass = c.positive("mass.mass", self.mass.mass)?;
        let buoyancy = c.positive("mass.buoyancy", self.mass.buoyancy)?;
        // An underwater vehicle flies near neutral buoyancy; a weight far from its buoyancy
        // is a typo in one of the two (mass = 1e300 would otherwise surface as an inertia
        // that is too small for it).
        let weight = mass * gravity;
        if !(weight.is_finite() && weight <= 2.0 * buoyancy && 2.0 * weight >= buoyancy) {
            return Err(c.invalid(
                "mass.mass",
                format!(
                    "the weight m·g = {weight:.4e} N is not within a factor 2 of the buoyancy \
                     {buoyancy} N (an underwater vehicle is near neutral)"
                ),
            ));
        }
        let cg = vec3(&c, "mass.cg", self.mass.cg)?;
        let cb = vec3(&c, "mass.cb", self.mass.cb)?;
        let [ix, iy, iz] = self.mass.inertia;
        let [ixy, ixz, iyz] = self.mass.products_of_inertia;
        c.positive("mass.inertia[0]", ix)?;
        c.positive("mass.inertia[1]", iy)?;
        c.positive("mass.inertia[2]", iz)?;
        vec3(
            &c,
            "mass.products_of_inertia",
            self.mass.products_of_inertia,
        )?;
        let inertia = Matrix3::new(ix, -ixy, -ixz, -ixy, iy, -iyz, -ixz, -iyz, iz);
        let added_mass = added_mass_matrix(&c, &self.added_mass)?;
        let mut hull = hull(&c, &self.hull, rho)?;
        if let Some(e) = hull.empirical.as_mut() {
            e.frontal_area = std::f64::consts::PI * diameter * diameter / 4.0;
            e.length = length;
        }
        let fins = self
            .fins
            .iter()
            .enumerate()
            .map(|(i, f)| fin(&c, i, f))
            .collect::<Result<Vec<_>, _>>()?;
        if fins.is_empty() {
            return Err(c.invalid("fins", "at least one fin is required"));
        }
        for (i, f) in fins.iter().enumerate() {
            // Within a nanometre and a nanoradian: the same fin written twice.
            let same = |g: &Fin| {
                let d = (g.hull_angle - f.hull_angle).rem_euclid(std::f64::consts::TAU);
                g.surface == f.surface
                    && (g.x - f.x).abs() < 1e-9
                    && (g.radius - f.radius).abs() < 1e-9
                    && d.min(std::f64::consts::TAU - d) < 1e-9
            };
            if let Some(k) = fins.iter().take(i).position(same) {
                return Err(c.invalid(
                    &format!("fins[{i}]"),
                    format!(
                        "`{}` is fins[{k}] (`{}`) again: the same surface, x, radius and hull angle",
                        f.name,
                        fins.get(k).map_or("", |g| g.name.as_str())
                    ),
                ));
            }
        }
        let mut surfaces_present = [false; MAX_SURFACES];
        for f in &fins {
            if let Some(p) = surfaces_present.get_mut(f.surface) {
                *p = true;
            }
        }
        let propeller = propeller(&c, &self.propeller)?;
        let tail = servo(&c, "servo", self.servo)?;
        let sail = match self.sail_servo {
            Some(s) => servo(&c, "sail_servo", s)?,
            None => tail,
        };
        let servos = [tail, tail, tail, tail, sail];
        let fin_pwm = super::pwm::calibrations(&c, &self.fin_pwm, &servos, &surfaces_present)?;
        let vehicle = Vehicle {
            name: self.name,
            source: None,
            water_density: rho,
            gravity,
            length,
            diameter,
            mass,
            buoyancy,
            cg,
            cb,
            inertia,
            added_mass,
            hull_includes_munk: self.added_mass.hull_includes_munk,
            hull,
            fins,
            propeller,
            servos,
            fin_pwm,
            surfaces_present,
        };
        if vehicle.rigid_body_mass_matrix().cholesky().is_none() {
            return Err(c.invalid(
                "mass.inertia",
                "the rigid-body mass matrix M_RB is not positive definite: the inertia about \
                 the body origin must exceed what the mass at the CG offset alone gives \
                 (parallel axes)",
            ));
        }
        if vehicle.mass_matrix().cholesky().is_none() {
            return Err(c.invalid(
                "added_mass",
                "the total mass matrix M_RB + M_A is not positive definite (the added-mass \
                 derivatives are negative numbers for a normal hull)",
            ));
        }
        Ok(vehicle)
    }
}

fn added_mass_matrix(c: &Checker<'_>, a: &AddedMassFile) -> Result<Matrix6<f64>, FileError> {
    let x_udot = c.finite("added_mass.x_udot", a.x_udot)?;
    let y_vdot = c.finite("added_mass.y_vdot", a.y_vdot)?;
    let y_rdot = c.finite("added_mass.y_rdot", a.y_rdot)?;
    let n_vdot = c.finite("added_mass.n_vdot", a.n_vdot)?;
    let n_rdot = c.finite("added_mass.n_rdot", a.n_rdot)?;
    let k_pdot = c.finite("added_mass.k_pdot", a.k_pdot)?;
    if (y_rdot - n_vdot).abs() > 1e-6 * (1.0 + y_rdot.abs()) {
        return Err(c.invalid(
            "added_mass.n_vdot",
            format!("must equal y_rdot ({y_rdot}) for a symmetric added-mass matrix, got {n_vdot}"),
        ));
    }
    let pick = |name: &str, v: Option<f64>, sym: f64| -> Result<f64, FileError> {
        let field = format!("added_mass.{name}");
        match (a.axisymmetric, v) {
            (true, None) => Ok(sym),
            (true, Some(_)) => Err(c.invalid(&field, "must not be given when axisymmetric = true")),
            (false, Some(x)) => c.finite(&field, x),
            (false, None) => Err(c.invalid(&field, "is required when axisymmetric = false")),
        }
    };
    let z_wdot = pick("z_wdot", a.z_wdot, y_vdot)?;
    let z_qdot = pick("z_qdot", a.z_qdot, -y_rdot)?;
    let m_wdot = pick("m_wdot", a.m_wdot, -n_vdot)?;
    let m_qdot = pick("m_qdot", a.m_qdot, n_rdot)?;
    if (z_qdot - m_wdot).abs() > 1e-6 * (1.0 + z_qdot.abs()) {
        return Err(c.invalid("added_mass.m_wdot", "must equal z_qdot (symmetric matrix)"));
    }
    let mut m = Matrix6::zeros();
    m[(0, 0)] = -x_udot;
    m[(1, 1)] = -y_vdot;
    m[(1, 5)] = -y_rdot;
    m[(5, 1)] = -n_vdot;
    m[(5, 5)] = -n_rdot;
    m[(2, 2)] = -z_wdot;
    m[(2, 4)] = -z_qdot;
    m[(4, 2)] = -m_wdot;
    m[(4, 4)] = -m_qdot;
    m[(3, 3)] = -k_pdot;
    Ok(m)
}

fn hull(c: &Checker<'_>, h: &HullFile, rho: f64) -> Result<Hull, FileError> {
    let mut hull = Hull {
        axial_drag: c.non_positive("hull.axial_drag", h.axial_drag)?,
        roll_damping_linear: c.non_positive("hull.roll_damping_linear", h.roll_damping_linear)?,
        roll_damping_quadratic: c
            .non_positive("hull.roll_damping_quadratic", h.roll_damping_quadratic)?,
        ..Hull::default()
    };
    if let Some(l) = &h.linear {
        hull.linear = Some(LinearHull {
            y_uv: c.finite("hull.linear.y_uv", l.y_uv)?,
            y_ur: c.finite("hull.linear.y_ur", l.y_ur)?,
            n_uv: c.finite("hull.linear.n_uv", l.n_uv)?,
            n_ur: c.finite("hull.linear.n_ur", l.n_ur)?,
        });
    }
    if let Some(x) = &h.crossflow {
        let cd = c.non_negative("hull.crossflow.drag_coefficient", x.drag_coefficient)?;
        let p = &x.myring;
        for (name, v) in [
            ("diameter", p.diameter),
            ("nose_index", p.nose_index),
            ("nose_length", p.nose_length),
            ("body_length", p.body_length),
            ("tail_length", p.tail_length),
        ] {
            c.positive(&format!("hull.crossflow.myring.{name}"), v)?;
        }
        for (name, v) in [
            ("nose_offset", p.nose_offset),
            ("tail_offset", p.tail_offset),
            ("tail_angle", p.tail_angle),
        ] {
            c.non_negative(&format!("hull.crossflow.myring.{name}"), v)?;
        }
        c.finite("hull.crossflow.myring.nose_x", p.nose_x)?;
        if p.nose_offset >= p.nose_length || p.tail_offset >= p.tail_length {
            return Err(c.invalid(
                "hull.crossflow.myring",
                "offsets must be shorter than nose/tail",
            ));
        }
        let stations: Vec<(f64, f64)> = p
            .stations()
            .into_iter()
            .map(|(x, r, w)| (x, 0.5 * rho * cd * 2.0 * r * w))
            .collect();
        hull.crossflow = Some(CrossflowDrag::new(&stations));
    }
    if let Some(t) = &h.tail_quadratic {
        let area = c.positive("hull.tail_quadratic.reference_area", t.reference_area)?;
        let yp = c.non_positive("hull.tail_quadratic.coefficient_prime", t.coefficient_prime)?;
        hull.tail_quadratic = Some(TailQuadratic {
            x: c.finite("hull.tail_quadratic.x", t.x)?,
            coefficient: 0.5 * rho * area * yp,
        });
    }
    if let Some(e) = &h.empirical {
        if hull.axial_drag != 0.0 {
            return Err(c.invalid(
                "hull.axial_drag",
                "must be 0 when [hull.empirical] gives the drag (it would be counted twice)",
            ));
        }
        let ldr = c.positive("hull.empirical.ldr", e.ldr)?;
        for (name, v) in [
            ("drag_beta2", e.drag_beta2),
            ("drag_ldr", e.drag_ldr),
            ("drag_const", e.drag_const),
            ("lift3[0]", e.lift3[0]),
            ("lift3[1]", e.lift3[1]),
            ("lift1[0]", e.lift1[0]),
            ("lift1[1]", e.lift1[1]),
            ("moment3", e.moment3),
            ("moment1", e.moment1),
        ] {
            c.finite(&format!("hull.empirical.{name}"), v)?;
        }
        let cd0 = (e.drag_ldr * ldr + e.drag_const) / 1000.0;
        if cd0 <= 0.0 {
            return Err(c.invalid(
                "hull.empirical.drag_const",
                "zero-incidence drag must be > 0",
            ));
        }
        let max_incidence_deg =
            c.positive("hull.empirical.max_incidence_deg", e.max_incidence_deg)?;
        hull.empirical = Some(EmpiricalHull {
            frontal_area: 0.0, // filled below from the diameter
            length: 0.0,
            cd_beta2: e.drag_beta2 / 1000.0,
            cd0,
            cl_beta3: (e.lift3[0] * ldr + e.lift3[1]) / 1000.0,
            cl_beta1: (e.lift1[0] * ldr + e.lift1[1]) / 1000.0,
            cm_beta3: e.moment3 / 1000.0,
            cm_beta1: e.moment1 / 1000.0,
            max_incidence_deg,
        });
    }
    Ok(hull)
}

fn fin(c: &Checker<'_>, i: usize, f: &FinFile) -> Result<Fin, FileError> {
    let p = |name: &str| format!("fins[{i}].{name}");
    if f.surface >= MAX_SURFACES {
        return Err(c.invalid(
            &p("surface"),
            format!("must be < {MAX_SURFACES}, got {}", f.surface),
        ));
    }
    if (f.sign.abs() - 1.0).abs() > 1e-12 {
        return Err(c.invalid(&p("sign"), format!("must be 1 or -1, got {}", f.sign)));
    }
    let curve = match &f.lift {
        LiftFile::Linear {
            slope,
            stall_angle_deg,
            stall_width_deg,
            zero_lift_drag,
            induced_drag_factor,
        } => LiftCurve::Linear {
            slope: c.positive(&p("lift.slope"), *slope)?,
            stall_angle: c
                .positive(&p("lift.stall_angle_deg"), *stall_angle_deg)?
                .to_radians(),
            stall_width: c
                .positive(&p("lift.stall_width_deg"), *stall_width_deg)?
                .to_radians(),
            zero_lift_drag: c.non_negative(&p("lift.zero_lift_drag"), *zero_lift_drag)?,
            induced_drag_factor: c
                .non_negative(&p("lift.induced_drag_factor"), *induced_drag_factor)?,
        },
        LiftFile::Table {
            alpha_deg,
            lift,
            drag,
            measured_aspect_ratio,
            aspect_ratio,
        } => {
            let arm = c.positive(&p("lift.measured_aspect_ratio"), *measured_aspect_ratio)?;
            let ar = c.positive(&p("lift.aspect_ratio"), *aspect_ratio)?;
            if alpha_deg.len() < 2 || lift.len() != alpha_deg.len() || drag.len() != alpha_deg.len()
            {
                return Err(c.invalid(
                    &p("lift"),
                    "alpha_deg, lift and drag must have the same length (at least 2)",
                ));
            }
            for (k, a) in alpha_deg.iter().enumerate() {
                c.finite(&p(&format!("lift.alpha_deg[{k}]")), *a)?;
            }
            if alpha_deg.first() != Some(&0.0) || alpha_deg.windows(2).any(|w| w[1] <= w[0]) {
                return Err(c.invalid(
                    &p("lift.alpha_deg"),
                    "must start at 0 and increase strictly",
                ));
            }
            for (k, (l, d)) in lift.iter().zip(drag).enumerate() {
                c.finite(&p(&format!("lift.lift[{k}]")), *l)?;
                c.non_negative(&p(&format!("lift.drag[{k}]")), *d)?;
            }
            let to_2d = (arm + 2.0) / arm;
            let to_ar = ar / (ar + 2.0);
            let induced = 1.0 / (std::f64::consts::PI * ar) - 1.0 / (std::f64::consts::PI * arm);
            let alpha: Vec<f64> = alpha_deg.iter().map(|a| a.to_radians()).collect();
            LiftCurve::Table {
                inverse_step: LiftCurve::uniform_inverse_step(&alpha),
                alpha,
                lift: lift.iter().map(|l| l * to_2d * to_ar).collect(),
                drag: lift
                    .iter()
                    .zip(drag)
                    .map(|(l, d)| d + (l * to_2d) * (l * to_2d) * induced)
                    .collect(),
            }
        }
    };
    Ok(Fin {
        name: f.name.clone(),
        surface: f.surface,
        sign: f.sign,
        x: c.finite(&p("x"), f.x)?,
        radius: c.non_negative(&p("radius"), f.radius)?,
        hull_angle: c
            .finite(&p("hull_angle_deg"), f.hull_angle_deg)?
            .to_radians(),
        area: c.positive(&p("area"), f.area)?,
        curve,
        crossflow_drag: c.non_negative(&p("crossflow_drag"), f.crossflow_drag)?,
        position: Vector3::zeros(),
        normal: Vector3::zeros(),
    }
    .with_geometry())
}

fn propeller(c: &Checker<'_>, p: &PropellerFile) -> Result<Propeller, FileError> {
    for (name, poly) in [
        ("kt_forward", p.kt_forward),
        ("kq_forward", p.kq_forward),
        ("kt_astern", p.kt_astern),
        ("kq_astern", p.kq_astern),
    ] {
        c.finite(&format!("propeller.{name}.c0"), poly.c0)?;
        c.finite(&format!("propeller.{name}.c1"), poly.c1)?;
        c.finite(&format!("propeller.{name}.c2"), poly.c2)?;
    }
    if p.kt_forward.c0 <= 0.0 {
        return Err(c.invalid("propeller.kt_forward.c0", "bollard Kt must be > 0"));
    }
    if p.kt_astern.c0 <= 0.0 {
        return Err(c.invalid(
            "propeller.kt_astern.c0",
            "bollard Kt must be > 0 (astern thrust comes from n|n|)",
        ));
    }
    Ok(Propeller {
        diameter: c.positive("propeller.diameter", p.diameter)?,
        wake_fraction: c.deduction("propeller.wake_fraction", p.wake_fraction)?,
        thrust_deduction: c.deduction("propeller.thrust_deduction", p.thrust_deduction)?,
        kt_forward: p.kt_forward,
        kq_forward: p.kq_forward,
        kt_astern: p.kt_astern,
        kq_astern: p.kq_astern,
        max_advance_ratio: c.positive("propeller.max_advance_ratio", p.max_advance_ratio)?,
        x: c.finite("propeller.x", p.x)?,
        max_rpm: c.positive("propeller.max_rpm", p.max_rpm)?,
        max_astern_rpm: c.positive("propeller.max_astern_rpm", p.max_astern_rpm)?,
        max_rpm_rate: c.positive("propeller.max_rpm_rate", p.max_rpm_rate)?,
        time_constant: c.non_negative("propeller.time_constant", p.time_constant)?,
    })
}

fn servo(c: &Checker<'_>, name: &str, s: ServoFile) -> Result<ServoSpec, FileError> {
    Ok(ServoSpec {
        limit: c
            .positive(&format!("{name}.limit_deg"), s.limit_deg)?
            .to_radians(),
        rate: c
            .positive(&format!("{name}.rate_deg_s"), s.rate_deg_s)?
            .to_radians(),
        time_constant: c.non_negative(&format!("{name}.time_constant"), s.time_constant)?,
    })
}

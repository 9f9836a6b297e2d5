//! Vehicle descriptions: validated, ready-to-simulate data built from a TOML file.
//!
//! A [`Vehicle`] is plain data (no behaviour beyond force evaluation helpers in its
//! sub-modules); it is read with [`Vehicle::from_toml_file`] or [`Vehicle::from_toml_str`],
//! which parse with serde ([`mod@file`]) and then check every field (a
//! [`crate::input::FileError`] names the file, the field and what is wrong). Frames: SNAME body axes about the vehicle's own body
//! origin (stated per vehicle file), SI units, radians.

pub mod atan;
pub mod file;
pub mod fin;
pub mod hull;
pub mod myring;
pub mod propeller;
pub mod pwm;

use nalgebra::{Matrix3, Matrix6, Vector3};
use std::path::PathBuf;

pub use fin::{Fin, LiftCurve};
pub use hull::{CrossflowDrag, EmpiricalHull, Hull, LinearHull, TailQuadratic};
pub use propeller::Propeller;

/// Number of commanded surfaces: 4 tail fins + one optional coupled sail/bow-plane pair
/// (same order as `auv_core::actuation::allocation`).
pub const MAX_SURFACES: usize = auv_core::actuation::allocation::MAX_SURFACES;

/// Servo of one commanded surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ServoSpec {
    /// Position limit Δ, rad (symmetric).
    pub limit: f64,
    /// Rate limit Ω, rad/s.
    pub rate: f64,
    /// First-order lag time constant, s (0 = no lag, rate limit only).
    pub time_constant: f64,
}

/// A validated vehicle.
#[derive(Clone, Debug)]
pub struct Vehicle {
    /// Human-readable name.
    pub name: String,
    /// File it was read from (for messages), if any.
    pub source: Option<PathBuf>,
    /// Water density ρ, kg/m³.
    pub water_density: f64,
    /// Gravity g, m/s².
    pub gravity: f64,
    /// Overall length, m.
    pub length: f64,
    /// Maximum hull diameter, m.
    pub diameter: f64,
    /// Rigid-body mass m, kg (for a free-flooding vehicle: the flooded mass).
    pub mass: f64,
    /// Buoyancy B = ρ g ∇, N (fully submerged).
    pub buoyancy: f64,
    /// Centre of gravity r_G in body axes, m.
    pub cg: Vector3<f64>,
    /// Centre of buoyancy r_B in body axes, m.
    pub cb: Vector3<f64>,
    /// Rigid-body inertia tensor about the body origin, kg·m².
    pub inertia: Matrix3<f64>,
    /// Added-mass matrix M_A (positive-definite form, M_A = −[X_u̇ …]), symmetric.
    pub added_mass: Matrix6<f64>,
    /// The hull data come from static captive tests that already contain the ideal-fluid
    /// (Munk) moment v × (A₁₁ v): exclude that part of C_A(ν)ν so it is not counted twice.
    pub hull_includes_munk: bool,
    /// Hull hydrodynamics (everything except fins and propeller).
    pub hull: Hull,
    /// Fins, each with its own local angle of attack.
    pub fins: Vec<Fin>,
    /// Propeller.
    pub propeller: Propeller,
    /// Servo per commanded surface (index = surface number).
    pub servos: [ServoSpec; MAX_SURFACES],
    /// Pulse-width calibration of each surface's servo when driven through PWM
    /// (`[[fin_pwm]]`; `None`: not stated).
    pub fin_pwm: [Option<auv_drivers::servo::ServoCalibration>; MAX_SURFACES],
    /// Which surfaces exist (a surface no fin uses is reported as absent).
    pub surfaces_present: [bool; MAX_SURFACES],
}

impl Vehicle {
    /// Rigid-body mass matrix M_RB about the body origin (Fossen 2011 eq 3.44).
    pub fn rigid_body_mass_matrix(&self) -> Matrix6<f64> {
        let m = self.mass;
        let s = skew(&self.cg) * m;
        let mut mrb = Matrix6::zeros();
        mrb.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Matrix3::identity() * m));
        mrb.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-s));
        mrb.fixed_view_mut::<3, 3>(3, 0).copy_from(&s);
        mrb.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.inertia);
        mrb
    }

    /// Total mass matrix M = M_RB + M_A.
    pub fn mass_matrix(&self) -> Matrix6<f64> {
        self.rigid_body_mass_matrix() + self.added_mass
    }

    /// Weight W = m g, N.
    pub fn weight(&self) -> f64 {
        self.mass * self.gravity
    }
}

/// Skew-symmetric matrix S(a) with S(a) b = a × b.
pub fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

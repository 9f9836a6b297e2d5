//! Dynamic stability coefficients of a vehicle's linear model (seed 003 eqs 2-3, after
//! Humphreys and Watkinson 1992).
//!
//! A design tool, not part of the step: it says whether the body the loops fly is stable on
//! its own in each plane, the way seed 003 Table 1 rates the VCUUV and a generic 6.1 m UUV.
//!
//! ```text
//! Gv = 1 − M'w (Z'q + m') / (Z'w M'q)      (eq 2, vertical plane)
//! Gh = 1 − N'v (Y'r − m') / (Y'v N'r)      (eq 3, horizontal plane)
//! ```
//!
//! Reading of the extraction: its "5" is "=", "2" is "−" and "1" is "+" (the same garbling
//! as the table's "21.90E201" for −1.90E−01); with that reading both equations reproduce all
//! four Table 1 values (tests). Negative → unstable; between 0 and 1 → dynamically stable;
//! above 1 → statically stable as well (seed 003, after eq 3). The ratio is dimensionless, so
//! any consistent normalisation works, including dimensional coefficients per unit speed
//! ([`HorizontalPlaneCoefficients::directional_stability`]). The "infinite speed"
//! approximation behind it neglects the CG-below-CB restoring moment, so Gv understates the
//! vertical-plane stability of a bottom-heavy vehicle.

use super::turning::HorizontalPlaneCoefficients;

/// Linear coefficients of one plane in seed 003's form: the force and moment per unit
/// transverse velocity and per unit rate, and the mass, in one consistent normalisation.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct PlaneCoefficients {
    /// Z'w (vertical) or Y'v (horizontal).
    pub force_per_velocity: f32,
    /// Z'q or Y'r.
    pub force_per_rate: f32,
    /// M'w or N'v.
    pub moment_per_velocity: f32,
    /// M'q or N'r.
    pub moment_per_rate: f32,
    /// m'.
    pub mass: f32,
}

/// What a stability coefficient says about the bare vehicle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Stability {
    /// G < 0: a disturbance grows without control.
    Unstable,
    /// 0 ≤ G ≤ 1: dynamically stable.
    DynamicallyStable,
    /// G > 1: statically stable as well.
    StaticallyStable,
}

impl Stability {
    /// The class of a coefficient `g`; `None` when `g` is not finite.
    pub fn of(g: f32) -> Option<Self> {
        if !g.is_finite() {
            None
        } else if g < 0.0 {
            Some(Self::Unstable)
        } else if g <= 1.0 {
            Some(Self::DynamicallyStable)
        } else {
            Some(Self::StaticallyStable)
        }
    }
}

fn finite(value: f32) -> Option<f32> {
    value.is_finite().then_some(value)
}

impl PlaneCoefficients {
    /// Seed 003 eq 2: Gv = 1 − M'w (Z'q + m') / (Z'w M'q), with `self` holding the
    /// vertical-plane coefficients. `None` when the divisor is zero or a value is not finite.
    pub fn vertical_stability(&self) -> Option<f32> {
        self.coefficient(self.mass)
    }

    /// Seed 003 eq 3: Gh = 1 − N'v (Y'r − m') / (Y'v N'r), with `self` holding the
    /// horizontal-plane coefficients. `None` when the divisor is zero or a value is not
    /// finite.
    pub fn horizontal_stability(&self) -> Option<f32> {
        self.coefficient(-self.mass)
    }

    /// 1 − (moment per velocity)(force per rate + `mass_term`) / (force per velocity ·
    /// moment per rate): eq 2 with `mass_term` = m', eq 3 with −m' (x + (−m) is x − m
    /// exactly in IEEE arithmetic).
    fn coefficient(&self, mass_term: f32) -> Option<f32> {
        let divisor = self.force_per_velocity * self.moment_per_rate;
        if divisor == 0.0 {
            return None;
        }
        finite(1.0 - self.moment_per_velocity * (self.force_per_rate + mass_term) / divisor)
    }
}

impl HorizontalPlaneCoefficients {
    /// Gh (seed 003 eq 3) from the speed-proportional coefficients of a seed-002-style model:
    /// Y_v = Y_uv·u, Y_r = Y_ur·u, N_v = N_uv·u, N_r = N_ur·u and the m·u·r term, so u
    /// cancels and Gh = 1 − N_uv (Y_ur − m) / (Y_uv N_ur).
    pub fn directional_stability(&self) -> Option<f32> {
        PlaneCoefficients {
            force_per_velocity: self.y_uv,
            force_per_rate: self.y_ur,
            moment_per_velocity: self.n_uv,
            moment_per_rate: self.n_ur,
            mass: self.mass,
        }
        .horizontal_stability()
    }
}

/// Seed 002's linear stability measures of the horizontal plane at one speed (its eqs
/// 3.1-3.5), from speed-proportional coefficients: Y_v = Y_uv U, Y_r = Y_ur U, N_v = N_uv U,
/// N_r = N_ur U.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct StabilityIndex {
    /// C = −Y_v (m x_G U − N_r) + N_v (m U − Y_r) (eq 3.1), > 0 for a controllable vehicle.
    pub index: f32,
    /// x_r = (m x_G U − N_r)/(m U − Y_r), the centre of rotational motion (eq 3.3), m.
    pub rotation_centre: f32,
    /// x_AC = N_v / Y_v, the aerodynamic centre (eq 3.4), m.
    pub aerodynamic_centre: f32,
}

impl StabilityIndex {
    /// x_r / x_AC: above 1 for a stable vehicle (eq 3.5 for x_AC > 0).
    pub fn ratio(&self) -> f32 {
        self.rotation_centre / self.aerodynamic_centre
    }
}

/// The rudder of seed 002 §5.1: one lifting surface pair at `x` whose sway force per unit
/// sway velocity is `force_per_velocity` (A = Y_δ/U in the seed's words: −ρ c_Lα S U, its
/// eqs 2.12-2.17 and 5.1-5.4 with the signs of chapter 2).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct RudderContribution {
    /// x_rud, m (negative: aft of the origin).
    pub x: f32,
    /// A, kg/s (negative).
    pub force_per_velocity: f32,
}

/// Seed 002 eqs 5.6-5.8: the rudder at which C = 0, and the scale factor to it.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct CriticalRudder {
    /// A_crit, kg/s: the rudder force coefficient at which the vehicle is neutrally stable.
    pub critical: f32,
    /// α = √(A_crit / A_rud): the linear scale of the rudder (same aspect ratio, area α²)
    /// at which C = 0.
    pub scale: f32,
}

impl HorizontalPlaneCoefficients {
    /// Seed 002 eqs 3.1-3.4 at speed `u` with the centre of gravity at `x_g` (m, body axes).
    /// `None` when Y_v or m U − Y_r is zero or a value is not finite.
    pub fn stability_index(&self, u: f32, x_g: f32) -> Option<StabilityIndex> {
        let (yv, yr, nv, nr) = (self.y_uv * u, self.y_ur * u, self.n_uv * u, self.n_ur * u);
        let mu = self.mass * u;
        let sway = mu - yr;
        if yv == 0.0 || sway == 0.0 {
            return None;
        }
        let yaw = self.mass * x_g * u - nr;
        let out = StabilityIndex {
            index: -yv * yaw + nv * sway,
            rotation_centre: yaw / sway,
            aerodynamic_centre: nv / yv,
        };
        crate::math::all_finite(&[out.index, out.rotation_centre, out.aerodynamic_centre])
            .then_some(out)
    }

    /// These coefficients without `rudder`: the body's own (seed 002 eqs 5.1-5.4 read with
    /// chapter 2's signs, A = Y_v,r: Y_v,r = A, Y_r,r = x A, N_v,r = x A, N_r,r = x² A, all per
    /// unit speed here).
    pub fn without(&self, rudder: &RudderContribution) -> Self {
        let (x, a) = (rudder.x, rudder.force_per_velocity);
        Self {
            y_uv: self.y_uv - a,
            y_ur: self.y_ur - x * a,
            n_uv: self.n_uv - x * a,
            n_ur: self.n_ur - x * x * a,
            ..*self
        }
    }

    /// Seed 002 eqs 5.5-5.8 with `self` the *body* coefficients (see [`Self::without`]):
    /// C(A) is linear in the rudder's A (a point force adds A x² A − x A · x A = 0 to
    /// Y_v N_r − N_v Y_r), so A_crit = −C_body/(dC/dA) and α = √(A_crit/A_rud) for the
    /// present rudder `rudder`. Per unit speed (U cancels). `None` when dC/dA is zero, the
    /// ratio is negative or a value is not finite.
    pub fn critical_rudder(&self, rudder: &RudderContribution, x_g: f32) -> Option<CriticalRudder> {
        let x = rudder.x;
        let body = self.stability_index(1.0, x_g)?.index;
        let sway = self.mass - self.y_ur;
        // dC/dA at U = 1: from C = −Y_v(m x_G − N_r) + N_v(m − Y_r) with Y_v = Y_vb + A,
        // N_r = N_rb + x²A, N_v = N_vb + xA, Y_r = Y_rb + xA.
        let slope = -(self.mass * x_g - self.n_ur) + self.y_uv * x * x + x * sway - self.n_uv * x;
        if slope == 0.0 {
            return None;
        }
        let critical = -body / slope;
        let ratio = critical / rudder.force_per_velocity;
        if !(ratio.is_finite() && ratio >= 0.0) {
            return None;
        }
        Some(CriticalRudder {
            critical,
            scale: libm::sqrtf(ratio),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::presets::REMUS100_HORIZONTAL_PLANE;

    /// Seed 003 Table 1, VCUUV (m' = 3.09E−02).
    const VCUUV_VERTICAL: PlaneCoefficients = PlaneCoefficients {
        force_per_velocity: -1.90e-1,
        force_per_rate: 9.08e-3,
        moment_per_velocity: 3.28e-2,
        moment_per_rate: -1.27e-3,
        mass: 3.09e-2,
    };
    const VCUUV_HORIZONTAL: PlaneCoefficients = PlaneCoefficients {
        force_per_velocity: -6.90e-2,
        force_per_rate: 3.15e-2,
        moment_per_velocity: -2.11e-3,
        moment_per_rate: -1.82e-2,
        mass: 3.09e-2,
    };
    /// Seed 003 Table 1, generic 6.1 m UUV (m' = 1.141E−02).
    const GENERIC_VERTICAL: PlaneCoefficients = PlaneCoefficients {
        force_per_velocity: -1.31e-2,
        force_per_rate: -6.16e-3,
        moment_per_velocity: 3.54e-3,
        moment_per_rate: -2.98e-3,
        mass: 1.141e-2,
    };
    const GENERIC_HORIZONTAL: PlaneCoefficients = PlaneCoefficients {
        force_per_velocity: -1.20e-2,
        force_per_rate: 5.59e-3,
        moment_per_velocity: -4.11e-3,
        moment_per_rate: -2.70e-3,
        mass: 1.141e-2,
    };

    fn near(value: Option<f32>, expected: f32, tolerance: f32) -> bool {
        value.is_some_and(|v| (v - expected).abs() <= tolerance)
    }

    #[test]
    fn vcuuv_is_unstable_in_pitch_and_stable_in_yaw_as_table_1_says() {
        // Gv = 1 − 0.0328·(0.00908 + 0.0309)/(−0.190·−0.00127) = 1 − 5.435 = −4.435.
        let gv = VCUUV_VERTICAL.vertical_stability();
        assert!(near(gv, -4.44, 0.01), "{gv:?}");
        // Gh = 1 − (−0.00211)(0.0315 − 0.0309)/(−0.069·−0.0182) = 1 + 0.00101 = 1.001.
        let gh = VCUUV_HORIZONTAL.horizontal_stability();
        assert!(near(gh, 1.00, 0.005), "{gh:?}");
        assert_eq!(gv.and_then(Stability::of), Some(Stability::Unstable));
        assert_eq!(
            gh.and_then(Stability::of),
            Some(Stability::StaticallyStable)
        );
    }

    #[test]
    fn generic_uuv_is_dynamically_stable_in_both_planes_as_table_1_says() {
        // Gv = 1 − 0.00354·0.00525/(0.0131·0.00298) = 1 − 0.4761 = 0.524.
        let gv = GENERIC_VERTICAL.vertical_stability();
        assert!(near(gv, 0.52, 0.005), "{gv:?}");
        // Gh = 1 − (−0.00411)(−0.00582)/(0.012·0.0027) = 1 − 0.7383 = 0.262.
        let gh = GENERIC_HORIZONTAL.horizontal_stability();
        assert!(near(gh, 0.26, 0.005), "{gh:?}");
        assert_eq!(
            gv.and_then(Stability::of),
            Some(Stability::DynamicallyStable)
        );
        assert_eq!(
            gh.and_then(Stability::of),
            Some(Stability::DynamicallyStable)
        );
    }

    #[test]
    fn remus_100_is_directionally_stable_and_agrees_with_the_yaw_poles() {
        // Seed 002 Table A.1: Gh = 1 − (−8.3723)(11.4407 − 30.5)/((−42.3714)(−9.8019))
        // = 1 − 159.570/415.318 = 0.6158. Stable, as the open-loop spiral of host-sim shows
        // (zero rudder → zero yaw rate) and as ε > 0 in seed 000's terms
        // (`presets::tests`: ε = 0.43057).
        let gh = REMUS100_HORIZONTAL_PLANE.directional_stability();
        assert!(near(gh, 0.6158, 1e-3), "{gh:?}");
        let epsilon = crate::design::turning::YawCoefficients::from_horizontal_plane(
            &REMUS100_HORIZONTAL_PLANE,
            1.33,
        )
        .transfer_function()
        .map(|tf| tf.stability);
        assert!(epsilon.is_some_and(|e| e > 0.0), "{epsilon:?}");
    }

    #[test]
    fn remus_critical_rudder_scale_is_seed_002s_0_8468() {
        // Body = Table A.1 less the rudder pair (Y_uuδr = 20.5391 → A = −20.5391 per unit
        // speed at x_rud = −0.6312): Y_vb = −21.8323, Y_rb = −1.5236, N_vb = −21.3366,
        // N_rb = −1.6189; C_body = 35.344 − 683.27 = −647.9, dC/dA = −43.998,
        // A_crit = −14.726, α = √(14.726/20.5391) = 0.8467 (seed 002 §5.1: 0.8468).
        let rudder = RudderContribution {
            x: -0.6312,
            force_per_velocity: -REMUS100_HORIZONTAL_PLANE.y_uu_rudder,
        };
        let body = REMUS100_HORIZONTAL_PLANE.without(&rudder);
        assert!((body.y_uv + 21.8323).abs() < 1e-3);
        let c = body.critical_rudder(&rudder, 0.0).expect("critical rudder");
        assert!((c.scale - 0.8468).abs() < 5e-4, "α = {}", c.scale);
        // With that rudder the whole vehicle is neutral: C = 0.
        let scaled = RudderContribution {
            force_per_velocity: c.critical,
            ..rudder
        };
        let neutral = HorizontalPlaneCoefficients {
            y_uv: body.y_uv + scaled.force_per_velocity,
            y_ur: body.y_ur + scaled.x * scaled.force_per_velocity,
            n_uv: body.n_uv + scaled.x * scaled.force_per_velocity,
            n_ur: body.n_ur + scaled.x * scaled.x * scaled.force_per_velocity,
            ..body
        };
        let index = neutral.stability_index(1.5, 0.0).expect("index").index;
        assert!(index.abs() < 0.5, "C = {index}");
    }

    #[test]
    fn remus_stability_index_and_centres_at_1_5_m_s_by_seed_002_eqs_3_1_to_3_5() {
        // Table A.1 at U = 1.5 m/s, x_G = 0.02 m: Y_v = −63.5571, Y_r = 17.16105,
        // N_v = −12.55845, N_r = −14.70285, m U = 45.75; m x_G U − N_r = 15.61785,
        // m U − Y_r = 28.58895. C = 63.5571·15.61785 − 12.55845·28.58895 = 633.592,
        // x_r = 15.61785/28.58895 = 0.546290, x_AC = N_v/Y_v = 0.197593, x_r/x_AC = 2.76472.
        let i = REMUS100_HORIZONTAL_PLANE
            .stability_index(1.5, 0.02)
            .expect("index");
        let close = |value: f32, expected: f32| (value - expected).abs() <= 1e-4 * expected;
        assert!(close(i.index, 633.592), "{i:?}");
        assert!(close(i.rotation_centre, 0.546_290), "{i:?}");
        assert!(close(i.aerodynamic_centre, 0.197_593), "{i:?}");
        assert!(close(i.ratio(), 2.764_72), "{}", i.ratio());
        // Moving the centre of gravity forward moves the centre of rotation forward, and
        // with it the margin: x_G = 0 gives C = 575.438 and x_r/x_AC = 2.60274.
        let level = REMUS100_HORIZONTAL_PLANE
            .stability_index(1.5, 0.0)
            .expect("index");
        assert!(close(level.index, 575.438), "{level:?}");
        assert!(close(level.ratio(), 2.602_74), "{}", level.ratio());
    }

    #[test]
    fn no_sway_force_or_a_sway_balance_of_zero_gives_no_index() {
        // Y_v = 0 (no x_AC) or m U = Y_r (no x_r), each on its own.
        let no_sway = HorizontalPlaneCoefficients {
            y_uv: 0.0,
            ..REMUS100_HORIZONTAL_PLANE
        };
        assert_eq!(no_sway.stability_index(1.5, 0.0), None);
        let balanced = HorizontalPlaneCoefficients {
            y_ur: REMUS100_HORIZONTAL_PLANE.mass,
            ..REMUS100_HORIZONTAL_PLANE
        };
        assert_eq!(balanced.stability_index(1.5, 0.0), None);
        assert!(
            REMUS100_HORIZONTAL_PLANE
                .stability_index(1.5, 0.0)
                .is_some()
        );
    }

    #[test]
    fn a_rudder_of_no_force_or_the_wrong_sign_has_no_critical_scale() {
        // α = √(A_crit/A_rud): no real scale when A_rud is 0 (∞) or of the sign opposite to
        // A_crit (negative ratio), each on its own.
        let rudder = RudderContribution {
            x: -0.6312,
            force_per_velocity: -REMUS100_HORIZONTAL_PLANE.y_uu_rudder,
        };
        let body = REMUS100_HORIZONTAL_PLANE.without(&rudder);
        assert!(body.critical_rudder(&rudder, 0.0).is_some());
        let none = RudderContribution {
            force_per_velocity: 0.0,
            ..rudder
        };
        assert_eq!(body.critical_rudder(&none, 0.0), None);
        let reversed = RudderContribution {
            force_per_velocity: REMUS100_HORIZONTAL_PLANE.y_uu_rudder,
            ..rudder
        };
        assert_eq!(body.critical_rudder(&reversed, 0.0), None);
    }

    #[test]
    fn a_coefficient_of_exactly_0_or_1_is_dynamically_stable() {
        // Seed 003: negative unstable, 0 to 1 dynamically stable, above 1 statically too.
        assert_eq!(Stability::of(0.0), Some(Stability::DynamicallyStable));
        assert_eq!(Stability::of(1.0), Some(Stability::DynamicallyStable));
        assert_eq!(Stability::of(-1e-6), Some(Stability::Unstable));
        assert_eq!(Stability::of(1.000_001), Some(Stability::StaticallyStable));
    }

    #[test]
    fn a_zero_divisor_or_a_non_finite_coefficient_gives_none() {
        let zero = PlaneCoefficients {
            moment_per_rate: 0.0,
            ..GENERIC_HORIZONTAL
        };
        assert_eq!(zero.horizontal_stability(), None);
        assert_eq!(zero.vertical_stability(), None);
        let nan = PlaneCoefficients {
            mass: f32::NAN,
            ..GENERIC_VERTICAL
        };
        assert_eq!(nan.vertical_stability(), None);
        assert_eq!(Stability::of(f32::INFINITY), None);
    }
}

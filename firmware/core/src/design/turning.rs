//! Yaw-plane vehicle constants from hydrodynamic coefficients (seed 000 Table 1, eqs 16-18).
//!
//! The heading law needs one number about the vehicle body besides its length and turning
//! radius: J, the effective normalized inertia (seed 000 eq 18). It comes from the yaw transfer
//! function of seed 000 Table 1, which in turn comes from the nondimensional coefficients of
//! eqs 10-11. This module computes that chain, so a preset can show where its J comes from
//! (e.g. REMUS 100 from seed 002 Table A.1), and the tests can check it against seed 000
//! Table 2.

/// Nondimensional yaw-plane coefficients in seed 000's form (eqs 10-11, Table 2 layout).
///
/// Any consistent nondimensionalization works: every quantity derived here (Kψ, a, A1, A2,
/// a1, ε, J) is a ratio in which the normalizing factors cancel.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct YawCoefficients {
    /// N'δr.
    pub n_rudder: f32,
    /// N'r.
    pub n_yaw_rate: f32,
    /// N'β.
    pub n_sideslip: f32,
    /// Y'δr.
    pub y_rudder: f32,
    /// Y'ψ̇ = m'_L + Y'r (seed 000, after eq 12).
    pub y_yaw_rate: f32,
    /// Y'β.
    pub y_sideslip: f32,
    /// m'_T.
    pub transverse_mass: f32,
    /// I'zz.
    pub yaw_inertia: f32,
}

/// Seed 000 Table 1: ψ/δr = Kψ (S + a) / S (S² + A1 S + A2), with the real roots of
/// S² + A1 S + A2 written as (S + a1)(S + ε) (eqs 16-17).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct YawTransferFunction {
    /// Kψ = N'δr / I'zz.
    pub gain: f32,
    /// a = (−Y'β + Y'δr N'β / N'δr) / m'_T.
    pub zero: f32,
    /// A1 = −Y'β/m'_T − N'r/I'zz.
    pub a1_sum: f32,
    /// A2 = (N'r Y'β − N'β Y'ψ̇) / (m'_T I'zz).
    pub a2_product: f32,
    /// a1 = A1/2 + √((A1/2)² − A2) (eq 16).
    pub fast_pole: f32,
    /// ε = A2 / a1, the body stability parameter (eq 17).
    pub stability: f32,
    /// Kβ = Y'δr / m'_T (β/δr = Kβ (S + b)/(S² + A1 S + A2)).
    pub sideslip_gain: f32,
    /// b = (−N'r + N'δr Y'ψ̇ / Y'δr) / I'zz.
    pub sideslip_zero: f32,
    /// c = b − Kψ/Kβ (y0/δr = Kβ (S² + c S + d)/S²(S² + A1 S + A2)).
    pub lateral_c: f32,
    /// d = −a Kψ/Kβ.
    pub lateral_d: f32,
}

impl YawTransferFunction {
    /// Seed 000 eq 18: J = −a1 / (Kψ a), the effective normalized inertia.
    pub fn effective_inertia(&self) -> f32 {
        -self.fast_pole / (self.gain * self.zero)
    }

    /// The real zeros of y0/δr, the roots of S² + c S + d (seed 000 Table 1), larger first;
    /// `None` when they are complex.
    pub fn lateral_zeros(&self) -> Option<(f32, f32)> {
        let half = 0.5 * self.lateral_c;
        let discriminant = half * half - self.lateral_d;
        if discriminant < 0.0 {
            return None;
        }
        let root = libm::sqrtf(discriminant);
        Some((-half + root, -half - root))
    }
}

impl YawCoefficients {
    /// Seed 000 Table 1 and eqs 16-17. `None` when a divisor (N'δr, Y'δr, m'_T, I'zz) is zero, a value is not finite,
    /// or the poles are complex (the simplified turning model then does not apply).
    pub fn transfer_function(&self) -> Option<YawTransferFunction> {
        let c = self;
        if c.n_rudder == 0.0 || c.transverse_mass == 0.0 || c.yaw_inertia == 0.0 {
            return None;
        }
        let gain = c.n_rudder / c.yaw_inertia;
        let zero = (-c.y_sideslip + c.y_rudder * c.n_sideslip / c.n_rudder) / c.transverse_mass;
        let a1_sum = -c.y_sideslip / c.transverse_mass - c.n_yaw_rate / c.yaw_inertia;
        let a2_product = (c.n_yaw_rate * c.y_sideslip - c.n_sideslip * c.y_yaw_rate)
            / (c.transverse_mass * c.yaw_inertia);
        let half = 0.5 * a1_sum;
        let discriminant = half * half - a2_product;
        if discriminant < 0.0 {
            return None;
        }
        let fast_pole = half + libm::sqrtf(discriminant);
        if fast_pole == 0.0 {
            return None;
        }
        let stability = a2_product / fast_pole;
        if c.y_rudder == 0.0 {
            return None;
        }
        let sideslip_gain = c.y_rudder / c.transverse_mass;
        let sideslip_zero =
            (-c.n_yaw_rate + c.n_rudder * c.y_yaw_rate / c.y_rudder) / c.yaw_inertia;
        let lateral_c = sideslip_zero - gain / sideslip_gain;
        let lateral_d = -zero * gain / sideslip_gain;
        let tf = YawTransferFunction {
            gain,
            zero,
            a1_sum,
            a2_product,
            fast_pole,
            stability,
            sideslip_gain,
            sideslip_zero,
            lateral_c,
            lateral_d,
        };
        let finite = crate::math::all_finite(&[
            gain,
            zero,
            a1_sum,
            a2_product,
            fast_pole,
            stability,
            sideslip_gain,
            sideslip_zero,
            lateral_c,
            lateral_d,
        ]);
        finite.then_some(tf)
    }

    /// Converts dimensional horizontal-plane coefficients in the layout of seed 002 eq 3.13
    /// (Table A.1) to seed 000's form, with the centre of gravity at the origin (seed 002
    /// makes the same assumption for its stability index) and the cross added-mass terms
    /// Y_ṙ, N_v̇ dropped (seed 000 eqs 2-3 have none).
    ///
    /// Seed 000 writes the sway equation for the sideslip β with v = −Vβ (course = ψ − β), so
    /// matching eq 2 term by term with seed 002 eq 3.13 linearized at u = V gives, per V²,
    /// Y_β = Y_uv, Y_δ = −Y_uuδr, Y_ψ̇ = m − Y_ur, m_T = m − Y_v̇, and in yaw (eq 3)
    /// N_β = −N_uv, N_r = N_ur, N_δ = N_uuδr, I_zz = I_z − N_ṙ. Normalized with ½ρA = 1:
    /// forces by l⁰, moments by l, rates by another l, masses by l and inertia by l³.
    pub fn from_horizontal_plane(c: &HorizontalPlaneCoefficients, length: f32) -> Self {
        let l = length;
        Self {
            n_rudder: c.n_uu_rudder / l,
            n_yaw_rate: c.n_ur / (l * l),
            n_sideslip: -c.n_uv / l,
            y_rudder: -c.y_uu_rudder,
            y_yaw_rate: (c.mass - c.y_ur) / l,
            y_sideslip: c.y_uv,
            transverse_mass: (c.mass - c.y_vdot) / l,
            yaw_inertia: (c.yaw_inertia - c.n_rdot) / (l * l * l),
        }
    }
}

/// Dimensional horizontal-plane coefficients (SI, seed 002 Table A.1 names and units).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct HorizontalPlaneCoefficients {
    /// m, kg.
    pub mass: f32,
    /// I_z, kg·m².
    pub yaw_inertia: f32,
    /// Y_v̇, kg.
    pub y_vdot: f32,
    /// N_ṙ, kg·m²/rad.
    pub n_rdot: f32,
    /// Y_ur, kg/rad.
    pub y_ur: f32,
    /// Y_uv, kg/m.
    pub y_uv: f32,
    /// Y_uuδr, kg/(m·rad).
    pub y_uu_rudder: f32,
    /// N_ur, kg·m/rad.
    pub n_ur: f32,
    /// N_uv, kg.
    pub n_uv: f32,
    /// N_uuδr, kg/rad.
    pub n_uu_rudder: f32,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Seed 000 Table 2, the typical submerged tail-controlled vehicle.
    pub(crate) const TABLE_2: YawCoefficients = YawCoefficients {
        n_rudder: -0.13,
        n_yaw_rate: -0.43,
        n_sideslip: 0.6,
        y_rudder: -0.27,
        y_yaw_rate: 0.96,
        y_sideslip: -2.0,
        transverse_mass: 3.67,
        yaw_inertia: 0.191,
    };

    #[test]
    fn table_1_reproduces_the_table_2_transfer_function() {
        // Hand computation from the Table 2 coefficients:
        //   Kψ = -0.13/0.191 = -0.6806 (Table 2 prints -0.693: its coefficients are rounded
        //        to two digits, so allow 2 %);
        //   a  = (2.0 + (-0.27)(0.6)/(-0.13))/3.67 = (2.0 + 1.2462)/3.67 = 0.8845 (0.89);
        //   A1 = 2.0/3.67 + 0.43/0.191 = 0.5450 + 2.2513 = 2.7963;
        //   A2 = ((-0.43)(-2.0) - 0.6·0.96)/(3.67·0.191) = 0.284/0.70097 = 0.4052;
        //   a1 = 1.3981 + √(1.9548 - 0.4052) = 1.3981 + 1.2448 = 2.6429 (2.65);
        //   ε  = 0.4052/2.6429 = 0.1533 (0.15).
        let tf = TABLE_2.transfer_function().expect("real poles");
        assert!((tf.gain + 0.6806).abs() < 1e-3, "Kψ = {}", tf.gain);
        assert!((tf.gain + 0.693).abs() < 0.02 * 0.693);
        assert!((tf.zero - 0.8845).abs() < 1e-3, "a = {}", tf.zero);
        assert!((tf.a1_sum - 2.7963).abs() < 1e-3);
        assert!((tf.a2_product - 0.4052).abs() < 1e-3);
        assert!(
            (tf.fast_pole - 2.6429).abs() < 1e-3,
            "a1 = {}",
            tf.fast_pole
        );
        assert!((tf.stability - 0.1533).abs() < 1e-3, "ε = {}", tf.stability);
        // β/δr: Kβ = −0.27/3.67 = −0.07357 (Table 2: −0.074), b = (0.43 + (−0.13)(0.96)/
        // (−0.27))/0.191 = 4.6713 (4.67). y0/δr: c = b − Kψ/Kβ = 4.6713 − 9.2512 = −4.5799,
        // d = −a Kψ/Kβ = −8.1827: zeros 5.954 and −1.374 (Table 2: (S + 1.37)(S − 6.05),
        // from its rounded Kψ = −0.693: 6.068 and −1.373).
        assert!((tf.sideslip_gain + 0.07357).abs() < 1e-4);
        assert!((tf.sideslip_zero - 4.6713).abs() < 1e-3);
        let (z1, z2) = tf.lateral_zeros().expect("real zeros");
        assert!(
            (z1 - 5.954).abs() < 2e-3 && (z2 + 1.374).abs() < 2e-3,
            "{z1} {z2}"
        );
    }

    #[test]
    fn effective_inertia_of_table_2_is_4_30() {
        // Seed 000 eq 18 with Table 2's printed transfer function (Kψ = -0.693, a = 0.89,
        // a1 = 2.65): J = 2.65/(0.693·0.89) = 2.65/0.61677 = 4.2966.
        let printed = YawTransferFunction {
            gain: -0.693,
            zero: 0.89,
            a1_sum: 0.0,
            a2_product: 0.0,
            fast_pole: 2.65,
            stability: 0.15,
            sideslip_gain: -0.074,
            sideslip_zero: 4.67,
            lateral_c: 0.0,
            lateral_d: 0.0,
        };
        assert!((printed.effective_inertia() - 4.2966).abs() < 1e-3);
    }

    #[test]
    fn each_zero_divisor_alone_gives_no_transfer_function() {
        for zeroed in [
            YawCoefficients {
                n_rudder: 0.0,
                ..TABLE_2
            },
            YawCoefficients {
                transverse_mass: 0.0,
                ..TABLE_2
            },
            YawCoefficients {
                yaw_inertia: 0.0,
                ..TABLE_2
            },
            YawCoefficients {
                y_rudder: 0.0,
                ..TABLE_2
            },
        ] {
            assert_eq!(zeroed.transfer_function(), None, "{zeroed:?}");
        }
    }

    #[test]
    fn a_double_lateral_zero_is_real_and_a_complex_pair_is_none() {
        let tf = TABLE_2.transfer_function().expect("real poles");
        // S² + 2S + 1 = (S + 1)²: one real zero, twice.
        let double = YawTransferFunction {
            lateral_c: 2.0,
            lateral_d: 1.0,
            ..tf
        };
        assert_eq!(double.lateral_zeros(), Some((-1.0, -1.0)));
        // S² + 2S + 2: −1 ± i.
        let complex = YawTransferFunction {
            lateral_d: 2.0,
            ..double
        };
        assert_eq!(complex.lateral_zeros(), None);
    }

    #[test]
    fn a_repeated_real_pole_is_a_transfer_function() {
        // A1 = −Y'β/m'_T − N'r/I'zz = 2, A2 = (N'r Y'β − N'β Y'ψ̇)/(m'_T I'zz) = 1:
        // S² + 2S + 1 = (S + 1)², so a1 = ε = 1 (the edge of the real-pole model).
        let repeated = YawCoefficients {
            n_yaw_rate: 0.0,
            n_sideslip: -1.0,
            y_yaw_rate: 1.0,
            y_sideslip: -2.0,
            transverse_mass: 1.0,
            yaw_inertia: 1.0,
            ..TABLE_2
        };
        let tf = repeated.transfer_function().expect("a repeated real pole");
        assert_eq!((tf.fast_pole, tf.stability), (1.0, 1.0));
    }

    #[test]
    fn complex_poles_are_rejected() {
        let oscillatory = YawCoefficients {
            n_sideslip: -5.0,
            ..TABLE_2
        };
        assert!(oscillatory.transfer_function().is_none());
        let degenerate = YawCoefficients {
            n_rudder: 0.0,
            ..TABLE_2
        };
        assert!(degenerate.transfer_function().is_none());
    }
}

//! Physical quantities at the core's API boundary.
//!
//! Every value that crosses a public API of the control core carries its unit in its type
//! (`Radians`, `MetersPerSecond`, ...), so a depth can never be passed where a heading is
//! expected. Inside a loop's maths the raw `f32` is taken out once with `.get()`.
//! Degrees exist only as constructors and accessors for people (CLI, reports).
//!
//! What stays a bare `f32`, with its unit in its doc: gains (a ratio of two quantities, e.g.
//! rad of rudder per rad of heading error), hydrodynamic derivatives and other coefficients
//! of one equation (named after the seed's symbol, e.g. X_u|u| in kg/m), dimensionless
//! fractions and scales, and lookup tables. The wire messages stay `f32` too: the node's
//! `wire` module is the one boundary where they become these types.

use core::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

macro_rules! quantity {
    ($(#[$meta:meta])* $name:ident, $unit:literal) => {
        $(#[$meta])*
        #[doc = concat!("Unit: ", $unit, ".")]
        #[derive(Clone, Copy, Debug, Default, PartialEq, PartialOrd)]
        #[cfg_attr(feature = "defmt", derive(defmt::Format))]
        #[repr(transparent)]
        pub struct $name(pub f32);

        impl $name {
            /// Zero.
            pub const ZERO: Self = Self(0.0);

            /// Wraps a raw value given in this type's unit.
            #[inline]
            pub const fn new(value: f32) -> Self {
                Self(value)
            }

            /// The raw value in this type's unit.
            #[inline]
            pub const fn get(self) -> f32 {
                self.0
            }

            /// True when the value is neither NaN nor infinite.
            #[inline]
            pub const fn is_finite(self) -> bool {
                self.0.is_finite()
            }

            /// Absolute value.
            #[inline]
            pub fn abs(self) -> Self {
                Self(libm::fabsf(self.0))
            }

            /// Clamps to `[-limit, limit]` (`limit` must be non-negative); NaN stays NaN.
            #[inline]
            pub fn clamp_symmetric(self, limit: Self) -> Self {
                Self(crate::math::clamp(self.0, -limit.0, limit.0))
            }
        }

        impl Add for $name {
            type Output = Self;
            #[inline]
            fn add(self, rhs: Self) -> Self {
                Self(self.0 + rhs.0)
            }
        }

        impl AddAssign for $name {
            #[inline]
            fn add_assign(&mut self, rhs: Self) {
                self.0 += rhs.0;
            }
        }

        impl Sub for $name {
            type Output = Self;
            #[inline]
            fn sub(self, rhs: Self) -> Self {
                Self(self.0 - rhs.0)
            }
        }

        impl SubAssign for $name {
            #[inline]
            fn sub_assign(&mut self, rhs: Self) {
                self.0 -= rhs.0;
            }
        }

        impl Neg for $name {
            type Output = Self;
            #[inline]
            fn neg(self) -> Self {
                Self(-self.0)
            }
        }

        impl Mul<f32> for $name {
            type Output = Self;
            #[inline]
            fn mul(self, rhs: f32) -> Self {
                Self(self.0 * rhs)
            }
        }
    };
}

quantity!(
    /// An angle (heading, pitch, roll, surface deflection).
    Radians,
    "rad"
);
quantity!(
    /// An angular rate (p, q, r, surface slew rate).
    RadiansPerSecond,
    "rad/s"
);
quantity!(
    /// A length or a depth (positive down for depth).
    Meters,
    "m"
);
quantity!(
    /// A speed (surge speed through the water).
    MetersPerSecond,
    "m/s"
);
quantity!(
    /// An acceleration (the depth reference's rate of change of depth rate).
    MetersPerSecondSquared,
    "m/s²"
);
quantity!(
    /// A density (the water's ρ).
    KilogramsPerCubicMeter,
    "kg/m³"
);
quantity!(
    /// A pressure (absolute, as a pressure sensor reads it).
    Pascals,
    "Pa"
);
quantity!(
    /// A temperature (the water's, as a pressure sensor reads it).
    DegreesCelsius,
    "°C"
);
quantity!(
    /// A duration (the control step `dt`).
    Seconds,
    "s"
);
quantity!(
    /// Propeller shaft speed, revolutions per minute (seed 004 eq 16: n = δRPM/60).
    Rpm,
    "rev/min"
);
quantity!(
    /// Rate of change of a shaft speed (the rpm command's slew limit).
    RpmPerSecond,
    "rev/min per s"
);
quantity!(
    /// A force (thrust, drag, heave force).
    Newtons,
    "N"
);
quantity!(
    /// A moment (propeller torque, pitch and roll moments).
    NewtonMeters,
    "N·m"
);

const DEG_PER_RAD: f32 = 180.0 / core::f32::consts::PI;

impl Radians {
    /// From degrees (for people: CLI, configuration files, reports).
    #[inline]
    pub const fn from_degrees(degrees: f32) -> Self {
        Self(degrees / DEG_PER_RAD)
    }

    /// In degrees (for people: CLI, reports).
    #[inline]
    pub const fn to_degrees(self) -> f32 {
        self.0 * DEG_PER_RAD
    }
}

impl RadiansPerSecond {
    /// From degrees per second.
    #[inline]
    pub const fn from_degrees(degrees_per_second: f32) -> Self {
        Self(degrees_per_second / DEG_PER_RAD)
    }

    /// In degrees per second.
    #[inline]
    pub const fn to_degrees(self) -> f32 {
        self.0 * DEG_PER_RAD
    }
}

impl Seconds {
    /// From milliseconds.
    #[inline]
    pub const fn from_millis(millis: f32) -> Self {
        Self(millis / 1000.0)
    }
}

impl Rpm {
    /// Revolutions per second (seed 004 eq 16: n_p = δRPM / 60).
    #[inline]
    pub const fn revolutions_per_second(self) -> f32 {
        self.0 / 60.0
    }

    /// From revolutions per second.
    #[inline]
    pub const fn from_revolutions_per_second(rps: f32) -> Self {
        Self(rps * 60.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn degrees_round_trip() {
        let a = Radians::from_degrees(30.0);
        assert!((a.get() - core::f32::consts::FRAC_PI_6).abs() < 1e-7);
        assert!((a.to_degrees() - 30.0).abs() < 1e-5);
    }

    #[test]
    fn rpm_is_revolutions_per_minute() {
        assert!((Rpm::new(120.0).revolutions_per_second() - 2.0).abs() < 1e-7);
        assert!((Rpm::from_revolutions_per_second(2.5).get() - 150.0).abs() < 1e-5);
    }

    #[test]
    fn milliseconds_are_thousandths_of_a_second() {
        assert!((Seconds::from_millis(20.0).get() - 0.02).abs() < 1e-9);
        assert!((Seconds::from_millis(1500.0).get() - 1.5).abs() < 1e-7);
    }
}

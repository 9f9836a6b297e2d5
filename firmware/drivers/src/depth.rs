//! Absolute pressure to depth: hydrostatics with a stated water density and surface
//! pressure, d = (p − p_surface) / (ρ·g).

use auv_core::units::{KilogramsPerCubicMeter, Meters, Pascals};

/// Standard gravity, m/s² (the conversion's g).
pub const GRAVITY: f32 = 9.806_65;

/// Why a [`DepthConversion`] was refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum DepthConversionError {
    /// The density is not finite or not within 900..=1100 kg/m³ (fresh to dense sea water).
    Density,
    /// The surface pressure is not finite or not within 50..=150 kPa.
    SurfacePressure,
}

/// The water and the air above it.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct DepthConversion {
    density: KilogramsPerCubicMeter,
    surface_pressure: Pascals,
}

impl DepthConversion {
    /// Sea water of 1025 kg/m³ under the standard atmosphere (101 325 Pa).
    pub const SEA_WATER: Self = Self {
        density: KilogramsPerCubicMeter(1025.0),
        surface_pressure: Pascals(101_325.0),
    };

    /// A conversion for water of `density` under an air pressure of `surface_pressure`
    /// (measured at the surface before the dive, or the standard atmosphere).
    pub fn new(
        density: KilogramsPerCubicMeter,
        surface_pressure: Pascals,
    ) -> Result<Self, DepthConversionError> {
        let rho = density.get();
        if !(rho.is_finite() && (900.0..=1100.0).contains(&rho)) {
            return Err(DepthConversionError::Density);
        }
        let p0 = surface_pressure.get();
        if !(p0.is_finite() && (50_000.0..=150_000.0).contains(&p0)) {
            return Err(DepthConversionError::SurfacePressure);
        }
        Ok(Self {
            density,
            surface_pressure,
        })
    }

    /// The water's density.
    pub const fn density(&self) -> KilogramsPerCubicMeter {
        self.density
    }

    /// The pressure at depth zero.
    pub const fn surface_pressure(&self) -> Pascals {
        self.surface_pressure
    }

    /// Depth below the surface (positive down; negative above it) at absolute `pressure`.
    pub fn depth(&self, pressure: Pascals) -> Meters {
        Meters::new((pressure.get() - self.surface_pressure.get()) / self.pascals_per_meter())
    }

    /// Absolute pressure at `depth` (the inverse of [`Self::depth`]).
    pub fn pressure(&self, depth: Meters) -> Pascals {
        Pascals::new(self.surface_pressure.get() + depth.get() * self.pascals_per_meter())
    }

    fn pascals_per_meter(&self) -> f32 {
        self.density.get() * GRAVITY
    }
}

#[cfg(test)]
mod tests;

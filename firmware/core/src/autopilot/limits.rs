//! Per-axis virtual limits: how far and how fast each virtual demand can go on its own.

use crate::actuation::allocation::{Allocator, Axis, TailGeometry, VirtualDemand};
use crate::units::{MetersPerSecond, NewtonMeters, Radians, RadiansPerSecond};

/// Largest virtual (δa, δs, δr) deflection and rate each axis can have on its own: the
/// tightest fin's Δ and Ω divided by that fin's share of the axis (from the allocator).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct VirtualLimits {
    /// Per axis (roll, pitch, yaw): the largest deflection.
    pub deflection: [Radians; 3],
    /// Per axis: the largest rate.
    pub rate: [RadiansPerSecond; 3],
}

impl VirtualLimits {
    /// Probes `allocator` with a small demand per axis. An axis the probe cannot see (every
    /// fin share below 1e-6) falls back to the tightest fin's limits.
    pub fn probe(allocator: &Allocator) -> Self {
        const PROBE: f32 = 1e-2;
        let geometry = allocator.geometry();
        let (fallback_deflection, fallback_rate) = tightest(geometry);
        let mut limits = Self {
            deflection: [Radians::new(fallback_deflection); 3],
            rate: [RadiansPerSecond::new(fallback_rate); 3],
        };
        let axes = [Axis::Roll, Axis::Pitch, Axis::Yaw];
        for ((axis, deflection), rate) in axes
            .iter()
            .zip(limits.deflection.iter_mut())
            .zip(limits.rate.iter_mut())
        {
            let mut demand = VirtualDemand::default();
            match axis {
                Axis::Roll => demand.roll = Radians::new(PROBE),
                Axis::Pitch => demand.pitch = Radians::new(PROBE),
                Axis::Yaw => demand.yaw = Radians::new(PROBE),
            }
            let allocation =
                allocator.allocate(&demand, NewtonMeters::ZERO, MetersPerSecond::new(1.0));
            let (mut best_deflection, mut best_rate) = (f32::INFINITY, f32::INFINITY);
            for (index, angle) in allocation.surfaces.iter().enumerate() {
                let share = libm::fabsf(angle.get()) / PROBE;
                if let (true, Some(l)) = (share > 1e-6, geometry.limits(index)) {
                    best_deflection = best_deflection.min(l.max_deflection.get() / share);
                    best_rate = best_rate.min(l.max_rate.get() / share);
                }
            }
            if best_deflection.is_finite() && best_rate.is_finite() {
                *deflection = Radians::new(best_deflection);
                *rate = RadiansPerSecond::new(best_rate);
            }
        }
        limits
    }

    /// Limits of one axis.
    pub fn axis(&self, axis: Axis) -> (Radians, RadiansPerSecond) {
        let index = axis as usize;
        (
            self.deflection.get(index).copied().unwrap_or(Radians::ZERO),
            self.rate
                .get(index)
                .copied()
                .unwrap_or(RadiansPerSecond::ZERO),
        )
    }
}

/// The smallest Δ and Ω among the tail fins.
fn tightest(geometry: &TailGeometry) -> (f32, f32) {
    geometry
        .fins
        .iter()
        .fold((f32::INFINITY, f32::INFINITY), |(d, r), fin| {
            (
                d.min(fin.limits.max_deflection.get()),
                r.min(fin.limits.max_rate.get()),
            )
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actuation::slew::SurfaceLimits;

    fn limits(deflection_deg: f32, rate: f32) -> SurfaceLimits {
        SurfaceLimits {
            max_deflection: Radians::from_degrees(deflection_deg),
            max_rate: RadiansPerSecond::new(rate),
        }
    }

    fn close(a: f32, b: f32) -> bool {
        (a - b).abs() <= 1e-5 * b.abs()
    }

    #[test]
    fn an_x_tail_gives_pitch_and_yaw_the_fin_limits_over_cos_45() {
        // X tail: a pitch or yaw demand moves every fin by cos 45° of it, so the fins reach
        // their Δ (13.6°) and Ω (1 rad/s) at Δ/cos 45° and Ω/cos 45° of virtual demand; a
        // roll demand moves every fin by all of it.
        let tail = TailGeometry::x_tail(limits(13.6, 1.0), 3.63);
        let probed = VirtualLimits::probe(&Allocator::new(&tail).unwrap());
        let delta = Radians::from_degrees(13.6).get();
        let sqrt2 = core::f32::consts::SQRT_2;
        for (axis, share) in [(Axis::Roll, 1.0), (Axis::Pitch, sqrt2), (Axis::Yaw, sqrt2)] {
            let (deflection, rate) = probed.axis(axis);
            assert!(
                close(deflection.get(), delta * share),
                "{axis:?} {probed:?}"
            );
            assert!(close(rate.get(), share), "{axis:?} {probed:?}");
        }
    }

    #[test]
    fn an_axis_whose_scaled_rate_overflows_falls_back_to_the_tightest_fin() {
        // Fin rates so large that Ω/cos 45° is no f32 (+∞): pitch and yaw take the tightest
        // fin's Δ and Ω as they are (fin 0: 10°, 3e38 rad/s), finite; roll (share 1) scales.
        let mut tail = TailGeometry::x_tail(limits(13.6, 3.2e38), 3.63);
        tail.fins[0].limits = limits(10.0, 3.0e38);
        let probed = VirtualLimits::probe(&Allocator::new(&tail).unwrap());
        for axis in [Axis::Pitch, Axis::Yaw] {
            let (deflection, rate) = probed.axis(axis);
            assert_eq!(
                deflection,
                Radians::from_degrees(10.0),
                "{axis:?} {probed:?}"
            );
            assert_eq!(rate, RadiansPerSecond::new(3.0e38), "{axis:?} {probed:?}");
        }
        let (deflection, rate) = probed.axis(Axis::Roll);
        assert!(
            close(deflection.get(), Radians::from_degrees(10.0).get()),
            "{probed:?}"
        );
        assert!(rate.is_finite(), "{probed:?}");
    }
}

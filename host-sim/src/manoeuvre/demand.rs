//! What a Manual command asks for, as written and as checked: surface angles and rpm.
//!
//! A turning circle's surfaces and an event's `manual` command are written the same way:
//! virtual deflections (`rudder_deg`, `stern_deg`, `aileron_deg`, sent in the virtual axes and
//! allocated to the tail by the flight code) or raw per-surface angles (`fins_deg`); and the
//! rpm as a number or `"trim"`.

use crate::input::{Checker, FileError};
use crate::vehicle::MAX_SURFACES;
use auv_core::Autopilot;
use auv_core::actuation::allocation::Axis;
use auv_node::wire;
use serde::Deserialize;

/// What a Manual command asks of the surfaces, as it goes on the wire: per-surface angles
/// (rad, fin order of the vehicle file; index 4 = sail/bow pair) or a virtual demand the
/// firmware allocates to its tail.
pub type Surfaces = protocol::ManualDemand;

/// `rpm = 1200.0` or `rpm = "trim"` (the rpm with zero net surge force at the initial speed).
#[derive(Clone, Debug, Deserialize)]
#[serde(untagged)]
pub enum RpmFile {
    /// A fixed rpm.
    Value(f64),
    /// A keyword (only `"trim"`).
    Keyword(String),
}

/// Surface demand as written: virtual deflections (allocated per fin by the preset's
/// allocator) or raw per-surface angles, degrees.
#[derive(Clone, Debug, Default)]
pub struct SurfacesFile {
    /// δr, degrees.
    pub rudder_deg: Option<f64>,
    /// δs, degrees.
    pub stern_deg: Option<f64>,
    /// δa, degrees.
    pub aileron_deg: Option<f64>,
    /// Raw per-surface angles, degrees.
    pub fins_deg: Option<Vec<f64>>,
}

/// The surfaces of a Manual command: raw per-surface angles (each within the preset's
/// limit, zero on a surface its tail lacks) or a virtual demand, which the flight code must
/// accept as it is (not saturating the tail). `prefix` is the dotted path of the table
/// (`manoeuvre.`, `events[2].manual.`).
///
/// # Errors
/// [`FileError::Invalid`] naming the field.
pub fn surfaces(
    c: &Checker<'_>,
    prefix: &str,
    s: &SurfacesFile,
    flight: &mut Autopilot,
) -> Result<Surfaces, FileError> {
    let tail = flight.config().vehicle.tail;
    let any_virtual = s.rudder_deg.is_some() || s.stern_deg.is_some() || s.aileron_deg.is_some();
    if let Some(fins) = &s.fins_deg {
        let field = format!("{prefix}fins_deg");
        if any_virtual {
            return Err(c.invalid(
                &field,
                "give either fins_deg or rudder_deg/stern_deg/aileron_deg, not both",
            ));
        }
        if fins.len() > MAX_SURFACES {
            return Err(c.invalid(
                &field,
                format!("at most {MAX_SURFACES} surfaces, got {}", fins.len()),
            ));
        }
        let mut out = [0.0; MAX_SURFACES];
        for (i, (o, &deg)) in out.iter_mut().zip(fins).enumerate() {
            let a = c.finite(&field, deg)?.to_radians();
            match tail.limits(i) {
                Some(l) if a.abs() <= f64::from(l.max_deflection.get()) => *o = a,
                Some(l) => {
                    return Err(c.invalid(
                        &field,
                        format!(
                            "surface {i}: {deg}° is beyond the preset's ±{:.1}°",
                            f64::from(l.max_deflection.get()).to_degrees()
                        ),
                    ));
                }
                None if a == 0.0 => {}
                None => {
                    return Err(c.invalid(
                        &field,
                        format!("surface {i} does not exist on the preset's tail"),
                    ));
                }
            }
        }
        // Wire values are f32 by definition of the protocol.
        #[allow(clippy::cast_possible_truncation)]
        return Ok(Surfaces::Surfaces(out.map(|a| a as f32)));
    }
    let deg = |name: &str, v: Option<f64>| -> Result<f32, FileError> {
        let v = c.finite(&format!("{prefix}{name}"), v.unwrap_or(0.0))?;
        // Degrees typed by a person: f32 holds them exactly enough.
        #[allow(clippy::cast_possible_truncation)]
        let r = v.to_radians() as f32;
        Ok(r)
    };
    let demand = Surfaces::Axes(protocol::VirtualAxes {
        roll: deg("aileron_deg", s.aileron_deg)?,
        pitch: deg("stern_deg", s.stern_deg)?,
        yaw: deg("rudder_deg", s.rudder_deg)?,
    });
    let command = protocol::ManualCommand { demand, rpm: 0.0 };
    if flight.set_manual(wire::manual_command(&command)).is_err() {
        let limits = flight.virtual_limits();
        let lim = |axis| f64::from(limits.axis(axis).0.get()).to_degrees();
        return Err(c.invalid(&format!("{prefix}rudder_deg"), format!(
            "the demand (rudder {:?}°, stern {:?}°, aileron {:?}°) is beyond what the preset's fins \
             can give (alone: rudder ±{:.1}°, stern ±{:.1}°, aileron ±{:.1}°)",
            s.rudder_deg.unwrap_or(0.0), s.stern_deg.unwrap_or(0.0), s.aileron_deg.unwrap_or(0.0),
            lim(Axis::Yaw), lim(Axis::Pitch), lim(Axis::Roll)
        )));
    }
    Ok(demand)
}

#[cfg(test)]
mod tests {
    use super::super::{Manoeuvre, load};
    use super::*;

    /// The surfaces of a REMUS 100 turning circle (four tail fins of ±13.6°, no sail plane)
    /// whose surface fields are `fields`, or its error.
    fn surfaces(fields: &str) -> Result<Surfaces, String> {
        match load(&format!("kind = \"turning_circle\"\n{fields}")) {
            Ok(Manoeuvre::TurningCircle(t)) => Ok(t.surfaces),
            Ok(other) => panic!("{other:?}"),
            Err(e) => Err(e.to_string()),
        }
    }

    fn rad(deg: f64) -> f32 {
        super::super::f32_of(deg.to_radians())
    }

    #[test]
    fn raw_angles_are_taken_in_radians_within_the_presets_limit_on_surfaces_it_has() {
        assert_eq!(
            surfaces("fins_deg = [10.0, -5.0, 0.0, 13.6]"),
            Ok(Surfaces::Surfaces([
                rad(10.0),
                rad(-5.0),
                0.0,
                rad(13.6),
                0.0
            ]))
        );
        // Zero on the absent sail plane is allowed, anything else refused.
        assert!(surfaces("fins_deg = [1.0, 0.0, 0.0, 0.0, 0.0]").is_ok());
        let absent = surfaces("fins_deg = [0.0, 0.0, 0.0, 0.0, 1.0]");
        assert!(
            absent
                .as_ref()
                .is_err_and(|e| e.contains("surface 4 does not exist")),
            "{absent:?}"
        );
        let beyond = surfaces("fins_deg = [0.0, 14.0]");
        assert!(
            beyond
                .as_ref()
                .is_err_and(|e| e.contains("surface 1: 14° is beyond")),
            "{beyond:?}"
        );
        let six = surfaces("fins_deg = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]");
        assert!(
            six.as_ref()
                .is_err_and(|e| e.contains("at most 5 surfaces, got 6")),
            "{six:?}"
        );
    }

    #[test]
    fn raw_angles_and_virtual_deflections_are_not_given_together() {
        for field in ["rudder_deg = 1.0", "stern_deg = 1.0", "aileron_deg = 1.0"] {
            let both = surfaces(&format!("fins_deg = [0.0]\n{field}"));
            assert!(
                both.as_ref().is_err_and(|e| e.contains("not both")),
                "{field}: {both:?}"
            );
        }
    }

    #[test]
    fn virtual_deflections_go_in_radians_when_the_tail_can_give_them() {
        assert_eq!(
            surfaces("rudder_deg = 5.0\nstern_deg = -3.0\naileron_deg = 1.0"),
            Ok(Surfaces::Axes(protocol::VirtualAxes {
                roll: rad(1.0),
                pitch: rad(-3.0),
                yaw: rad(5.0),
            }))
        );
        let beyond = surfaces("rudder_deg = 13.0\nstern_deg = 13.0\naileron_deg = 13.0");
        assert!(
            beyond
                .as_ref()
                .is_err_and(|e| e.contains("beyond what the preset's fins can give")),
            "{beyond:?}"
        );
    }
}

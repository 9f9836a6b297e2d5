//! Turning circle: the surfaces held from `start`; the steady turn read from `steady_from`.
//!
//! Figures: steady radius (least-squares circle through the steady track), yaw rate, drift
//! angle β = −atan2(v, u), speed, speed loss against the approach (the 2 s before the start),
//! and, relative to the position and heading at the start, the advance (along the original
//! heading) and transfer (across it) when the heading has changed by 90° and the tactical
//! diameter (across) at 180°.

use super::demand::{self, RpmFile, Surfaces, SurfacesFile};
use super::response::unwrap;
use super::{Context, Figures, Orders, Pilot};
use crate::input::FileError;
use crate::openloop::{Sample, steady_turn};
use crate::record::{MarkKind, Record};
use serde::Deserialize;

/// `[manoeuvre]` with `kind = "turning_circle"`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct File {
    /// First rudder, s.
    #[serde(default)]
    pub start: f64,
    /// Shaft speed in Manual mode (default: the initial rpm).
    pub rpm: Option<RpmFile>,
    /// Virtual rudder δr, degrees (README: > 0 turns to port).
    pub rudder_deg: Option<f64>,
    /// Virtual stern plane δs, degrees (README: > 0 dives).
    pub stern_deg: Option<f64>,
    /// Virtual aileron δa, degrees.
    pub aileron_deg: Option<f64>,
    /// Raw angles per surface (4 tail fins in the vehicle file's order, then the sail/bow
    /// pair), degrees; excludes the virtual fields.
    pub fins_deg: Option<Vec<f64>>,
    /// Steady-turn figures are read from this time, s (default: halfway from the start to
    /// the end).
    pub steady_from: Option<f64>,
}

impl File {
    /// The surface fields.
    pub fn surfaces(&self) -> SurfacesFile {
        SurfacesFile {
            rudder_deg: self.rudder_deg,
            stern_deg: self.stern_deg,
            aileron_deg: self.aileron_deg,
            fins_deg: self.fins_deg.clone(),
        }
    }

    pub(super) fn check(&self, cx: &mut Context<'_>) -> Result<TurningCircle, FileError> {
        let start = cx.start(self.start)?;
        let surfaces = demand::surfaces(&cx.checker, "manoeuvre.", &self.surfaces(), cx.flight)?;
        let steady_from = cx.steady_from(self.steady_from, 0.5 * (start + cx.duration))?;
        Ok(TurningCircle {
            start,
            surfaces,
            steady_from,
        })
    }
}

/// A checked turning circle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TurningCircle {
    /// First rudder, s.
    pub start: f64,
    /// Surface angles held.
    pub surfaces: Surfaces,
    /// Steady-turn figures are read from this time, s.
    pub steady_from: f64,
}

impl TurningCircle {
    /// At `start`: the surfaces, held from then on.
    pub(super) fn start_turn(&self, orders: &mut Orders<'_>) -> Pilot {
        orders.manual(self.surfaces);
        let rudder = match self.surfaces {
            Surfaces::Axes(axes) => Some(f64::from(axes.yaw)),
            Surfaces::Surfaces(_) => None,
        };
        orders.mark(MarkKind::Start { rudder });
        Pilot::Holding
    }

    pub(super) fn figures(&self, s: &mut Figures, records: &[Record]) {
        let (start, steady_from) = (self.start, self.steady_from);
        let samples: Vec<Sample> = records.iter().map(sample).collect();
        let approach: Vec<f64> = records
            .iter()
            .filter(|r| r.time < start && r.time >= start - 2.0)
            .map(Record::speed)
            .collect();
        let u0 = approach.iter().sum::<f64>() / approach.len().max(1) as f64;
        let turn = steady_turn(&samples, steady_from);
        s.push("approach_speed_m_s", "approach speed", Some(u0), "m/s");
        s.push(
            "steady_radius_m",
            "steady turning radius",
            turn.map(|t| t.radius),
            "m",
        );
        s.push(
            "steady_yaw_rate_deg_s",
            "steady yaw rate",
            turn.map(|t| t.yaw_rate.to_degrees()),
            "deg/s",
        );
        s.push(
            "drift_angle_deg",
            "drift angle",
            turn.map(|t| t.drift_angle.to_degrees()),
            "deg",
        );
        s.push(
            "steady_speed_m_s",
            "steady speed",
            turn.map(|t| t.speed),
            "m/s",
        );
        s.push(
            "speed_loss_percent",
            "speed loss",
            turn.map(|t| 100.0 * (1.0 - t.speed / u0)),
            "%",
        );
        let (advance, transfer, tactical_diameter) = tactical(records, start);
        s.push("advance_m", "advance (90°)", advance, "m");
        s.push("transfer_m", "transfer (90°)", transfer, "m");
        s.push(
            "tactical_diameter_m",
            "tactical diameter (180°)",
            tactical_diameter,
            "m",
        );
        if turn.is_none() {
            s.warn(format!(
                "no circle could be fitted to the track after {steady_from} s"
            ));
        }
    }
}

fn sample(r: &Record) -> Sample {
    Sample {
        time: r.time,
        north: r.position[0],
        east: r.position[1],
        depth: r.position[2],
        roll: r.euler[0],
        pitch: r.euler[1],
        heading: r.euler[2],
        u: r.relative[0],
        v: r.relative[1],
        w: r.relative[2],
        r: r.velocity[5],
        rpm: r.rpm,
    }
}

/// Track figures relative to the position and heading at `start`: advance (along the
/// original heading) and transfer (across it) when the heading has changed by 90°, tactical
/// diameter (across) at 180°.
fn tactical(records: &[Record], start: f64) -> (Option<f64>, Option<f64>, Option<f64>) {
    let Some(i0) = records.iter().position(|r| r.time >= start) else {
        return (None, None, None);
    };
    let part = &records[i0..];
    let psi = unwrap(part.iter().map(|r| r.euler[2]));
    let (n0, e0, h0) = (part[0].position[0], part[0].position[1], psi[0]);
    let (c, s) = (h0.cos(), h0.sin());
    let along = |r: &Record| (r.position[0] - n0) * c + (r.position[1] - e0) * s;
    let across = |r: &Record| -(r.position[0] - n0) * s + (r.position[1] - e0) * c;
    let at = |angle: f64| {
        part.iter()
            .zip(&psi)
            .find(|(_, p)| (*p - h0).abs() >= angle)
            .map(|(r, _)| r)
    };
    let half = std::f64::consts::FRAC_PI_2;
    let q = at(half);
    let h = at(std::f64::consts::PI);
    (
        q.map(along),
        q.map(|r| across(r).abs()),
        h.map(|r| across(r).abs()),
    )
}

#[cfg(test)]
mod tests {
    use super::super::value;
    use super::*;
    use crate::link::OperatorCommand;
    use protocol::VirtualAxes;

    #[test]
    fn the_approach_speed_is_the_mean_of_the_two_seconds_before_the_start() {
        // 3 m/s until 8 s, 1 m/s from 8 s to the start at 10 s, 9 m/s after it; the track is
        // straight, so no circle is fitted and the heading never turns 90°.
        let records: Vec<Record> = (0..=40u32)
            .map(|k| {
                let t = 0.5 * f64::from(k);
                let u = match t {
                    t if t < 8.0 => 3.0,
                    t if t < 10.0 => 1.0,
                    _ => 9.0,
                };
                Record {
                    time: t,
                    position: [u * t, 0.0, 10.0],
                    relative: [u, 0.0, 0.0],
                    ..Record::default()
                }
            })
            .collect();
        let circle = TurningCircle {
            start: 10.0,
            surfaces: Surfaces::Axes(VirtualAxes::default()),
            steady_from: 15.0,
        };
        let mut s = Figures::default();
        circle.figures(&mut s, &records);
        assert_eq!(value(&s, "approach_speed_m_s"), Some(1.0));
        for key in [
            "steady_radius_m",
            "speed_loss_percent",
            "advance_m",
            "transfer_m",
        ] {
            assert_eq!(value(&s, key), None, "{key}");
        }
        assert_eq!(value(&s, "tactical_diameter_m"), None);
        assert_eq!(
            s.warnings,
            ["no circle could be fitted to the track after 15 s"]
        );
        // No record at or after the start: no track figures either.
        let mut s = Figures::default();
        circle.figures(&mut s, &records[..20]);
        assert_eq!(value(&s, "advance_m"), None);
    }

    #[test]
    fn the_turn_holds_the_surfaces_and_marks_the_virtual_rudder_if_there_is_one() {
        let axes = Surfaces::Axes(VirtualAxes {
            yaw: 0.3,
            ..VirtualAxes::default()
        });
        let raw = Surfaces::Surfaces([0.1, 0.0, -0.1, 0.0, 0.0]);
        for (surfaces, rudder) in [(axes, Some(f64::from(0.3f32))), (raw, None)] {
            let mut setpoint = protocol::Setpoint::default();
            let (mut commands, mut marks) = (Vec::new(), Vec::new());
            let mut orders = Orders {
                tick: 7,
                period: 0.1,
                rpm: 1200.0,
                setpoint: &mut setpoint,
                commands: &mut commands,
                marks: &mut marks,
            };
            let circle = TurningCircle {
                start: 0.7,
                surfaces,
                steady_from: 30.0,
            };
            assert_eq!(circle.start_turn(&mut orders), Pilot::Holding);
            assert_eq!(
                commands,
                [OperatorCommand::Manual(protocol::ManualCommand {
                    demand: surfaces,
                    rpm: 1200.0
                })]
            );
            assert_eq!(marks.len(), 1);
            assert_eq!(
                marks.first().map(|m| (m.tick, m.kind)),
                Some((7, MarkKind::Start { rudder }))
            );
        }
    }

    /// Straight at 1.5 m/s on heading 0.5 rad until 10 s, then an exact circle of R = 8 m to
    /// starboard at U = 1.2 m/s with a drift angle of 4° (v = −U sin β), every 0.01 s to
    /// 120 s. (Off north and off the origin, so that every term of the track figures counts.)
    fn circle_records() -> Vec<Record> {
        let (radius, speed, beta, psi0) = (8.0, 1.2, 4f64.to_radians(), 0.5f64);
        let (c, s) = (psi0.cos(), psi0.sin());
        // From the start of the turn (at north 100 m, east −50 m): x ahead along ψ0, y to
        // starboard.
        let place = |x: f64, y: f64| [100.0 + x * c - y * s, -50.0 + x * s + y * c, 10.0];
        (0..12_000u32)
            .map(|k| {
                let t = f64::from(k) * 0.01;
                let mut r = Record {
                    tick: k,
                    time: t,
                    ..Record::default()
                };
                if t < 10.0 {
                    r.position = place(1.5 * (t - 10.0), 0.0);
                    r.euler[2] = psi0;
                    r.relative = [1.5, 0.0, 0.0];
                } else {
                    let a = speed / radius * (t - 10.0);
                    r.position = place(radius * a.sin(), radius * (1.0 - a.cos()));
                    r.euler[2] = auv_core::math::wrap_pi_f64(psi0 + a);
                    r.relative = [speed * beta.cos(), -speed * beta.sin(), 0.0];
                    r.velocity[5] = speed / radius;
                }
                r
            })
            .collect()
    }

    #[test]
    fn an_exact_circle_gives_its_radius_rate_drift_speed_loss_advance_and_transfer() {
        // r = U/R = 0.15 rad/s, speed loss 1 − 1.2/1.5 = 20 %. After 90° of turn the vehicle
        // is R ahead of the turn start and R across; at 180°, 2R across (sampled every 0.01
        // s: within U·0.01 s).
        let circle = TurningCircle {
            start: 10.0,
            surfaces: Surfaces::Axes(VirtualAxes::default()),
            steady_from: 60.0,
        };
        let mut s = Figures::default();
        circle.figures(&mut s, &circle_records());
        assert!(s.warnings.is_empty(), "{s:?}");
        let close = |key: &str, want: f64, tolerance: f64| {
            let v = value(&s, key).unwrap_or(f64::NAN);
            assert!((v - want).abs() < tolerance, "{key}: {v}, not {want}");
        };
        close("approach_speed_m_s", 1.5, 1e-12);
        close("steady_radius_m", 8.0, 1e-6);
        close("steady_yaw_rate_deg_s", 0.15f64.to_degrees(), 1e-9);
        close("drift_angle_deg", 4.0, 1e-9);
        close("steady_speed_m_s", 1.2, 1e-9);
        close("speed_loss_percent", 20.0, 1e-9);
        close("advance_m", 8.0, 0.02);
        close("transfer_m", 8.0, 0.02);
        close("tactical_diameter_m", 16.0, 0.02);
    }

    #[test]
    fn the_steady_turn_is_read_from_halfway_unless_given_and_the_surfaces_are_the_files() {
        let circle = |table: &str| match super::super::load(table) {
            Ok(super::super::Manoeuvre::TurningCircle(c)) => c,
            other => panic!("{other:?}"),
        };
        // A 20 s run, the rudder at 4 s: halfway from 4 s to 20 s is 12 s.
        let halfway = circle("kind = \"turning_circle\"\nstart = 4.0\nrudder_deg = 5.0");
        assert!((halfway.steady_from - 12.0).abs() < 1e-12, "{halfway:?}");
        assert_eq!(
            halfway.surfaces,
            Surfaces::Axes(VirtualAxes {
                yaw: super::super::f32_of(5f64.to_radians()),
                ..VirtualAxes::default()
            })
        );
        let given = circle("kind = \"turning_circle\"\nrudder_deg = 5.0\nsteady_from = 7.5");
        assert!((given.steady_from - 7.5).abs() < 1e-12, "{given:?}");
    }
}

//! Depth keeping: the autopilot holds the initial setpoint (in waves, near the surface);
//! statistics from `steady_from`.
//!
//! Figures: depth error RMS, mean and largest, pitch RMS, stern-plane (virtual δs) RMS,
//! heading error RMS, least depth.

use super::response::rms;
use super::{Context, Figures};
use crate::input::FileError;
use crate::record::Record;
use auv_core::math::wrap_pi_f64;
use serde::Deserialize;

/// `[manoeuvre]` with `kind = "depth_keeping"`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct File {
    /// Statistics from this time, s (default: a quarter of the run).
    pub steady_from: Option<f64>,
}

impl File {
    pub(super) fn check(&self, cx: &mut Context<'_>) -> Result<DepthKeeping, FileError> {
        Ok(DepthKeeping {
            steady_from: cx.steady_from(self.steady_from, 0.25 * cx.duration)?,
        })
    }
}

/// A checked depth-keeping run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DepthKeeping {
    /// Statistics from this time, s.
    pub steady_from: f64,
}

impl DepthKeeping {
    pub(super) fn figures(&self, s: &mut Figures, records: &[Record]) {
        let from = self.steady_from;
        let part: Vec<&Record> = records.iter().filter(|r| r.time >= from).collect();
        let target = |r: &Record| r.setpoint.map(|p| f64::from(p.depth));
        let errors: Vec<f64> = part
            .iter()
            .filter_map(|r| target(r).map(|d| r.position[2] - d))
            .collect();
        if errors.is_empty() {
            s.warn("no setpoint in the analysed part");
            return;
        }
        let mean = errors.iter().sum::<f64>() / errors.len() as f64;
        s.push(
            "depth_error_rms_m",
            "depth error RMS",
            Some(rms(errors.iter().copied())),
            "m",
        );
        s.push("depth_error_mean_m", "depth error mean", Some(mean), "m");
        s.push(
            "depth_error_max_m",
            "largest |depth error|",
            Some(errors.iter().map(|e| e.abs()).fold(0.0, f64::max)),
            "m",
        );
        s.push(
            "pitch_rms_deg",
            "pitch RMS",
            Some(rms(part.iter().map(|r| r.euler[1])).to_degrees()),
            "deg",
        );
        s.push(
            "stern_plane_rms_deg",
            "stern-plane (virtual δs) RMS",
            Some(rms(part.iter().map(|r| f64::from(r.virtual_command[1]))).to_degrees()),
            "deg",
        );
        let heading_err = part.iter().filter_map(|r| {
            r.setpoint
                .map(|p| wrap_pi_f64(r.euler[2] - f64::from(p.heading)))
        });
        s.push(
            "heading_error_rms_deg",
            "heading error RMS",
            Some(rms(heading_err).to_degrees()),
            "deg",
        );
        let least = part
            .iter()
            .map(|r| r.position[2])
            .fold(f64::INFINITY, f64::min);
        s.push("least_depth_m", "least depth", Some(least), "m");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn value(s: &Figures, key: &str) -> f64 {
        s.figures
            .iter()
            .find(|f| f.key == key)
            .and_then(|f| f.value)
            .unwrap_or_else(|| panic!("no {key} in {s:?}"))
    }

    /// A record at `time` with depth, pitch, heading and virtual δs; `setpoint` heading 3.0 rad,
    /// depth 10 m.
    fn record(time: f64, depth: f64, pitch: f64, heading: f64, stern: f32, set: bool) -> Record {
        Record {
            time,
            position: [0.0, 0.0, depth],
            euler: [0.0, pitch, heading],
            virtual_command: [0.0, stern, 0.0],
            setpoint: set.then_some(protocol::Setpoint {
                heading: 3.0,
                depth: 10.0,
                speed: 1.5,
            }),
            ..Record::default()
        }
    }

    #[test]
    fn the_statistics_are_of_the_steady_part_against_the_setpoint() {
        // Before 10 s: far off (ignored). From 10 s: depth errors 0.4, −0.1, 0.1, −0.2 (mean
        // 0.05, RMS √0.055, largest 0.4); heading errors 0.1, −0.1, 0.2 (3.2 rad wrapped to
        // 3.2 − 2π), 0 (RMS √0.015); the record without a setpoint counts for pitch, δs and
        // the least depth only.
        let wrapped = 3.2 - std::f64::consts::TAU;
        let records = [
            record(8.0, 30.0, 1.0, 0.0, 1.0, true),
            record(9.0, 2.0, -1.0, 1.0, -1.0, true),
            record(10.0, 10.4, 0.1, 3.1, 0.2, true),
            record(11.0, 9.9, -0.1, 2.9, 0.2, true),
            record(12.0, 10.1, 0.1, wrapped, -0.2, true),
            record(13.0, 9.8, -0.1, 3.0, -0.2, true),
            record(14.0, 9.85, 0.0, 0.0, 0.0, false),
        ];
        let mut s = Figures::default();
        DepthKeeping { steady_from: 10.0 }.figures(&mut s, &records);
        assert!(s.warnings.is_empty(), "{s:?}");
        let close = |key: &str, expected: f64| {
            let v = value(&s, key);
            assert!((v - expected).abs() < 1e-9, "{key}: {v}, not {expected}");
        };
        close("depth_error_rms_m", 0.055f64.sqrt());
        close("depth_error_mean_m", 0.05);
        close("depth_error_max_m", 0.4);
        close("pitch_rms_deg", 0.008f64.sqrt().to_degrees());
        close(
            "stern_plane_rms_deg",
            (0.8 * f64::from(0.2f32).powi(2)).sqrt().to_degrees(),
        );
        close("heading_error_rms_deg", 0.015f64.sqrt().to_degrees());
        close("least_depth_m", 9.8);
    }

    #[test]
    fn a_steady_part_without_a_setpoint_is_warned_of_and_gives_no_figures() {
        let records = [
            record(5.0, 10.0, 0.0, 3.0, 0.0, true),
            record(10.0, 10.0, 0.0, 3.0, 0.0, false),
        ];
        let mut s = Figures::default();
        DepthKeeping { steady_from: 10.0 }.figures(&mut s, &records);
        assert!(s.figures.is_empty(), "{s:?}");
        assert_eq!(s.warnings, ["no setpoint in the analysed part"]);
    }

    #[test]
    fn the_statistics_start_at_a_quarter_of_the_run_unless_given() {
        let steady_from = |table: &str| match super::super::load(table) {
            Ok(super::super::Manoeuvre::DepthKeeping(d)) => d.steady_from,
            other => panic!("{other:?}"),
        };
        assert!((steady_from("kind = \"depth_keeping\"") - 5.0).abs() < 1e-12);
        let given = steady_from("kind = \"depth_keeping\"\nsteady_from = 12.5");
        assert!((given - 12.5).abs() < 1e-12);
    }
}

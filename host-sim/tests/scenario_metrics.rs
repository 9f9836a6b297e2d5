//! The summary's figures on synthetic runs with known answers.

use host_sim::analysis::response::step_response;
use host_sim::analysis::summarize;
use host_sim::runner::{Mark, MarkKind, Record, RunOutput};
use host_sim::scenario::Scenario;
use std::path::PathBuf;

fn scenario(name: &str) -> Scenario {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(name);
    Scenario::from_file(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// The marks of a zig-zag up to its start: armed at tick 3, the first rudder (−0.17 rad)
/// at 10 s.
fn zigzag_start() -> Vec<Mark> {
    vec![
        Mark {
            tick: 3,
            time: 0.03,
            kind: MarkKind::Armed,
        },
        Mark {
            tick: 1000,
            time: 10.0,
            kind: MarkKind::Start {
                rudder: Some(-0.17),
            },
        },
    ]
}

#[test]
fn a_track_on_an_exact_circle_gives_its_radius_rate_drift_and_speed_loss() {
    // Straight north at 1.5 m/s until t = 10 s, then an exact circle of R = 8 m to starboard
    // at U = 1.2 m/s with a drift angle of 4° (v = −U sin β): r = U/R = 0.15 rad/s = 8.594°/s,
    // speed loss 1 − 1.2/1.5 = 20 %.
    let s = scenario("remus_turning_circle.toml");
    let (radius, speed, beta) = (8.0, 1.2, 4f64.to_radians());
    let records: Vec<Record> = (0..12_000u32)
        .map(|k| {
            let t = f64::from(k) * 0.01;
            let mut r = Record {
                tick: k,
                time: t,
                ..Record::default()
            };
            if t < 10.0 {
                r.position = [1.5 * t, 0.0, 10.0];
                r.relative = [1.5, 0.0, 0.0];
            } else {
                let a = speed / radius * (t - 10.0);
                r.position = [15.0 + radius * a.sin(), radius * (1.0 - a.cos()), 10.0];
                r.euler[2] = a;
                r.relative = [speed * beta.cos(), -speed * beta.sin(), 0.0];
                r.velocity[5] = speed / radius;
            }
            r
        })
        .collect();
    let run = RunOutput {
        records,
        marks: vec![Mark {
            tick: 3,
            time: 0.03,
            kind: MarkKind::Armed,
        }],
        ..RunOutput::default()
    };
    let sum = summarize(&s, &run);
    let get = |k: &str| sum.get(k).unwrap_or_else(|| panic!("{k}: {}", sum.table()));
    assert!((get("steady_radius_m") - 8.0).abs() < 1e-6);
    assert!((get("steady_yaw_rate_deg_s") - 0.15f64.to_degrees()).abs() < 1e-9);
    assert!((get("drift_angle_deg") - 4.0).abs() < 1e-9);
    assert!((get("speed_loss_percent") - 20.0).abs() < 1e-9);
    // After 90° of turn the vehicle is R ahead of the turn start and R across; at 180°, 2R
    // across (advance R = 8 m, transfer 8 m, tactical diameter 16 m; sampled at 10 ms, so
    // within U·0.01 s).
    assert!((get("advance_m") - 8.0).abs() < 0.02);
    assert!((get("transfer_m") - 8.0).abs() < 0.02);
    assert!((get("tactical_diameter_m") - 16.0).abs() < 0.02);
}

#[test]
fn the_step_figures_of_a_second_order_response_match_the_closed_form() {
    // ζ = 0.3, ω = 0.5 rad/s, step 0 → 20 at t = 5 s: overshoot exp(−πζ/√(1−ζ²)) =
    // exp(−0.98798) = 37.23 % = 7.447.
    let (zeta, omega) = (0.3f64, 0.5f64);
    let wd = omega * (1.0 - zeta * zeta).sqrt();
    let phi = (1.0 - zeta * zeta).sqrt().atan2(zeta);
    let t: Vec<f64> = (0..100_000).map(|i| f64::from(i) * 0.001).collect();
    let y: Vec<f64> = t
        .iter()
        .map(|&t| {
            let s = (t - 5.0).max(0.0);
            20.0 * (1.0
                - (-zeta * omega * s).exp() / (1.0 - zeta * zeta).sqrt() * (wd * s + phi).sin())
        })
        .collect();
    let r = step_response(&t, &y, 5.0, 0.0, 20.0, 0.02, 10.0).expect("response");
    assert!(
        (r.overshoot_percent - 37.23).abs() < 0.01,
        "{}",
        r.overshoot_percent
    );
    assert!((r.overshoot - 7.447).abs() < 0.002, "{}", r.overshoot);
    // 2 % envelope estimate 4/(ζω) = 26.7 s; the last band exit lies within half a damped
    // period (2π/ω_d/2 = 6.6 s) before it.
    let ts = r.settling_time.expect("settles");
    assert!((20.0..=26.7).contains(&ts), "{ts}");
}

#[test]
fn zigzag_overshoots_are_read_after_each_execute() {
    // A synthetic 10/10 zig-zag: heading change (first turn to starboard, so ψ grows)
    // ψ(t) = 15° sin(2π t / 8 s) from t = 10 s; executes at the 10° crossings. Overshoot
    // after each execute = 15° − 10° = 5°, period = 8 s.
    let s = scenario("remus_zigzag_10_10.toml");
    let psi = |t: f64| 15f64.to_radians() * (std::f64::consts::TAU * (t - 10.0) / 8.0).sin();
    let records: Vec<Record> = (0..6_000u32)
        .map(|k| {
            let t = f64::from(k) * 0.01;
            let mut r = Record {
                tick: k,
                time: t,
                ..Record::default()
            };
            r.euler[2] = if t >= 10.0 { psi(t) } else { 0.0 };
            r
        })
        .collect();
    // ψ = 10° at 8/(2π)·asin(2/3) = 0.9290 s after each zero crossing going up, and at
    // 4 − 0.9290 s going down; −10° at 4.9290 s and 7.0710 s.
    let first = 10.0 + 8.0 / std::f64::consts::TAU * (2.0f64 / 3.0).asin();
    let times = [
        first,
        10.0 + 4.0 + (first - 10.0),
        first + 8.0,
        first + 12.0,
    ];
    let mut marks = zigzag_start();
    for (i, &t) in times.iter().enumerate() {
        let rudder = if i % 2 == 0 { 0.17 } else { -0.17 };
        marks.push(Mark {
            tick: 0,
            time: t,
            kind: MarkKind::Execute { rudder },
        });
    }
    let run = RunOutput {
        records,
        marks,
        ..RunOutput::default()
    };
    let sum = summarize(&s, &run);
    let get = |k: &str| sum.get(k).unwrap_or_else(|| panic!("{k}: {}", sum.table()));
    assert!(
        (get("first_overshoot_deg") - 5.0).abs() < 1e-3,
        "{}",
        sum.table()
    );
    assert!(
        (get("second_overshoot_deg") - 5.0).abs() < 1e-3,
        "{}",
        sum.table()
    );
    assert!((get("period_s") - 8.0).abs() < 1e-9);
    assert!((get("time_to_first_execute_s") - (first - 10.0)).abs() < 1e-9);
}

#[test]
fn a_run_above_the_surface_is_warned_of_and_one_at_the_surface_is_not() {
    // Depth is positive down: a record at −0.5 m is out of the water, one at exactly 0 m is
    // not (the warning says the plant does not model broaching).
    let s = scenario("remus_depth_step.toml");
    let run_at = |depth: f64| {
        let records = (0..100u32)
            .map(|k| Record {
                tick: k,
                time: f64::from(k) * 0.01,
                position: [0.0, 0.0, if k == 50 { depth } else { 5.0 }],
                ..Record::default()
            })
            .collect();
        let run = RunOutput {
            records,
            marks: vec![Mark {
                tick: 3,
                time: 0.03,
                kind: MarkKind::Armed,
            }],
            ..RunOutput::default()
        };
        summarize(&s, &run).warnings
    };
    let above = run_at(-0.5);
    assert!(
        above
            .iter()
            .any(|w| w.starts_with("the vehicle broke the surface (least depth -0.50 m)")),
        "{above:?}"
    );
    let at = run_at(0.0);
    assert!(!at.iter().any(|w| w.contains("surface")), "{at:?}");
}

#[test]
fn a_zigzag_cut_short_is_warned_of_and_its_last_overshoot_runs_to_the_last_record() {
    // Heading change growing 0.5°/s from t = 10 s to the last record (59.99 s), starboard
    // first; executes (10° trigger) at the given times. With one execute the first overshoot
    // is read up to the end of the run: 0.5·49.99 − 10 = 14.995°.
    let s = scenario("remus_zigzag_10_10.toml");
    let run_with = |executes: &[f64]| {
        let records = (0..6_000u32)
            .map(|k| {
                let t = f64::from(k) * 0.01;
                let mut r = Record {
                    tick: k,
                    time: t,
                    ..Record::default()
                };
                r.euler[2] = (0.5 * (t - 10.0).max(0.0)).to_radians();
                r
            })
            .collect();
        let mut marks = zigzag_start();
        marks.extend(executes.iter().map(|&time| Mark {
            tick: 0,
            time,
            kind: MarkKind::Execute { rudder: 0.17 },
        }));
        summarize(
            &s,
            &RunOutput {
                records,
                marks,
                ..RunOutput::default()
            },
        )
    };
    let short = run_with(&[30.0]);
    let overshoot = short.get("first_overshoot_deg").expect("read to the end");
    assert!((overshoot - 14.995).abs() < 1e-9, "{overshoot}");
    assert!(
        short
            .warnings
            .iter()
            .any(|w| w.starts_with("only 1 rudder executes")),
        "{:?}",
        short.warnings
    );
    let full = run_with(&[30.0, 40.0, 50.0]);
    assert!(
        !full.warnings.iter().any(|w| w.contains("rudder executes")),
        "{:?}",
        full.warnings
    );
}

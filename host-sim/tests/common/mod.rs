//! Shared helpers for the validation tests.
#![allow(dead_code)] // each test binary uses a different subset

use host_sim::Vehicle;
use std::path::PathBuf;

/// Path of a vehicle file shipped with the crate.
pub fn vehicle_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("vehicles")
        .join(name)
}

/// Loads a shipped vehicle (test failure if it does not load).
pub fn vehicle(name: &str) -> Vehicle {
    match Vehicle::from_toml_file(vehicle_path(name)) {
        Ok(v) => v,
        Err(e) => panic!("{e}"),
    }
}

/// Loads a shipped scenario (test failure if it does not load).
pub fn scenario(name: &str) -> host_sim::scenario::Scenario {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(name);
    host_sim::scenario::Scenario::from_file(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// Flies `s` in this process: the node on its simulated board when the scenario has an
/// `[onboard]` section, the core alone otherwise; the run's records.
pub fn fly(s: &host_sim::scenario::Scenario) -> Vec<host_sim::runner::Record> {
    use host_sim::link::{self, Kind};
    let mut computer = match &s.onboard {
        Some(o) => link::open_onboard(&Kind::InProcess, s.preset, s.period, o.spec),
        None => link::open(&Kind::InProcess, s.preset, s.period),
    }
    .expect("link");
    host_sim::runner::run(
        s,
        computer.as_mut(),
        host_sim::runner::RunOptions::default(),
        &mut |_| {},
    )
    .expect("run")
    .records
}

/// Every run in `runs` ends within 0.1 m of `depth` with no fault latched.
pub fn assert_settled_at(runs: &[&[host_sim::runner::Record]], depth: f64) {
    for run in runs {
        let last = run.last().expect("a record");
        assert!(
            (last.position[2] - depth).abs() < 0.1,
            "{}",
            last.position[2]
        );
        assert_eq!(last.faults, 0);
    }
}

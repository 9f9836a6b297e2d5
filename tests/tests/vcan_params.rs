//! Parameters over vcan from an independent python-can operator: a gain set, the autopilot
//! restarted, the gain read back with `ParamGet` from the autopilot's `--params` file.
//!
//! Runs under `cargo xtask hil` (vcan); plain `cargo test` prints why it does not run here.

use std::time::Duration;

use integration_tests::hil::{self, Process, Vcan};
use integration_tests::peers;

/// `ParamStatus` variant indices on the wire (protocol/README.md).
const ACCEPTED: u64 = 0;
const READ: u64 = 6;

fn autopilot(vcan: &Vcan, name: &str) -> Process {
    let params = vcan.results.join("params.bin");
    let params = params.display().to_string();
    let args = [
        "--mode", "realtime", "--rate", "10", "--preset", "remus100", "--params", &params,
    ];
    hil::start_autopilot(&vcan.iface, &vcan.results, name, &args)
}

fn ack(answer: &str) -> serde_json::Value {
    let ack: serde_json::Value = serde_json::from_str(answer.trim()).expect("operator.py JSON");
    assert_eq!(ack["crc_ok"], true, "{ack}");
    ack
}

#[test]
fn a_gain_set_over_the_bus_survives_a_restart_of_the_autopilot() {
    let Some(vcan) = hil::vcan("params_survive_restart") else {
        return;
    };
    // DEP_GAIN (key 201): remus100 flies 0.4 1/s.
    let mut first = autopilot(&vcan, "autopilot-first");
    let before = ack(&peers::operator(&vcan.iface, &["get", "201"]));
    assert_eq!(
        (&before["status"], &before["value"]),
        (&READ.into(), &"0.4".into()),
        "{before}"
    );
    let set = ack(&peers::operator(&vcan.iface, &["param", "201", "0.25"]));
    assert_eq!(
        (&set["status"], &set["value"]),
        (&ACCEPTED.into(), &"0.25".into()),
        "{set}"
    );
    // Saved after the next step (10 Hz, disarmed): give it a few.
    std::thread::sleep(Duration::from_millis(500));
    let _ = first.stop();
    let report = hil::autopilot_report(&vcan.results, "autopilot-first");
    assert_eq!(report["params"]["saves"], 1, "{report:#}");
    assert_eq!(report["params"]["save_errors"], 0, "{report:#}");

    let mut second = autopilot(&vcan, "autopilot-second");
    let after = ack(&peers::operator(&vcan.iface, &["get", "201"]));
    let _ = second.stop();
    assert_eq!(
        (&after["key"], &after["status"]),
        (&201.into(), &READ.into()),
        "{after}"
    );
    assert_eq!(after["value"], "0.25", "{after}");
    assert_eq!(after["len"], 12, "{after}");
    let report = hil::autopilot_report(&vcan.results, "autopilot-second");
    assert_eq!(report["params"]["generation"], 1, "{report:#}");
    assert_eq!(report["params"]["applied"], 31, "{report:#}");
    assert_eq!(report["params"]["refused"], 0, "{report:#}");
}

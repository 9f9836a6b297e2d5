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

/// The value of an acknowledgement as the f32 it was on the wire (python prints the double).
fn value(ack: &serde_json::Value) -> f32 {
    let text = ack["value"].as_str().expect("value as text");
    #[allow(clippy::cast_possible_truncation)] // a double that came from an f32
    let value = text.parse::<f64>().expect("a number") as f32;
    value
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
    assert_eq!(before["status"], READ, "{before}");
    assert_eq!(value(&before).to_bits(), 0.4_f32.to_bits(), "{before}");
    let set = ack(&peers::operator(&vcan.iface, &["param", "201", "0.25"]));
    assert_eq!(set["status"], ACCEPTED, "{set}");
    assert_eq!(value(&set).to_bits(), 0.25_f32.to_bits(), "{set}");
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
    assert_eq!(value(&after).to_bits(), 0.25_f32.to_bits(), "{after}");
    assert_eq!(after["len"], 12, "{after}");
    let report = hil::autopilot_report(&vcan.results, "autopilot-second");
    assert_eq!(report["params"]["generation"], 1, "{report:#}");
    assert_eq!(report["params"]["applied"], 31, "{report:#}");
    assert_eq!(report["params"]["refused"], 0, "{report:#}");
}

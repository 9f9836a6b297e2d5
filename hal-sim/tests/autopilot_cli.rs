//! The `autopilot` binary's arguments, refused before it touches a bus.

use std::process::Command;

fn autopilot(args: &[&str]) -> (bool, String) {
    let output = Command::new(env!("CARGO_BIN_EXE_autopilot"))
        .args(args)
        .output()
        .expect("run autopilot");
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
    (output.status.success(), text)
}

#[test]
fn zero_overrun_steps_are_refused_by_name() {
    let (ok, text) = autopilot(&["--bus", "vcan-none", "--overrun-steps", "0"]);
    assert!(!ok, "{text}");
    assert!(text.contains("--overrun-steps"), "{text}");
}

#[test]
fn an_absent_bus_is_a_clear_error_once_the_arguments_are_good() {
    let (ok, text) = autopilot(&["--bus", "vcan-none", "--overrun-steps", "25"]);
    assert!(!ok, "{text}");
    assert!(text.contains("vcan-none"), "{text}");
    assert!(!text.contains("--overrun-steps"), "{text}");
}

//! The `host-sim` binary's standard output: a closed pipe ends quietly, a full disk is an
//! error, and `decode` says by its exit status whether the log had errors.

use std::fs::File;
use std::io::Write;
use std::process::{Command, Output, Stdio};

fn host_sim() -> Command {
    Command::new(env!("CARGO_BIN_EXE_host-sim"))
}

/// Runs `command` with its standard output going to a pipe whose reading end is already
/// closed (what `host-sim list | head -1` becomes once `head` has exited).
fn into_closed_pipe(mut command: Command) -> Output {
    let (reader, writer) = std::io::pipe().expect("pipe");
    drop(reader);
    command
        .stdout(writer)
        .stderr(Stdio::piped())
        .output()
        .expect("runs")
}

fn into_full_disk(mut command: Command) -> Output {
    let full = File::create("/dev/full").expect("/dev/full");
    command
        .stdout(full)
        .stderr(Stdio::piped())
        .output()
        .expect("runs")
}

fn temp(name: &str) -> std::path::PathBuf {
    std::env::temp_dir().join(format!("host-sim-cli-output-{}-{name}", std::process::id()))
}

#[test]
fn list_into_a_closed_pipe_ends_quietly() {
    let mut command = host_sim();
    command.arg("list");
    let out = into_closed_pipe(command);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{:?}: {stderr}", out.status);
    assert!(stderr.is_empty(), "{stderr}");
}

#[test]
fn list_onto_a_full_disk_is_an_error() {
    let mut command = host_sim();
    command.arg("list");
    let out = into_full_disk(command);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("standard output"), "{stderr}");
}

#[test]
fn run_onto_a_full_disk_is_an_error() {
    let dir = temp("run");
    let mut command = host_sim();
    command.args(["run", "remus_hard_over", "--no-plots", "--out"]);
    command.arg(&dir);
    let out = into_full_disk(command);
    let _ = std::fs::remove_dir_all(&dir);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("standard output"), "{stderr}");
}

/// A capture with one good sensor frame, optionally followed by a line that is not a frame.
/// `name` keeps the tests' files apart: they run in parallel and each removes its own.
fn log(name: &str, with_error: bool) -> std::path::PathBuf {
    let mut tx = protocol::Transmitter::new();
    let frame = tx
        .encode(&protocol::Message::Sensor(protocol::SensorFrame::default()))
        .expect("encode");
    let hex: String = frame.payload().iter().map(|b| format!("{b:02X}")).collect();
    let path = temp(&format!("{name}.log"));
    let mut file = File::create(&path).expect("log");
    writeln!(file, "(1.000000) vcan0 {:03X}##0{hex}", frame.id()).expect("write");
    if with_error {
        writeln!(file, "(1.010000) vcan0 830#00").expect("write");
    }
    path
}

#[test]
fn decode_onto_a_full_disk_is_an_error() {
    let path = log("full-disk", false);
    let mut command = host_sim();
    command.arg("decode").arg(&path);
    let out = into_full_disk(command);
    let _ = std::fs::remove_file(&path);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
}

#[test]
fn decode_exits_non_zero_when_the_log_had_errors_unless_allowed() {
    let (good, bad) = (log("good", false), log("bad", true));
    let status = |path: &std::path::Path, allow: bool| {
        let mut command = host_sim();
        command.args(["decode", "--quiet"]).arg(path);
        if allow {
            command.arg("--allow-errors");
        }
        command.output().expect("runs")
    };
    let clean = status(&good, false);
    let failed = status(&bad, false);
    let allowed = status(&bad, true);
    let _ = (std::fs::remove_file(&good), std::fs::remove_file(&bad));
    assert!(clean.status.success());
    assert_eq!(failed.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&failed.stderr);
    assert!(stderr.contains("the log had errors"), "{stderr}");
    // The totals are printed either way.
    assert!(String::from_utf8_lossy(&failed.stdout).contains("unparsed=1"));
    assert!(allowed.status.success());
}

//! Closed-loop heading and depth steps flown through the firmware node's bus path:
//!
//! - always: the node in this process behind an in-memory bus (`--bus memory`) gives a log
//!   bit-identical to the in-process link;
//! - over vcan (HIL): the `autopilot` binary and `host-sim run --bus vcan0` in lock-step give
//!   a log bit-identical to the in-process run, so the same response figures, which meet
//!   the design thresholds below; `candump` captures the traffic and `host-sim decode` reads
//!   it back with every frame in sequence; python-can checks every frame with its own E2E
//!   code; garbage, wrong lengths, wrong IDs, remote and 29-bit frames, a bus-off error
//!   frame and a replay of an old capture (`canplayer`) are refused and counted, and the log
//!   stays bit-identical: no effect on control.

use std::fs;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use std::time::Duration;

use host_sim::link::Kind;
use integration_tests::hil::{self, Vcan};
use integration_tests::peers::{self, Candump, E2eMonitor};
use integration_tests::scenarios::{
    self, DEPTH_STEP, HEADING_STEP, HilScenario, Run, first_difference, reference,
};

/// Thresholds of this file (the design's response requirements for REMUS 100 at 1.5 m/s).
struct Options {
    /// Heading step: largest overshoot, % of the step.
    heading_overshoot_percent: f64,
    /// Heading step: largest 2 % settling time, s.
    heading_settling_s: f64,
    /// Heading step: largest |steady error| over the last 10 s, degrees.
    heading_steady_error_deg: f64,
    /// Depth step: largest overshoot, % of the step.
    depth_overshoot_percent: f64,
    /// Depth step: largest 10-90 % rise time, s.
    depth_rise_s: f64,
    /// Depth step: largest 2 % settling time, s.
    depth_settling_s: f64,
    /// A whole `host-sim run` over vcan (debug build in the TCG VM: about a minute).
    run_timeout: Duration,
    /// Frames of each kind injected per burst.
    burst: u32,
}

const OPTIONS: Options = Options {
    heading_overshoot_percent: 5.0,
    heading_settling_s: 10.0,
    heading_steady_error_deg: 0.5,
    depth_overshoot_percent: 10.0,
    depth_rise_s: 30.0,
    depth_settling_s: 30.0,
    run_timeout: Duration::from_secs(600),
    burst: 50,
};

fn figure(summary: &host_sim::analysis::Summary, key: &str) -> f64 {
    summary
        .get(key)
        .unwrap_or_else(|| panic!("figure {key} missing from {:?}", summary.figures))
}

fn assert_identical(reference: &Run, csv: &[u8], what: &str) {
    assert!(
        reference.csv == csv,
        "{what}: the log differs from the in-process run; first difference at {}",
        first_difference(&reference.csv, csv)
    );
}

fn check_heading_figures(summary: &host_sim::analysis::Summary) {
    let overshoot = figure(summary, "heading_overshoot_percent");
    let settling = figure(summary, "heading_settling_time_s");
    let steady = figure(summary, "heading_steady_error_deg");
    assert!(
        overshoot <= OPTIONS.heading_overshoot_percent,
        "overshoot {overshoot} %"
    );
    assert!(
        settling <= OPTIONS.heading_settling_s,
        "settling {settling} s"
    );
    assert!(
        steady.abs() <= OPTIONS.heading_steady_error_deg,
        "steady error {steady}°"
    );
}

fn check_depth_figures(summary: &host_sim::analysis::Summary) {
    let overshoot = figure(summary, "depth_overshoot_percent");
    let rise = figure(summary, "depth_rise_time_s");
    assert!(
        overshoot <= OPTIONS.depth_overshoot_percent,
        "overshoot {overshoot} %"
    );
    assert!(rise <= OPTIONS.depth_rise_s, "rise time {rise} s");
    let settling = figure(summary, "depth_settling_time_s");
    assert!(
        settling <= OPTIONS.depth_settling_s,
        "settling {settling} s"
    );
}

/// Figures of two runs are the same: the reference summary is written as JSON by the same
/// writer as `host-sim run`'s, and both files are read back by the same parser (whose float
/// parsing is not bit-exact, so comparing parsed values with the in-memory f64 would not do).
fn assert_same_figures(
    reference: &host_sim::analysis::Summary,
    theirs: &serde_json::Value,
    dir: &Path,
) {
    let path = dir.join("reference.summary.json");
    host_sim::log::write_summary_json(reference, &path).expect("write reference summary");
    let ours: serde_json::Value =
        serde_json::from_slice(&fs::read(&path).expect("read reference summary")).expect("JSON");
    assert_eq!(
        ours["figures"], theirs["figures"],
        "figures differ from the in-process run"
    );
    assert!(
        !ours["figures"].as_array().is_none_or(Vec::is_empty),
        "no figures"
    );
}

// ---- always: the node behind an in-memory bus -------------------------------------------

fn memory_bus_matches(scenario: &HilScenario) -> Run {
    let dir = hil::results_dir(&format!("memory_{}", scenario.name));
    let path = scenario.write(&dir);
    let run = scenarios::run_in_this_process(&path, &Kind::Memory);
    assert_identical(reference(scenario), &run.csv, "memory bus");
    run
}

#[test]
fn node_over_a_memory_bus_flies_the_heading_step_bit_identically() {
    let run = memory_bus_matches(&HEADING_STEP);
    check_heading_figures(&run.summary);
}

#[test]
fn node_over_a_memory_bus_flies_the_depth_step_bit_identically() {
    let run = memory_bus_matches(&DEPTH_STEP);
    check_depth_figures(&run.summary);
}

// ---- over vcan ----------------------------------------------------------------------------

/// What one lock-step flight over vcan left behind.
struct Flight {
    dir: PathBuf,
    csv: Vec<u8>,
    summary: serde_json::Value,
    autopilot: serde_json::Value,
    capture: PathBuf,
    monitor: serde_json::Value,
}

/// Flies `scenario` over `vcan` in lock-step with candump and the python-can monitor on the
/// bus. `before` runs once the autopilot is up and before the simulator starts; `during`
/// runs on a thread while the simulator flies.
fn fly(
    vcan: &Vcan,
    tag: &str,
    scenario: &HilScenario,
    before: &dyn Fn(&str),
    during: Option<Box<dyn FnOnce(String) + Send>>,
) -> Flight {
    let dir = vcan.results.join(tag);
    fs::create_dir_all(&dir).expect("create flight directory");
    let path = scenario.write(&dir);
    let candump = Candump::start(&vcan.iface, &dir, "candump");
    let monitor = E2eMonitor::start(&vcan.iface, &dir);
    let args = [
        "--mode", "lockstep", "--rate", "100", "--preset", "remus100",
    ];
    let mut autopilot = hil::start_autopilot(&vcan.iface, &dir, "autopilot", &args);
    before(&vcan.iface);
    let injector = during.map(|f| {
        let iface = vcan.iface.clone();
        std::thread::spawn(move || f(iface))
    });
    let out = dir.join("out");
    let output = hil::run(
        &hil::bin("host-sim"),
        [
            "run",
            &path.display().to_string(),
            "--bus",
            &vcan.iface,
            "--out",
            &out.display().to_string(),
            "--no-plots",
            "--bus-timeout-ms",
            "20000",
        ],
        OPTIONS.run_timeout,
    );
    fs::write(dir.join("host-sim.log"), hil::text(&output)).expect("write host-sim log");
    if let Some(thread) = injector {
        thread.join().expect("injector thread");
    }
    assert!(
        output.status.success(),
        "host-sim run failed:\n{}",
        hil::text(&output)
    );
    let status = autopilot.stop();
    assert!(status.is_some_and(|s| s.success()), "autopilot: {status:?}");
    let capture = candump.stop();
    let monitor = monitor.finish();
    let read = |p: &Path| fs::read(p).unwrap_or_else(|e| panic!("read {}: {e}", p.display()));
    let json = |p: &Path| -> serde_json::Value {
        serde_json::from_slice(&read(p)).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
    };
    Flight {
        csv: read(&out.join(format!("{}.csv", scenario.name))),
        summary: json(&out.join(format!("{}.summary.json", scenario.name))),
        autopilot: hil::autopilot_report(&dir, "autopilot"),
        capture,
        monitor,
        dir,
    }
}

fn no_injection(_: &str) {}

/// Rows of a CSV log and the number with a sensor frame.
fn rows_and_sensor_frames(csv: &[u8]) -> (u64, u64) {
    let text = String::from_utf8_lossy(csv);
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let column = header
        .iter()
        .position(|c| *c == "sensor_valid")
        .expect("sensor_valid column");
    let (mut rows, mut sensors) = (0, 0);
    for line in lines {
        rows += 1;
        if line.split(',').nth(column) == Some("1") {
            sensors += 1;
        }
    }
    (rows, sensors)
}

/// The nominal checks of a clean flight: bit-identical log, decoded capture, monitor.
fn check_clean_flight(flight: &Flight, scenario: &HilScenario) {
    let reference = reference(scenario);
    assert_identical(reference, &flight.csv, "vcan lock-step");
    assert_same_figures(&reference.summary, &flight.summary, &flight.dir);
    let (rows, sensor_frames) = rows_and_sensor_frames(&flight.csv);
    let ticks = u64::from(reference.ticks);
    assert_eq!(rows, ticks);

    // The autopilot's own account: every tick stepped, nothing refused.
    let ap = &flight.autopilot;
    assert_eq!(ap["steps"].as_u64(), Some(ticks), "{ap:#}");
    for key in ["errors", "wrong_sequence", "repeated", "lost"] {
        assert_eq!(
            ap["link"][key].as_u64(),
            Some(0),
            "autopilot link.{key}: {ap:#}"
        );
    }
    assert_eq!(ap["node"]["stale_sensor"].as_u64(), Some(0));

    // candump's capture, read back by `host-sim decode`.
    let output = hil::run(
        &hil::bin("host-sim"),
        [
            "decode",
            "--quiet",
            "--timeout-ms",
            "4000000000",
            &flight.capture.display().to_string(),
        ],
        OPTIONS.run_timeout,
    );
    let decoded = hil::text(&output);
    fs::write(flight.dir.join("decode.txt"), &decoded).expect("write decode output");
    assert!(output.status.success(), "host-sim decode: {decoded}");
    let value = |key: &str| -> u64 {
        decoded
            .split_whitespace()
            .find_map(|w| w.strip_prefix(&format!("{key}=")))
            .and_then(|v| v.parse().ok())
            .unwrap_or_else(|| panic!("{key}= missing from:\n{decoded}"))
    };
    assert_eq!(value("errors"), 0, "{decoded}");
    assert_eq!(value("wrong_sequence"), 0, "{decoded}");
    assert_eq!(value("repeated"), 0, "{decoded}");
    assert_eq!(value("lost"), 0, "{decoded}");
    assert_eq!(value("SensorFrame"), sensor_frames, "{decoded}");
    assert_eq!(value("ActuatorFrame"), ticks, "{decoded}");
    assert_eq!(value("Status"), ticks, "{decoded}");
    // The candump marker frames (ID 0x7FE, sent until candump showed one) are the only
    // frames outside the table.
    let markers = fs::read_to_string(&flight.capture)
        .expect("read capture")
        .matches(peers::MARKER)
        .count();
    assert_eq!(value("ignored"), markers as u64, "{decoded}");

    // python-can's independent E2E check of every frame.
    let monitor = &flight.monitor;
    for (stream, stats) in monitor.as_object().expect("monitor JSON object") {
        assert_eq!(stats["crc_bad"].as_u64(), Some(0), "{stream}: {stats}");
        assert_eq!(stats["jumps"].as_u64(), Some(0), "{stream}: {stats}");
        assert_eq!(stats["repeated"].as_u64(), Some(0), "{stream}: {stats}");
    }
    assert_eq!(monitor["ActuatorFrame"]["crc_ok"].as_u64(), Some(ticks));
    assert_eq!(monitor["ActuatorFrame"]["tick_backwards"].as_u64(), Some(0));
    assert_eq!(
        monitor["SensorFrame"]["crc_ok"].as_u64(),
        Some(sensor_frames)
    );
}

/// The heading-step flight, flown once per test binary (the replay test replays its capture).
fn heading_flight(vcan: &Vcan) -> &'static Flight {
    static FLIGHT: OnceLock<Flight> = OnceLock::new();
    FLIGHT.get_or_init(|| fly(vcan, "heading_step", &HEADING_STEP, &no_injection, None))
}

#[test]
fn heading_step_over_vcan_is_bit_identical_and_meets_the_response_figures() {
    let Some(vcan) = hil::vcan("heading_step_over_vcan") else {
        return;
    };
    let flight = heading_flight(&vcan);
    check_clean_flight(flight, &HEADING_STEP);
    check_heading_figures(&reference(&HEADING_STEP).summary);
}

#[test]
fn depth_step_over_vcan_is_bit_identical_and_meets_the_response_figures() {
    let Some(vcan) = hil::vcan("depth_step_over_vcan") else {
        return;
    };
    let flight = fly(&vcan, "depth_step", &DEPTH_STEP, &no_injection, None);
    check_clean_flight(&flight, &DEPTH_STEP);
    check_depth_figures(&reference(&DEPTH_STEP).summary);
}

/// Garbage of every shape on the bus, from can-utils and python-can.
fn inject(iface: &str, burst: u32) {
    let n = burst.to_string();
    let n = n.as_str();
    // Random FD payloads of random length on the sensor, sync, setpoint and actuator IDs.
    for id in ["020", "702", "032", "010", "040"] {
        peers::cangen(
            iface,
            &["-I", id, "-L", "r", "-D", "r", "-f", "-g", "1", "-n", n],
        );
    }
    // Random 11-bit IDs (mostly outside the table), classic frames.
    peers::cangen(
        iface,
        &["-I", "r", "-L", "r", "-D", "r", "-g", "1", "-n", n],
    );
    // 29-bit IDs and remote frames: not protocol frames at all.
    peers::cangen(iface, &["-e", "-g", "1", "-n", n]);
    peers::cangen(iface, &["-R", "-I", "020", "-g", "1", "-n", n]);
    // Wrong lengths on protocol IDs: a 7-byte sensor frame, an 8-byte and a 20-byte setpoint.
    peers::cansend(iface, "020#00112233445566");
    peers::cansend(iface, "032#0011223344556677");
    peers::cansend(iface, "032##000112233445566778899AABBCCDDEEFF00112233");
    // python-can: broken E2E trailers on protocol IDs, and a bus-off error frame.
    let _ = peers::operator(iface, &["garbage", n]);
    let _ = peers::operator(iface, &["bus-off"]);
}

#[test]
fn garbage_wrong_lengths_wrong_ids_and_error_frames_change_nothing() {
    let Some(vcan) = hil::vcan("garbage_on_the_bus") else {
        return;
    };
    // One burst before the simulator starts (deterministic), one while it flies.
    let flight = fly(
        &vcan,
        "injection",
        &HEADING_STEP,
        &|iface| inject(iface, OPTIONS.burst),
        Some(Box::new(|iface| inject(&iface, OPTIONS.burst))),
    );
    assert_identical(
        reference(&HEADING_STEP),
        &flight.csv,
        "with injected garbage",
    );
    let ap = &flight.autopilot;
    let count = |path: &[&str]| path.iter().fold(ap, |v, k| &v[*k]).as_u64().unwrap_or(0);
    // The first burst alone: 5 cangen bursts on protocol IDs, 3 wrong lengths, python's
    // garbage; every one an E2E/decode error (a random frame passes CRC-16 with p = 2^-16).
    let first_burst_errors = u64::from(OPTIONS.burst) * 6 + 3;
    assert!(count(&["link", "errors"]) >= first_burst_errors, "{ap:#}");
    assert!(count(&["link", "ignored"]) > 0, "{ap:#}");
    assert!(
        count(&["adapter", "unsupported"]) >= 2 * u64::from(OPTIONS.burst),
        "{ap:#}"
    );
    assert!(count(&["adapter", "bus_off"]) >= 1, "{ap:#}");
    assert!(count(&["node", "link_down"]) >= 1, "{ap:#}");
    assert_eq!(count(&["node", "refused_commands"]), 0, "{ap:#}");
    assert_eq!(count(&["steps"]), u64::from(reference(&HEADING_STEP).ticks));
}

/// The lines of a candump capture from its first protocol frame up to and including the
/// sensor frame of tick `last` (the markers and the wait for the autopilot before the
/// flight are left out, so a replay at the capture's pace starts with the flight's frames).
fn capture_until_tick(capture: &Path, last: u32, into: &Path) -> usize {
    let text = fs::read_to_string(capture).expect("read capture");
    let mut kept = Vec::new();
    let lines = text
        .lines()
        .skip_while(|line| peers::decode_frame(line).is_none());
    for line in lines {
        kept.push(line);
        if let Some(protocol::Message::Sensor(s)) = peers::decode_line(line)
            && s.tick >= last
        {
            break;
        }
    }
    fs::write(into, kept.join("\n") + "\n").expect("write replay log");
    kept.len()
}

/// The highest sensor tick in a growing candump capture.
fn latest_sensor_tick(capture: &Path) -> Option<u32> {
    let text = fs::read_to_string(capture).ok()?;
    text.lines()
        .rev()
        .find_map(|line| match peers::decode_line(line)? {
            protocol::Message::Sensor(s) => Some(s.tick),
            _ => None,
        })
}

#[test]
fn replayed_old_frames_are_refused_and_change_nothing() {
    let Some(vcan) = hil::vcan("replay_of_an_old_capture") else {
        return;
    };
    // The old log: the first 2 s of an earlier flight of the same scenario (its sensor
    // frames, syncs, operator commands and the autopilot's answers).
    let old = heading_flight(&vcan);
    let replay = vcan.results.join("replay.log");
    let lines = capture_until_tick(&old.capture, 200, &replay);
    let live = vcan.results.join("replay").join("candump.log");
    let during = move |iface: String| {
        // Replay once the new flight is past tick 200, so every replayed frame is old.
        let started = std::time::Instant::now();
        while latest_sensor_tick(&live).is_none_or(|t| t <= 200) {
            assert!(
                started.elapsed() < OPTIONS.run_timeout,
                "the flight never reached tick 200"
            );
            std::thread::sleep(Duration::from_millis(20));
        }
        // At the capture's own pace: the frames come as fast as the first flight sent them,
        // which the autopilot drained then. A burst faster than it drains its socket (debug
        // build in the VM) would be dropped by the kernel, not refused by the firmware.
        peers::canplayer(&iface, &iface, &replay);
    };
    let flight = fly(
        &vcan,
        "replay",
        &HEADING_STEP,
        &no_injection,
        Some(Box::new(during)),
    );
    assert_identical(
        reference(&HEADING_STEP),
        &flight.csv,
        "with a replayed capture",
    );
    let ap = &flight.autopilot;
    let count = |group: &str, key: &str| ap[group][key].as_u64().unwrap_or(0);
    // Every replayed sensor frame and sync is older than what the node has seen: refused by
    // tick/uptime before the E2E counter check, so the streams never resynchronise on them.
    assert!(
        count("node", "stale_sensor") >= 150,
        "{ap:#} ({lines} lines replayed)"
    );
    assert!(count("node", "stale_sync") >= 150, "{ap:#}");
    assert_eq!(count("node", "refused_commands"), 0, "{ap:#}");
    assert_eq!(count("link", "errors"), 0, "{ap:#}");
}

//! A run that fails or is interrupted keeps what it simulated, flushed and marked partial,
//! and never leaves its log beside an earlier run's summary and plots.

use host_sim::link::{self, FlightComputer, LinkError, OperatorCommand};
use host_sim::scenario::Scenario;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "host-sim-interrupted-{}-{name}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn scenarios() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios")
}

/// The in-process flight computer, whose link breaks at tick `fail_at`.
struct Breaks {
    inner: Box<dyn FlightComputer>,
    fail_at: u32,
}

impl FlightComputer for Breaks {
    fn exchange(
        &mut self,
        tick: u32,
        sensor: Option<&protocol::SensorFrame>,
        operator: &[OperatorCommand],
    ) -> Result<protocol::ActuatorFrame, LinkError> {
        if tick == self.fail_at {
            return Err(LinkError::Transport("the cable was pulled".to_owned()));
        }
        self.inner.exchange(tick, sensor, operator)
    }
    fn status(&self) -> Option<protocol::Status> {
        self.inner.status()
    }
    fn describe(&self) -> String {
        self.inner.describe()
    }
}

fn lines(path: &Path) -> usize {
    std::fs::read_to_string(path).unwrap().lines().count()
}

/// The log of a run that fails at tick 100 holds its 100 ticks (it was empty or held only
/// the header: the last chunk was never handed to the writer thread).
#[test]
fn a_run_that_fails_at_tick_100_keeps_its_100_ticks_in_the_log() {
    let scenario = Scenario::from_file(scenarios().join("remus_depth_step.toml")).unwrap();
    let mut computer = Breaks {
        inner: link::open(&link::Kind::InProcess, scenario.preset, scenario.period).unwrap(),
        fail_at: 100,
    };
    let dir = temp("fails");
    let log = dir.join("run.csv");
    let error = host_sim::cli::run_scenario_reported(&scenario, &mut computer, false, Some(&log))
        .expect_err("the link broke");
    assert!(
        format!("{error:#}").contains("cable was pulled"),
        "{error:#}"
    );
    assert_eq!(lines(&log), 1 + 100);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A long scenario: REMUS's depth step, flown for a day.
fn long_scenario(dir: &Path) -> PathBuf {
    let text = std::fs::read_to_string(scenarios().join("remus_depth_step.toml")).unwrap();
    let vehicle = Path::new(env!("CARGO_MANIFEST_DIR")).join("vehicles/remus100.toml");
    let text = text
        .replace("../vehicles/remus100.toml", &vehicle.display().to_string())
        .replace("duration = 100.0", "duration = 86400.0");
    let path = dir.join("day.toml");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn sigint_keeps_a_flushed_partial_log_and_no_earlier_results() {
    let dir = temp("sigint");
    let scenario = long_scenario(&dir);
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    // An earlier run's complete set.
    for suffix in ["csv", "summary.json", "svg", "png", "link.json"] {
        std::fs::write(out.join(format!("day.{suffix}")), "earlier run\n").unwrap();
    }
    let mut child = Command::new(env!("CARGO_BIN_EXE_host-sim"))
        .arg("run")
        .arg(&scenario)
        .arg("--out")
        .arg(&out)
        .arg("--quiet")
        .args(["--bus", "memory", "--capture", "--log", "csv,mcap"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait until some records have reached the log, then interrupt.
    let temp_log = out.join(".day.tmp.csv");
    let started = Instant::now();
    while std::fs::metadata(&temp_log).map_or(0, |m| m.len()) < 100_000 {
        assert!(
            started.elapsed() < Duration::from_secs(120),
            "the run wrote nothing"
        );
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run ended by itself"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    let killed = Command::new("kill")
        .arg("-INT")
        .arg(child.id().to_string())
        .status()
        .unwrap();
    assert!(killed.success());
    let output = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("interrupted before tick"), "{stderr}");

    // Nothing of the earlier run is left beside the partial log, and no temporary file.
    let mut names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "day.partial.candump.log",
            "day.partial.csv",
            "day.partial.mcap",
            "day.partial.summary.json"
        ],
        "{stderr}"
    );
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("day.partial.summary.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(summary["partial"], true);
    assert!(
        summary["reason"].as_str().unwrap().contains("interrupted"),
        "{summary}"
    );
    let ticks = summary["ticks_done"].as_u64().unwrap();
    assert!(ticks > 0 && ticks < 8_640_000, "{summary}");
    // Every simulated tick is in the log, flushed: the header and one line per tick.
    let log = std::fs::read_to_string(out.join("day.partial.csv")).unwrap();
    assert_eq!(log.lines().count() as u64, 1 + ticks);
    assert!(log.ends_with('\n'));
    // The capture too: its last frame is the autopilot's answer to the last tick logged.
    let capture = std::fs::read_to_string(out.join("day.partial.candump.log")).unwrap();
    assert!(capture.ends_with('\n'));
    let last_actuator = capture
        .lines()
        .filter_map(
            |l| match host_sim::decode::parse::parse_line(l).unwrap()?.payload {
                host_sim::decode::parse::Payload::Data { id, data, .. } => {
                    protocol::decode(u16::try_from(id).ok()?, &data).ok()
                }
                _ => None,
            },
        )
        .filter_map(|d| match d.message {
            protocol::Message::Actuator(a) => Some(a.tick),
            _ => None,
        })
        .next_back();
    assert_eq!(last_actuator.map(u64::from), Some(ticks - 1));
    // The MCAP file is finished (summary and footer written): a reader finds every tick.
    let mcap = std::fs::read(out.join("day.partial.mcap")).unwrap();
    let summary = mcap::Summary::read(&mcap)
        .unwrap()
        .expect("a summary section");
    let stats = summary.stats.expect("statistics");
    let plant = summary
        .channels
        .values()
        .find(|c| c.topic == "/plant/state")
        .unwrap();
    assert_eq!(
        stats.channel_message_counts.get(&plant.id).copied(),
        Some(ticks)
    );

    // A complete run afterwards replaces the partial set.
    std::fs::write(
        &scenario,
        std::fs::read_to_string(&scenario)
            .unwrap()
            .replace("duration = 86400.0", "duration = 20.0")
            .replace("start = 10.0", "start = 5.0"),
    )
    .unwrap();
    let status = Command::new(env!("CARGO_BIN_EXE_host-sim"))
        .arg("run")
        .arg(&scenario)
        .arg("--out")
        .arg(&out)
        .arg("--quiet")
        .arg("--no-plots")
        .status()
        .unwrap();
    assert!(status.success());
    let mut names: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["day.csv", "day.summary.json"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

//! HIL benchmark over vcan: lock-step steps per second, frame round trips, and the
//! firmware loop's jitter in real time. Figures, not tests: nothing here is asserted.
//!
//! Run (release binaries; where the kernel has no vcan, inside the VM):
//!
//! ```text
//! tests/bench-hil.sh            # builds, then `cargo xtask vm -- <this bench> --bench`
//! ```
//!
//! Measurements (0 runs anywhere, 1-3 need vcan and the `autopilot` release binary):
//!
//! 0. lock-step over an in-memory bus, the node's runtime on another thread: the same code
//!    path without the kernel's CAN stack (the figure a machine without vcan can take);
//! 1. lock-step, link only: the simulator's `BusLink` against `autopilot --mode lockstep`,
//!    synthetic sensor frames, no plant: exchanges per second (= control steps per second)
//!    and the round trip sensor frame -> actuator frame (includes one control step);
//! 2. lock-step, closed loop: `host-sim run remus_heading_step --bus <iface>` (plant, sensors,
//!    log) against the in-process link: ticks per second of wall time, × real time;
//! 3. real time at 100 Hz and 1 kHz: `autopilot --mode realtime` with the simulator's
//!    real-time link sending sensor frames at the same rate: the firmware loop's wake-up
//!    lateness (jitter) p50/p99/max, step time, missed deadlines; the real-time latency
//!    sensor frame -> first actuator frame resting on it.
//!
//! Results go to stdout and `<results>/hil_bench.json`; `AUV_HIL_WHERE` says whether they
//! were taken natively or in the TCG VM (several times slower than native).

use std::fs;
use std::time::{Duration, Instant};

use auv_linux::WaitBus;
use auv_linux::can::SocketCanBus;
use host_sim::link::{BusLink, FlightComputer, Timing};
use integration_tests::hil::{self, Process, Vcan};
use protocol::SensorFrame;
use serde_json::json;

/// What to measure, how much.
struct Options {
    /// Lock-step link-only exchanges.
    lockstep_exchanges: u32,
    /// Real-time steps at 100 Hz.
    steps_100hz: u32,
    /// Real-time steps at 1 kHz.
    steps_1khz: u32,
}

const OPTIONS: Options = Options {
    lockstep_exchanges: 20_000,
    steps_100hz: 2_000,
    steps_1khz: 10_000,
};

fn sensor(tick: u32) -> SensorFrame {
    hil::drifting_sensor(tick, 0.2, 1e-5)
}

fn autopilot(vcan: &Vcan, name: &str, extra: &[&str]) -> Process {
    let mut args = vec!["--preset", "remus100"];
    args.extend_from_slice(extra);
    hil::start_autopilot(&vcan.iface, &vcan.results, name, &args)
}

fn report(vcan: &Vcan, name: &str) -> serde_json::Value {
    hil::autopilot_report(&vcan.results, name)
}

fn micros(summary: auv_linux::runtime::Summary) -> serde_json::Value {
    let us = |d: Duration| (d.as_secs_f64() * 1e7).round() / 10.0;
    json!({"count": summary.count, "p50_us": us(summary.p50), "p99_us": us(summary.p99),
           "max_us": us(summary.max)})
}

fn ns_to_us(v: &serde_json::Value) -> serde_json::Value {
    let us = |k: &str| v[k].as_f64().map(|ns| (ns / 100.0).round() / 10.0);
    json!({"count": v["count"], "p50_us": us("p50_ns"), "p99_us": us("p99_ns"), "max_us": us("max_ns")})
}

/// `OPTIONS.lockstep_exchanges` lock-step exchanges through the simulator's `BusLink` on
/// `bus` (synthetic sensor frames, no plant): steps per second and the round trips.
fn lockstep_exchanges<B: WaitBus>(bus: B, iface: String) -> serde_json::Value {
    let mut link =
        BusLink::new(bus, iface, Timing::Lockstep, 0.01, Duration::from_secs(5)).expect("link");
    let started = Instant::now();
    for k in 0..OPTIONS.lockstep_exchanges {
        link.exchange(k, Some(&sensor(k)), &[]).expect("exchange");
    }
    let wall = started.elapsed().as_secs_f64();
    let steps_per_s = f64::from(OPTIONS.lockstep_exchanges) / wall;
    json!({
        "exchanges": OPTIONS.lockstep_exchanges,
        "wall_s": wall,
        "steps_per_s": steps_per_s,
        "x_real_time_at_100hz": steps_per_s / 100.0,
        "round_trip": micros(link.stats().round_trip.summary()),
    })
}

fn lockstep_link_only(vcan: &Vcan) -> serde_json::Value {
    let mut process = autopilot(vcan, "lockstep", &["--mode", "lockstep", "--rate", "100"]);
    let bus = SocketCanBus::open(&vcan.iface).expect("open bus");
    let mut figures = lockstep_exchanges(bus, vcan.iface.clone());
    let _ = process.stop();
    figures["autopilot_step_time"] = ns_to_us(&report(vcan, "lockstep")["step_time"]);
    figures
}

/// "N ticks, S s simulated in W s wall (Xx real time)" from `host-sim run`.
fn wall_seconds(output: &str) -> Option<f64> {
    let line = output.lines().find(|l| l.contains("s wall"))?;
    let before = line.split(" s wall").next()?;
    before.rsplit(' ').next()?.parse().ok()
}

fn lockstep_closed_loop(vcan: &Vcan) -> serde_json::Value {
    let scenario = integration_tests::scenarios::workspace()
        .join("host-sim")
        .join("scenarios")
        .join("remus_heading_step.toml");
    let run = |bus: Option<&str>| -> f64 {
        let out = vcan
            .results
            .join(if bus.is_some() { "vcan" } else { "in_process" });
        let mut args = vec![
            "run".to_owned(),
            scenario.display().to_string(),
            "--out".to_owned(),
            out.display().to_string(),
            "--no-plots".to_owned(),
        ];
        if let Some(iface) = bus {
            args.extend(["--bus".to_owned(), iface.to_owned()]);
        }
        let output = hil::run(&hil::bin("host-sim"), &args, Duration::from_secs(1800));
        let text = hil::text(&output);
        assert!(output.status.success(), "{text}");
        wall_seconds(&text).unwrap_or_else(|| panic!("no wall time in:\n{text}"))
    };
    let in_process = run(None);
    let mut process = autopilot(
        vcan,
        "closed_loop",
        &["--mode", "lockstep", "--rate", "100"],
    );
    let over_vcan = run(Some(&vcan.iface));
    let _ = process.stop();
    // remus_heading_step: 60 s at 100 Hz.
    let (ticks, simulated) = (6000.0, 60.0);
    json!({
        "scenario": "remus_heading_step (60 s, 100 Hz, 6000 ticks)",
        "in_process": {"wall_s": in_process, "ticks_per_s": ticks / in_process, "x_real_time": simulated / in_process},
        "over_vcan": {"wall_s": over_vcan, "ticks_per_s": ticks / over_vcan, "x_real_time": simulated / over_vcan},
    })
}

fn realtime(vcan: &Vcan, rate: u32, steps: u32) -> serde_json::Value {
    let name = format!("realtime_{rate}hz");
    let rate_arg = rate.to_string();
    let steps_arg = (steps + rate).to_string();
    let mut process = autopilot(
        vcan,
        &name,
        &[
            "--mode", "realtime", "--rate", &rate_arg, "--steps", &steps_arg,
        ],
    );
    let bus = SocketCanBus::open(&vcan.iface).expect("open bus");
    let period = 1.0 / f64::from(rate);
    let mut link = BusLink::new(
        bus,
        vcan.iface.clone(),
        Timing::Realtime,
        period,
        Duration::from_secs(5),
    )
    .expect("link")
    .with_loss_ticks(u32::MAX);
    for k in 0..steps {
        link.exchange(k, Some(&sensor(k)), &[]).expect("exchange");
    }
    let status = process
        .wait(Duration::from_secs(120))
        .or_else(|| process.stop());
    assert!(status.is_some(), "autopilot did not finish");
    let ap = report(vcan, &name);
    let mean_lag = link.stats().lag.mean();
    json!({
        "rate_hz": rate,
        "steps": ap["steps"],
        "lateness": ns_to_us(&ap["lateness"]),
        "step_time": ns_to_us(&ap["step_time"]),
        "missed_deadlines": ap["missed_deadlines"],
        "overruns": ap["status"]["overruns"],
        "sensor_to_actuator": micros(link.stats().round_trip.summary()),
        "mean_command_lag_ticks": mean_lag,
        "node": ap["node"],
    })
}

/// The same lock-step exchange with the node's lock-step runtime on another thread and an
/// in-memory bus between them: the code path without the kernel's CAN stack, and the one
/// figure of this file that can be taken on a machine without vcan (thread wake-ups stand
/// in for process wake-ups).
fn lockstep_memory_threads() -> serde_json::Value {
    use auv_linux::runtime::{self, Limits};
    use auv_node::{Node, NodeConfig};
    let (node_end, sim_end) = auv_linux::memory::pair();
    let limits = Limits {
        max_steps: Some(OPTIONS.lockstep_exchanges),
        ..Limits::default()
    };
    let node_thread = std::thread::spawn(move || {
        let config = NodeConfig::new(10_000).expect("node config");
        let mut node = Node::new(auv_core::presets::remus100(), config).expect("node");
        let mut bus = node_end;
        runtime::lockstep::run(
            &mut node,
            &mut bus,
            &auv_linux::clock::MonotonicClock,
            &limits,
            &mut runtime::Persistence::new(None),
        )
        .expect("lock-step runtime")
    });
    let mut figures = lockstep_exchanges(sim_end, "memory".into());
    let report = node_thread.join().expect("node thread");
    figures["node_step_time"] = micros(report.step_time);
    figures
}

fn main() {
    // `cargo bench` passes --bench; anything else (cargo test's listing) does nothing.
    if !std::env::args().any(|a| a == "--bench") {
        return;
    }
    let place = std::env::var("AUV_HIL_WHERE").unwrap_or_else(|_| "native".to_owned());
    let memory = lockstep_memory_threads();
    println!(
        "lock-step over an in-memory bus, node on another thread ({place}):\n{}",
        serde_json::to_string_pretty(&memory).expect("JSON")
    );
    let Some(vcan) = hil::vcan("hil_bench") else {
        return;
    };
    println!("HIL benchmark on {} ({})", vcan.iface, vcan.place);
    let results = json!({
        "where": vcan.place,
        "iface": vcan.iface,
        "lockstep_memory_threads": memory,
        "lockstep_link_only": lockstep_link_only(&vcan),
        "lockstep_closed_loop": lockstep_closed_loop(&vcan),
        "realtime_100hz": realtime(&vcan, 100, OPTIONS.steps_100hz),
        "realtime_1khz": realtime(&vcan, 1000, OPTIONS.steps_1khz),
        // Again at the end: the first figure is taken right after the VM booted.
        "lockstep_link_only_again": lockstep_link_only(&vcan),
    });
    let text = serde_json::to_string_pretty(&results).expect("JSON");
    println!("{text}");
    fs::write(vcan.results.join("hil_bench.json"), &text).expect("write results");
}

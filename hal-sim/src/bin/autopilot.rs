//! `autopilot`: the host build of the firmware — `auv_node::Node` on a SocketCAN bus.
//!
//! ```text
//! cargo run -p auv-linux --bin autopilot -- --bus vcan0 --mode lockstep --rate 100 --preset remus100
//! ```
//!
//! Lock-step: steps once per simulator tick (its heartbeat closes each tick); run
//! `host-sim run <scenario> --bus vcan0` as the other end. Real time: steps on its own
//! fixed-rate timer. On exit (steps reached, idle, SIGTERM/SIGINT) it prints a summary —
//! counters and timing — on stdout, and as JSON to `--report` if given.
//!
//! `--params <file>`: the parameter store on a file (created when missing; 8 KiB, the flash
//! image of 4 STM32G474 pages). At start the stored table is applied over the preset; an
//! unreadable one is reported and the preset flies. A `ParamSet` that changes a value is
//! saved there after the next step that finds the vehicle disarmed.

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

use anyhow::{Context, Result, bail};
use auv_core::presets::Preset;
use auv_linux::can::SocketCanBus;
use auv_linux::clock::MonotonicClock;
use auv_linux::params::{ParamFile, SaveParams};
use auv_linux::runtime::{self, Limits, Persistence, Report};
use auv_node::{Node, NodeConfig};
use clap::{Parser, ValueEnum};

/// Timing mode.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum Mode {
    /// One step per simulator tick, as fast as the frames go (deterministic).
    Lockstep,
    /// The firmware's own fixed-rate timer on the wall clock.
    Realtime,
}

/// The AUV autopilot firmware (host build) on a CAN FD bus.
#[derive(Debug, Parser)]
#[command(name = "autopilot", version)]
struct Args {
    /// CAN interface (vcan0, can0).
    #[arg(long)]
    bus: String,
    /// Timing mode.
    #[arg(long, value_enum, default_value = "lockstep")]
    mode: Mode,
    /// Control rate \[Hz\]; the step is dt = 1/rate (the scenario's `control_rate`).
    #[arg(long, default_value_t = 100.0)]
    rate: f64,
    /// Vehicle preset: remus100, mun_explorer, generic_torpedo.
    #[arg(long, default_value = "remus100")]
    preset: String,
    /// Stop after this many steps.
    #[arg(long)]
    steps: Option<u32>,
    /// Lock-step: stop when no frame arrived for this many milliseconds.
    #[arg(long)]
    idle_exit_ms: Option<u64>,
    /// Send Status every N steps.
    #[arg(long, default_value_t = 1)]
    status_every: u32,
    /// Send the Heartbeat every N steps [default: 1 s worth of steps].
    #[arg(long)]
    heartbeat_every: Option<u32>,
    /// Latch LOOP_OVERRUN after this many consecutive overrun steps [default: 3]. A
    /// shared or emulated machine that stalls for a few periods (the HIL tests' TCG VM)
    /// needs more; on a vehicle computer keep the default.
    #[arg(long)]
    overrun_steps: Option<u32>,
    /// Also write the summary as JSON here.
    #[arg(long)]
    report: Option<PathBuf>,
    /// Keep the parameters in this file (a flash image; created when missing).
    #[arg(long)]
    params: Option<PathBuf>,
}

/// What the parameter file gave at start.
struct Boot {
    /// The store, to save to.
    file: Option<ParamFile>,
    /// JSON for the report.
    json: serde_json::Value,
}

/// The preset's configuration with the stored parameters of `--params` applied.
fn load_params(args: &Args, preset: &auv_core::Config) -> Result<(auv_core::Config, Boot)> {
    let Some(path) = &args.params else {
        return Ok((
            *preset,
            Boot {
                file: None,
                json: serde_json::Value::Null,
            },
        ));
    };
    let mut file = ParamFile::open(path).context("--params")?;
    let (config, json) = match file.load() {
        Ok(table) => {
            let (config, restored) = auv_core::params::restore(preset, &table.entries);
            eprintln!(
                "autopilot: parameters from {}: generation {}, {} applied, {} refused",
                path.display(),
                table.generation,
                restored.applied,
                restored.refused
            );
            let json = serde_json::json!({
                "file": path.display().to_string(), "generation": table.generation,
                "applied": restored.applied, "refused": restored.refused, "error": null,
            });
            (config, json)
        }
        Err(error) => {
            eprintln!(
                "autopilot: parameters in {} unreadable ({error}): flying the preset's",
                path.display()
            );
            let json = serde_json::json!({
                "file": path.display().to_string(), "generation": 0,
                "applied": 0, "refused": 0, "error": error.to_string(),
            });
            (*preset, json)
        }
    };
    Ok((
        config,
        Boot {
            file: Some(file),
            json,
        },
    ))
}

fn main() -> ExitCode {
    match run(&Args::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("autopilot: error: {error:#}");
            ExitCode::FAILURE
        }
    }
}

fn run(args: &Args) -> Result<()> {
    if !(args.rate.is_finite() && (1.0..=100_000.0).contains(&args.rate)) {
        bail!("--rate {} Hz: must be within 1..=100000", args.rate);
    }
    let period = 1.0 / args.rate;
    // Within 10 µs..=1 s after the range check above.
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let period_us = (period * 1e6).round() as u32;
    let config = Preset::from_name(&args.preset)
        .with_context(|| {
            let known: Vec<&str> = Preset::ALL.iter().map(|preset| preset.name()).collect();
            format!(
                "unknown preset `{}` (known: {})",
                args.preset,
                known.join(", ")
            )
        })?
        .config();
    let mut node_config = NodeConfig::new(period_us)
        .map_err(|e| anyhow::anyhow!("node configuration: {e}"))?
        .with_status_period(args.status_every)
        .map_err(|e| anyhow::anyhow!("--status-every: {e}"))?;
    if let Some(every) = args.heartbeat_every {
        node_config = node_config
            .with_heartbeat_period(every)
            .map_err(|e| anyhow::anyhow!("--heartbeat-every: {e}"))?;
    }
    if let Some(steps) = args.overrun_steps {
        node_config = node_config
            .with_overrun_ticks(steps)
            .map_err(|e| anyhow::anyhow!("--overrun-steps: {e}"))?;
    }
    let (config, mut boot) = load_params(args, &config)?;
    let mut node = Node::new(config, node_config)
        .map_err(|e| anyhow::anyhow!("preset {}: {e}", args.preset))?;
    let mut bus = SocketCanBus::open(&args.bus)?;

    let stop = Arc::new(AtomicBool::new(false));
    for signal in [signal_hook::consts::SIGTERM, signal_hook::consts::SIGINT] {
        signal_hook::flag::register(signal, Arc::clone(&stop)).context("install signal handler")?;
    }
    let limits = Limits {
        max_steps: args.steps,
        idle_timeout: args.idle_exit_ms.map(Duration::from_millis),
        stop,
    };
    eprintln!(
        "autopilot: node 1 on {} ({:?}, {} Hz, dt {} s, preset {})",
        args.bus,
        args.mode,
        args.rate,
        node.config().dt().get(),
        args.preset
    );
    let clock = MonotonicClock;
    let mut persist = Persistence::new(boot.file.as_mut().map(|file| file as &mut dyn SaveParams));
    let report = match args.mode {
        Mode::Lockstep => {
            runtime::lockstep::run(&mut node, &mut bus, &clock, &limits, &mut persist)
        }
        Mode::Realtime => {
            MonotonicClock::set_timer_slack(Duration::from_micros(1));
            let period = Duration::from_micros(u64::from(period_us));
            runtime::realtime::run(&mut node, &mut bus, &clock, period, &limits, &mut persist)
        }
    }
    .with_context(|| format!("on {}", args.bus))?;
    let adapter = bus.counters();
    print!("{}", summary_text(&report));
    println!(
        "adapter: received={} sent={} error_frames={} bus_off={} unsupported={} tx_full={}",
        adapter.received,
        adapter.sent,
        adapter.error_frames,
        adapter.bus_off,
        adapter.unsupported,
        adapter.tx_full
    );
    if let Some(path) = &args.report {
        let mut json = summary_json(args, &report, adapter);
        json["params"] = boot.json;
        json["params"]["saves"] = report.param_saves.into();
        json["params"]["save_errors"] = report.param_save_errors.into();
        std::fs::write(path, format!("{json:#}\n"))
            .with_context(|| format!("write {}", path.display()))?;
    }
    Ok(())
}

fn summary_text(report: &Report) -> String {
    let c = &report.counters;
    let l = &report.link;
    let mut text = format!(
        "autopilot: ended={:?} steps={} step_time[{}]\n",
        report.ended, report.steps, report.step_time
    );
    if let Some(lateness) = report.lateness {
        text.push_str(&format!(
            "realtime: lateness[{lateness}] missed_deadlines={}\n",
            report.missed_deadlines
        ));
    }
    text.push_str(&format!(
        "link: errors={} wrong_sequence={} repeated={} lost={} timeouts={} ignored={}\n",
        l.errors, l.wrong_sequence, l.repeated, l.lost, l.timeouts, l.ignored
    ));
    text.push_str(&format!(
        "node: stale_sensor={} stale_sync={} superseded={} refused_commands={} unsupported={} \
         not_for_us={} link_down={} tx_dropped={} steps_without_sensor={}\n",
        c.stale_sensor,
        c.stale_sync,
        c.superseded,
        c.refused_commands,
        c.unsupported,
        c.not_for_us,
        c.link_down,
        c.tx_dropped,
        c.steps_without_sensor
    ));
    text.push_str(&format!(
        "params: saves={} save_errors={}\n",
        report.param_saves, report.param_save_errors
    ));
    if let Some(status) = report.status {
        text.push_str(&format!(
            "status: tick={} mode={:?} faults={:#06x} overruns={}\n",
            status.tick, status.mode, status.faults, status.overruns
        ));
    }
    text
}

fn nanos(d: Duration) -> u64 {
    u64::try_from(d.as_nanos()).unwrap_or(u64::MAX)
}

fn summary_json(
    args: &Args,
    report: &Report,
    adapter: &auv_linux::can::AdapterCounters,
) -> serde_json::Value {
    let timing = |s: runtime::Summary| {
        serde_json::json!({
            "count": s.count,
            "p50_ns": nanos(s.p50),
            "p99_ns": nanos(s.p99),
            "max_ns": nanos(s.max),
        })
    };
    let c = &report.counters;
    let l = &report.link;
    serde_json::json!({
        "bus": args.bus,
        "mode": format!("{:?}", args.mode).to_lowercase(),
        "rate_hz": args.rate,
        "preset": args.preset,
        "ended": format!("{:?}", report.ended),
        "steps": report.steps,
        "step_time": timing(report.step_time),
        "lateness": report.lateness.map(timing),
        "missed_deadlines": report.missed_deadlines,
        "link": {
            "errors": l.errors, "wrong_sequence": l.wrong_sequence, "repeated": l.repeated,
            "lost": l.lost, "timeouts": l.timeouts, "ignored": l.ignored,
        },
        "node": {
            "stale_sensor": c.stale_sensor, "stale_sync": c.stale_sync,
            "superseded": c.superseded, "refused_commands": c.refused_commands,
            "unsupported": c.unsupported, "not_for_us": c.not_for_us,
            "link_down": c.link_down, "tx_dropped": c.tx_dropped,
            "steps_without_sensor": c.steps_without_sensor,
        },
        "adapter": {
            "received": adapter.received, "sent": adapter.sent,
            "error_frames": adapter.error_frames, "bus_off": adapter.bus_off,
            "unsupported": adapter.unsupported, "tx_full": adapter.tx_full,
        },
        "status": report.status.map(|s| serde_json::json!({
            "tick": s.tick, "mode": format!("{:?}", s.mode), "faults": s.faults,
            "overruns": s.overruns,
        })),
    })
}

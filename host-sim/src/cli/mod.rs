//! The `host-sim` command line: `run` a scenario, `list` the scenarios, `decode` a candump log,
//! `calibrate` a vehicle to sea trials, `design`: the seeds' design tables for a vehicle.
//!
//! Subcommands are one enum ([`Command`]) and the choice of flight computer is one flattened
//! argument group ([`LinkArgs`] → [`crate::link::Kind`]), so a bus option or a `decode`
//! subcommand is a variant and a field, not a new parser.

mod calibrate;
mod design;
mod list;
mod run;
mod sweep;

use crate::link::Kind;
use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

/// AUV plant simulator: flies a scenario with the autopilot and reports the manoeuvring figures.
#[derive(Debug, Parser)]
#[command(name = "host-sim", version, about, long_about = None)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a scenario: CSV log, plots (SVG, PNG), summary (table and JSON).
    Run(RunArgs),
    /// List the scenario files of a directory with their titles.
    List(ListArgs),
    /// Decode a `candump` log (`candump -L`, or the default format): each frame's message,
    /// counter and E2E verdict, then the totals.
    Decode(DecodeArgs),
    /// Fit vehicle parameters to a trial set's turning circles, check them on the runs not
    /// fitted, and write the calibrated vehicle file.
    Calibrate(CalibrateArgs),
    /// The seeds' design tables for a vehicle file or a coefficient-only description: the
    /// yaw model, J, η, Ω and the recommended heading gains (seed 000), Gv and Gh (seed 003),
    /// C, x_r/x_AC and the critical rudder (seed 002), the normalised turning model's figures.
    Design(DesignArgs),
    /// Fly a Monte Carlo campaign (`campaigns/*.toml`): every run in parallel, or one shard
    /// (`--shard i/N`); `sweep merge <dirs...>` joins shards. Writes the results table, the
    /// summary and the plots.
    Sweep(SweepArgs),
}

/// `host-sim sweep`.
#[derive(Debug, Clone, Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct SweepArgs {
    /// `merge`: join shard directories.
    #[command(subcommand)]
    pub command: Option<SweepCommand>,
    /// The campaign file.
    pub campaign: Option<PathBuf>,
    /// Output directory (default: `target/host-sim/campaigns/<campaign>`, a shard's in
    /// `shard-<i>-of-<N>/` under it).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Per-run files: `none`, `summary` (`runs/<i>.summary.json`) or `full` (also the CSV
    /// log of every tick, `runs/<i>.csv`).
    #[arg(long, value_enum, default_value = "summary")]
    pub log: crate::campaign::sweep::LogLevel,
    /// Only shard `i` of `N` (0-based): runs ⌊i·R/N⌋ .. ⌊(i+1)·R/N⌋.
    #[arg(long, value_name = "i/N")]
    pub shard: Option<String>,
    /// Worker threads (default: one per core).
    #[arg(long, short)]
    pub jobs: Option<usize>,
    /// Skip the plots.
    #[arg(long)]
    pub no_plots: bool,
    /// Print nothing but errors (and no progress bar).
    #[arg(long, short)]
    pub quiet: bool,
}

/// `host-sim sweep` subcommands.
#[derive(Debug, Clone, Subcommand)]
pub enum SweepCommand {
    /// Join the shard directories of one campaign into its table, summary and plots.
    Merge(MergeArgs),
}

/// `host-sim sweep merge`.
#[derive(Debug, Clone, Args)]
pub struct MergeArgs {
    /// The shard directories (each with its results.csv and summary.json).
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// Output directory (default: the campaign's).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Skip the plots.
    #[arg(long)]
    pub no_plots: bool,
}

/// `host-sim design`.
#[derive(Debug, Clone, Args)]
pub struct DesignArgs {
    /// A vehicle file (`host-sim/vehicles/*.toml`) or a coefficient-only description
    /// (`host-sim/vehicles/coefficients/*.toml`).
    pub vehicle: PathBuf,
    /// The autopilot preset whose tail flies a vehicle file (default: the one named like it).
    #[arg(long)]
    pub preset: Option<String>,
    /// Speed for a vehicle file, m/s (default: the preset's reference speed).
    #[arg(long)]
    pub speed: Option<f64>,
    /// A description whose `[horizontal_plane]` and `[measured]` sections are printed beside
    /// a vehicle file's linearised coefficients (e.g. seed 002's for REMUS 100).
    #[arg(long)]
    pub reference: Option<PathBuf>,
    /// Output directory for the JSON report and the figures (default:
    /// `target/host-sim/design/<file stem>`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Skip the normalised turning model's figures (seed 000 Figs 10, 13, 14).
    #[arg(long)]
    pub no_figures: bool,
    /// Write the recommended heading design (vehicle files only) as a heading file a
    /// scenario can fly (`heading_design = "<file>"`).
    #[arg(long)]
    pub heading_file: Option<PathBuf>,
    /// Which recommendation the heading file carries: `finite` (eqs 36-37 followed over
    /// Ω_n 1.5-20, as the presets) or `infinite` (eq 38 at Ω_n = 5).
    #[arg(long, default_value = "finite")]
    pub slew: String,
}

/// `host-sim calibrate`.
#[derive(Debug, Clone, Args)]
pub struct CalibrateArgs {
    /// The trial set (TOML: vehicle, runs, fit runs, parameters with bounds).
    pub trials: PathBuf,
    /// The calibrated vehicle file (default: the trial set's `output`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// The JSON report (default: `target/host-sim/calibrate/<trial set>.json`).
    #[arg(long)]
    pub report: Option<PathBuf>,
    /// Skip the cross-validation over every other choice of fit runs.
    #[arg(long)]
    pub no_cross_validation: bool,
}

/// `host-sim decode`.
#[derive(Debug, Clone, Args)]
pub struct DecodeArgs {
    /// The log file (`-` for standard input).
    pub log: PathBuf,
    /// Print only the totals.
    #[arg(long, short)]
    pub quiet: bool,
    /// Largest accepted counter step per stream.
    #[arg(long, default_value_t = 3)]
    pub max_delta: u8,
    /// A stream is stale after this long without an accepted frame \[ms\].
    #[arg(long, default_value_t = 1000)]
    pub timeout_ms: u32,
    /// Exit 0 even when the log had errors (a frame that failed a check, an error frame, a
    /// line that could not be read); without it such a log exits 1 after the totals.
    #[arg(long)]
    pub allow_errors: bool,
}

/// Which flight computer flies the scenario.
#[derive(Debug, Clone, Default, Args)]
pub struct LinkArgs {
    /// Fly the firmware node over a bus: a SocketCAN interface (`vcan0`, `can0`; start
    /// `autopilot --bus <iface> --mode <mode> --rate <control_rate> --preset <preset>` as the
    /// other end), `memory` (the node in this process behind an in-memory bus), or
    /// `qemu[:<elf>]` (the Cortex-M4 image under QEMU mps2-an386, built with `cargo xtask mcu
    /// build` unless an ELF is given).
    #[arg(long)]
    pub bus: Option<String>,
    /// `--bus qemu`: the image's transport (semihosting FIFOs, or UART0 on a socket).
    #[arg(long, value_enum, default_value = "semihosting", requires = "bus")]
    pub qemu_transport: QemuTransport,
    /// `--bus qemu`: the QEMU program (a path, or a name looked up on PATH).
    #[arg(long, default_value = "qemu-system-arm", requires = "bus")]
    pub qemu_program: std::ffi::OsString,
    /// Timing over a SocketCAN bus (only with `--bus`: in process there is no wall clock).
    #[arg(long, value_enum, default_value = "lockstep", requires = "bus")]
    pub mode: BusMode,
    /// Over SocketCAN: in lock-step, an exchange without an answer for this long fails the
    /// run; in real time, tick 0 waits this long for the autopilot's first Status
    /// [ms; default 2000].
    #[arg(long, requires = "bus")]
    pub bus_timeout_ms: Option<u64>,
    /// Real time over SocketCAN: exchanges in a row without an actuator frame before the
    /// autopilot counts as lost [default 3]. Raise it only where the host itself stalls
    /// (an emulated machine under load).
    #[arg(long, requires = "bus", value_parser = clap::value_parser!(u32).range(1..))]
    pub loss_ticks: Option<u32>,
}

/// The QEMU image's transport.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum QemuTransport {
    /// Semihosting reads and writes on two FIFOs (lock-step only; fast).
    #[default]
    Semihosting,
    /// The CMSDK UART (lock-step or real time; one byte per QEMU main-loop round trip).
    Uart,
}

/// Timing over a bus.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum BusMode {
    /// The simulator is the clock: deterministic, as fast as the frames go.
    #[default]
    Lockstep,
    /// Both ends on the wall clock.
    Realtime,
}

impl LinkArgs {
    /// The link these arguments choose (in-process unless a bus is named).
    pub fn kind(&self) -> Kind {
        let timing = match self.mode {
            BusMode::Lockstep => crate::link::Timing::Lockstep,
            BusMode::Realtime => crate::link::Timing::Realtime,
        };
        match self.bus.as_deref() {
            None => Kind::InProcess,
            Some("memory") => Kind::Memory,
            Some(qemu) if qemu == "qemu" || qemu.starts_with("qemu:") => {
                let elf = qemu.strip_prefix("qemu:").map(PathBuf::from);
                Kind::Qemu(crate::link::qemu::QemuOptions {
                    elf,
                    transport: match self.qemu_transport {
                        QemuTransport::Semihosting => crate::link::qemu::Transport::Semihosting,
                        QemuTransport::Uart => crate::link::qemu::Transport::Uart,
                    },
                    timing,
                    timeout: self.bus_timeout_ms.map_or(
                        crate::link::qemu::DEFAULT_TIMEOUT,
                        std::time::Duration::from_millis,
                    ),
                    qemu: self.qemu_program.clone(),
                    log: None,
                })
            }
            Some(iface) => Kind::Can {
                iface: iface.to_owned(),
                timing,
                timeout: self.bus_timeout_ms.map_or(
                    crate::link::can::DEFAULT_TIMEOUT,
                    std::time::Duration::from_millis,
                ),
                loss_ticks: self.loss_ticks,
            },
        }
    }
}

/// The scenario `host-sim run` flies when none is named: the REMUS 100 autopilot turning
/// from 0° to 45°.
pub const DEFAULT_SCENARIO: &str = "remus_heading_step";

/// `host-sim run`.
#[derive(Debug, Clone, Args)]
pub struct RunArgs {
    /// Scenario file, or the name of one in the crate's `scenarios/` directory
    /// (e.g. `remus_turning_circle`); without one, the autopilot's heading step.
    #[arg(default_value = DEFAULT_SCENARIO)]
    pub scenario: PathBuf,
    /// Output directory (default: `target/host-sim/<scenario name>`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Skip the plots.
    #[arg(long)]
    pub no_plots: bool,
    /// Print nothing but errors.
    #[arg(long, short)]
    pub quiet: bool,
    /// The flight computer.
    #[command(flatten)]
    pub link: LinkArgs,
    /// Override a value of the scenario (`environment.waves.seed=3`) or, after `vehicle.`,
    /// of its vehicle file (`vehicle.mass.mass=31.0`); repeatable.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Replay one run of a campaign file (with `--index`): its scenario and inputs.
    #[arg(long, requires = "index", conflicts_with = "scenario")]
    pub campaign: Option<PathBuf>,
    /// The run of `--campaign` to replay.
    #[arg(long, requires = "campaign")]
    pub index: Option<u64>,
    /// The logs written as the run goes (comma-separated or repeated): `csv` (every tick,
    /// `<name>.csv`), `mcap` (`<name>.mcap`: ROS 2 CDR messages for Foxglove and
    /// PlotJuggler, the bus frames of a bus run included), `mcap-json` (the same with JSON
    /// messages); docs/logs.md.
    #[arg(long, value_enum, value_delimiter = ',', default_value = "csv")]
    pub log: Vec<RunLog>,
    /// Also write every bus frame, as it crossed the bus, to `<name>.candump.log`
    /// (candump's log format, simulated time; docs/logs.md): needs `--bus`.
    #[arg(long, requires = "bus")]
    pub capture: bool,
}

/// A log `host-sim run` writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum RunLog {
    /// The CSV, one line per tick.
    Csv,
    /// MCAP, ROS 2 CDR messages with `ros2msg` schemas.
    Mcap,
    /// MCAP, JSON messages with JSON Schema.
    McapJson,
}

/// `host-sim list`.
#[derive(Debug, Clone, Args)]
pub struct ListArgs {
    /// Directory (default: the crate's `scenarios/`).
    pub dir: Option<PathBuf>,
}

/// The crate's own scenario directory.
pub fn scenario_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenarios")
}

/// Runs the command line.
pub fn main(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Run(args) => run::run(&args).map(|_| ()),
        Command::List(args) => list::list(&args),
        Command::Decode(args) => decode(&args),
        Command::Calibrate(args) => calibrate::run(&args),
        Command::Design(args) => design::run(&args),
        Command::Sweep(args) => sweep::run(&args),
    }
}

pub use run::{Outputs, resolve_scenario, run_scenario, run_scenario_reported};

/// The error of writing to standard output (a closed pipe among them: see
/// [`is_closed_pipe`]).
pub(crate) fn stdout_error(error: std::io::Error) -> anyhow::Error {
    anyhow::Error::new(error).context("writing to standard output")
}

/// True when `error` comes from writing to a pipe whose reader has gone (`host-sim list |
/// head -1`): the command then ends quietly, as `ls | head` does.
pub fn is_closed_pipe(error: &anyhow::Error) -> bool {
    error.chain().any(|cause| {
        cause
            .downcast_ref::<std::io::Error>()
            .is_some_and(|e| e.kind() == std::io::ErrorKind::BrokenPipe)
    })
}

fn decode(args: &DecodeArgs) -> anyhow::Result<()> {
    use anyhow::Context;
    let options = crate::decode::DecodeOptions {
        max_delta: args.max_delta,
        timeout_ms: args.timeout_ms,
    };
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    let summary = if args.log.as_os_str() == "-" {
        crate::decode::decode_log(std::io::stdin().lock(), &mut out, options, args.quiet)
            .context("decoding standard input")?
    } else {
        let file = std::fs::File::open(&args.log)
            .with_context(|| format!("cannot open {}", args.log.display()))?;
        crate::decode::decode_log(std::io::BufReader::new(file), &mut out, options, args.quiet)
            .with_context(|| format!("decoding {}", args.log.display()))?
    };
    if !summary.is_clean() && !args.allow_errors {
        anyhow::bail!(
            "the log had errors ({} failed a check, {} wrong sequence, {} repeated, {} error \
             frames, {} lines unparsed, {} too long); --allow-errors exits 0",
            summary.errors,
            summary.wrong_sequence,
            summary.repeated,
            summary.error_frames,
            summary.unparsed,
            summary.too_long
        );
    }
    Ok(())
}

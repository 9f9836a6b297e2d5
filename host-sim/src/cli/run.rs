//! `host-sim run`: scenario → run → log, plots, summary.
//!
//! A run's files (`<name>.csv`, `.summary.json`, `.svg`, `.png`, `.link.json`) are written
//! under hidden temporary names (`.<name>.tmp.*`) and take their names only when the whole
//! run succeeded. A run that fails, or that SIGINT/SIGTERM stops before its next tick,
//! removes the earlier run's set and keeps what it simulated, flushed, as
//! `<name>.partial.csv` beside `<name>.partial.summary.json` (`"partial": true`, the
//! reason, the ticks done); the command then exits 1. A second signal ends it at once.

use super::{RunArgs, scenario_dir};
use crate::analysis::{Summary, summarize};
use crate::link;
use crate::runner::{self, RunOptions, RunOutput};
use crate::scenario::Scenario;
use anyhow::Context;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// Files a run wrote.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Outputs {
    /// Output directory.
    pub dir: PathBuf,
    /// CSV log (`--log csv`).
    pub log: Option<PathBuf>,
    /// MCAP log (`--log mcap` or `mcap-json`).
    pub mcap: Option<PathBuf>,
    /// Summary JSON.
    pub summary: PathBuf,
    /// Plot files (SVG, PNG), if drawn.
    pub plots: Vec<PathBuf>,
    /// The candump capture of the bus frames (`--capture`).
    pub capture: Option<PathBuf>,
}

/// `path` itself if it exists, else `scenarios/<path>.toml` of the crate.
pub fn resolve_scenario(path: &Path) -> PathBuf {
    if path.exists() {
        return path.to_path_buf();
    }
    let named = scenario_dir().join(path).with_extension("toml");
    if named.exists() {
        named
    } else {
        path.to_path_buf()
    }
}

struct Watch<'a> {
    bar: ProgressBar,
    period: f64,
    log: Option<crate::log::Logs>,
    /// Records made (and given to the log).
    ticks: u32,
    /// Set by SIGINT/SIGTERM: the run stops before the next tick.
    stop: Option<&'a AtomicBool>,
}

impl runner::Observer for Watch<'_> {
    fn record(&mut self, record: &runner::Record) {
        self.ticks = self.ticks.saturating_add(1);
        if let Some(l) = &mut self.log {
            l.record(record);
        }
    }

    fn stopped(&mut self) -> bool {
        self.stop.is_some_and(|s| s.load(Ordering::Relaxed))
    }

    fn progress(&mut self, ticks: u32) {
        self.bar.set_position(u64::from(ticks));
        self.bar
            .set_message(format!("{:.0} s", f64::from(ticks) * self.period));
    }
}

/// The flight computer `scenario` is flown by on `kind`: with its on-board devices when it
/// has an `[onboard]` section, with its heading design when it has one.
fn open(
    scenario: &Scenario,
    kind: &link::Kind,
) -> Result<Box<dyn link::FlightComputer>, link::LinkError> {
    match &scenario.onboard {
        Some(onboard) => link::open_onboard(kind, scenario.preset, scenario.period, onboard.spec),
        None => link::open_configured(
            kind,
            scenario.preset,
            scenario.heading_design.as_ref().map(|(_, c)| *c),
            scenario.period,
        ),
    }
}

/// Runs a loaded scenario with the link of `kind`, showing a progress bar on a terminal
/// when `progress` is set and streaming the CSV log to `log` (written on a second thread
/// while the run goes on) when given.
pub fn run_scenario(
    scenario: &Scenario,
    kind: &link::Kind,
    progress: bool,
    log: Option<&Path>,
) -> anyhow::Result<(RunOutput, Summary)> {
    let mut computer = open(scenario, kind)?;
    let (out, summary, _) = run_scenario_reported(scenario, computer.as_mut(), progress, log)?;
    Ok((out, summary))
}

/// [`run_scenario`] with a flight computer already open; also what it reported at the end
/// ([`link::FlightComputer::finish`]). When the run fails, the log holds every tick that
/// was simulated, flushed, before the error is returned.
pub fn run_scenario_reported(
    scenario: &Scenario,
    computer: &mut dyn link::FlightComputer,
    progress: bool,
    log: Option<&Path>,
) -> anyhow::Result<(RunOutput, Summary, Option<link::FinishReport>)> {
    let logs = crate::log::LogFiles::csv(log);
    run_scenario_stoppable(scenario, computer, progress, &logs, None).map_err(|failed| failed.error)
}

/// A run that did not finish.
struct Failed {
    error: anyhow::Error,
    /// Ticks simulated (and logged) before it stopped.
    ticks: u32,
}

fn run_scenario_stoppable(
    scenario: &Scenario,
    computer: &mut dyn link::FlightComputer,
    progress: bool,
    logs: &crate::log::LogFiles,
    stop: Option<&AtomicBool>,
) -> Result<(RunOutput, Summary, Option<link::FinishReport>), Failed> {
    let failed = |error: anyhow::Error| Failed { error, ticks: 0 };
    let bar = if progress {
        let b = ProgressBar::with_draw_target(
            Some(u64::from(scenario.ticks)),
            ProgressDrawTarget::stderr(),
        );
        b.set_style(
            ProgressStyle::with_template(
                "{spinner} [{bar:40}] {percent:>3}% simulated {msg} ({elapsed})",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
        );
        b
    } else {
        ProgressBar::hidden()
    };
    let stream = crate::log::Logs::open(logs, computer).map_err(failed)?;
    let mut watch = Watch {
        bar,
        period: scenario.period,
        log: Some(stream),
        ticks: 0,
        stop,
    };
    let result = runner::run_observed(scenario, computer, RunOptions::default(), &mut watch)
        .with_context(|| format!("running {}", scenario.path.display()))
        .and_then(|out| {
            let finished = computer
                .finish()
                .with_context(|| format!("ending {}", scenario.path.display()))?;
            Ok((out, finished))
        });
    watch.bar.finish_and_clear();
    // The log is flushed whether the run finished or not: a failed run keeps every tick it
    // simulated.
    let flushed = watch.log.take().map_or(Ok(()), crate::log::Logs::finish);
    let ticks = watch.ticks;
    let (out, finished) = match (result, flushed) {
        (Ok(done), Ok(())) => done,
        (Err(error), _) | (Ok(_), Err(error)) => return Err(Failed { error, ticks }),
    };
    let summary = summarize(scenario, &out);
    Ok((out, summary, finished))
}

fn stem(path: &Path) -> String {
    path.file_stem().map_or_else(
        || "scenario".to_owned(),
        |s| s.to_string_lossy().into_owned(),
    )
}

/// The files of one run named `name` in `dir`: each is written under a temporary name and
/// renamed when the whole run succeeded, so the directory never holds a mixed set.
struct FileSet {
    dir: PathBuf,
    name: String,
}

/// The complete set's suffixes.
const COMPLETE: [&str; 7] = [
    "csv",
    "mcap",
    "candump.log",
    "summary.json",
    "svg",
    "png",
    "link.json",
];
/// The logs written while the run goes on: a stopped run keeps them as `partial.<suffix>`.
const LOGS: [&str; 3] = ["csv", "mcap", "candump.log"];
/// A stopped run's set.
const PARTIAL: [&str; 4] = [
    "partial.csv",
    "partial.mcap",
    "partial.candump.log",
    "partial.summary.json",
];

impl FileSet {
    /// The final file `<name>.<suffix>`.
    fn path(&self, suffix: &str) -> PathBuf {
        self.dir.join(format!("{}.{suffix}", self.name))
    }

    /// The temporary stem (`.<name>.tmp`): hidden, and never taken for a result.
    fn temp_stem(&self) -> String {
        format!(".{}.tmp", self.name)
    }

    /// The temporary file of `<name>.<suffix>`.
    fn temp(&self, suffix: &str) -> PathBuf {
        self.dir.join(format!("{}.{suffix}", self.temp_stem()))
    }

    fn remove(path: &Path) -> anyhow::Result<()> {
        match std::fs::remove_file(path) {
            Ok(()) => Ok(()),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
            Err(e) => {
                Err(anyhow::Error::new(e).context(format!("cannot remove {}", path.display())))
            }
        }
    }

    fn rename(from: &Path, to: &Path) -> anyhow::Result<()> {
        std::fs::rename(from, to)
            .with_context(|| format!("cannot rename {} to {}", from.display(), to.display()))
    }

    /// The run succeeded: each written temporary file takes its final name; the files of an
    /// earlier run this one did not write (plots under --no-plots, a partial set) go.
    fn commit(&self) -> anyhow::Result<()> {
        for suffix in COMPLETE {
            let temp = self.temp(suffix);
            if temp.exists() {
                Self::rename(&temp, &self.path(suffix))?;
            } else {
                Self::remove(&self.path(suffix))?;
            }
        }
        for suffix in PARTIAL {
            Self::remove(&self.path(suffix))?;
        }
        Ok(())
    }

    /// The run stopped after `ticks` of `total`: the earlier run's files go, the flushed
    /// logs of what was simulated become `<name>.partial.csv` (`.partial.candump.log`)
    /// beside `<name>.partial.summary.json`, which says why. Returns the partial logs.
    fn keep_partial(
        &self,
        scenario: &Scenario,
        ticks: u32,
        reason: &str,
    ) -> anyhow::Result<Vec<PathBuf>> {
        for suffix in COMPLETE.into_iter().chain(PARTIAL) {
            Self::remove(&self.path(suffix))?;
        }
        let mut logs = Vec::new();
        for suffix in LOGS {
            let temp_log = self.temp(suffix);
            if temp_log.exists() {
                let log = self.path(&format!("partial.{suffix}"));
                Self::rename(&temp_log, &log)?;
                logs.push(log);
            }
        }
        let name = |p: &PathBuf| p.file_name().map(|n| n.to_string_lossy().into_owned());
        for suffix in COMPLETE {
            Self::remove(&self.temp(suffix))?;
        }
        let summary = serde_json::json!({
            "partial": true,
            "reason": reason,
            "name": scenario.name,
            "scenario": scenario.path.display().to_string(),
            "vehicle": scenario.vehicle.name,
            "preset": scenario.preset.name(),
            "ticks_done": ticks,
            "ticks": scenario.ticks,
            "simulated_s": scenario.time(ticks),
            "duration_s": scenario.duration(),
            "log": logs.first().filter(|p| p.extension().is_some_and(|e| e == "csv")).and_then(name),
            "logs": logs.iter().filter_map(name).collect::<Vec<_>>(),
        });
        let path = self.path("partial.summary.json");
        std::fs::write(&path, format!("{summary:#}\n"))
            .with_context(|| format!("cannot write {}", path.display()))?;
        Ok(logs)
    }
}

/// SIGINT and SIGTERM set the returned flag (the run stops before its next tick and keeps
/// what it simulated); a second one ends the process at once, with status 130.
fn stop_on_signals() -> anyhow::Result<Arc<AtomicBool>> {
    let stop = Arc::new(AtomicBool::new(false));
    for signal in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        signal_hook::flag::register_conditional_shutdown(signal, 130, Arc::clone(&stop))
            .context("installing the signal handlers")?;
        signal_hook::flag::register(signal, Arc::clone(&stop))
            .context("installing the signal handlers")?;
    }
    Ok(stop)
}

/// The scenario `args` name, its `--set` overrides applied (checked key by key), or the
/// run of `--campaign` at `--index`; and the name of its output files.
fn load(args: &RunArgs) -> anyhow::Result<(Scenario, String)> {
    use crate::campaign::overrides::Override;
    let overrides: Vec<Override> = args
        .set
        .iter()
        .map(|s| Override::parse(s).map_err(|e| anyhow::anyhow!("--set {e}")))
        .collect::<anyhow::Result<_>>()?;
    if let (Some(file), Some(index)) = (&args.campaign, args.index) {
        let campaign = crate::campaign::Campaign::from_file(file)?;
        if index >= campaign.runs {
            anyhow::bail!(
                "--index {index}: {} has runs 0..{}",
                file.display(),
                campaign.runs
            );
        }
        for o in &overrides {
            campaign.sources.check_key(&o.key, &o.value, false)?;
        }
        let scenario = campaign.scenario_with(index, &overrides)?;
        return Ok((scenario, format!("{}_run{index}", campaign.stem())));
    }
    let path = resolve_scenario(&args.scenario);
    if overrides.is_empty() {
        return Ok((Scenario::from_file(&path)?, stem(&path)));
    }
    let sources = crate::campaign::sources::Sources::load(&path)?;
    for o in &overrides {
        sources.check_key(&o.key, &o.value, false)?;
    }
    Ok((sources.scenario(&overrides, &[])?, stem(&path)))
}

pub(super) fn run(args: &RunArgs) -> anyhow::Result<Outputs> {
    let (scenario, name) = load(args)?;
    for warning in &scenario.warnings {
        eprintln!("warning: {warning}");
    }
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("target").join("host-sim").join(&name));
    std::fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let files = FileSet {
        dir: dir.clone(),
        name: name.clone(),
    };
    let stop = stop_on_signals()?;
    let started = std::time::Instant::now();
    let mut kind = args.link.kind();
    if let link::Kind::Qemu(options) = &mut kind {
        // The image's defmt log, undecoded: `defmt-print -e <elf> < <name>.defmt`.
        options.log = Some(dir.join(format!("{name}.defmt")));
    }
    let mut computer = open(&scenario, &kind)?;
    let has = |l: super::RunLog| args.log.contains(&l);
    if has(super::RunLog::Mcap) && has(super::RunLog::McapJson) {
        anyhow::bail!("--log: mcap and mcap-json write the same file: choose one");
    }
    let encoding = if has(super::RunLog::Mcap) {
        Some(crate::log::mcap::Encoding::Cdr)
    } else {
        has(super::RunLog::McapJson).then_some(crate::log::mcap::Encoding::Json)
    };
    let logs = crate::log::LogFiles {
        csv: has(super::RunLog::Csv).then(|| files.temp("csv")),
        mcap: encoding.map(|e| (files.temp("mcap"), e)),
        capture: args
            .capture
            .then(|| (files.temp("candump.log"), interface(&kind))),
    };
    let ran = run_scenario_stoppable(
        &scenario,
        computer.as_mut(),
        !args.quiet,
        &logs,
        Some(&stop),
    );
    drop(computer);
    let (out, summary, finished) = match ran {
        Ok(done) => done,
        Err(Failed { error, ticks }) => {
            let reason = format!("{error:#}");
            let logs = files.keep_partial(&scenario, ticks, &reason)?;
            let kept: Vec<String> = logs.iter().map(|p| p.display().to_string()).collect();
            eprintln!(
                "stopped after {ticks} of {} ticks ({:.2} s of {} s simulated): kept in {} \
                 and its partial.summary.json",
                scenario.ticks,
                scenario.time(ticks),
                scenario.duration(),
                kept.join(", ")
            );
            return Err(error);
        }
    };
    let wall = started.elapsed().as_secs_f64();
    let log = logs.csv.is_some().then(|| files.path("csv"));
    let mcap = logs.mcap.is_some().then(|| files.path("mcap"));
    let json = files.path("summary.json");
    let capture = args.capture.then(|| files.path("candump.log"));
    let written = write_results(args, &scenario, &files, &out, &summary, finished.as_ref());
    if let Err(error) = written {
        let reason = format!("{error:#}");
        files.keep_partial(&scenario, scenario.ticks, &reason)?;
        return Err(error);
    }
    files.commit()?;
    let plots = if args.no_plots {
        Vec::new()
    } else {
        vec![files.path("svg"), files.path("png")]
    };
    if !args.quiet {
        let mut out = std::io::stdout().lock();
        let mut text = summary.table();
        for line in finished.iter().flat_map(|report| &report.lines) {
            text.push_str(line);
            text.push('\n');
        }
        text.push_str(&format!(
            "  {} ticks, {:.0} s simulated in {:.2} s wall with the log ({:.0}x real time)\n",
            scenario.ticks,
            scenario.duration(),
            wall,
            scenario.duration() / wall.max(1e-9)
        ));
        for p in log.iter().chain(&mcap) {
            text.push_str(&format!("  log {}\n", p.display()));
        }
        text.push_str(&format!("  summary {}\n", json.display()));
        if let Some(p) = &capture {
            text.push_str(&format!("  capture {}\n", p.display()));
        }
        for p in &plots {
            text.push_str(&format!("  plot {}\n", p.display()));
        }
        out.write_all(text.as_bytes())
            .and_then(|()| out.flush())
            .map_err(super::stdout_error)?;
    }
    Ok(Outputs {
        dir,
        log,
        mcap,
        summary: json,
        plots,
        capture,
    })
}

/// The interface name a capture's lines carry for `kind`.
fn interface(kind: &link::Kind) -> String {
    match kind {
        link::Kind::Can { iface, .. } => iface.clone(),
        link::Kind::Qemu(_) => "qemu".to_owned(),
        _ => "memory".to_owned(),
    }
}

/// The summary, the plots and the link's report, each under its temporary name.
fn write_results(
    args: &RunArgs,
    scenario: &Scenario,
    files: &FileSet,
    out: &RunOutput,
    summary: &Summary,
    finished: Option<&link::FinishReport>,
) -> anyhow::Result<()> {
    let json = files.temp("summary.json");
    crate::log::write_summary_json(summary, &json)
        .with_context(|| format!("cannot write {}", files.path("summary.json").display()))?;
    if !args.no_plots {
        let figure = crate::plot::Figure::of(scenario, &out.marks, summary);
        crate::plot::write(&out.records, &figure, &files.dir, &files.temp_stem())?;
    }
    if let Some(report) = finished {
        let path = files.temp("link.json");
        std::fs::write(&path, format!("{:#}\n", report.json))
            .with_context(|| format!("cannot write {}", files.path("link.json").display()))?;
    }
    Ok(())
}

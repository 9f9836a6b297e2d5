//! `host-sim sweep`: a campaign's runs in parallel (rayon, one process), or one shard of
//! them, and `sweep merge`: shards joined into the table one process would have written.
//!
//! A sweep's directory holds `results.csv` ([`super::table`]), `summary.json`
//! ([`super::summary`]) and, unless turned off, the plots ([`super::plot`]); with
//! `--log summary` every run's `runs/<index>.summary.json`, with `--log full` also its
//! `runs/<index>.csv`. The table and the summary are written under temporary names and
//! renamed when complete. Shard `i` of `N` runs the indices `⌊i·R/N⌋ .. ⌊(i+1)·R/N⌋`.

use super::Campaign;
use super::table::{self, Row, Table};
use crate::link::Kind;
use anyhow::{Context, bail};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// What each run writes.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum LogLevel {
    /// Nothing per run (the table has its figures).
    None,
    /// `runs/<index>.summary.json`.
    #[default]
    Summary,
    /// Also the CSV log of every tick, `runs/<index>.csv`.
    Full,
}

/// One shard of `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// 0-based index.
    pub index: u64,
    /// Number of shards.
    pub count: u64,
}

impl std::str::FromStr for Shard {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || format!("shard `{s}`: expected i/N with 0 <= i < N (e.g. 0/4)");
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let index: u64 = i.trim().parse().map_err(|_| bad())?;
        let count: u64 = n.trim().parse().map_err(|_| bad())?;
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Self { index, count })
    }
}

impl Shard {
    /// The run indices of this shard of `runs`.
    pub fn range(&self, runs: u64) -> std::ops::Range<u64> {
        let at = |i: u64| {
            let v = u128::from(runs) * u128::from(i) / u128::from(self.count);
            u64::try_from(v).unwrap_or(runs)
        };
        at(self.index)..at(self.index + 1)
    }
}

/// How to sweep.
#[derive(Debug, Clone)]
pub struct Options {
    /// Output directory.
    pub out: PathBuf,
    /// Per-run files.
    pub log: LogLevel,
    /// Worker threads (`None`: one per core).
    pub jobs: Option<usize>,
    /// Only this shard.
    pub shard: Option<Shard>,
    /// A progress bar on standard error.
    pub progress: bool,
    /// Draw the plots.
    pub plots: bool,
}

/// What a sweep or merge produced.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// The table.
    pub table: Table,
    /// The summary.
    pub summary: serde_json::Value,
    /// Where they are.
    pub dir: PathBuf,
}

/// The input column names of `campaign`'s table.
pub fn input_columns(campaign: &Campaign) -> Vec<String> {
    campaign
        .vary
        .iter()
        .map(|v| {
            if v.scale {
                format!("scale:{}", v.key)
            } else {
                v.key.clone()
            }
        })
        .collect()
}

fn failed_row(run: u64, inputs: Vec<String>, error: &str) -> Row {
    Row {
        run,
        inputs,
        status: "failed".to_owned(),
        faults: String::new(),
        mode: String::new(),
        warnings: 0,
        figures: Vec::new(),
        error: table::clean(error),
    }
}

/// Flies run `run` and makes its row; per-run files go to `runs` as `log` says.
pub fn run_one(campaign: &Campaign, run: u64, log: LogLevel, runs: &Path) -> Row {
    let inputs: Vec<String> = campaign
        .inputs(run)
        .iter()
        .map(|(_, v)| table::cell(v))
        .collect();
    let scenario = match campaign.scenario(run) {
        Ok(s) => s,
        Err(e) => return failed_row(run, inputs, &format!("input refused: {}", e.chain())),
    };
    // Streamed under a temporary name: an interrupted sweep leaves no `<run>.csv` that
    // looks whole.
    let temp_csv = runs.join(format!(".{run}.csv.tmp"));
    let log_path = (log == LogLevel::Full).then_some(temp_csv.as_path());
    let ran = crate::cli::run_scenario(&scenario, &Kind::InProcess, false, log_path);
    let (out, summary) = match ran {
        Ok(done) => done,
        Err(e) => {
            if log_path.is_some() {
                let _ = std::fs::rename(&temp_csv, runs.join(format!("{run}.partial.csv")));
            }
            return failed_row(run, inputs, &format!("{e:#}"));
        }
    };
    let mut error = String::new();
    if log_path.is_some() {
        let csv = runs.join(format!("{run}.csv"));
        if let Err(e) = std::fs::rename(&temp_csv, &csv) {
            error = table::clean(&format!("cannot write {}: {e}", csv.display()));
        }
    }
    if log != LogLevel::None {
        let path = runs.join(format!("{run}.summary.json"));
        let written = serde_json::to_string_pretty(&summary)
            .map_err(anyhow::Error::from)
            .and_then(|json| write_atomic(&path, &format!("{json}\n")));
        if let Err(e) = written {
            error = table::clean(&format!("{e:#}"));
        }
    }
    let last = out.records.last();
    Row {
        run,
        inputs,
        status: if error.is_empty() { "ok" } else { "failed" }.to_owned(),
        faults: format!("{:#06x}", last.map_or(0, |r| r.faults)),
        mode: last
            .map_or_else(|| "none".to_owned(), |r| format!("{:?}", r.mode))
            .to_lowercase(),
        warnings: summary.warnings.len(),
        figures: summary
            .figures
            .iter()
            .filter_map(|f| f.value.map(|v| (f.key.clone(), table::number(Some(v)))))
            .collect(),
        error,
    }
}

/// Writes `text` to `path` through a temporary file in the same directory, renamed at the
/// end: `path` is either the old file or the whole new one.
pub fn write_atomic(path: &Path, text: &str) -> anyhow::Result<()> {
    let name = path
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    let temp = path.with_file_name(format!(".{name}.tmp"));
    std::fs::write(&temp, text).with_context(|| format!("cannot write {}", temp.display()))?;
    std::fs::rename(&temp, path)
        .with_context(|| format!("cannot rename {} to {}", temp.display(), path.display()))
}

fn progress_bar(runs: u64, show: bool) -> ProgressBar {
    if !show {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(Some(runs), ProgressDrawTarget::stderr());
    bar.set_style(
        ProgressStyle::with_template(
            "{spinner} [{bar:40}] {pos}/{len} runs, {msg}, ETA {eta} ({elapsed})",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> "),
    );
    bar.set_message("0 failed");
    bar
}

/// Runs the campaign's runs (or a shard's) and writes the table, the summary and the plots.
///
/// # Errors
/// The thread pool, or an output that cannot be written (a failed run is a row, not an
/// error).
pub fn sweep(campaign: &Campaign, options: &Options) -> anyhow::Result<Outcome> {
    let range = options
        .shard
        .map_or(0..campaign.runs, |s| s.range(campaign.runs));
    let dir = &options.out;
    let runs_dir = dir.join("runs");
    let made = if options.log == LogLevel::None {
        std::fs::create_dir_all(dir)
    } else {
        std::fs::create_dir_all(&runs_dir)
    };
    made.with_context(|| format!("cannot create {}", runs_dir.display()))?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.jobs.unwrap_or(0))
        .build()
        .context("starting the worker threads")?;
    let bar = progress_bar(range.end - range.start, options.progress);
    let failed = AtomicU64::new(0);
    let rows: Vec<Row> = pool.install(|| {
        range
            .clone()
            .collect::<Vec<u64>>()
            .into_par_iter()
            .map(|run| {
                let row = run_one(campaign, run, options.log, &runs_dir);
                if row.failed() {
                    let n = failed.fetch_add(1, Ordering::Relaxed) + 1;
                    bar.set_message(format!("{n} failed"));
                }
                bar.inc(1);
                row
            })
            .collect()
    });
    bar.finish_and_clear();
    let table = Table::new(super::sweep::input_columns(campaign), rows);
    let shard = options.shard.map(|s| (s.index, s.count));
    write_outputs(campaign, &table, shard, dir, options.plots)
}

/// Writes a table, its summary and its plots into `dir`.
fn write_outputs(
    campaign: &Campaign,
    table: &Table,
    shard: Option<(u64, u64)>,
    dir: &Path,
    plots: bool,
) -> anyhow::Result<Outcome> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let summary = super::summary::summarize(campaign, table, shard);
    if plots {
        super::plot::write(campaign, table, dir)?;
    }
    write_atomic(&dir.join("results.csv"), &table.to_csv())?;
    write_atomic(&dir.join("summary.json"), &format!("{summary:#}\n"))?;
    Ok(Outcome {
        table: table.clone(),
        summary,
        dir: dir.to_path_buf(),
    })
}

/// One shard's directory, read back.
struct ShardDir {
    dir: PathBuf,
    shard: Shard,
    hash: String,
    campaign: PathBuf,
    table: Table,
}

fn read_shard(dir: &Path) -> anyhow::Result<ShardDir> {
    let path = dir.join("summary.json");
    let text = std::fs::read_to_string(&path)
        .with_context(|| format!("cannot read {}", path.display()))?;
    let summary: serde_json::Value =
        serde_json::from_str(&text).with_context(|| format!("{} is not JSON", path.display()))?;
    let field = |v: &serde_json::Value, name: &str| {
        v.as_u64()
            .with_context(|| format!("{}: no `{name}`", path.display()))
    };
    let shard = &summary["shard"];
    if shard.is_null() {
        bail!(
            "{} is not a shard's directory (its summary has no `shard`: a sweep without \
             --shard needs no merge)",
            dir.display()
        );
    }
    let shard = Shard {
        index: field(&shard["index"], "shard.index")?,
        count: field(&shard["count"], "shard.count")?,
    };
    let prov = &summary["provenance"];
    let text = |name: &str| {
        prov[name]
            .as_str()
            .map(str::to_owned)
            .with_context(|| format!("{}: no `provenance.{name}`", path.display()))
    };
    let csv_path = dir.join("results.csv");
    let csv = std::fs::read_to_string(&csv_path)
        .with_context(|| format!("cannot read {}", csv_path.display()))?;
    let table =
        Table::from_csv(&csv).map_err(|e| anyhow::anyhow!("{}: {e}", csv_path.display()))?;
    Ok(ShardDir {
        dir: dir.to_path_buf(),
        shard,
        hash: text("campaign_hash")?,
        campaign: PathBuf::from(text("campaign_file")?),
        table,
    })
}

/// Joins shard directories into the whole campaign's table and summary in `out` (default:
/// the campaign's directory). Refuses shards of different campaigns (their campaign hash),
/// of different shard counts, a shard twice or missing, or a campaign file changed since.
///
/// # Errors
/// Any of those, or an unreadable shard.
pub fn merge(dirs: &[PathBuf], out: Option<&Path>, plots: bool) -> anyhow::Result<Outcome> {
    let Some(first) = dirs.first() else {
        bail!("sweep merge: name the shard directories");
    };
    let shards: Vec<ShardDir> = dirs
        .iter()
        .map(|d| read_shard(d))
        .collect::<anyhow::Result<_>>()?;
    let head = shards
        .first()
        .with_context(|| format!("no shard in {}", first.display()))?;
    let campaign = Campaign::from_file(&head.campaign)
        .map_err(|e| anyhow::anyhow!("{}", e.chain()))
        .with_context(|| format!("the campaign of {}", head.dir.display()))?;
    if campaign.hash() != head.hash {
        bail!(
            "{}: the campaign, scenario or vehicle file changed since the shards were run \
             (campaign hash {} now, {} in the shards)",
            head.campaign.display(),
            campaign.hash(),
            head.hash
        );
    }
    let count = head.shard.count;
    let mut seen = vec![false; usize::try_from(count).unwrap_or(usize::MAX).min(1 << 20)];
    let mut rows = Vec::new();
    for s in &shards {
        if s.hash != head.hash {
            bail!(
                "{} is a shard of another campaign (hash {}) than {} ({})",
                s.dir.display(),
                s.hash,
                head.dir.display(),
                head.hash
            );
        }
        if s.shard.count != count {
            bail!(
                "{} is shard {}/{}, {} is of {count} shards",
                s.dir.display(),
                s.shard.index,
                s.shard.count,
                head.dir.display()
            );
        }
        let slot = usize::try_from(s.shard.index)
            .ok()
            .and_then(|i| seen.get_mut(i))
            .with_context(|| format!("{}: shard index out of range", s.dir.display()))?;
        if std::mem::replace(slot, true) {
            bail!("shard {}/{count} is given twice", s.shard.index);
        }
        let range = s.shard.range(campaign.runs);
        let runs: Vec<u64> = s.table.rows.iter().map(|r| r.run).collect();
        if runs != range.clone().collect::<Vec<_>>() {
            bail!(
                "{}: shard {}/{count} must hold runs {}..{}",
                s.dir.display(),
                s.shard.index,
                range.start,
                range.end
            );
        }
        if s.table.inputs != input_columns(&campaign) {
            bail!(
                "{}: its input columns are not the campaign's",
                s.dir.display()
            );
        }
        rows.extend(s.table.rows.iter().cloned());
    }
    let missing: Vec<usize> = (0..seen.len()).filter(|i| !seen[*i]).collect();
    if !missing.is_empty() {
        bail!("shards of {count} missing: {missing:?}");
    }
    let table = Table::new(input_columns(&campaign), rows);
    let dir = out.map_or_else(|| default_dir(&campaign), Path::to_path_buf);
    write_outputs(&campaign, &table, None, &dir, plots)
}

/// `target/host-sim/campaigns/<campaign stem>`.
pub fn default_dir(campaign: &Campaign) -> PathBuf {
    PathBuf::from("target")
        .join("host-sim")
        .join("campaigns")
        .join(campaign.stem())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shard_specs_outside_0_to_n_are_refused() {
        for bad in ["3/2", "0/0", "2/2", "a/2", "1", "-1/2", "1/2/3"] {
            let e = bad.parse::<Shard>().unwrap_err();
            assert!(e.contains("expected i/N"), "{bad}: {e}");
        }
        assert_eq!("1/4".parse(), Ok(Shard { index: 1, count: 4 }));
    }

    #[test]
    fn shards_cover_every_run_once_in_order() {
        for (runs, count) in [(10, 3), (3, 5), (1000, 7), (1, 1)] {
            let all: Vec<u64> = (0..count)
                .flat_map(|index| Shard { index, count }.range(runs))
                .collect();
            assert_eq!(all, (0..runs).collect::<Vec<_>>(), "{runs} runs / {count}");
        }
    }
}

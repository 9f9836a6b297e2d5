//! `host-sim sweep`: a campaign's runs in parallel, one shard of them, or `sweep merge`.

use super::{SweepArgs, SweepCommand};
use crate::campaign::Campaign;
use crate::campaign::sweep::{self, Options};
use anyhow::Context;
use std::io::Write;

fn load(path: &std::path::Path) -> anyhow::Result<Campaign> {
    Campaign::from_file(path).map_err(|e| anyhow::anyhow!("{}", e.chain()))
}

pub(super) fn run(args: &SweepArgs) -> anyhow::Result<()> {
    let started = std::time::Instant::now();
    let outcome = match &args.command {
        Some(SweepCommand::Merge(m)) => sweep::merge(&m.dirs, m.out.as_deref(), !m.no_plots)?,
        None => {
            let path = args
                .campaign
                .as_deref()
                .context("name a campaign file (or `sweep merge <dirs...>`)")?;
            let shard = args
                .shard
                .as_deref()
                .map(str::parse::<sweep::Shard>)
                .transpose()
                .map_err(|e| anyhow::anyhow!("--shard: {e}"))?;
            let campaign = load(path)?;
            let out = args.out.clone().unwrap_or_else(|| {
                let dir = sweep::default_dir(&campaign);
                match shard {
                    Some(s) => dir.join(format!("shard-{}-of-{}", s.index, s.count)),
                    None => dir,
                }
            });
            let options = Options {
                out,
                log: args.log,
                jobs: args.jobs,
                shard,
                progress: !args.quiet,
                plots: !args.no_plots,
            };
            sweep::sweep(&campaign, &options)?
        }
    };
    if !args.quiet {
        let wall = started.elapsed().as_secs_f64();
        let mut text = crate::campaign::summary::text(&outcome.summary);
        text.push_str(&format!(
            "  {} runs in {wall:.1} s wall\n  table {}\n  summary {}\n",
            outcome.table.rows.len(),
            outcome.dir.join("results.csv").display(),
            outcome.dir.join("summary.json").display()
        ));
        let mut out = std::io::stdout().lock();
        out.write_all(text.as_bytes())
            .and_then(|()| out.flush())
            .map_err(super::stdout_error)?;
    }
    Ok(())
}

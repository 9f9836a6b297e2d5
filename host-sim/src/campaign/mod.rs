//! Monte Carlo campaigns: one scenario flown many times with varied inputs.
//!
//! A campaign file (TOML, `campaigns/*.toml`; every key in `docs/campaigns.md`) names a base
//! scenario, fixed overrides (`[set]`), the varied inputs with their distributions or grids
//! (`[vary]`, [`vary`]), the number of runs and a campaign seed. Run `i`'s inputs follow from
//! (campaign seed, `i`) alone ([`Campaign::inputs`]), so `host-sim sweep` ([`sweep`]) can run
//! them on any number of threads or shards and `host-sim run --campaign c.toml --index i`
//! replays one exactly. Keys are the dotted paths of [`overrides`].

pub mod overrides;
pub mod plot;
pub mod sources;
pub mod summary;
pub mod sweep;
pub mod table;
pub mod vary;

use crate::input::{self, FileError};
use crate::scenario::Scenario;
use overrides::{Key, Override};
use serde::Deserialize;
use sha2::{Digest, Sha256};
use sources::Sources;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use toml::Value;
use vary::{Vary, VaryFile};

/// Runs a campaign may have at most.
pub const MAX_RUNS: u64 = 10_000_000;

/// The campaign file as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CampaignFile {
    /// Title (default: the scenario's).
    pub name: Option<String>,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// The base scenario: a path relative to the campaign file, or the name of one of the
    /// crate's scenarios.
    pub scenario: String,
    /// Number of runs (default: the grid's points).
    pub runs: Option<u64>,
    /// The campaign seed.
    pub seed: u64,
    /// Fixed overrides of the base scenario and vehicle, by key.
    #[serde(default)]
    pub set: BTreeMap<String, Value>,
    /// Varied inputs, by key.
    #[serde(default)]
    pub vary: BTreeMap<String, VaryFile>,
    /// The figures plotted (default: all); the worst runs are ranked by the first.
    #[serde(default)]
    pub figures: Vec<String>,
    /// How the worst runs are ranked.
    #[serde(default)]
    pub worst: WorstFile,
}

/// `worst = { figure = "...", lowest = false, count = 10 }`.
#[derive(Clone, Debug, Deserialize, PartialEq, Eq)]
#[serde(deny_unknown_fields)]
pub struct WorstFile {
    /// The figure (default: the first of `figures`, else the first the runs report).
    pub figure: Option<String>,
    /// The lowest values are the worst (default: the highest).
    #[serde(default)]
    pub lowest: bool,
    /// How many are named.
    #[serde(default = "ten")]
    pub count: usize,
}

impl Default for WorstFile {
    fn default() -> Self {
        Self {
            figure: None,
            lowest: false,
            count: ten(),
        }
    }
}

fn ten() -> usize {
    10
}

/// A checked campaign.
#[derive(Clone, Debug)]
pub struct Campaign {
    /// The campaign file.
    pub path: PathBuf,
    /// Its text.
    pub text: String,
    /// Title.
    pub name: String,
    /// Free text.
    pub description: String,
    /// The base scenario and vehicle.
    pub sources: Sources,
    /// Runs.
    pub runs: u64,
    /// The campaign seed.
    pub seed: u64,
    /// Fixed overrides.
    pub set: Vec<Override>,
    /// Varied inputs, in key order.
    pub vary: Vec<Vary>,
    /// Key figures.
    pub figures: Vec<String>,
    /// Worst-run ranking.
    pub worst: WorstFile,
}

impl Campaign {
    /// Reads and checks a campaign file: the distributions, the keys, and the base scenario
    /// with the fixed overrides and with run 0's inputs.
    ///
    /// # Errors
    /// A [`FileError`] naming the campaign file and the field (or the scenario's error).
    pub fn from_file(path: &Path) -> Result<Self, FileError> {
        let text = input::read(path)?;
        // Absolute, so that a merge run elsewhere finds it (the summary names it).
        let path = &std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
        let file = path.display().to_string();
        let raw: CampaignFile = input::parse(&text, &file)?;
        let c = input::Checker::new(&file);
        let base = path.parent().unwrap_or_else(|| Path::new("."));
        let mut scenario_path = base.join(&raw.scenario);
        if !scenario_path.exists() {
            scenario_path = crate::cli::resolve_scenario(Path::new(&raw.scenario));
        }
        let sources = Sources::load(&scenario_path).map_err(|source| FileError::Named {
            file: file.clone(),
            field: "scenario".to_owned(),
            source: Box::new(source),
        })?;
        let mut set = Vec::with_capacity(raw.set.len());
        for (key, value) in raw.set {
            let k = Key::parse(&key).map_err(|e| c.invalid(&format!("set.{key}"), e.problem))?;
            set.push(Override { key: k, value });
        }
        let mut vary = Vec::with_capacity(raw.vary.len());
        for (key, v) in raw.vary {
            Key::parse(&key).map_err(|e| c.invalid(&format!("vary.{key}"), e.problem))?;
            vary.push(Vary::check(&key, v).map_err(|p| c.invalid(&format!("vary.{key}"), p))?);
        }
        let has_grid = vary.iter().any(|v| matches!(v.dist, vary::Dist::Grid(_)));
        let runs = match raw.runs {
            Some(n) => n,
            None if has_grid => vary::grid_points(&vary),
            None => return Err(c.invalid("runs", "required (there is no grid to count)")),
        };
        if runs == 0 || runs > MAX_RUNS {
            return Err(c.invalid("runs", format!("must be 1 ..= {MAX_RUNS}, got {runs}")));
        }
        if raw.worst.count == 0 {
            return Err(c.invalid("worst.count", "must be at least 1"));
        }
        let campaign = Self {
            path: path.to_path_buf(),
            text,
            name: raw.name.unwrap_or_default(),
            description: raw.description,
            sources,
            runs,
            seed: raw.seed,
            set,
            vary,
            figures: raw.figures,
            worst: raw.worst,
        };
        // Every key must be one the scenario and vehicle schemas know.
        let named = |field: String| {
            let file = file.clone();
            move |source| FileError::Named {
                file,
                field,
                source: Box::new(source),
            }
        };
        for o in &campaign.set {
            let field = format!("set.{}", o.key.text);
            (campaign.sources)
                .check_key(&o.key, &o.value, false)
                .map_err(named(field))?;
        }
        for (v, (key, value)) in campaign.vary.iter().zip(campaign.inputs(0)) {
            let k = Key::parse(&key).map_err(|e| c.invalid(&format!("vary.{key}"), e.problem))?;
            (campaign.sources)
                .check_key(&k, &value, v.scale)
                .map_err(named(format!("vary.{key}")))?;
        }
        let first = campaign.scenario(0).map_err(|source| FileError::Named {
            file: file.clone(),
            field: "vary (run 0)".to_owned(),
            source: Box::new(source),
        })?;
        Ok(Self {
            name: if campaign.name.is_empty() {
                first.name
            } else {
                campaign.name.clone()
            },
            ..campaign
        })
    }

    /// The file's stem (output names).
    pub fn stem(&self) -> String {
        self.path.file_stem().map_or_else(
            || "campaign".to_owned(),
            |s| s.to_string_lossy().into_owned(),
        )
    }

    /// Run `run`'s varied inputs, in key order.
    pub fn inputs(&self, run: u64) -> Vec<(String, Value)> {
        let grid = vary::grid_indices(&self.vary, run);
        self.vary
            .iter()
            .zip(grid)
            .map(|(v, g)| (v.key.clone(), v.draw(self.seed, run, g)))
            .collect()
    }

    /// Run `run`'s scenario: the base, the fixed overrides, then the run's inputs.
    ///
    /// # Errors
    /// An input the scenario or vehicle refuses (the error names the key).
    pub fn scenario(&self, run: u64) -> Result<Scenario, FileError> {
        self.scenario_with(run, &[])
    }

    /// [`Campaign::scenario`] with `extra` overrides applied last (`run --set`).
    ///
    /// # Errors
    /// As [`Campaign::scenario`].
    pub fn scenario_with(&self, run: u64, extra: &[Override]) -> Result<Scenario, FileError> {
        let mut overrides = self.set.clone();
        let mut scaled = Vec::new();
        for (v, (key, value)) in self.vary.iter().zip(self.inputs(run)) {
            let k = Key::parse(&key).map_err(|e| self.invalid(&key, e.problem))?;
            if v.scale {
                scaled.push((k, value));
            } else {
                overrides.push(Override { key: k, value });
            }
        }
        overrides.extend_from_slice(extra);
        self.sources.scenario(&overrides, &scaled)
    }

    fn invalid(&self, key: &str, problem: String) -> FileError {
        FileError::Invalid {
            file: self.path.display().to_string(),
            field: format!("vary.{key}"),
            problem,
        }
    }

    /// SHA-256 of the campaign, scenario and vehicle files' texts (hex): shards of one
    /// campaign carry the same.
    pub fn hash(&self) -> String {
        let mut h = Sha256::new();
        for text in [
            &self.text,
            &self.sources.scenario_text,
            &self.sources.vehicle_text,
        ] {
            h.update((text.len() as u64).to_le_bytes());
            h.update(text.as_bytes());
        }
        hex(&h.finalize())
    }
}

/// Lower-case hex of `bytes`.
pub fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// SHA-256 of `text`, hex.
pub fn sha256(text: &str) -> String {
    hex(&Sha256::digest(text.as_bytes()))
}

/// The git commit of the checkout the crate was built from (`git rev-parse HEAD` there, at
/// run time), with `-dirty` when it has changes; `unknown` outside a checkout.
pub fn git_commit() -> String {
    let dir = env!("CARGO_MANIFEST_DIR");
    let git = |args: &[&str]| {
        std::process::Command::new("git")
            .arg("-C")
            .arg(dir)
            .args(args)
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_owned())
    };
    match git(&["rev-parse", "HEAD"]) {
        Some(commit) if !commit.is_empty() => {
            let dirty = git(&["status", "--porcelain", "--untracked-files=no"])
                .is_some_and(|s| !s.is_empty());
            if dirty {
                format!("{commit}-dirty")
            } else {
                commit
            }
        }
        _ => "unknown".to_owned(),
    }
}

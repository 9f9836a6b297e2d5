//! `cargo xtask mutants`: mutation testing of the flight code with cargo-mutants.
//!
//! cargo-mutants changes one expression of the code at a time (a `<` to `<=`, a function
//! body to a constant, ...) and runs the tests of the package: a mutant that no test notices
//! ("missed") is behaviour the tests do not pin. The configuration is `.cargo/mutants.toml`;
//! every mutant excluded there is listed with the reason it is equivalent to the original.
//!
//! - `cargo xtask mutants` (the `mutants` stage of `ci`): the mutants on the lines of the
//!   flight code (auv-bus, protocol, auv-frame-stream, auv-core, auv-node, auv-board-support,
//!   auv-drivers)
//!   changed since the recorded base (`.cargo/mutants-base`, the commit up to which
//!   the mutants were tested), so a change that adds untested behaviour fails CI;
//! - `cargo xtask mutants --all`: every mutant of the flight crates (hours on two cores);
//!   writes the score to [`SCORE_FILE`] and records the current commit as the new base;
//! - `cargo xtask mutants --package NAME`: one flight crate (writes its row of the score);
//! - `cargo xtask mutants --host`: the manoeuvre figures of host-sim (`src/manoeuvre/`,
//!   `src/analysis.rs`);
//! - `cargo xtask mutants --file PATH...`: only those files (the score file is not touched).
//!
//! Mutants run one at a time (`--jobs 1`: the machines have two cores and cargo already
//! builds on both), in a copy of the tree, building into `target/mutants` (profile
//! `mutants`, no debug info) so that the dependencies are built once per machine.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use anyhow::{Context, Result, bail};
use xshell::cmd;

use crate::process;
use crate::repo::Repo;

/// The pinned cargo-mutants, installed into `target/tools` by `cargo xtask setup`.
pub const CARGO_MUTANTS_VERSION: &str = "27.1.0";

/// The flight code: package and source directory.
const FLIGHT: &[(&str, &str)] = &[
    ("auv-bus", "protocol/bus/src"),
    ("protocol", "protocol/src"),
    ("auv-frame-stream", "protocol/stream/src"),
    ("auv-core", "firmware/core/src"),
    ("auv-node", "firmware/node/src"),
    ("auv-board-support", "firmware/board-support/src"),
    ("auv-drivers", "firmware/drivers/src"),
    ("auv-params-store", "firmware/params-store/src"),
];

/// The host code whose figures a user trusts: host-sim, its manoeuvre figures.
const HOST: &[(&str, &str)] = &[("host-sim", "host-sim/src")];

/// The files of the manoeuvre figures (each kind's module and the run summary).
const HOST_FILES: &[&str] = &["host-sim/src/manoeuvre/**", "host-sim/src/analysis.rs"];

/// The commit up to which the flight code's mutants were tested (the last full run, or a
/// change whose mutants were all tested): CI tests the mutants of the lines changed since.
const BASE_FILE: &str = ".cargo/mutants-base";

/// The score of the last run over whole packages (`--all`, `--host`), quoted by the README.
pub const SCORE_FILE: &str = "docs/mutation-score.md";

/// Mutants on changed lines that the CI stage accepts to run (about 40 s each on two
/// shared cores: 25 mutants stay within 20 minutes). More means a large change: run
/// `cargo xtask mutants --all`, which records a new base.
const CI_MUTANT_BUDGET: usize = 25;

/// Under the CI stage (no baseline run to time), a test run that takes longer than this under
/// a mutant is a timeout (an infinite loop). The other runs time the unmutated tests first and
/// let cargo-mutants set the timeout from that (five times the baseline, at least 20 s): an
/// auv-core mutant that loops then costs 20 s instead of 300.
const CI_TIMEOUT_SECONDS: &str = "300";

/// The property tests' seed under the mutants (any fixed value: the same cases each run).
const PROPTEST_SEED: &str = "20261224";

/// The command line.
pub const USAGE: &str = "cargo xtask mutants [--all | --package NAME | --host | --file PATH...]";

/// What to mutate.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Scope {
    /// The flight code's lines changed since the recorded base (the CI stage).
    Diff,
    /// Every flight crate; writes the score and the new base.
    All,
    /// host-sim's manoeuvre figures; writes its score.
    Host,
    /// One flight crate; writes its score.
    Package(String),
    /// These files of the flight code or host-sim.
    Files(Vec<String>),
}

impl Scope {
    /// From the command-line arguments after `mutants`.
    pub fn parse(args: &[&str]) -> Result<Self> {
        match args {
            [] => Ok(Self::Diff),
            ["--all"] => Ok(Self::All),
            ["--host"] => Ok(Self::Host),
            ["--package", package] => FLIGHT
                .iter()
                .any(|(name, _)| name == package)
                .then(|| Self::Package((*package).to_owned()))
                .with_context(|| format!("{package} is not a flight crate")),
            ["--file", files @ ..] if !files.is_empty() => Ok(Self::Files(
                files.iter().map(|file| (*file).to_owned()).collect(),
            )),
            _ => bail!("usage: {USAGE}"),
        }
    }
}

/// How the mutants of one run ended (cargo-mutants' `*.txt` lists).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
struct Score {
    caught: usize,
    missed: usize,
    unviable: usize,
    timeouts: usize,
    excluded: usize,
}

/// The CI stage: the mutants of the flight code changed since the recorded base.
pub fn ci(repo: &Repo) -> Result<()> {
    run(repo, &Scope::Diff)
}

/// Runs cargo-mutants on `scope`; fails when a mutant is missed.
pub fn run(repo: &Repo, scope: &Scope) -> Result<()> {
    let tool = find(repo)?;
    let mut missed = 0;
    match scope {
        Scope::Diff => {
            if let Some(diff) = changed_flight_code(repo)? {
                missed += run_one(repo, &tool, FLIGHT, &Selection::Diff(diff))?.missed;
            }
        }
        Scope::All => {
            for flight in FLIGHT {
                let package = core::slice::from_ref(flight);
                missed += run_one(repo, &tool, package, &Selection::Whole)?.missed;
            }
        }
        Scope::Package(name) => {
            let package: Vec<_> = FLIGHT.iter().filter(|(n, _)| n == name).copied().collect();
            missed += run_one(repo, &tool, &package, &Selection::Whole)?.missed;
        }
        Scope::Host => missed += run_one(repo, &tool, HOST, &Selection::Host)?.missed,
        Scope::Files(files) => {
            let selection = Selection::Files(files.clone());
            missed += run_one(repo, &tool, &owners(files)?, &selection)?.missed;
        }
    }
    if missed > 0 {
        bail!(
            "{missed} mutants survived (no test failed; listed above): kill each with a test \
             of the behaviour, or exclude it in .cargo/mutants.toml with the reason it is \
             equivalent"
        );
    }
    if *scope == Scope::All {
        record_base(repo)?;
    }
    Ok(())
}

/// Which mutants of the packages one cargo-mutants run takes.
enum Selection {
    /// Those on the lines of this diff.
    Diff(PathBuf),
    /// All of them.
    Whole,
    /// Those of host-sim's manoeuvre figures.
    Host,
    /// Those of these files.
    Files(Vec<String>),
}

/// One cargo-mutants run over `packages`; prints the survivors; writes the score of a whole
/// crate (or of host-sim's manoeuvre figures).
fn run_one(
    repo: &Repo,
    tool: &Path,
    packages: &[(&str, &str)],
    selection: &Selection,
) -> Result<Score> {
    let started = Instant::now();
    // The commit the mutants are made from (the tree is copied now; HEAD may move meanwhile).
    let commit = head(repo)?;
    let (name, whole) = match selection {
        Selection::Diff(_) => ("diff".to_owned(), false),
        Selection::Whole => (packages_of(packages).join("+"), true),
        Selection::Host => ("host".to_owned(), true),
        Selection::Files(_) => ("files".to_owned(), false),
    };
    let output = repo.target_dir()?.join("mutants-out").join(&name);
    let mut arguments: Vec<String> = Vec::new();
    for (package, _) in packages {
        arguments.extend(["--package".to_owned(), (*package).to_owned()]);
    }
    match selection {
        Selection::Diff(diff) => {
            arguments.extend(["--in-diff".to_owned(), diff.display().to_string()]);
        }
        Selection::Whole => {}
        Selection::Host => {
            for file in HOST_FILES {
                arguments.extend(["--file".to_owned(), (*file).to_owned()]);
            }
        }
        Selection::Files(files) => {
            for file in files {
                arguments.extend(["--file".to_owned(), file.clone()]);
            }
        }
    }
    let listed = list(repo, tool, &arguments, true)?;
    println!("mutants: {name}: {listed} mutants to test");
    if listed == 0 {
        return Ok(Score::default());
    }
    if matches!(selection, Selection::Diff(_)) && listed > CI_MUTANT_BUDGET {
        bail!(
            "{listed} mutants on the flight code changed since the base in {BASE_FILE} \
             (more than the CI budget of {CI_MUTANT_BUDGET}): run `cargo xtask mutants --all`, \
             which tests every mutant and records a new base"
        );
    }
    // The CI stage runs after the test stage: the unmutated tree is known to pass.
    let baseline: &[&str] = if matches!(selection, Selection::Diff(_)) {
        &["--baseline", "skip", "--timeout", CI_TIMEOUT_SECONDS]
    } else {
        &[]
    };
    let tests = test_arguments(packages);
    std::fs::create_dir_all(&output).with_context(|| format!("create {}", output.display()))?;
    let run_arguments = arguments.clone();
    let sh = repo.shell()?;
    let _target = sh.push_env("CARGO_TARGET_DIR", repo.target_dir()?);
    // Every mutant's property tests draw the cases the baseline drew (and passed), and a
    // failure is not saved into the scratch tree: a saved case that the unmutated code also
    // fails would make every later mutant "caught" by that one test.
    let _seed = sh.push_env("PROPTEST_RNG_SEED", PROPTEST_SEED);
    let _persistence = sh.push_env("PROPTEST_DISABLE_FAILURE_PERSISTENCE", "1");
    // The outcome is read from cargo-mutants' lists, not its exit status (which is non-zero
    // for missed mutants and timeouts alike).
    cmd!(
        sh,
        "{tool} mutants {run_arguments...} {baseline...} {tests...} --jobs 1 --output {output}"
    )
    .ignore_status()
    .run()
    .context("run cargo-mutants")?;
    let lists = output.join("mutants.out");
    let mut score = read_score(&lists);
    if score.caught + score.missed + score.unviable + score.timeouts == 0 {
        bail!(
            "cargo-mutants tested nothing; its log is in {}",
            lists.display()
        );
    }
    if whole {
        // A run stopped part-way (interrupted, killed) leaves lists of what it got to: that is
        // no score of the whole crate.
        complete(&score, listed).with_context(|| {
            format!(
                "no score written for {name}; its lists are in {}",
                lists.display()
            )
        })?;
        score.excluded = list(repo, tool, &arguments, false)?.saturating_sub(listed);
    }
    let elapsed = started.elapsed();
    println!(
        "mutants: {name}: {} caught, {} missed, {} unviable, {} timeouts, {} excluded in {}",
        score.caught,
        score.missed,
        score.unviable,
        score.timeouts,
        score.excluded,
        process::seconds(elapsed)
    );
    if score.missed > 0 {
        let missed = std::fs::read_to_string(lists.join("missed.txt")).unwrap_or_default();
        println!("mutants: {name}: survivors:\n{missed}");
    }
    if whole {
        let row = match selection {
            Selection::Host => "host-sim (manoeuvre figures)".to_owned(),
            _ => name,
        };
        write_score(repo, &row, &score, elapsed.as_secs(), &commit)?;
    }
    Ok(score)
}

/// The tests each mutant of `packages` runs.
///
/// The flight crates: their unit and integration tests, not the doctests (examples of use,
/// compiled one by one: slow, and they check no behaviour the tests do not) nor the benches.
/// host-sim: its unit tests only, built alone (`--lib` on every cargo command): the manoeuvre
/// figures are pinned by tests on synthetic runs with hand-computed answers, so a mutant that
/// only a whole-scenario check (a range around published data) notices counts as missed. That
/// also takes a host-sim mutant from 50-75 s (thirty test binaries linked, the validation
/// scenarios flown) to about 10 s.
fn test_arguments(packages: &[(&str, &str)]) -> &'static [&'static str] {
    let host = |name: &str| HOST.iter().any(|(host, _)| *host == name);
    if !packages.is_empty() && packages.iter().all(|(name, _)| host(name)) {
        &["--cargo-arg=--lib"]
    } else {
        &["--cargo-test-arg=--tests"]
    }
}

/// The cached cargo-mutants, if it is the pinned version.
pub fn find(repo: &Repo) -> Result<PathBuf> {
    let path = path(repo);
    if !is_current(&path) {
        bail!("cargo-mutants {CARGO_MUTANTS_VERSION} is not installed: run `cargo xtask setup`");
    }
    Ok(path)
}

/// `target/tools/bin/cargo-mutants`.
pub fn path(repo: &Repo) -> PathBuf {
    repo.tools_dir().join("bin").join("cargo-mutants")
}

/// True when `path` runs and reports the pinned version.
pub fn is_current(path: &Path) -> bool {
    Command::new(path)
        .args(["mutants", "--version"])
        .output()
        .map(|output| {
            String::from_utf8_lossy(&output.stdout).trim()
                == format!("cargo-mutants {CARGO_MUTANTS_VERSION}")
        })
        .unwrap_or(false)
}

/// Writes the flight code's diff since the merge base with the recorded base to a file;
/// `None` when no flight source changed.
fn changed_flight_code(repo: &Repo) -> Result<Option<PathBuf>> {
    let base_file = repo.root().join(BASE_FILE);
    let base = std::fs::read_to_string(&base_file)
        .with_context(|| format!("read {}", base_file.display()))?;
    let base = base
        .lines()
        .map(str::trim)
        .find(|line| !line.is_empty() && !line.starts_with('#'))
        .with_context(|| format!("{BASE_FILE} names no commit"))?
        .to_owned();
    let sh = repo.shell()?;
    let merge_base = cmd!(sh, "git merge-base HEAD {base}")
        .read()
        .with_context(|| {
            format!("the base {base} of {BASE_FILE} is not in this clone's history")
        })?;
    // The whole tree with rename detection, then the flight files: a file moved unchanged
    // into a flight crate has no changed line (a path-limited diff would see it as new).
    let whole = cmd!(sh, "git diff --find-renames {merge_base}").read()?;
    let diff = flight_files(&whole);
    println!(
        "mutants: flight code changed since {merge_base} (base {base}): {} diff lines",
        diff.lines().count()
    );
    if diff.trim().is_empty() {
        println!("mutants: no flight code changed since the last full run");
        return Ok(None);
    }
    let path = repo.target_dir()?.join("mutants-out").join("flight.diff");
    std::fs::create_dir_all(path.parent().context("diff path has a parent")?)?;
    std::fs::write(&path, format!("{diff}\n"))
        .with_context(|| format!("write {}", path.display()))?;
    Ok(Some(path))
}

/// The parts of a `git diff` that change lines of flight code: each file's section whose new
/// path is in a flight crate and which has a hunk (a pure rename has none).
fn flight_files(diff: &str) -> String {
    let mut out = String::new();
    let mut rest = diff;
    while !rest.is_empty() {
        let end = rest
            .get(1..)
            .and_then(|tail| tail.find("\ndiff --git ").map(|at| at + 2))
            .unwrap_or(rest.len());
        let (section, next) = rest.split_at(end);
        let new_path = section
            .lines()
            .next()
            .and_then(|header| header.rsplit_once(" b/"))
            .map(|(_, path)| path);
        let flight = new_path.is_some_and(|path| {
            FLIGHT
                .iter()
                .any(|(_, dir)| path.starts_with(&format!("{dir}/")))
        });
        if flight && section.lines().any(|line| line.starts_with("@@")) {
            out.push_str(section);
        }
        rest = next;
    }
    out
}

/// The packages of `files` (each must be flight code or host-sim's).
fn owners(files: &[String]) -> Result<Vec<(&'static str, &'static str)>> {
    let mut owners: Vec<(&'static str, &'static str)> = Vec::new();
    for file in files {
        let owner = FLIGHT
            .iter()
            .chain(HOST)
            .find(|(_, dir)| file.starts_with(dir))
            .with_context(|| format!("{file} is not in a flight crate or host-sim/src"))?;
        if !owners.contains(owner) {
            owners.push(*owner);
        }
    }
    Ok(owners)
}

fn packages_of(set: &[(&str, &str)]) -> Vec<String> {
    set.iter()
        .map(|(package, _)| (*package).to_owned())
        .collect()
}

/// How many mutants `selection` has; `with_config` false counts the excluded ones too.
fn list(repo: &Repo, tool: &Path, selection: &[String], with_config: bool) -> Result<usize> {
    let sh = repo.shell()?;
    let no_config: &[&str] = if with_config { &[] } else { &["--no-config"] };
    let listing = cmd!(sh, "{tool} mutants --list {selection...} {no_config...}")
        .quiet()
        .read()
        .context("cargo mutants --list")?;
    Ok(listing
        .lines()
        .filter(|line| !line.trim().is_empty())
        .count())
}

fn read_score(dir: &Path) -> Score {
    let count = |name: &str| {
        std::fs::read_to_string(dir.join(name))
            .map(|text| text.lines().filter(|line| !line.trim().is_empty()).count())
            .unwrap_or(0)
    };
    Score {
        caught: count("caught.txt"),
        missed: count("missed.txt"),
        unviable: count("unviable.txt"),
        timeouts: count("timeout.txt"),
        excluded: 0,
    }
}

/// Fails unless every one of the `listed` mutants has an outcome in `score`.
fn complete(score: &Score, listed: usize) -> Result<()> {
    let tested = score.caught + score.missed + score.unviable + score.timeouts;
    if tested < listed {
        bail!("cargo-mutants stopped after {tested} of {listed} mutants");
    }
    Ok(())
}

fn head(repo: &Repo) -> Result<String> {
    let sh = repo.shell()?;
    Ok(cmd!(sh, "git rev-parse HEAD").quiet().read()?)
}

/// A new [`SCORE_FILE`]: the table's header.
const SCORE_HEADER: &str = "# Mutation score

Written by `cargo xtask mutants --all` (each flight crate), `--package NAME` and `--host`
(see `xtask/src/mutants.rs`), with cargo-mutants. A missed mutant is a change of the code
that no test notices; unviable ones do not compile; the excluded ones are listed with the
reason they are equivalent in `.cargo/mutants.toml`. Minutes on two shared cores.

| code | caught | missed | unviable | excluded | timeouts | minutes | commit |
|---|---:|---:|---:|---:|---:|---:|---|
";

/// Replaces (or adds) the row of `row` in the table of [`SCORE_FILE`]; `commit` is the one the
/// mutants were made from.
fn write_score(repo: &Repo, row: &str, score: &Score, seconds: u64, commit: &str) -> Result<()> {
    let path = repo.root().join(SCORE_FILE);
    let line = format!(
        "| {row} | {} | {} | {} | {} | {} | {} | {} |",
        score.caught,
        score.missed,
        score.unviable,
        score.excluded,
        score.timeouts,
        seconds.div_ceil(60),
        commit.get(..10).unwrap_or(commit)
    );
    let text = std::fs::read_to_string(&path).unwrap_or_else(|_| SCORE_HEADER.to_owned());
    let text = replace_row(&text, row, &line);
    std::fs::write(&path, text).with_context(|| format!("write {}", path.display()))?;
    println!("mutants: {row}: score written to {SCORE_FILE}");
    Ok(())
}

/// `text` with the score table's row whose first cell is `row` replaced by `line` (or
/// `line` added after that table's last row). The score table is the file's first table; the
/// tables after it (the base moves, by change) are left alone.
fn replace_row(text: &str, row: &str, line: &str) -> String {
    let prefix = format!("| {row} |");
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    let start = lines.iter().position(|l| l.starts_with('|'));
    let end = start.map(|start| {
        lines
            .iter()
            .skip(start)
            .position(|l| !l.starts_with('|'))
            .map_or(lines.len(), |rows| start + rows)
    });
    let table = start.zip(end).map_or(0..0, |(start, end)| start..end);
    if let Some(existing) = lines
        .get_mut(table.clone())
        .and_then(|rows| rows.iter_mut().find(|l| l.starts_with(&prefix)))
    {
        line.clone_into(existing);
    } else {
        let at = if table.is_empty() {
            lines.len()
        } else {
            table.end
        };
        lines.insert(at, line.to_owned());
    }
    let mut out = lines.join("\n");
    out.push('\n');
    out
}

/// Records the current commit as the base of the CI stage.
fn record_base(repo: &Repo) -> Result<()> {
    let path = repo.root().join(BASE_FILE);
    let text = format!(
        "# The commit up to which the flight code's mutants were tested (`cargo xtask mutants --all`\n\
         # writes it; see docs/mutation-score.md): the CI stage tests the mutants of the flight code\n\
         # changed since.\n{}\n",
        head(repo)?
    );
    std::fs::write(&path, text).with_context(|| format!("write {}", path.display()))?;
    println!("mutants: base recorded in {BASE_FILE}");
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_diff_keeps_only_changed_flight_files() {
        let diff = "diff --git a/firmware/bus/src/frame.rs b/protocol/bus/src/frame.rs\n\
                    similarity index 100%\n\
                    rename from firmware/bus/src/frame.rs\n\
                    rename to protocol/bus/src/frame.rs\n\
                    diff --git a/host-sim/src/lib.rs b/host-sim/src/lib.rs\n\
                    --- a/host-sim/src/lib.rs\n\
                    +++ b/host-sim/src/lib.rs\n\
                    @@ -1 +1 @@\n\
                    -a\n\
                    +b\n\
                    diff --git a/firmware/core/src/mode.rs b/firmware/core/src/mode.rs\n\
                    --- a/firmware/core/src/mode.rs\n\
                    +++ b/firmware/core/src/mode.rs\n\
                    @@ -1 +1 @@\n\
                    -c\n\
                    +d\n";
        let kept = super::flight_files(diff);
        assert!(
            kept.starts_with("diff --git a/firmware/core/src/mode.rs"),
            "{kept}"
        );
        assert!(kept.ends_with("+d\n"), "{kept}");
        assert!(
            !kept.contains("host-sim") && !kept.contains("rename"),
            "{kept}"
        );
        assert_eq!(super::flight_files(""), "");
    }

    use super::*;

    #[test]
    fn a_row_is_replaced_in_place_or_added_after_the_last() {
        let text = "# T\n\n| code | n |\n|---|---|\n| a | 1 |\n| b | 2 |\n\nafter\n";
        assert_eq!(
            replace_row(text, "a", "| a | 3 |"),
            "# T\n\n| code | n |\n|---|---|\n| a | 3 |\n| b | 2 |\n\nafter\n"
        );
        assert_eq!(
            replace_row(text, "c", "| c | 4 |"),
            "# T\n\n| code | n |\n|---|---|\n| a | 1 |\n| b | 2 |\n| c | 4 |\n\nafter\n"
        );
        assert!(
            replace_row(SCORE_HEADER, "auv-bus", "| auv-bus | 1 |").ends_with("| auv-bus | 1 |\n")
        );
        assert_eq!(replace_row("# T\n", "a", "| a | 1 |"), "# T\n| a | 1 |\n");
    }

    #[test]
    fn a_row_goes_into_the_score_table_not_a_later_one() {
        // The score is the first table; the base moves' tables follow it.
        let text = "| code | n |\n|---|---|\n| a | 1 |\n\ntext\n\n| change | m |\n|---|---|\n\
                    | b | 2 |\n";
        assert_eq!(
            replace_row(text, "c", "| c | 3 |"),
            "| code | n |\n|---|---|\n| a | 1 |\n| c | 3 |\n\ntext\n\n| change | m |\n\
             |---|---|\n| b | 2 |\n"
        );
        // A later table's row of the same name is not the score's.
        assert_eq!(
            replace_row(text, "b", "| b | 4 |"),
            "| code | n |\n|---|---|\n| a | 1 |\n| b | 4 |\n\ntext\n\n| change | m |\n\
             |---|---|\n| b | 2 |\n"
        );
    }

    #[test]
    fn a_run_stopped_part_way_is_no_score() {
        let part = Score {
            caught: 354,
            missed: 25,
            unviable: 40,
            ..Score::default()
        };
        let error = complete(&part, 2438).unwrap_err().to_string();
        assert_eq!(error, "cargo-mutants stopped after 419 of 2438 mutants");
        assert!(complete(&part, 419).is_ok());
        let with_timeouts = Score {
            timeouts: 1,
            ..part
        };
        assert!(complete(&with_timeouts, 420).is_ok());
        assert!(complete(&with_timeouts, 421).is_err());
    }

    #[test]
    fn host_sim_runs_its_unit_tests_and_the_flight_crates_all_but_doctests() {
        assert_eq!(test_arguments(HOST), ["--cargo-arg=--lib"]);
        assert_eq!(test_arguments(FLIGHT), ["--cargo-test-arg=--tests"]);
        let mixed = [FLIGHT[0], HOST[0]];
        assert_eq!(test_arguments(&mixed), ["--cargo-test-arg=--tests"]);
    }

    #[test]
    fn scopes_parse_and_files_find_their_package() {
        assert_eq!(Scope::parse(&[]).unwrap(), Scope::Diff);
        assert_eq!(Scope::parse(&["--all"]).unwrap(), Scope::All);
        assert_eq!(
            Scope::parse(&["--package", "auv-core"]).unwrap(),
            Scope::Package("auv-core".to_owned())
        );
        assert!(Scope::parse(&["--package", "host-sim"]).is_err());
        assert!(Scope::parse(&["--file"]).is_err());
        let files = [
            "firmware/core/src/actuation/slew.rs".to_owned(),
            "protocol/src/receiver.rs".to_owned(),
            "firmware/core/src/control/heading.rs".to_owned(),
        ];
        let packages: Vec<_> = owners(&files).unwrap().iter().map(|(p, _)| *p).collect();
        assert_eq!(packages, ["auv-core", "protocol"]);
        let host = ["host-sim/src/manoeuvre/zigzag.rs".to_owned()];
        assert_eq!(owners(&host).unwrap()[0].0, "host-sim");
        assert!(owners(&["xtask/src/main.rs".to_owned()]).is_err());
    }
}

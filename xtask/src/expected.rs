//! Expected outputs as committed files (`ci/expected/<stage>/*.txt`) that CI diffs.
//!
//! Each file is a few lines of `key value ...` text. A check compares what a run produced
//! with the file and fails on any difference, printing both and the command that blesses
//! the new figures (`cargo xtask mcu bless`, `cargo xtask board bless`) when the change is
//! intended.

use anyhow::{Context, Result, bail};

use crate::repo::Repo;

/// Compares `actual` with `ci/expected/mcu/<name>`, or writes it there when `bless`.
///
/// # Errors
/// The file is missing or differs (and `bless` is off), or cannot be written.
pub fn check(repo: &Repo, name: &str, actual: &str, bless: bool) -> Result<()> {
    let what = format!(
        "Exact instruction counts under QEMU -icount shift={} (not Cortex-M4 cycles; p50/p99 of \
         node steps to the top of a 64-instruction bucket) and arm-none-eabi-size bytes.",
        crate::icount::ICOUNT_SHIFT
    );
    check_in(
        repo,
        "mcu",
        name,
        &what,
        actual,
        bless,
        "cargo xtask mcu bless",
    )
}

/// Compares `actual` with `ci/expected/<dir>/<name>` (after a header saying `what` the
/// figures are and that `bless_command` writes them), or writes it there when `bless`.
///
/// # Errors
/// The file is missing or differs (and `bless` is off), or cannot be written.
pub fn check_in(
    repo: &Repo,
    dir: &str,
    name: &str,
    what: &str,
    actual: &str,
    bless: bool,
    bless_command: &str,
) -> Result<()> {
    let path = repo.root().join("ci").join("expected").join(dir).join(name);
    let header =
        format!("# {name}: written by `{bless_command}`, compared by `cargo xtask ci`. {what}\n");
    let actual = format!("{header}{actual}");
    if bless {
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent)
                .with_context(|| format!("create {}", parent.display()))?;
        }
        std::fs::write(&path, &actual).with_context(|| format!("write {}", path.display()))?;
        println!("{dir}: blessed {}", path.display());
        return Ok(());
    }
    let expected = std::fs::read_to_string(&path).with_context(|| {
        format!(
            "read {} (run `{bless_command}` to create it)",
            path.display()
        )
    })?;
    if expected == actual {
        println!("{dir}: {} matches", path.display());
        return Ok(());
    }
    let mut report = String::new();
    for (index, (want, got)) in expected.lines().zip(actual.lines()).enumerate() {
        if want != got {
            report.push_str(&format!(
                "  line {}:\n    expected: {want}\n    measured: {got}\n",
                index + 1
            ));
        }
    }
    if expected.lines().count() != actual.lines().count() {
        report.push_str(&format!(
            "  {} lines expected, {} measured\n",
            expected.lines().count(),
            actual.lines().count()
        ));
    }
    bail!(
        "{} differs from this run:\n{report}If the change is intended (a new compiler, a \
         change to the firmware), run `{bless_command}` and commit the file.",
        path.display()
    )
}

//! `cargo xtask hil`: the hardware-in-the-loop suite over vcan, in one VM boot.
//!
//! 1. Build on the host: every test binary of `integration-tests`
//!    (`cargo test -p integration-tests --no-run --message-format=json`) and the workspace's
//!    binaries (`cargo build --bins`, for tests that spawn `autopilot`/`host-sim` processes;
//!    `cargo build --release` of both for the real-time flights with the plant).
//! 2. Next to vcan (natively, or in the VM): the smoke checks, then each test binary with
//!    `--test-threads=1` (vcan is one shared bus) and the environment below.
//!
//! | variable | value |
//! |---|---|
//! | `AUV_VCAN` | `vcan0`: the interface to test on |
//! | `AUV_VCAN_ALL` | `vcan0,vcan1`: every interface that is up |
//! | `AUV_HIL_REQUIRED` | `1`: a vcan test must fail, not skip, if it cannot use `AUV_VCAN` |
//! | `AUV_HIL_RESULTS` | a writable directory for this binary's logs (written back to the host) |
//! | `AUV_HIL_WHERE` | `vm` or `native` (timing figures from the VM are VM figures) |
//! | `AUV_VCAN_ECHO` | `1` when vcan was loaded with `echo=1` (netem fault injection works) |
//! | `AUV_BIN_DIR` | the host build's binaries (`autopilot`, `host-sim`, ...) |
//! | `AUV_RELEASE_BIN_DIR` | their release build, for real-time runs with the plant |
//! | `AUV_PYTHON` | a Python with python-can (an independent bus peer) |
//! | `AUV_REPO` | the repository root (read-only inside the VM) |
//!
//! Results land in `<target>/hil/hil/`: `summary.tsv`, one `<step>.log` per step, and one
//! `<step>/` directory per test binary (its `AUV_HIL_RESULTS`).

use std::fs;
use std::path::PathBuf;
use std::time::Duration;

use anyhow::{Context, Result, bail};
use xshell::cmd;

use crate::plan::{Plan, Step};
use crate::repo::Repo;
use crate::vcan;

/// The package whose test binaries make up the suite.
const TEST_PACKAGE: &str = "integration-tests";
/// One test binary is killed (and fails) after this long.
const TEST_BINARY_TIMEOUT: Duration = Duration::from_secs(15 * 60);

/// A test binary built on the host.
struct TestBinary {
    /// Step name: `<kind>-<target name>`.
    name: String,
    executable: PathBuf,
    manifest_dir: PathBuf,
}

/// Builds, boots once, runs everything; fails if any step fails (or cannot run).
pub fn run(repo: &Repo, force_vm: bool) -> Result<()> {
    let tools = crate::setup::find(repo)?;
    let binaries = build_test_binaries(repo)?;
    let bin_dir = build_workspace_binaries(repo)?;
    let release_bin_dir = build_release_binaries(repo)?;
    let place = vcan::decide(force_vm)?;

    let results = repo.hil_dir("hil")?;
    if results.exists() {
        fs::remove_dir_all(&results).with_context(|| format!("clean {}", results.display()))?;
    }
    let mut env = vcan::base_env(repo, &tools, &place)?;
    env.insert("AUV_BIN_DIR".into(), bin_dir.display().to_string());
    env.insert(
        "AUV_RELEASE_BIN_DIR".into(),
        release_bin_dir.display().to_string(),
    );
    let mut steps = vec![Step::Smoke];
    for binary in &binaries {
        steps.push(Step::Run {
            name: binary.name.clone(),
            timeout: TEST_BINARY_TIMEOUT,
            cwd: binary.manifest_dir.clone(),
            argv: vec![
                binary.executable.display().to_string(),
                "--test-threads=1".into(),
            ],
        });
    }
    let plan = Plan {
        results: results.clone(),
        env,
        steps,
        ..Plan::default()
    };
    let code = vcan::execute(repo, &tools, &place, plan)?;
    if code != 0 {
        bail!(
            "HIL suite failed (exit {code}); logs in {}",
            results.display()
        );
    }
    Ok(())
}

fn build_test_binaries(repo: &Repo) -> Result<Vec<TestBinary>> {
    let sh = repo.shell()?;
    eprintln!("$ cargo test -p {TEST_PACKAGE} --no-run --message-format=json");
    let messages = cmd!(
        sh,
        "cargo test -p {TEST_PACKAGE} --no-run --message-format=json"
    )
    .read()
    .with_context(|| format!("build the {TEST_PACKAGE} test binaries"))?;
    let mut binaries = Vec::new();
    for line in messages.lines() {
        let Ok(message) = serde_json::from_str::<serde_json::Value>(line) else {
            continue;
        };
        if let Some(binary) = test_binary(&message) {
            binaries.push(binary);
        }
    }
    if binaries.is_empty() {
        bail!("cargo built no test binary for {TEST_PACKAGE}");
    }
    binaries.sort_by(|a, b| a.name.cmp(&b.name));
    for binary in &binaries {
        println!(
            "hil: test binary {} ({})",
            binary.name,
            binary.executable.display()
        );
    }
    Ok(binaries)
}

/// A `compiler-artifact` message of a test target with an executable.
fn test_binary(message: &serde_json::Value) -> Option<TestBinary> {
    if message.get("reason")?.as_str()? != "compiler-artifact" {
        return None;
    }
    if !message.get("profile")?.get("test")?.as_bool()? {
        return None;
    }
    let executable = message.get("executable")?.as_str()?;
    let target = message.get("target")?;
    let name = target.get("name")?.as_str()?;
    let kind = target.get("kind")?.get(0)?.as_str()?;
    let manifest = PathBuf::from(message.get("manifest_path")?.as_str()?);
    Some(TestBinary {
        name: format!("{kind}-{name}"),
        executable: PathBuf::from(executable),
        manifest_dir: manifest.parent()?.to_owned(),
    })
}

/// Builds the default members' binaries; returns the directory they are in.
fn build_workspace_binaries(repo: &Repo) -> Result<PathBuf> {
    let sh = repo.shell()?;
    cmd!(sh, "cargo build --bins").run()?;
    Ok(repo.target_dir()?.join("debug"))
}

/// Builds the release `autopilot` and `host-sim` (real-time runs with the plant: a debug
/// plant is slower than real time in the TCG VM); returns their directory.
fn build_release_binaries(repo: &Repo) -> Result<PathBuf> {
    let sh = repo.shell()?;
    cmd!(sh, "cargo build --release -p auv-linux -p host-sim --bins").run()?;
    Ok(repo.target_dir()?.join("release"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn test_artifacts_are_found_and_others_are_not() {
        let test = serde_json::json!({
            "reason": "compiler-artifact",
            "manifest_path": "/repo/tests/Cargo.toml",
            "target": {"name": "closed_loop", "kind": ["test"]},
            "profile": {"test": true},
            "executable": "/repo/target/debug/deps/closed_loop-abc"
        });
        let binary = test_binary(&test).expect("a test artifact");
        assert_eq!(binary.name, "test-closed_loop");
        assert_eq!(binary.manifest_dir, PathBuf::from("/repo/tests"));

        let library = serde_json::json!({
            "reason": "compiler-artifact",
            "manifest_path": "/repo/tests/Cargo.toml",
            "target": {"name": "integration_tests", "kind": ["lib"]},
            "profile": {"test": false},
            "executable": null
        });
        assert!(test_binary(&library).is_none());
        assert!(test_binary(&serde_json::json!({"reason": "build-finished"})).is_none());
    }
}

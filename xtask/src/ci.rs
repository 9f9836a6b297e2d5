//! `cargo xtask ci`: the project's test command (README, `.ci/run`).
//!
//! Stages run in order and stop at the first failure; each prints a header and its
//! duration, and a table of all of them is printed at the end. A stage that cannot run
//! (a missing tool, no VM) is a failure, never a skip.

use std::process::ExitCode;
use std::time::{Duration, Instant};

use anyhow::Result;
use xshell::cmd;

use crate::process;
use crate::repo::Repo;
use crate::{board, dbc, hil, layers, mcu, mcu_loop, mutants, setup};

/// One stage: a name and what it runs.
struct Stage {
    name: &'static str,
    what: &'static str,
    run: fn(&Repo) -> Result<()>,
}

const STAGES: &[Stage] = &[
    Stage {
        name: "setup",
        what: "install/verify the tools (cargo xtask setup)",
        run: |repo| setup::run(repo).map(|_| ()),
    },
    Stage {
        name: "fmt",
        what: "cargo fmt --all --check (root workspace, firmware/mps2-an386, firmware/stm32g474)",
        run: fmt,
    },
    Stage {
        name: "layers",
        what: "crate dependency rules (auv-core and auv-bus never reach protocol); protocol/auv.dbc up to date",
        run: |repo| layers::check(repo).and_then(|()| dbc::run(repo, true)),
    },
    Stage {
        name: "clippy",
        what: "cargo clippy --workspace --all-targets -- -D warnings",
        run: |repo| {
            cargo(
                repo,
                &[
                    "clippy",
                    "--workspace",
                    "--all-targets",
                    "--",
                    "-D",
                    "warnings",
                ],
            )
        },
    },
    Stage {
        name: "test",
        what: "cargo test --workspace (host)",
        run: |repo| cargo(repo, &["test", "--workspace"]),
    },
    Stage {
        name: "mcap",
        what: "the MCAP log read by the Python mcap reader and checked against the CSV (required)",
        run: mcap,
    },
    Stage {
        name: "slurm",
        what: "a single-node Slurm (slurm-wlm, munge): campaign job array + merge = one-process table",
        run: slurm,
    },
    Stage {
        name: "exhaustive",
        what: "every 3-bit flip of every frame kind through the decoder (release, --ignored)",
        run: |repo| {
            cargo(
                repo,
                &[
                    "test",
                    "--release",
                    "-p",
                    "protocol",
                    "--test",
                    "bit_flips",
                    "--",
                    "--ignored",
                ],
            )
        },
    },
    Stage {
        name: "mutants",
        what: "cargo-mutants on the flight code changed since the last full run (.cargo/mutants-base)",
        run: mutants::ci,
    },
    Stage {
        name: "doc",
        what: "cargo doc --workspace --no-deps with rustdoc warnings denied",
        run: doc,
    },
    Stage {
        name: "thumb-core",
        what: "every no_std crate built for thumbv7em-none-eabihf",
        run: mcu::build_core,
    },
    Stage {
        name: "mcu-qemu",
        what: "MCU images: build, sizes, trace under QEMU, host/MCU digest, core step costs",
        run: |repo| mcu::run_and_compare(repo, false),
    },
    Stage {
        name: "mcu-loop",
        what: "the node image flies every scenario under QEMU, bit-identical to in-process",
        run: |repo| mcu_loop::run(repo, false),
    },
    Stage {
        name: "board",
        what: "STM32G474 board image: clippy -D warnings, build, flash/RAM budgets, ci/expected/board/sizes.txt",
        run: |repo| board::check(repo, false),
    },
    Stage {
        name: "hil-vcan",
        what: "HIL suite over vcan (smoke + integration-tests binaries, one VM boot)",
        run: |repo| hil::run(repo, false),
    },
];

/// Runs every stage; prints the timing table.
pub fn run(repo: &Repo) -> Result<ExitCode> {
    let started = Instant::now();
    let mut done: Vec<(&str, Duration, bool)> = Vec::new();
    let mut failure = None;
    for (index, stage) in STAGES.iter().enumerate() {
        println!(
            "\n==> [{}/{}] {}: {}",
            index + 1,
            STAGES.len(),
            stage.name,
            stage.what
        );
        let stage_started = Instant::now();
        let result = (stage.run)(repo);
        let elapsed = stage_started.elapsed();
        let passed = result.is_ok();
        println!(
            "<== {} {} in {}",
            stage.name,
            if passed { "passed" } else { "FAILED" },
            process::seconds(elapsed)
        );
        done.push((stage.name, elapsed, passed));
        if let Err(error) = result {
            failure = Some((stage.name, error));
            break;
        }
    }
    println!("\nci: stage timings");
    for (name, elapsed, passed) in &done {
        println!(
            "  {name:<12} {:>6}  {}",
            if *passed { "ok" } else { "FAILED" },
            process::seconds(*elapsed)
        );
    }
    for stage in STAGES.iter().skip(done.len()) {
        println!("  {:<12} {:>6}", stage.name, "not run");
    }
    println!(
        "  {:<12} {:>6}  {}",
        "total",
        "",
        process::seconds(started.elapsed())
    );
    match failure {
        None => {
            println!("ci: all {} stages passed", STAGES.len());
            Ok(ExitCode::SUCCESS)
        }
        Some((name, error)) => {
            eprintln!("ci: stage `{name}` failed: {error:#}");
            Ok(ExitCode::FAILURE)
        }
    }
}

/// Runs host `cargo` with `args` in the repository root.
fn cargo(repo: &Repo, args: &[&str]) -> Result<()> {
    let sh = repo.shell()?;
    cmd!(sh, "cargo {args...}").run()?;
    Ok(())
}

/// The MCAP tests with the Python reader required: `cargo test` skips them where python3
/// lacks `mcap`; here a missing reader fails.
fn mcap(repo: &Repo) -> Result<()> {
    let sh = repo.shell()?;
    let _required = sh.push_env("AUV_HIL_REQUIRED", "1");
    let python = setup::find_python()?;
    let _python = sh.push_env("AUV_PYTHON", python);
    cmd!(sh, "cargo test -p host-sim --test mcap_log -- --nocapture").run()?;
    Ok(())
}

/// Installs Slurm (this stage only), then host-sim's Slurm test starts a single-node cluster,
/// submits the campaign's job array and merge job, and compares the merged table with the
/// one-process table.
pub fn slurm(repo: &Repo) -> Result<()> {
    setup::ensure_slurm()?;
    let sh = repo.shell()?;
    let _required = sh.push_env("AUV_SLURM", "1");
    cmd!(
        sh,
        "cargo test -p host-sim --test campaign_slurm -- --nocapture --test-threads 1"
    )
    .run()?;
    Ok(())
}

/// API docs of the workspace; a broken intra-doc link or bad HTML fails the stage.
fn doc(repo: &Repo) -> Result<()> {
    let sh = repo.shell()?;
    let _flags = sh.push_env("RUSTDOCFLAGS", "-D warnings");
    cmd!(sh, "cargo doc --workspace --no-deps").run()?;
    Ok(())
}

/// The root workspace, then the MCU and board workspaces (not members, so `--all` does not
/// reach them).
fn fmt(repo: &Repo) -> Result<()> {
    let sh = repo.shell()?;
    cmd!(sh, "cargo fmt --all --check").run()?;
    for dir in [repo.mcu_dir(), repo.board_dir()] {
        let manifest = dir.join("Cargo.toml");
        cmd!(sh, "cargo fmt --check --manifest-path {manifest}").run()?;
    }
    Ok(())
}

//! `cargo xtask <command>`: the project's automation and its test command.
//!
//! Run from the repository root (it refuses to run anywhere else). Commands:
//!
//! ```text
//! setup                  install what the tests need (idempotent; docs/environment.md)
//! ci                     THE test command: setup, fmt, clippy, host tests, exhaustive
//!                        protocol bit flips (release), mutants of the changed flight code,
//!                        rustdoc -D warnings, thumbv7em core build, MCU image under QEMU (host/MCU digest), board image
//!                        budgets, HIL suite over vcan
//! layers                 the crates' dependency rules (auv-core never reaches protocol)
//! dbc [--check]          write protocol/auv.dbc and docs/protocol.md from the protocol's
//!                        definitions / fail if a committed one is stale
//! mcu build|run|size|core
//!                        MCU images: build; run the trace under QEMU and compare the digest
//!                        with the host; text/data/bss against budgets; the core libs for thumbv7em
//! mcu loop               the node image flies every scenario under QEMU, bit-identical to
//!                        in-process; fault, can-fail and QEMU-lifetime tests; step costs
//! mcu bless              write what `mcu run` and `mcu loop` measured to ci/expected/mcu/
//! mcu profile            the node image's instructions per function and phase (exec trace)
//! board build|clippy|check|bless
//!                        the STM32G474 board image: build and check flash/RAM budgets; clippy
//!                        -D warnings on its workspace; check = clippy + build + budgets +
//!                        compare the figures with ci/expected/board/; rewrite that file
//! qemu [--no-icount] ELF run any firmware ELF under QEMU, defmt decoded
//! vm [--force-vm] -- CMD run CMD with vcan0/vcan1 up (natively if the kernel has vcan, else
//!                        in a virtme-ng VM); its exit status is propagated
//! hil [--force-vm]       the HIL suite: smoke checks + every `integration-tests` binary with
//!                        AUV_VCAN set, in one VM boot
//! bench mcu              per-step instruction counts of the core under `qemu -icount`
//! mutants [--all|--package NAME|--host|--file PATH...]
//!                        mutation testing (cargo-mutants): the flight code changed since
//!                        the last full run (as in ci); every flight crate or one, writing
//!                        the score to docs/mutation-score.md; host-sim's manoeuvre
//!                        figures; some files
//! ```
//!
//! Every stage of `ci` prints a header and its duration; a stage that cannot run fails.

mod board;
mod ci;
mod dbc;
mod expected;
mod guest;
mod hil;
mod icount;
mod layers;
mod mcu;
mod mcu_loop;
mod mutants;
mod plan;
mod process;
mod profile;
mod protocol_doc;
mod repo;
mod setup;
mod smoke;
mod toolchain;
mod vcan;

use std::process::ExitCode;

use anyhow::{Result, bail};

use crate::repo::Repo;

const USAGE: &str = "\
usage: cargo xtask <command>
  setup                      install what the tests need (idempotent)
  ci                         the test command (README, .ci/run)
  layers                     the crates' dependency rules (the core never reaches protocol)
  dbc [--check]              write protocol/auv.dbc and docs/protocol.md / fail if one is stale
  mcu build|run|size|core    MCU images: build / trace under QEMU + digest check / sizes / core libs
  mcu loop                   the node image flies every scenario under QEMU (bit-identical)
  mcu bless                  regenerate ci/expected/mcu/ from `mcu run` and `mcu loop`
  mcu profile [-- <run args>] where the node image's instructions go, per function (QEMU exec trace)
  board build|clippy|check|bless
                             STM32G474 board image: build + budgets / clippy -D warnings /
                             clippy + build + ci/expected/board/ / rewrite it
  qemu [--no-icount] <ELF>   run a firmware ELF under QEMU with defmt decoding
  vm [--force-vm] -- <cmd>   run <cmd> with vcan up (natively or in a virtme-ng VM)
  hil [--force-vm]           the HIL suite over vcan (one VM boot)
  bench mcu                  per-step instruction counts under qemu -icount
  slurm                      a single-node Slurm runs a campaign's job array + merge (the ci stage)
  mutants [--all | --package NAME | --host | --file PATH...]
                             mutation testing: changed flight code (as in ci) / all of it /
                             one flight crate / host-sim's manoeuvre figures / some files";

fn main() -> ExitCode {
    match run() {
        Ok(code) => code,
        Err(error) => {
            eprintln!("xtask: error: {error:#}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> Result<ExitCode> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    // Inside the VM: run a plan written by the host (not a user command).
    if let ["__guest", plan] = args.as_slice() {
        return guest::main(std::path::Path::new(plan));
    }
    let repo = Repo::discover()?;
    match args.as_slice() {
        ["setup"] => setup::run(&repo).map(|_| ExitCode::SUCCESS),
        ["ci"] => ci::run(&repo),
        ["layers"] => layers::check(&repo).map(|()| ExitCode::SUCCESS),
        ["dbc"] => dbc::run(&repo, false).map(|()| ExitCode::SUCCESS),
        ["dbc", "--check"] => dbc::run(&repo, true).map(|()| ExitCode::SUCCESS),
        ["mcu", "build"] => mcu::build(&repo).map(|_| ExitCode::SUCCESS),
        ["mcu", "run"] => mcu::run_and_compare(&repo, false).map(|_| ExitCode::SUCCESS),
        ["mcu", "loop"] => mcu_loop::run(&repo, false).map(|_| ExitCode::SUCCESS),
        ["mcu", "bless"] => mcu::run_and_compare(&repo, true)
            .and_then(|()| mcu_loop::run(&repo, true))
            .map(|_| ExitCode::SUCCESS),
        ["mcu", "profile"] => profile::run(&repo, &[]).map(|()| ExitCode::SUCCESS),
        ["mcu", "profile", "--", rest @ ..] => {
            profile::run(&repo, rest).map(|()| ExitCode::SUCCESS)
        }
        ["mcu", "size"] => mcu::size(&repo).map(|_| ExitCode::SUCCESS),
        ["mcu", "core"] => mcu::build_core(&repo).map(|_| ExitCode::SUCCESS),
        ["board", "build"] => board::build_and_size(&repo).map(|()| ExitCode::SUCCESS),
        ["board", "clippy"] => board::clippy(&repo).map(|()| ExitCode::SUCCESS),
        ["board", "check"] => board::check(&repo, false).map(|()| ExitCode::SUCCESS),
        ["board", "bless"] => board::check(&repo, true).map(|()| ExitCode::SUCCESS),
        ["qemu", elf] => mcu::qemu(&repo, std::path::Path::new(elf), true),
        ["qemu", "--no-icount", elf] => mcu::qemu(&repo, std::path::Path::new(elf), false),
        ["vm", rest @ ..] => {
            let (force_vm, command) = split_vm_args(rest)?;
            vcan::run_command(&repo, command, force_vm)
        }
        ["hil"] => hil::run(&repo, false).map(|_| ExitCode::SUCCESS),
        ["hil", "--force-vm"] => hil::run(&repo, true).map(|_| ExitCode::SUCCESS),
        ["bench", "mcu"] => mcu::bench(&repo).map(|_| ExitCode::SUCCESS),
        ["slurm"] => ci::slurm(&repo).map(|()| ExitCode::SUCCESS),
        ["mutants", rest @ ..] => {
            mutants::run(&repo, &mutants::Scope::parse(rest)?).map(|()| ExitCode::SUCCESS)
        }
        [] | ["help" | "-h" | "--help"] => {
            println!("{USAGE}");
            Ok(ExitCode::SUCCESS)
        }
        _ => bail!("unknown command `{}`\n{USAGE}", args.join(" ")),
    }
}

/// `[--force-vm] -- cmd args...`
fn split_vm_args<'a>(args: &'a [&'a str]) -> Result<(bool, &'a [&'a str])> {
    let (force_vm, rest) = match args {
        ["--force-vm", rest @ ..] => (true, rest),
        rest => (false, rest),
    };
    match rest {
        ["--", command @ ..] if !command.is_empty() => Ok((force_vm, command)),
        _ => bail!("usage: cargo xtask vm [--force-vm] -- <command> [args...]"),
    }
}

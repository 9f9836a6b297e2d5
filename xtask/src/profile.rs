//! `cargo xtask mcu profile [-- <host-sim run arguments>]`: where the node image's
//! instructions go, function by function.
//!
//! QEMU runs the semihosting node image with one instruction per translation block and
//! `-d exec,nochain`, so its log has one line per executed instruction: the PC and the ELF
//! symbol it lies in. The log goes through a FIFO (a 2 s flight is about 10 million lines)
//! into [`Profile`], which rebuilds the logical call stack from that sequence (a jump to a
//! symbol's first instruction is a call; landing in a symbol lower on the stack is a
//! return) and joins each frame with `arm-none-eabi-addr2line`'s inline chain of its call
//! site. Every instruction is then charged once to each function on its logical stack,
//! inlined or not: inclusive counts. The lock-step window the image measures is split into
//! its three phases, `Node::poll` (frames in, E2E), `Node::step` (the control step and the
//! frames it encodes) and `Node::flush` (frames out), and each phase's heaviest functions
//! are printed per step. Without `-icount` the counts are the same (they are instructions,
//! not time).

use std::collections::{BTreeMap, HashMap};
use std::io::{BufRead, BufReader, Write};
use std::path::Path;
use std::process::{Command, Stdio};

use anyhow::{Context, Result, bail};

use crate::mcu;
use crate::repo::Repo;
use crate::toolchain::THUMB_TARGET;

/// What a profile of the default flight runs: the heading step, 2 s with the step at 0.5 s.
const DEFAULT_RUN: &[&str] = &[
    "remus_heading_step",
    "--set",
    "duration=2",
    "--set",
    "manoeuvre.start=0.5",
];
/// Functions printed per phase.
const TOP: usize = 25;
/// The frames around every phase (the reset handler down to the lock-step loop): left out
/// of the printout, where they would only repeat the phase's total.
const OUTER: &[&str] = &[
    "Reset",
    "main",
    "node_semihosting::__cortex_m_rt_main",
    "mps2_an386::node::",
    "mps2_an386::lockstep::run",
];
/// The phases of the measured window, by the node function that contains them.
const PHASES: [(&str, &str); 3] = [
    ("poll", "<auv_node::Node>::poll"),
    ("step", "<auv_node::Node>::step"),
    ("flush", "<auv_node::Node>::flush"),
];

/// Builds the images, flies `args` (host-sim `run` arguments) with the semihosting image
/// under an instruction-tracing QEMU, and prints the profile.
pub fn run(repo: &Repo, args: &[&str]) -> Result<()> {
    mcu::build(repo)?;
    let elf = repo
        .mcu_target_dir()?
        .join(THUMB_TARGET)
        .join("release")
        .join("node-semihosting");
    let sh = repo.shell()?;
    xshell::cmd!(sh, "cargo build --release -p host-sim --bin host-sim").run()?;
    let dir = repo.target_dir()?.join("mcu-profile");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir)?;
    let fifo = dir.join("exec.fifo");
    let status = Command::new("mkfifo").arg(&fifo).status()?;
    if !status.success() {
        bail!("mkfifo {} failed", fifo.display());
    }
    let wrapper = dir.join("qemu-exec-trace");
    let mut script = std::fs::File::create(&wrapper)?;
    writeln!(
        script,
        "#!/bin/sh\nexec qemu-system-arm -accel tcg,one-insn-per-tb=on -d exec,nochain -D '{}' \"$@\"",
        fifo.display()
    )?;
    drop(script);
    Command::new("chmod").arg("+x").arg(&wrapper).status()?;
    let args: Vec<&str> = if args.is_empty() {
        DEFAULT_RUN.to_vec()
    } else {
        args.to_vec()
    };
    println!("profile: host-sim run {}", args.join(" "));
    let mut simulator = Command::new(repo.target_dir()?.join("release").join("host-sim"))
        .arg("run")
        .args(&args)
        .arg("--bus")
        .arg(format!("qemu:{}", elf.display()))
        .arg("--qemu-program")
        .arg(&wrapper)
        .args(["--no-plots", "--quiet", "--out"])
        .arg(dir.join("run"))
        .stdout(Stdio::inherit())
        .spawn()
        .context("start host-sim")?;
    // Opening blocks until QEMU opens its end.
    let log = std::fs::File::open(&fifo).with_context(|| format!("open {}", fifo.display()))?;
    let trace = Trace::read(BufReader::with_capacity(1 << 20, log))?;
    let status = simulator.wait()?;
    if !status.success() {
        bail!("host-sim failed ({status})");
    }
    let mut profile = Profile::new(&elf, &trace)?;
    profile.steps = flown_ticks(&dir.join("run"))?;
    profile.print();
    Ok(())
}

/// The executed instructions: PC and symbol (interned) of each.
struct Trace {
    pcs: Vec<u32>,
    symbols: Vec<u32>,
    names: Vec<String>,
}

impl Trace {
    fn read(reader: impl BufRead) -> Result<Self> {
        let mut interned: HashMap<String, u32> = HashMap::new();
        let mut trace = Self {
            pcs: Vec::new(),
            symbols: Vec::new(),
            names: Vec::new(),
        };
        for line in reader.lines() {
            let line = line?;
            // "Trace 0: 0x7f.. [00800408/0000000000000400/00000110/ff022201] Reset"
            let Some(rest) = line.strip_prefix("Trace ") else {
                continue;
            };
            let Some((fields, symbol)) = rest.split_once("] ") else {
                continue;
            };
            let Some(pc) = fields.split('/').nth(1) else {
                continue;
            };
            let Ok(pc) = u64::from_str_radix(pc, 16) else {
                continue;
            };
            let id = match interned.get(symbol) {
                Some(&id) => id,
                None => {
                    let id = u32::try_from(trace.names.len())?;
                    interned.insert(symbol.to_owned(), id);
                    trace.names.push(symbol.to_owned());
                    id
                }
            };
            trace.pcs.push(u32::try_from(pc)?);
            trace.symbols.push(id);
        }
        if trace.pcs.is_empty() {
            bail!("QEMU logged no instruction");
        }
        Ok(trace)
    }
}

/// Inclusive instruction counts per phase and function.
struct Profile {
    steps: u64,
    totals: BTreeMap<&'static str, u64>,
    functions: BTreeMap<&'static str, Vec<(u64, String)>>,
}

impl Profile {
    fn new(elf: &Path, trace: &Trace) -> Result<Self> {
        let starts = symbol_starts(elf)?;
        let chains = inline_chains(elf, &trace.pcs)?;
        let mut names: Vec<String> = Vec::new();
        let mut ids: HashMap<String, u32> = HashMap::new();
        let mut intern = |name: &str| -> u32 {
            *ids.entry(name.to_owned()).or_insert_with(|| {
                names.push(name.to_owned());
                u32::try_from(names.len() - 1).unwrap_or(u32::MAX)
            })
        };
        // Each PC's inline chain, outermost first, as name ids.
        let chain_ids: HashMap<u32, Vec<u32>> = chains
            .iter()
            .map(|(pc, chain)| (*pc, chain.iter().rev().map(|name| intern(name)).collect()))
            .collect();
        let phase_of = |name: &str| PHASES.iter().position(|(_, f)| name.starts_with(f));
        let phase_ids: Vec<Option<usize>> = names.iter().map(|name| phase_of(name)).collect();
        // Frames: (symbol, names on the logical stack up to and including its call site).
        let mut stack: Vec<(u32, Vec<u32>)> = Vec::new();
        let mut counts: HashMap<(usize, u32), u64> = HashMap::new();
        let mut totals = [0_u64; PHASES.len()];
        let mut previous_pc = None;
        let empty = Vec::new();
        for (&pc, &symbol) in trace.pcs.iter().zip(&trace.symbols) {
            if stack.last().is_none_or(|(top, _)| *top != symbol) {
                let name = trace.names.get(symbol as usize).map_or("", String::as_str);
                if starts.get(name) == Some(&(pc & !1)) {
                    let mut prefix = stack.last().map_or_else(Vec::new, |(_, p)| p.clone());
                    if let Some(site) = previous_pc.and_then(|p| chain_ids.get(&p)) {
                        for id in site {
                            if !prefix.contains(id) {
                                prefix.push(*id);
                            }
                        }
                    }
                    stack.push((symbol, prefix));
                } else {
                    while stack.last().is_some_and(|(top, _)| *top != symbol) {
                        stack.pop();
                    }
                    if stack.is_empty() {
                        stack.push((symbol, Vec::new()));
                    }
                }
            }
            let prefix = stack.last().map_or(&empty, |(_, p)| p);
            let here = chain_ids.get(&pc).unwrap_or(&empty);
            let phase = prefix
                .iter()
                .chain(here)
                .find_map(|id| phase_ids.get(*id as usize).copied().flatten());
            previous_pc = Some(pc);
            let Some(phase) = phase else {
                continue;
            };
            if let Some(total) = totals.get_mut(phase) {
                *total += 1;
            }
            for id in prefix
                .iter()
                .chain(here.iter().filter(|id| !prefix.contains(id)))
            {
                *counts.entry((phase, *id)).or_default() += 1;
            }
        }
        let mut functions: BTreeMap<&'static str, Vec<(u64, String)>> = BTreeMap::new();
        for ((phase, id), count) in counts {
            let (Some((label, _)), Some(name)) = (PHASES.get(phase), names.get(id as usize)) else {
                continue;
            };
            functions
                .entry(label)
                .or_default()
                .push((count, name.clone()));
        }
        for list in functions.values_mut() {
            list.sort_by(|a, b| b.0.cmp(&a.0).then_with(|| a.1.cmp(&b.1)));
        }
        Ok(Self {
            steps: 0,
            totals: PHASES
                .iter()
                .zip(totals)
                .map(|((label, _), total)| (*label, total))
                .collect(),
            functions,
        })
    }

    fn print(&self) {
        let steps = self.steps.max(1);
        let total: u64 = self.totals.values().sum();
        println!(
            "profile: {} steps; instructions per step in the measured window: {} \
             (inclusive counts: a function's callees count in it too)",
            self.steps,
            total / steps
        );
        for (label, _) in PHASES {
            let phase_total = self.totals.get(label).copied().unwrap_or(0);
            println!("\n== {label}: {} per step", phase_total / steps);
            let functions = self.functions.get(label).into_iter().flatten();
            let inner = functions.filter(|(_, name)| !is_outer(name));
            for (count, name) in inner.take(TOP) {
                let short: String = name.chars().take(110).collect();
                println!("{:>8} {short}", count / steps);
            }
        }
    }
}

/// True for one of the [`OUTER`] frames (a name, or a module path ending in `::`).
fn is_outer(name: &str) -> bool {
    OUTER.iter().any(|outer| match name.strip_prefix(outer) {
        Some(rest) => rest.is_empty() || outer.ends_with("::") || rest.starts_with("::"),
        None => false,
    })
}

/// The ticks of the run in `dir` (its summary's `ticks`): one node step each.
fn flown_ticks(dir: &Path) -> Result<u64> {
    for entry in std::fs::read_dir(dir)? {
        let path = entry?.path();
        if path.to_string_lossy().ends_with(".summary.json") {
            let summary: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(&path)?)?;
            let ticks = summary["ticks"]
                .as_u64()
                .with_context(|| format!("no ticks in {}", path.display()))?;
            return Ok(ticks);
        }
    }
    bail!("no run summary in {}", dir.display())
}

/// Each function symbol's first address (Thumb bit cleared).
fn symbol_starts(elf: &Path) -> Result<HashMap<String, u32>> {
    let out = Command::new("arm-none-eabi-nm")
        .arg(elf)
        .output()
        .context("run arm-none-eabi-nm (binutils-arm-none-eabi)")?;
    let mut starts = HashMap::new();
    for line in String::from_utf8_lossy(&out.stdout).lines() {
        let mut fields = line.split_whitespace();
        if let (Some(address), Some(_), Some(name)) = (fields.next(), fields.next(), fields.next())
            && let Ok(address) = u32::from_str_radix(address, 16)
        {
            starts.insert(name.to_owned(), address & !1);
        }
    }
    Ok(starts)
}

/// addr2line's inline chain (innermost first, demangled names) of each distinct PC.
fn inline_chains(elf: &Path, pcs: &[u32]) -> Result<HashMap<u32, Vec<String>>> {
    let mut unique: Vec<u32> = pcs.to_vec();
    unique.sort_unstable();
    unique.dedup();
    let mut child = Command::new("arm-none-eabi-addr2line")
        .args(["-f", "-C", "-i", "-a", "-e"])
        .arg(elf)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .context("run arm-none-eabi-addr2line (binutils-arm-none-eabi)")?;
    let mut stdin = child.stdin.take().context("addr2line stdin")?;
    let input: String = unique.iter().map(|pc| format!("{pc:#x}\n")).collect();
    let writer = std::thread::spawn(move || stdin.write_all(input.as_bytes()));
    let out = child.wait_with_output()?;
    writer
        .join()
        .map_err(|_| anyhow::anyhow!("addr2line writer"))??;
    let mut chains: HashMap<u32, Vec<String>> = HashMap::new();
    let mut current: Option<u32> = None;
    let text = String::from_utf8_lossy(&out.stdout);
    let mut lines = text.lines();
    while let Some(line) = lines.next() {
        if let Some(hex) = line.strip_prefix("0x") {
            current = u32::from_str_radix(hex, 16).ok();
            continue;
        }
        // A function line, then its file:line.
        let _ = lines.next();
        if let Some(pc) = current {
            chains.entry(pc).or_default().push(line.to_owned());
        }
    }
    Ok(chains)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_trace_keeps_each_instructions_pc_and_symbol_and_skips_other_lines() {
        let log = "Trace 0: 0x7ff1 [00800408/0000000000000400/00000110/ff022201] Reset\n\
                   Stopped execution of TB chain before 0x7ff1 [00000000000004d4] main\n\
                   Trace 0: 0x7ff2 [00800408/000000000001089c/00000110/ff022201] _defmt_timestamp\n\
                   Trace 0: 0x7ff3 [00800408/0000000000000402/00000110/ff022201] Reset\n";
        let trace = Trace::read(log.as_bytes()).unwrap();
        assert_eq!(trace.pcs, vec![0x400, 0x1089c, 0x402]);
        assert_eq!(trace.symbols, vec![0, 1, 0]);
        assert_eq!(trace.names, vec!["Reset", "_defmt_timestamp"]);
    }

    #[test]
    fn the_frames_around_every_phase_are_left_out() {
        assert!(is_outer("main") && is_outer("Reset"));
        assert!(is_outer(
            "mps2_an386::node::serve::<mps2_an386::semihosting::HostFiles>"
        ));
        assert!(is_outer(
            "mps2_an386::lockstep::run::<mps2_an386::semihosting::HostFiles>"
        ));
        assert!(!is_outer("mainly") && !is_outer("<auv_node::Node>::step"));
    }

    #[test]
    fn a_log_without_instructions_is_an_error() {
        assert!(Trace::read("qemu: nothing\n".as_bytes()).is_err());
    }
}

//! The MCU image (`firmware/mps2-an386`): build, sizes, QEMU runs, the host/MCU digest check and
//! the per-step instruction counts.

use std::collections::BTreeMap;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode, Stdio};
use std::time::Duration;

use anyhow::{Context, Result, bail};
use xshell::{Shell, cmd};

use crate::expected;
use crate::icount::{ICOUNT_SHIFT, TICKS_PER_INSTRUCTION};
use crate::process;
use crate::repo::Repo;
use crate::toolchain::{THUMB_TARGET, ThumbToolchain};

/// The trace image's binary name (the host/MCU digest check).
const TRACE_IMAGE: &str = "trace";
/// The node images (`host-sim run --bus qemu` flies them).
pub const NODE_IMAGES: [&str; 2] = ["node-semihosting", "node-uart"];
/// A QEMU run is killed (and fails) after this long.
const QEMU_TIMEOUT: Duration = Duration::from_secs(120);

/// Budgets the image is held to. Reference part: an STM32F4-class Cortex-M4F
/// (512 KiB flash, 128 KiB RAM, 168 MHz).
/// Flash (text + data): half the part, leaving room for a bootloader and the parameter store.
const FLASH_BUDGET_BYTES: u64 = 256 * 1024;
/// Static RAM (data + bss), stack not included.
const STATIC_RAM_BUDGET_BYTES: u64 = 64 * 1024;
/// Stack high-water mark of the whole image (trace driver, autopilot state, one step).
const STACK_BUDGET_BYTES: u64 = 32 * 1024;
/// Worst step: at 1 kHz a 168 MHz M4 has 168 000 cycles per tick; 50 000 instructions keeps
/// the core under a third of it at about one cycle per instruction.
const STEP_INSTRUCTION_BUDGET: u64 = 50_000;

/// Every `no_std` crate of the root workspace: each is built for the MCU target, so none can
/// pull in `std` unnoticed.
pub const NO_STD_CRATES: [&str; 9] = [
    "auv-bus",
    "protocol",
    "auv-frame-stream",
    "auv-core",
    "auv-node",
    "auv-trace",
    "auv-board-support",
    "auv-drivers",
    "auv-params-store",
];

/// Builds the `no_std` libraries for the MCU target (keeps std out of every one of them).
pub fn build_core(repo: &Repo) -> Result<()> {
    let toolchain = ThumbToolchain::detect()?;
    println!(
        "mcu: core libraries for {THUMB_TARGET} with {}",
        toolchain.describe()
    );
    let target_dir = repo.thumb_core_target_dir()?;
    let sh = repo.shell()?;
    let build_std = toolchain.build_std_args();
    toolchain
        .cargo(
            &sh,
            &["build", "--release", "--lib", "--target", THUMB_TARGET],
        )
        .arg("--target-dir")
        .arg(&target_dir)
        .args(NO_STD_CRATES.iter().flat_map(|krate| ["-p", krate]))
        .args(build_std)
        .run()?;
    Ok(())
}

/// Builds every image (release); returns the trace image's ELF.
pub fn build(repo: &Repo) -> Result<PathBuf> {
    let toolchain = ThumbToolchain::detect()?;
    println!("mcu: image with {}", toolchain.describe());
    let target_dir = repo.mcu_target_dir()?;
    let sh = repo.shell()?;
    toolchain.build_release(&sh, &repo.mcu_dir(), &target_dir)?;
    for image in NODE_IMAGES.iter().chain([&TRACE_IMAGE]) {
        let elf = target_dir.join(THUMB_TARGET).join("release").join(image);
        if !elf.is_file() {
            bail!("the build did not produce {}", elf.display());
        }
    }
    Ok(target_dir
        .join(THUMB_TARGET)
        .join("release")
        .join(TRACE_IMAGE))
}

/// Sizes of an ELF (`arm-none-eabi-size`, Berkeley format).
#[derive(Clone, Copy, Debug)]
pub struct Sizes {
    /// Code and read-only data (flash).
    pub text: u64,
    /// Initialised statics (flash and RAM).
    pub data: u64,
    /// Zeroed statics (RAM).
    pub bss: u64,
}

impl Sizes {
    /// Runs `arm-none-eabi-size` on `elf`.
    pub fn of(elf: &Path) -> Result<Self> {
        let sh = Shell::new()?;
        let output = cmd!(sh, "arm-none-eabi-size {elf}").read()?;
        let numbers: Vec<u64> = output
            .lines()
            .nth(1)
            .context("arm-none-eabi-size printed no sizes")?
            .split_whitespace()
            .take(3)
            .map(str::parse)
            .collect::<Result<_, _>>()
            .context("parse arm-none-eabi-size output")?;
        let [text, data, bss] = numbers[..] else {
            bail!("unexpected arm-none-eabi-size output: {output}");
        };
        Ok(Self { text, data, bss })
    }

    fn flash(self) -> u64 {
        self.text + self.data
    }

    fn static_ram(self) -> u64 {
        self.data + self.bss
    }
}

/// `mcu size`: builds, prints text/data/bss, fails over budget.
pub fn size(repo: &Repo) -> Result<()> {
    build(repo)?;
    print!("{}", image_sizes(repo)?);
    Ok(())
}

fn check_sizes(elf: &Path) -> Result<Sizes> {
    let sizes = Sizes::of(elf)?;
    let name = elf
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    println!(
        "mcu: {name}: text {} B, data {} B, bss {} B -> flash {} B (budget {} B), static RAM {} B \
         (budget {} B)",
        sizes.text,
        sizes.data,
        sizes.bss,
        sizes.flash(),
        FLASH_BUDGET_BYTES,
        sizes.static_ram(),
        STATIC_RAM_BUDGET_BYTES
    );
    if sizes.flash() > FLASH_BUDGET_BYTES || sizes.static_ram() > STATIC_RAM_BUDGET_BYTES {
        bail!("the MCU image is over its size budget");
    }
    Ok(sizes)
}

/// The QEMU command line from `firmware/mps2-an386/.cargo/config.toml`'s `runner` (one source of
/// truth), without the trailing `-kernel`.
fn runner(repo: &Repo) -> Result<Vec<String>> {
    let config_path = repo.mcu_dir().join(".cargo").join("config.toml");
    let config = std::fs::read_to_string(&config_path)
        .with_context(|| format!("read {}", config_path.display()))?;
    let line = config
        .lines()
        .find_map(|line| line.trim().strip_prefix("runner = \""))
        .and_then(|rest| rest.strip_suffix('"'))
        .with_context(|| format!("no `runner = \"...\"` line in {}", config_path.display()))?;
    let mut words: Vec<String> = line.split_whitespace().map(str::to_owned).collect();
    if words.last().map(String::as_str) != Some("-kernel") {
        bail!(
            "the runner in {} must end with -kernel",
            config_path.display()
        );
    }
    words.pop();
    Ok(words)
}

/// A decoded QEMU run.
struct Run {
    /// defmt-print's output, one log line each.
    lines: Vec<String>,
    /// QEMU's exit code (semihosting exit status).
    code: i32,
}

/// Runs `elf` under QEMU (`-icount shift=`[`ICOUNT_SHIFT`] when `icount`), defmt decoded.
fn run_qemu(repo: &Repo, elf: &Path, icount: bool) -> Result<Run> {
    let defmt_print = crate::setup::find_defmt_print(repo)?;
    let runner = runner(repo)?;
    let (program, args) = runner.split_first().context("empty runner")?;
    let mut qemu = Command::new(program);
    qemu.args(args);
    if icount {
        // Deterministic virtual time: 1 instruction = 128 ns (docs/environment.md).
        qemu.arg("-icount").arg(format!("shift={ICOUNT_SHIFT}"));
    }
    qemu.arg("-kernel")
        .arg(elf)
        .stdin(Stdio::null())
        .stdout(Stdio::piped());
    process::echo(&qemu);
    let mut qemu_child = qemu.spawn().with_context(|| format!("start {program}"))?;
    let qemu_stdout = qemu_child.stdout.take().context("QEMU stdout")?;
    let mut decoder = Command::new(&defmt_print)
        .arg("-e")
        .arg(elf)
        .stdin(Stdio::from(qemu_stdout))
        .stdout(Stdio::piped())
        .spawn()
        .with_context(|| format!("start {}", defmt_print.display()))?;
    let mut decoded = decoder.stdout.take().context("defmt-print stdout")?;
    let reader = std::thread::spawn(move || {
        let mut text = String::new();
        decoded.read_to_string(&mut text).map(|_| text)
    });
    let status = process::wait_with_timeout(&mut qemu_child, QEMU_TIMEOUT)?;
    let decoder_status = process::wait_with_timeout(&mut decoder, Duration::from_secs(10))?;
    let text = reader
        .join()
        .map_err(|_| anyhow::anyhow!("defmt-print reader thread panicked"))?
        .context("read defmt-print output")?;
    let Some(status) = status else {
        bail!(
            "QEMU did not exit within {} s; log so far:\n{text}",
            QEMU_TIMEOUT.as_secs()
        );
    };
    if !decoder_status.is_some_and(|status| status.success()) {
        bail!("defmt-print failed ({decoder_status:?}); output:\n{text}");
    }
    Ok(Run {
        lines: text.lines().map(str::to_owned).collect(),
        code: status.code().unwrap_or(-1),
    })
}

/// `qemu <ELF>`: prints the decoded log; QEMU's exit status is ours.
pub fn qemu(repo: &Repo, elf: &Path, icount: bool) -> Result<ExitCode> {
    let run = run_qemu(repo, elf, icount)?;
    for line in &run.lines {
        println!("{line}");
    }
    println!("qemu: exit status {}", run.code);
    Ok(ExitCode::from(u8::try_from(run.code).unwrap_or(1)))
}

/// `key=value` words of a log line.
fn fields(line: &str) -> BTreeMap<&str, &str> {
    line.split_whitespace()
        .filter_map(|word| word.split_once('='))
        .collect()
}

fn number(fields: &BTreeMap<&str, &str>, key: &str, line: &str) -> Result<u64> {
    fields
        .get(key)
        .context(format!("no {key}= in {line:?}"))?
        .parse()
        .with_context(|| format!("{key} in {line:?}"))
}

/// What the trace printed: checkpoints (tick, digest) and the final (ticks, digest).
#[derive(Debug, PartialEq, Eq)]
struct TraceDigest {
    checkpoints: Vec<(u64, u64)>,
    done: (u64, u64),
}

impl TraceDigest {
    fn parse(lines: &[String]) -> Result<Self> {
        let mut checkpoints = Vec::new();
        let mut done = None;
        for line in lines {
            let found = fields(line);
            if line.contains("checkpoint tick=") {
                checkpoints.push((
                    number(&found, "tick", line)?,
                    number(&found, "digest", line)?,
                ));
            } else if line.contains("trace done ticks=") {
                done = Some((
                    number(&found, "ticks", line)?,
                    number(&found, "digest", line)?,
                ));
            }
        }
        let done = done.context("no `trace done` line")?;
        Ok(Self { checkpoints, done })
    }
}

/// Per-step cost from the image: instruction counts, each converted from its SysTick
/// reading on the image.
struct StepCost {
    min: u64,
    p50: u64,
    p99: u64,
    max: u64,
    mean: f64,
    steps: u64,
}

/// Checks the image's calibration line: the loop's SysTick ticks are
/// [`TICKS_PER_INSTRUCTION`] per instruction (QEMU ran with `-icount shift=`[`ICOUNT_SHIFT`])
/// and the image's conversion gives back the loop's length exactly.
fn check_calibration(lines: &[String]) -> Result<()> {
    let calibration = lines
        .iter()
        .find(|line| line.contains("calibration instructions="))
        .context("no calibration line")?;
    let found = fields(calibration);
    let instructions = number(&found, "instructions", calibration)?;
    let ticks = number(&found, "systick", calibration)?;
    let overhead = number(&found, "overhead", calibration)?;
    let measured = number(&found, "measured", calibration)?;
    #[allow(clippy::cast_precision_loss)] // counts far below 2^52
    let ratio = ticks as f64 / (instructions + overhead).max(1) as f64;
    // The loop's window holds a few set-up instructions the empty window does not.
    if (ratio - TICKS_PER_INSTRUCTION).abs() > 1e-3 || measured.abs_diff(instructions) > 8 {
        bail!(
            "SysTick calibration gives {ratio:.4} ticks per instruction (the image measured \
             {measured} of {instructions} instructions), not {TICKS_PER_INSTRUCTION}: was QEMU \
             run with -icount shift={ICOUNT_SHIFT}?"
        );
    }
    Ok(())
}

impl StepCost {
    fn parse(lines: &[String]) -> Result<Self> {
        check_calibration(lines)?;
        let stats = lines
            .iter()
            .find(|line| line.contains("step instructions "))
            .context("no step statistics line")?;
        let found = fields(stats);
        let steps = number(&found, "steps", stats)?;
        #[allow(clippy::cast_precision_loss)] // counts far below 2^52
        let mean = number(&found, "sum", stats)? as f64 / steps.max(1) as f64;
        Ok(Self {
            min: number(&found, "min", stats)?,
            p50: number(&found, "p50", stats)?,
            p99: number(&found, "p99", stats)?,
            max: number(&found, "max", stats)?,
            mean,
            steps,
        })
    }

    fn print(&self) {
        println!(
            "mcu: Autopilot::step over {} ticks, QEMU -icount shift={ICOUNT_SHIFT} INSTRUCTION \
             counts (exact; not Cortex-M4 cycles):",
            self.steps
        );
        println!(
            "mcu:   min {}  p50 {}  p99 {}  max {}  mean {:.0}  (budget: max <= {})",
            self.min, self.p50, self.p99, self.max, self.mean, STEP_INSTRUCTION_BUDGET
        );
    }
}

/// Fails on a non-zero exit or any error/panic line in the image's log.
fn check_run(run: &Run) -> Result<()> {
    let errors: Vec<&String> = run
        .lines
        .iter()
        .filter(|line| line.starts_with("ERROR") || line.contains("panic"))
        .collect();
    if run.code != 0 || !errors.is_empty() {
        bail!(
            "the MCU image failed (exit {}):\n{}",
            run.code,
            run.lines.join("\n")
        );
    }
    Ok(())
}

/// Runs the trace on the host: `cargo run -p auv-trace --bin trace-digest`.
fn host_digest(repo: &Repo) -> Result<TraceDigest> {
    let sh = repo.shell()?;
    eprintln!("$ cargo run --quiet -p auv-trace --bin trace-digest");
    let output = cmd!(sh, "cargo run --quiet -p auv-trace --bin trace-digest").read()?;
    let lines: Vec<String> = output.lines().map(str::to_owned).collect();
    TraceDigest::parse(&lines)
}

/// `mcu run`: build, sizes of every image, the trace under QEMU compared with the host,
/// the budgets; the digest, core step costs and sizes against `ci/expected/mcu/` (written
/// there instead when `bless`).
pub fn run_and_compare(repo: &Repo, bless: bool) -> Result<()> {
    let elf = build(repo)?;
    let sizes = image_sizes(repo)?;
    let run = run_qemu(repo, &elf, true)?;
    check_run(&run)?;
    let mcu = TraceDigest::parse(&run.lines)?;
    let host = host_digest(repo)?;
    compare(&host, &mcu)?;
    let cost = StepCost::parse(&run.lines)?;
    cost.print();
    if cost.max > STEP_INSTRUCTION_BUDGET {
        bail!("the worst step is over the instruction budget");
    }
    let stack = check_stack(&run.lines)?;
    expected::check(repo, "sizes.txt", &sizes, bless)?;
    let trace = format!(
        "trace ticks {} digest {:#018x}\ncore-step instructions p50 {} p99 {} max {} mean {:.2}\n\
         trace-image stack {stack}\n",
        mcu.done.0, mcu.done.1, cost.p50, cost.p99, cost.max, cost.mean
    );
    expected::check(repo, "trace.txt", &trace, bless)
}

/// Sizes of every image (`image text data bss`), checked against the budgets.
fn image_sizes(repo: &Repo) -> Result<String> {
    let dir = repo.mcu_target_dir()?.join(THUMB_TARGET).join("release");
    let mut text = String::new();
    for image in NODE_IMAGES.iter().chain([&TRACE_IMAGE]) {
        let sizes = check_sizes(&dir.join(image))?;
        text.push_str(&format!(
            "{image} text {} data {} bss {}\n",
            sizes.text, sizes.data, sizes.bss
        ));
    }
    Ok(text)
}

/// The image's stack high-water mark (painted window) against its budget; the mark.
fn check_stack(lines: &[String]) -> Result<u64> {
    let line = lines
        .iter()
        .find(|line| line.contains("stack used="))
        .context("no stack line in the MCU log")?;
    let found = fields(line);
    let used = number(&found, "used", line)?;
    let window = number(&found, "window", line)?;
    println!(
        "mcu: stack high-water {used} B (whole image: trace driver, autopilot, step; budget \
         {STACK_BUDGET_BYTES} B)"
    );
    if used >= window {
        bail!("the stack used the whole painted window ({window} B): at least {used} B");
    }
    if used > STACK_BUDGET_BYTES {
        bail!("the MCU image is over its stack budget");
    }
    Ok(used)
}

fn compare(host: &TraceDigest, mcu: &TraceDigest) -> Result<()> {
    if host == mcu {
        println!(
            "mcu: host and MCU outputs are bit-identical: {} ticks, digest {:#018x}, {} \
             checkpoints equal",
            host.done.0,
            host.done.1,
            host.checkpoints.len()
        );
        return Ok(());
    }
    let first_difference = host
        .checkpoints
        .iter()
        .zip(&mcu.checkpoints)
        .find(|(h, m)| h != m);
    match first_difference {
        Some(((tick, host_digest), (_, mcu_digest))) => bail!(
            "host and MCU outputs differ by tick {tick}: host digest {host_digest:#018x}, MCU \
             {mcu_digest:#018x}"
        ),
        None => bail!("host and MCU traces differ: host {host:?}, MCU {mcu:?}"),
    }
}

/// `bench mcu`: per-step instruction counts of the core under `qemu -icount`.
pub fn bench(repo: &Repo) -> Result<()> {
    let elf = build(repo)?;
    check_sizes(&elf)?;
    let run = run_qemu(repo, &elf, true)?;
    check_run(&run)?;
    StepCost::parse(&run.lines)?.print();
    check_stack(&run.lines).map(|_| ())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lines(text: &str) -> Vec<String> {
        text.lines().map(str::to_owned).collect()
    }

    #[test]
    fn trace_digest_reads_checkpoints_and_the_final_line() {
        let log = lines(
            "INFO  tick=99 Outputs { .. }\n\
             INFO  checkpoint tick=99 digest=12\n\
             INFO  checkpoint tick=199 digest=34\n\
             INFO  trace done ticks=200 digest=34\n",
        );
        let digest = TraceDigest::parse(&log).expect("parses");
        assert_eq!(digest.checkpoints, [(99, 12), (199, 34)]);
        assert_eq!(digest.done, (200, 34));
        assert!(TraceDigest::parse(&lines("INFO  checkpoint tick=1 digest=2")).is_err());
    }

    #[test]
    fn step_cost_reads_the_images_instruction_counts() {
        // 2 000 000 + 40 instructions at 3.2 ticks each: 6 400 128 ticks.
        let log = lines(
            "INFO  calibration instructions=2000000 systick=6400128 overhead=40 measured=2000000\n\
             INFO  step instructions min=100 p50=500 p99=900 max=901 sum=5000 steps=10\n",
        );
        let cost = StepCost::parse(&log).expect("parses");
        assert_eq!(
            (cost.min, cost.p50, cost.p99, cost.max),
            (100, 500, 900, 901)
        );
        assert!((cost.mean - 500.0).abs() < 1e-9);
    }

    #[test]
    fn step_cost_refuses_a_run_without_the_shift() {
        let step = "INFO  step instructions min=0 p50=0 p99=0 max=0 sum=0 steps=10";
        // Without -icount: the ticks follow the host's clock.
        let log = lines(&format!(
            "INFO  calibration instructions=2000000 systick=3000 overhead=0 measured=938\n{step}"
        ));
        assert!(StepCost::parse(&log).is_err());
        // shift=0: 40 instructions per tick.
        let log = lines(&format!(
            "INFO  calibration instructions=2000000 systick=50001 overhead=0 measured=15625\n{step}"
        ));
        assert!(StepCost::parse(&log).is_err());
        // The right ratio, but the image's conversion disagrees.
        let log = lines(&format!(
            "INFO  calibration instructions=2000000 systick=6400128 overhead=40 measured=1999980\n{step}"
        ));
        assert!(StepCost::parse(&log).is_err());
    }

    #[test]
    fn a_different_checkpoint_is_reported_at_its_tick() {
        let host = TraceDigest {
            checkpoints: vec![(99, 1), (199, 2)],
            done: (200, 2),
        };
        let mcu = TraceDigest {
            checkpoints: vec![(99, 1), (199, 3)],
            done: (200, 3),
        };
        let error = compare(&host, &mcu).expect_err("differs").to_string();
        assert!(error.contains("tick 199"), "{error}");
        assert!(compare(&host, &host).is_ok());
    }
}

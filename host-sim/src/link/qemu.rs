//! The flashed image in the loop: the MCU node image under QEMU `mps2-an386`.
//!
//! [`open`] starts `qemu-system-arm` with the Cortex-M4 image (`node-semihosting` or
//! `node-uart` from `firmware/mps2-an386`, built by `cargo xtask mcu build` unless an ELF is
//! given), connects to it over a byte stream (`auv-frame-stream`: the semihosting FIFOs
//! `to-node`/`from-node` in a fresh directory, or UART0 on a Unix socket), sends the boot
//! configuration (preset, period, timing) and waits for the image's `ready`. From then on it
//! is a [`BusLink`] like any other bus: the same frames, the same lock-step sync, so the log
//! must be bit-identical to the in-process run.
//!
//! QEMU is this process's child for exactly the life of the link: it is killed when the link
//! is dropped (end of run, error, panic), and started under `setpriv --pdeathsig KILL` where
//! `setpriv` exists, so that the kernel kills it when this process dies by a signal too.
//! QEMU's working directory (`auv-qemu-<pid>-<n>` in the temporary directory: the FIFOs or
//! the UART socket, QEMU's standard error) is removed as soon as the image has answered the
//! configuration (both ends hold the stream open then), so a run killed by a signal leaves nothing behind; one killed during the boot
//! leaves its directory, which the next run removes (its owner is gone).
//! [`QemuLink::finish`] sends the end-of-run marker, reads the image's report (step costs,
//! stack, stream counters) and waits for QEMU to exit with status 0.

use std::ffi::OsString;
use std::fs::File;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::atomic::{AtomicU32, Ordering};
use std::time::{Duration, Instant};

use auv_core::presets::Preset;
use auv_frame_stream::{ConfigStatus, Configure, RunReport, Timing as StreamTiming};
use auv_linux::stream::{Control, StreamBus};

use super::bus::{BusLink, Timing};
use super::{FinishReport, FlightComputer, LinkError, OperatorCommand};

/// How the image talks to the simulator (which image is run).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Transport {
    /// Semihosting reads and writes on two FIFOs (`node-semihosting`): fast, lock-step only.
    #[default]
    Semihosting,
    /// The CMSDK UART0 on a Unix socket (`node-uart`): one byte per QEMU main-loop round
    /// trip; lock-step or real time.
    Uart,
}

impl Transport {
    /// The image's binary name.
    pub const fn image(self) -> &'static str {
        match self {
            Self::Semihosting => "node-semihosting",
            Self::Uart => "node-uart",
        }
    }
}

/// How to run the image.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct QemuOptions {
    /// The ELF; `None`: build it with `cargo xtask mcu build` and take it from the target
    /// directory.
    pub elf: Option<PathBuf>,
    /// Semihosting or UART.
    pub transport: Transport,
    /// Lock-step or real time (real time needs the UART).
    pub timing: Timing,
    /// Lock-step: an exchange without an answer for this long is a fault.
    pub timeout: Duration,
    /// The QEMU program.
    pub qemu: OsString,
    /// Where QEMU's standard output (the image's defmt log, undecoded) goes; `None`: nowhere.
    pub log: Option<PathBuf>,
}

/// QEMU's `-icount shift` in lock-step: 2^7 = 128 ns of virtual time per instruction, 3.2
/// ticks of the image's 25 MHz SysTick, so that the image converts each SysTick reading to
/// the exact instruction count (the image's `cost` module holds the same value, and so does
/// `cargo xtask mcu`). [`ImageReport::check_calibration`] refuses any other factor.
pub const ICOUNT_SHIFT: u32 = 7;
/// SysTick ticks per instruction under [`ICOUNT_SHIFT`]: 128 ns / 40 ns.
pub const TICKS_PER_INSTRUCTION: f64 = 3.2;

/// Default lock-step answer timeout (the image's first step includes QEMU's translation of
/// its code; later ones take well under a millisecond).
pub const DEFAULT_TIMEOUT: Duration = Duration::from_secs(5);
/// How long QEMU may take to open the stream and answer the configuration.
const BOOT_TIMEOUT: Duration = Duration::from_secs(60);
/// How often the boot wait looks whether QEMU is still running.
const BOOT_POLL: Duration = Duration::from_millis(100);
/// How long the image may take to send its report and exit after the end-of-run marker.
const FINISH_TIMEOUT: Duration = Duration::from_secs(10);

impl Default for QemuOptions {
    fn default() -> Self {
        Self {
            elf: None,
            transport: Transport::Semihosting,
            timing: Timing::Lockstep,
            timeout: DEFAULT_TIMEOUT,
            qemu: OsString::from("qemu-system-arm"),
            log: None,
        }
    }
}

/// QEMU's working directory, removed when dropped (on every exit path of [`open`]).
#[derive(Debug)]
struct RunDir(PathBuf);

impl RunDir {
    /// Directory names: `auv-qemu-<pid of the simulator>-<run>`.
    const PREFIX: &'static str = "auv-qemu-";

    /// A fresh directory for run `run` of this process in `base`; first removes the
    /// directories in `base` whose simulator is gone (runs killed during their boot).
    fn create(base: &Path, run: u32) -> std::io::Result<Self> {
        remove_stale_dirs(base);
        let dir = base.join(format!("{}{}-{run}", Self::PREFIX, std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir)?;
        Ok(Self(dir))
    }

    fn path(&self) -> &Path {
        &self.0
    }
}

impl Drop for RunDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Removes `auv-qemu-<pid>-<n>` directories in `base` whose process `<pid>` no longer exists
/// (Linux `/proc`; nothing is removed where `/proc` is missing).
pub fn remove_stale_dirs(base: &Path) {
    if !Path::new("/proc/self").exists() {
        return;
    }
    let Ok(entries) = std::fs::read_dir(base) else {
        return;
    };
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(owner) = name
            .to_str()
            .and_then(|name| name.strip_prefix(RunDir::PREFIX))
            .and_then(|rest| rest.split_once('-'))
            .and_then(|(pid, run)| {
                run.parse::<u32>().ok()?;
                pid.parse::<u32>().ok()
            })
        else {
            continue;
        };
        if !Path::new(&format!("/proc/{owner}")).exists() {
            let _ = std::fs::remove_dir_all(entry.path());
        }
    }
}

/// QEMU, killed and reaped when dropped; its working directory removed.
#[derive(Debug)]
pub struct QemuProcess {
    child: Child,
    dir: RunDir,
    /// QEMU's standard error, open for reading (it outlives the directory).
    stderr: Option<File>,
}

impl QemuProcess {
    /// QEMU's process ID.
    pub fn id(&self) -> u32 {
        self.child.id()
    }

    fn alive(&mut self) -> bool {
        matches!(self.child.try_wait(), Ok(None))
    }

    /// QEMU's standard error so far (for messages).
    fn stderr(&self) -> String {
        use std::io::{Read, Seek};
        let mut text = String::new();
        if let Some(mut file) = self.stderr.as_ref() {
            let _ = file.rewind();
            let _ = file.read_to_string(&mut text);
        }
        text
    }

    /// Removes the working directory once both ends hold the stream open (QEMU keeps its
    /// open files; nothing is left if this process is killed).
    fn remove_dir(&self) {
        let _ = std::fs::remove_dir_all(self.dir.path());
    }

    /// QEMU's exit code once it has exited (-1 for a signal); `None` while it runs.
    fn exit_code(&mut self) -> Option<i32> {
        match self.child.try_wait() {
            Ok(Some(status)) => Some(status.code().unwrap_or(-1)),
            _ => None,
        }
    }

    /// Waits up to `timeout` for QEMU to exit; its exit code (`None`: still running).
    fn wait_exit(&mut self, timeout: Duration) -> Option<i32> {
        let started = Instant::now();
        while started.elapsed() < timeout {
            if let Some(code) = self.exit_code() {
                return Some(code);
            }
            std::thread::sleep(Duration::from_millis(5));
        }
        None
    }
}

impl Drop for QemuProcess {
    fn drop(&mut self) {
        if matches!(self.child.try_wait(), Ok(None)) {
            // Only the process we started, by its handle.
            let _ = self.child.kill();
        }
        let _ = self.child.wait();
    }
}

/// The image under QEMU, as the runner's flight computer.
pub struct QemuLink {
    // Field order: the link (its FIFOs) closes before QEMU is killed.
    link: BusLink<StreamBus>,
    process: QemuProcess,
    elf: PathBuf,
    transport: Transport,
    icount: bool,
    exchanges: u32,
    first_exchange: Option<Instant>,
    period: f64,
}

static RUNS: AtomicU32 = AtomicU32::new(0);

/// `error` and its causes, `a: b: c`, each once.
fn chain(error: &dyn std::error::Error) -> String {
    let mut text = error.to_string();
    let mut cause = error.source();
    while let Some(c) = cause {
        text = format!("{text}: {c}");
        cause = c.source();
    }
    text
}

fn setup(message: impl Into<String>) -> LinkError {
    LinkError::Setup(message.into())
}

/// The repository root (this crate's parent directory).
fn repository() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf)
}

/// Where `cargo xtask mcu build` puts `image`.
pub fn built_image(image: &str) -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map_or_else(|| repository().join("target"), PathBuf::from);
    target
        .join("mcu")
        .join("thumbv7em-none-eabihf")
        .join("release")
        .join(image)
}

fn build_image(image: &str) -> Result<PathBuf, LinkError> {
    let status = Command::new("cargo")
        .args(["xtask", "mcu", "build"])
        .current_dir(repository())
        .stdout(Stdio::null())
        .status()
        .map_err(|e| setup(format!("cannot run `cargo xtask mcu build`: {e}")))?;
    if !status.success() {
        return Err(setup(format!(
            "`cargo xtask mcu build` failed ({status}); give the image as --bus qemu:<elf>"
        )));
    }
    Ok(built_image(image))
}

/// `program` on `PATH` (or the path itself when it names a file).
fn find_program(program: &std::ffi::OsStr) -> Option<PathBuf> {
    let path = Path::new(program);
    if path.components().count() > 1 {
        return path.is_file().then(|| path.to_path_buf());
    }
    std::env::var_os("PATH")?
        .to_str()?
        .split(':')
        .map(|dir| Path::new(dir).join(program))
        .find(|candidate| candidate.is_file())
}

/// Starts QEMU with `elf` and connects to the image.
///
/// # Errors
/// [`LinkError::Setup`] when QEMU or the image is missing, QEMU exits or never opens the
/// stream, or the image refuses the configuration (unknown preset, period, timing).
pub fn open(options: &QemuOptions, preset: Preset, period: f64) -> Result<QemuLink, LinkError> {
    let qemu = find_program(&options.qemu).ok_or_else(|| {
        setup(format!(
            "`{}` not found: the MCU image runs under QEMU's mps2-an386 machine (Debian: \
             `apt-get install -t bookworm-backports qemu-system-arm`, or `cargo xtask setup`)",
            options.qemu.to_string_lossy()
        ))
    })?;
    if options.timing == Timing::Realtime && options.transport == Transport::Semihosting {
        return Err(setup(
            "real time needs the UART image (--qemu-transport uart): a semihosting read \
             stops the emulated CPU until the simulator writes",
        ));
    }
    let elf = match &options.elf {
        Some(elf) => elf.clone(),
        None => build_image(options.transport.image())?,
    };
    if !elf.is_file() {
        return Err(setup(format!("no MCU image at {}", elf.display())));
    }
    // QEMU runs in its own directory.
    let elf = elf
        .canonicalize()
        .map_err(|e| setup(format!("{}: {e}", elf.display())))?;
    // The image decides which periods it can step at; the packet carries whole µs.
    let period_us = (period * 1e6).round();
    if !(1.0..=f64::from(u32::MAX)).contains(&period_us) {
        return Err(setup(format!("control period {period} s")));
    }
    // Within 1..=u32::MAX after the check above.
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let period_us = period_us as u32;

    let base = std::env::temp_dir();
    let run_dir = RunDir::create(&base, RUNS.fetch_add(1, Ordering::Relaxed)).map_err(|e| {
        setup(format!(
            "cannot create a directory in {}: {e}",
            base.display()
        ))
    })?;
    let dir = run_dir.path().to_path_buf();
    let icount = options.timing == Timing::Lockstep;
    let mut command = qemu_command(&qemu, &elf, options.transport, icount, &dir);
    let stdout = match &options.log {
        Some(path) => File::create(path)
            .map_err(|e| setup(format!("cannot write {}: {e}", path.display())))?
            .into(),
        None => Stdio::null(),
    };
    let stderr = File::create(dir.join("qemu.stderr"))
        .map_err(|e| setup(format!("cannot write in {}: {e}", dir.display())))?;
    let stderr_reader = File::open(dir.join("qemu.stderr")).ok();
    command
        .current_dir(&dir)
        .stdin(Stdio::null())
        .stdout(stdout)
        .stderr(stderr);
    // The FIFOs exist before QEMU starts (the image opens them at once).
    let fifos = match options.transport {
        Transport::Semihosting => Some(
            StreamBus::make_fifos(&dir).map_err(|e| setup(format!("QEMU link: {}", chain(&e))))?,
        ),
        Transport::Uart => None,
    };
    let child = command
        .spawn()
        .map_err(|e| setup(format!("cannot start {}: {e}", qemu.display())))?;
    let mut process = QemuProcess {
        child,
        dir: run_dir,
        stderr: stderr_reader,
    };
    let opened = match &fifos {
        Some((to_node, from_node)) => {
            StreamBus::open_fifos(to_node, from_node, BOOT_TIMEOUT, || process.alive())
        }
        None => StreamBus::connect_socket(&dir.join("uart.sock"), BOOT_TIMEOUT, || process.alive()),
    };
    let mut bus = opened.map_err(|e| {
        let exited = process.wait_exit(Duration::ZERO);
        setup(format!(
            "QEMU ({}) did not open the image's stream: {}{}\n{}",
            elf.display(),
            chain(&e),
            exited.map_or_else(String::new, |code| format!(" (QEMU exited with {code})")),
            process.stderr()
        ))
    })?;
    configure(&mut bus, &mut process, preset, period_us, options.timing)?;
    // The image answered, so both ends hold the stream open (the semihosting image opens
    // `from-node` after `to-node`): nothing in the directory is needed any more.
    process.remove_dir();
    let name = format!(
        "the {} image under QEMU mps2-an386 ({})",
        options.transport.image(),
        match options.transport {
            Transport::Semihosting => "semihosting FIFOs",
            Transport::Uart => "UART0 on a socket",
        }
    );
    let link = BusLink::new(bus, name, options.timing, period, options.timeout)?;
    Ok(QemuLink {
        link,
        process,
        elf,
        transport: options.transport,
        icount,
        exchanges: 0,
        first_exchange: None,
        period,
    })
}

fn qemu_command(
    qemu: &Path,
    elf: &Path,
    transport: Transport,
    icount: bool,
    dir: &Path,
) -> Command {
    // Under setpriv, the kernel kills QEMU when this process dies (even by SIGKILL).
    let mut command = match find_program("setpriv".as_ref()) {
        Some(setpriv) => {
            let mut command = Command::new(setpriv);
            command.args(["--pdeathsig", "KILL", "--"]).arg(qemu);
            command
        }
        None => Command::new(qemu),
    };
    // `-display none -monitor none`, not `-nographic`: the monitor must not write into the
    // defmt log on standard output.
    command.args([
        "-cpu",
        "cortex-m4",
        "-machine",
        "mps2-an386",
        "-display",
        "none",
        "-monitor",
        "none",
        "-semihosting-config",
        "enable=on,target=native",
    ]);
    if icount {
        // Deterministic virtual time: 1 instruction = 128 ns, so the image's SysTick readings
        // convert to exact instruction counts.
        command.arg("-icount").arg(format!("shift={ICOUNT_SHIFT}"));
    }
    match transport {
        Transport::Semihosting => {
            command.args(["-serial", "null"]);
        }
        Transport::Uart => {
            let socket = dir.join("uart.sock");
            command
                .arg("-chardev")
                .arg(format!(
                    "socket,id=uart0,path={},server=on,wait=on",
                    socket.display()
                ))
                .args(["-serial", "chardev:uart0"]);
        }
    }
    command.arg("-kernel").arg(elf);
    command
}

fn configure(
    bus: &mut StreamBus,
    process: &mut QemuProcess,
    preset: Preset,
    period_us: u32,
    timing: Timing,
) -> Result<(), LinkError> {
    let timing = match timing {
        Timing::Lockstep => StreamTiming::Lockstep,
        Timing::Realtime => StreamTiming::Realtime,
    };
    bus.send_configure(&Configure {
        period_us,
        timing,
        preset: preset.name(),
    })
    .map_err(|e| setup(format!("sending the configuration: {e:?}")))?;
    // In slices, so that an image that stops at boot (a failed self-test, a fault) is
    // reported when QEMU exits, not after the whole timeout.
    let started = Instant::now();
    let answer = loop {
        let answer = bus.wait_control(BOOT_POLL).map_err(|e| {
            setup(format!(
                "the image closed its stream: {e:?}\n{}",
                process.stderr()
            ))
        })?;
        if answer.is_some() || started.elapsed() >= BOOT_TIMEOUT {
            break answer;
        }
        if let Some(code) = process.exit_code() {
            return Err(setup(format!(
                "QEMU exited (status {code}) before the image answered the configuration\n{}",
                process.stderr()
            )));
        }
    };
    match answer {
        Some(Control::Ready(ConfigStatus::Accepted)) => Ok(()),
        Some(Control::Ready(status)) => Err(setup(format!(
            "the image refused the configuration (preset {}, period {period_us} µs, {timing:?}): \
             {status:?}",
            preset.name()
        ))),
        Some(other) => Err(setup(format!(
            "the image answered the configuration with {other:?}"
        ))),
        None => Err(setup(format!(
            "no answer to the configuration within {} s\n{}",
            BOOT_TIMEOUT.as_secs(),
            process.stderr()
        ))),
    }
}

impl QemuLink {
    /// QEMU's process ID (tests check that it is gone after the link).
    pub fn qemu_pid(&self) -> u32 {
        self.process.id()
    }

    /// QEMU's working directory (removed once the stream is open).
    pub fn work_dir(&self) -> &Path {
        self.process.dir.path()
    }

    /// The simulator's end of the stream.
    pub fn link(&self) -> &BusLink<StreamBus> {
        &self.link
    }

    /// The simulator's end of the stream, to inject bytes or take control packets.
    pub fn link_mut(&mut self) -> &mut BusLink<StreamBus> {
        &mut self.link
    }

    /// Ends the run: the end-of-run marker out, the image's report in, QEMU's exit status 0.
    ///
    /// # Errors
    /// [`LinkError::Transport`] without a report or a clean exit.
    pub fn end(&mut self) -> Result<ImageReport, LinkError> {
        let wall = self.first_exchange.map(|t| t.elapsed());
        let bus = self.link.bus_mut();
        bus.send_end_of_run()
            .map_err(|e| LinkError::Transport(format!("end-of-run marker: {e:?}")))?;
        let started = Instant::now();
        let report = loop {
            let left = FINISH_TIMEOUT.saturating_sub(started.elapsed());
            match bus.wait_control(left) {
                Ok(Some(Control::EndOfRun(bytes))) => break RunReport::from_bytes(&bytes),
                Ok(Some(_)) => {}
                Ok(None) | Err(_) => break None,
            }
        };
        let report = report.ok_or_else(|| {
            LinkError::Transport(format!(
                "the image sent no end-of-run report\n{}",
                self.process.stderr()
            ))
        })?;
        match self.process.wait_exit(FINISH_TIMEOUT) {
            Some(0) => {}
            code => {
                return Err(LinkError::Transport(format!(
                    "QEMU exited with {code:?} after the run\n{}",
                    self.process.stderr()
                )));
            }
        }
        let image = ImageReport {
            report,
            exchanges: self.exchanges,
            wall,
            period: self.period,
            icount: self.icount,
        };
        if image.icount {
            image.check_calibration().map_err(LinkError::Transport)?;
        }
        Ok(image)
    }
}

/// What the image reported, with the simulator's wall time for the run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImageReport {
    /// The image's own figures.
    pub report: RunReport,
    /// Exchanges (ticks) of the run.
    pub exchanges: u32,
    /// Wall time from the first exchange to the end-of-run marker.
    pub wall: Option<Duration>,
    /// Control period \[s\].
    pub period: f64,
    /// QEMU ran with `-icount shift=`[`ICOUNT_SHIFT`] (step costs are instruction counts).
    pub icount: bool,
}

impl ImageReport {
    /// Checks that the image's calibration loop took [`TICKS_PER_INSTRUCTION`] SysTick ticks
    /// per instruction (QEMU ran with `-icount shift=`[`ICOUNT_SHIFT`]), so that its step
    /// costs are exact instruction counts.
    ///
    /// # Errors
    /// What the calibration gave instead.
    pub fn check_calibration(&self) -> Result<(), String> {
        let r = &self.report;
        let instructions =
            f64::from(r.calibration_instructions) + f64::from(r.calibration_overhead);
        let ratio = f64::from(r.calibration_ticks) / instructions.max(1.0);
        if (ratio - TICKS_PER_INSTRUCTION).abs() > 1e-3 {
            return Err(format!(
                "the image's SysTick calibration gives {ratio:.4} ticks per instruction, not \
                 {TICKS_PER_INSTRUCTION} (was QEMU run with -icount shift={ICOUNT_SHIFT}?)"
            ));
        }
        Ok(())
    }

    /// Mean node step \[instructions\].
    pub fn mean_instructions(&self) -> f64 {
        #[allow(clippy::cast_precision_loss)] // counts far below 2^52
        let sum = self.report.step_sum as f64;
        sum / f64::from(self.report.steps.max(1))
    }

    /// Wall time per tick \[ms\].
    pub fn ms_per_tick(&self) -> Option<f64> {
        let wall = self.wall?;
        Some(wall.as_secs_f64() * 1e3 / f64::from(self.exchanges.max(1)))
    }
}

impl FlightComputer for QemuLink {
    fn exchange(
        &mut self,
        tick: u32,
        sensor: Option<&protocol::SensorFrame>,
        operator: &[OperatorCommand],
    ) -> Result<protocol::ActuatorFrame, LinkError> {
        self.first_exchange.get_or_insert_with(Instant::now);
        self.exchanges = self.exchanges.saturating_add(1);
        self.link.exchange(tick, sensor, operator)
    }

    fn status(&self) -> Option<protocol::Status> {
        self.link.status()
    }

    fn tap(&mut self, tap: super::tap::Tap) -> bool {
        self.link.tap(tap)
    }

    fn describe(&self) -> String {
        format!("{} ({})", self.link.describe(), self.elf.display())
    }

    fn finish(&mut self) -> Result<Option<FinishReport>, LinkError> {
        let image = self.end()?;
        Ok(Some(finish_report(&image, self.transport)))
    }
}

fn finish_report(image: &ImageReport, transport: Transport) -> FinishReport {
    let r = &image.report;
    let mean = image.mean_instructions();
    let mut lines = Vec::new();
    if image.icount {
        lines.push(format!(
            "  image: {} steps; node step (frames in, E2E, step, frames out) p50 {}, p99 {}, \
             max {}, mean {mean:.1} instructions (QEMU -icount shift={ICOUNT_SHIFT}, exact; not \
             Cortex-M4 cycles)",
            r.steps, r.step_p50, r.step_p99, r.step_max,
        ));
    } else {
        lines.push(format!(
            "  image: {} steps over {} timer periods, {} overruns",
            r.steps, r.timer_periods, r.overruns
        ));
    }
    lines.push(format!(
        "  image: stack {} B + statics {} B; stream {} packets in, {} refused",
        r.stack_bytes, r.static_bytes, r.stream_packets, r.stream_errors
    ));
    if let Some(ms) = image.ms_per_tick() {
        lines.push(format!(
            "  link ({}): {ms:.3} ms wall per tick, {:.1}x real time",
            transport.image(),
            image.period * 1e3 / ms
        ));
    }
    let json = serde_json::json!({
        "image": transport.image(),
        "icount": image.icount,
        "steps": r.steps,
        "step_instructions": if image.icount { serde_json::json!({
            "p50": r.step_p50,
            "p99": r.step_p99,
            "max": r.step_max,
            "mean": mean,
        }) } else { serde_json::Value::Null },
        "stack_bytes": r.stack_bytes,
        "static_bytes": r.static_bytes,
        "stream_packets": r.stream_packets,
        "stream_errors": r.stream_errors,
        "overruns": r.overruns,
        "timer_periods": r.timer_periods,
        "ms_per_tick": image.ms_per_tick(),
    });
    FinishReport { lines, json }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fresh, empty directory for one test.
    fn scratch(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("qemu-link-test-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn directories_of_gone_simulators_are_removed_and_live_ones_kept() {
        let base = scratch("stale");
        // Above the kernel's largest PID (2^22): never a live process.
        let gone = base.join("auv-qemu-4194305-0");
        let live = base.join(format!("auv-qemu-{}-3", std::process::id()));
        let other = base.join("auv-qemu-notapid-0");
        for dir in [&gone, &live, &other] {
            std::fs::create_dir_all(dir).unwrap();
            std::fs::write(dir.join("qemu.stderr"), "left over").unwrap();
        }
        remove_stale_dirs(&base);
        assert!(!gone.exists(), "a dead simulator's directory is removed");
        assert!(live.exists(), "a live simulator's directory is kept");
        assert!(other.exists(), "other names are not touched");
        let _ = std::fs::remove_dir_all(&base);
    }

    #[test]
    fn a_run_directory_goes_with_its_guard() {
        let base = scratch("guard");
        let dir = {
            let run = RunDir::create(&base, 7).unwrap();
            std::fs::write(run.path().join("qemu.stderr"), "x").unwrap();
            run.path().to_path_buf()
        };
        assert!(!dir.exists());
        let _ = std::fs::remove_dir_all(&base);
    }

    /// A stand-in for QEMU that opens the image's end of the FIFOs, takes the first byte of
    /// the configuration and exits with status 3 without answering (an image that stops at
    /// boot).
    #[test]
    fn an_image_that_stops_at_boot_is_reported_when_qemu_exits() {
        use std::os::unix::fs::PermissionsExt;
        let dir = scratch("stops-at-boot");
        std::fs::create_dir_all(&dir).unwrap();
        let fake = dir.join("fake-qemu");
        std::fs::write(
            &fake,
            "#!/bin/sh\nexec 3<to-node 4>from-node\nhead -c 1 <&3 >/dev/null\nexit 3\n",
        )
        .unwrap();
        std::fs::set_permissions(&fake, std::fs::Permissions::from_mode(0o755)).unwrap();
        let options = QemuOptions {
            elf: Some(fake.clone()),
            qemu: fake.clone().into_os_string(),
            ..QemuOptions::default()
        };
        let started = Instant::now();
        let error = open(&options, Preset::Remus100, 0.01)
            .err()
            .expect("no answer");
        assert!(
            error.to_string().contains("QEMU exited (status 3)"),
            "{error}"
        );
        // Not the boot timeout (60 s).
        assert!(
            started.elapsed() < Duration::from_secs(10),
            "{:?}",
            started.elapsed()
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}

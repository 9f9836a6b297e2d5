//! The HIL environment: the vcan interface, results, binaries, child processes.

use std::ffi::OsStr;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Output, Stdio};
use std::time::{Duration, Instant};

/// The vcan interface a test runs on.
#[derive(Clone, Debug)]
pub struct Vcan {
    /// Interface name (`vcan0`).
    pub iface: String,
    /// This test's results directory (fresh).
    pub results: PathBuf,
    /// `vm` or `native`: where timing figures come from.
    pub place: String,
}

fn env(name: &str) -> Option<String> {
    std::env::var(name).ok().filter(|v| !v.is_empty())
}

/// True when `iface` is an up CAN interface (ARPHRD_CAN, IFF_UP).
pub fn is_can_up(iface: &str) -> bool {
    let sys = Path::new("/sys/class/net").join(iface);
    let read = |f: &str| fs::read_to_string(sys.join(f)).unwrap_or_default();
    let flags = u32::from_str_radix(read("flags").trim().trim_start_matches("0x"), 16).unwrap_or(0);
    read("type").trim() == "280" && flags & 1 != 0
}

/// True when the HIL environment requires the vcan tests to run (`AUV_HIL_REQUIRED=1`).
pub fn required() -> bool {
    env("AUV_HIL_REQUIRED").as_deref() == Some("1")
}

/// The interface for `test`, or `None` after saying why the test does not run.
///
/// # Panics
/// When `AUV_HIL_REQUIRED=1` and the interface is not an up CAN interface: under the HIL
/// command an absent bus is a failure, never a skip.
pub fn vcan(test: &str) -> Option<Vcan> {
    let named = env("AUV_VCAN");
    let iface = named.clone().unwrap_or_else(|| "vcan0".to_owned());
    if !is_can_up(&iface) {
        assert!(
            !required(),
            "{test}: AUV_HIL_REQUIRED=1 but {iface} is not an up CAN interface"
        );
        println!(
            "{test}: vcan is absent ({iface} is not an up CAN interface): not run here; \
             `cargo xtask hil` runs it (in a VM when the kernel has no vcan)"
        );
        return None;
    }
    if named.is_none() && !required() {
        // vcan0 exists on this workstation but nobody asked for it: run anyway, say so.
        println!("{test}: using {iface} (AUV_VCAN unset)");
    }
    Some(Vcan {
        iface,
        results: results_dir(test),
        place: env("AUV_HIL_WHERE").unwrap_or_else(|| "native".to_owned()),
    })
}

/// A fresh directory for `test`'s files: under `AUV_HIL_RESULTS` (written back from the VM)
/// or `target/integration-tests/`.
pub fn results_dir(test: &str) -> PathBuf {
    let base = env("AUV_HIL_RESULTS").map_or_else(
        || {
            Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("..")
                .join("target")
                .join("integration-tests")
        },
        PathBuf::from,
    );
    let dir = base.join(test);
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("create {}: {e}", dir.display()));
    dir
}

/// The workspace binary `name` (`autopilot`, `host-sim`): in `AUV_BIN_DIR`, else next to the
/// running test binary (`target/<profile>/`).
///
/// # Panics
/// When it is not there, with the command that builds it.
pub fn bin(name: &str) -> PathBuf {
    let beside_this_test = || {
        let exe = std::env::current_exe().expect("current_exe");
        // target/<profile>/deps/<test> -> target/<profile>
        exe.parent()
            .and_then(Path::parent)
            .map(Path::to_path_buf)
            .expect("test binary directory")
    };
    built(name, "AUV_BIN_DIR", beside_this_test, "")
}

/// The release build of the workspace binary `name`, for runs that must keep real time in
/// the TCG VM (a debug plant is slower than real time there): in `AUV_RELEASE_BIN_DIR`, else
/// `target/release/`.
///
/// # Panics
/// When it is not there, with the command that builds it.
pub fn release_bin(name: &str) -> PathBuf {
    let release = || {
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("..")
            .join("target")
            .join("release")
    };
    built(name, "AUV_RELEASE_BIN_DIR", release, "--release ")
}

/// `name` in the directory `variable` names, else in `default()`; `profile` is the cargo
/// flag that builds it, for the message.
fn built(name: &str, variable: &str, default: impl FnOnce() -> PathBuf, profile: &str) -> PathBuf {
    let path = env(variable).map_or_else(default, PathBuf::from).join(name);
    assert!(
        path.is_file(),
        "{} not found: build it with `cargo build {profile}-p auv-linux -p host-sim --bins` \
         (or set {variable})",
        path.display()
    );
    path
}

/// `name` on PATH (can-utils, python), or the bare name (the error comes when run).
pub fn tool(name: &str) -> PathBuf {
    std::env::var_os("PATH")
        .and_then(|path| {
            std::env::split_paths(&path)
                .map(|dir| dir.join(name))
                .find(|p| p.is_file())
        })
        .unwrap_or_else(|| PathBuf::from(name))
}

/// A synthetic sensor frame for tick `tick`: level at 1.5 m/s and 1200 rpm, heading and depth
/// (from `heading` rad and 5 m) creeping by `drift` per tick so that no two frames are
/// alike (the frozen-sensor check stays quiet). For link tests that fly no plant.
pub fn drifting_sensor(tick: u32, heading: f32, drift: f32) -> protocol::SensorFrame {
    #[allow(clippy::cast_precision_loss)]
    let drift = tick as f32 * drift;
    protocol::SensorFrame {
        tick,
        heading: heading + drift,
        depth: 5.0 + drift,
        speed: 1.5,
        rpm: 1200.0,
        ..protocol::SensorFrame::default()
    }
}

/// A Python that starts, or `None` after saying why `test` does not run.
///
/// # Panics
/// When `AUV_HIL_REQUIRED=1` and no Python starts: under the HIL command a missing peer is a
/// failure, never a skip.
pub fn python_available(test: &str) -> Option<PathBuf> {
    let program = python();
    let starts = Command::new(&program)
        .arg("--version")
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|status| status.success());
    if starts {
        return Some(program);
    }
    assert!(
        !required(),
        "{test}: AUV_HIL_REQUIRED=1 but {} does not start",
        program.display()
    );
    println!(
        "{test}: python3 is absent ({} does not start): not run here; `cargo xtask setup` \
         installs it and `cargo xtask ci` runs it",
        program.display()
    );
    None
}

/// The Python with python-can (`AUV_PYTHON`, else `python3`).
pub fn python() -> PathBuf {
    env("AUV_PYTHON").map_or_else(|| tool("python3"), PathBuf::from)
}

/// A child process that is killed (by its own handle, never by name) when dropped.
pub struct Process {
    name: String,
    child: Option<Child>,
}

impl Process {
    /// Starts `program` with `args`, stdout and stderr to `<log>` (a file).
    ///
    /// # Panics
    /// When it cannot be started.
    pub fn spawn<I, S>(name: &str, program: &Path, args: I, log: &Path) -> Self
    where
        I: IntoIterator<Item = S>,
        S: AsRef<OsStr>,
    {
        let out = fs::File::create(log).unwrap_or_else(|e| panic!("create {}: {e}", log.display()));
        let err = out.try_clone().expect("duplicate log handle");
        let mut command = Command::new(program);
        command
            .args(args)
            .stdin(Stdio::null())
            .stdout(out)
            .stderr(err);
        Self::from_command(name, &mut command)
    }

    /// Starts a prepared `command`.
    ///
    /// # Panics
    /// When it cannot be started.
    pub fn from_command(name: &str, command: &mut Command) -> Self {
        let child = command
            .spawn()
            .unwrap_or_else(|e| panic!("start {name} ({:?}): {e}", command.get_program()));
        Self {
            name: name.to_owned(),
            child: Some(child),
        }
    }

    /// Its process ID.
    pub fn pid(&self) -> u32 {
        self.child.as_ref().map_or(0, Child::id)
    }

    /// Sends `signal` (`STOP`, `CONT`, `TERM`, `INT`) to this process only.
    pub fn signal(&self, signal: &str) {
        let status = Command::new(tool("kill"))
            .arg(format!("-{signal}"))
            .arg(self.pid().to_string())
            .status()
            .expect("run kill");
        assert!(
            status.success(),
            "kill -{signal} {} ({})",
            self.pid(),
            self.name
        );
    }

    /// Waits up to `timeout` for it to exit.
    pub fn wait(&mut self, timeout: Duration) -> Option<ExitStatus> {
        let child = self.child.as_mut()?;
        let started = Instant::now();
        loop {
            if let Ok(Some(status)) = child.try_wait() {
                self.child = None;
                return Some(status);
            }
            if started.elapsed() > timeout {
                return None;
            }
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    /// Stops it with SIGINT (so it prints its summary) and waits; kills it if it lingers.
    pub fn stop(&mut self) -> Option<ExitStatus> {
        self.child.as_ref()?;
        self.signal("INT");
        let status = self.wait(Duration::from_secs(10));
        if status.is_none() {
            self.kill();
        }
        status
    }

    fn kill(&mut self) {
        if let Some(mut child) = self.child.take() {
            let _ = child.kill();
            let _ = child.wait();
        }
    }
}

impl Drop for Process {
    fn drop(&mut self) {
        self.kill();
    }
}

/// Runs `program` to completion (killed after `timeout`); its output.
///
/// # Panics
/// When it cannot be started or does not finish in time.
pub fn run<I, S>(program: &Path, args: I, timeout: Duration) -> Output
where
    I: IntoIterator<Item = S>,
    S: AsRef<OsStr>,
{
    let child = Command::new(program)
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("start {}: {e}", program.display()));
    let id = child.id();
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(child.wait_with_output());
    });
    match rx.recv_timeout(timeout) {
        Ok(output) => output.unwrap_or_else(|e| panic!("wait for {}: {e}", program.display())),
        Err(_) => {
            // Ours: kill it by its PID, then fail.
            let _ = Command::new(tool("kill"))
                .arg("-KILL")
                .arg(id.to_string())
                .status();
            panic!("{} did not finish within {timeout:?}", program.display());
        }
    }
}

/// Text of stdout and stderr.
pub fn text(output: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    )
}

/// Waits until `path` holds a line containing `needle` (a child's log), up to `timeout`.
pub fn wait_for_text(path: &Path, needle: &str, timeout: Duration) -> bool {
    let started = Instant::now();
    while started.elapsed() < timeout {
        if fs::read_to_string(path).is_ok_and(|t| t.contains(needle)) {
            return true;
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    false
}

/// Starts the `autopilot` binary on `iface` with `args` (besides `--bus` and
/// `--report <dir>/<name>.json`), its output in `<dir>/<name>.log`, and waits until it is on the bus.
///
/// # Panics
/// When it does not report itself started within 60 s.
pub fn start_autopilot(iface: &str, dir: &Path, name: &str, args: &[&str]) -> Process {
    start_autopilot_with(&[], &bin("autopilot"), iface, dir, name, args)
}

/// [`start_autopilot`] of the binary `program`, started through `launcher` (`["chrt", "-f",
/// "50"]`: a real-time priority, as a vehicle computer runs its control loop) when not empty.
///
/// # Panics
/// When it does not report itself started within 60 s.
pub fn start_autopilot_with(
    launcher: &[&str],
    program: &Path,
    iface: &str,
    dir: &Path,
    name: &str,
    args: &[&str],
) -> Process {
    let log = dir.join(format!("{name}.log"));
    let report = dir.join(format!("{name}.json"));
    let mut all: Vec<String> = launcher.iter().skip(1).map(|a| (*a).to_owned()).collect();
    if !launcher.is_empty() {
        all.push(program.display().to_string());
    }
    all.extend([
        "--bus".to_owned(),
        iface.to_owned(),
        "--report".to_owned(),
        report.display().to_string(),
    ]);
    all.extend(args.iter().map(|a| (*a).to_owned()));
    let started = launcher
        .first()
        .map_or_else(|| program.to_path_buf(), |first| tool(first));
    let process = Process::spawn(name, &started, &all, &log);
    assert!(
        wait_for_text(&log, "autopilot: node 1 on", Duration::from_secs(60)),
        "the autopilot did not start: {}",
        fs::read_to_string(&log).unwrap_or_default()
    );
    process
}

/// The JSON summary an autopilot started by [`start_autopilot`] wrote on exit.
///
/// # Panics
/// When it is missing or not JSON.
pub fn autopilot_report(dir: &Path, name: &str) -> serde_json::Value {
    let path = dir.join(format!("{name}.json"));
    let text = fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

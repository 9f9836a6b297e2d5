//! Bus peers we did not write: can-utils and python-can (`tests/peers/*.py`).

use std::fs;
use std::path::{Path, PathBuf};
use std::time::Duration;

use crate::hil::{Process, python, run, text, tool, wait_for_text};

/// How long a can-utils or python one-shot may take (TCG VM included).
const ONE_SHOT: Duration = Duration::from_secs(60);

/// The directory of the python peers.
pub fn peers_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("peers")
}

/// The frame [`Candump::start`] sends until candump shows it (ID 0x7FE: not a protocol ID).
pub const MARKER: &str = "7FE#C0FFEE";

/// `candump -L <iface>` writing to a log file, started and seen to receive.
pub struct Candump {
    process: Process,
    /// The log (`candump -L` format).
    pub log: PathBuf,
}

impl Candump {
    /// Starts candump on `iface` into `<dir>/<name>.log` and waits until it shows a marker
    /// frame (ID 0x7FE, outside the protocol's table), so nothing sent after this is missed.
    /// Start it before the autopilot, which would count the marker as an unknown ID.
    ///
    /// # Panics
    /// When candump does not show the marker within 30 s.
    pub fn start(iface: &str, dir: &Path, name: &str) -> Self {
        let log = dir.join(format!("{name}.log"));
        let stderr_log = dir.join(format!("{name}.stderr"));
        let out = fs::File::create(&log).expect("create candump log");
        let err = fs::File::create(&stderr_log).expect("create candump stderr");
        let mut command = std::process::Command::new(tool("candump"));
        command
            // 8 MiB receive queue (SO_RCVBUFFORCE as root): candump must not drop frames
            // while the VM's two vCPUs are busy with the run.
            .args(["-L", "-r", "8388608", iface])
            .stdin(std::process::Stdio::null())
            .stdout(out)
            .stderr(err);
        let process = Process::from_command(name, &mut command);
        let marker = MARKER;
        let mut seen = false;
        for _ in 0..60 {
            cansend(iface, marker);
            if wait_for_text(&log, marker, Duration::from_millis(500)) {
                seen = true;
                break;
            }
        }
        assert!(seen, "candump on {iface} never showed the marker frame");
        Self { process, log }
    }

    /// Stops candump (SIGINT flushes its output) and returns the log's path.
    pub fn stop(mut self) -> PathBuf {
        let _ = self.process.stop();
        self.log.clone()
    }
}

/// The protocol message on one line of a candump log, if it holds a frame that decodes
/// (markers, error frames and rejected frames give `None`).
pub fn decode_line(line: &str) -> Option<protocol::Message> {
    decode_frame(line).map(|decoded| decoded.message)
}

/// [`decode_line`] with the stream and E2E counter of the frame.
pub fn decode_frame(line: &str) -> Option<protocol::Decoded> {
    let frame = host_sim::decode::parse::parse_line(line).ok()??;
    let host_sim::decode::parse::Payload::Data { id, data, .. } = frame.payload else {
        return None;
    };
    protocol::decode(u16::try_from(id).ok()?, &data).ok()
}

/// The protocol messages of a candump log, in bus order.
///
/// # Panics
/// When the log cannot be read.
pub fn captured(log: &Path) -> Vec<protocol::Message> {
    let text = fs::read_to_string(log).expect("read the candump capture");
    text.lines().filter_map(decode_line).collect()
}

/// `cansend <iface> <frame>` (`123#DEADBEEF`, `123##1...` for CAN FD).
///
/// # Panics
/// When cansend fails.
pub fn cansend(iface: &str, frame: &str) {
    let output = run(&tool("cansend"), [iface, frame], ONE_SHOT);
    assert!(
        output.status.success(),
        "cansend {iface} {frame}: {}",
        text(&output)
    );
}

/// `cangen <iface> <args...>` to completion (give it `-n <count>`).
///
/// # Panics
/// When cangen fails.
pub fn cangen(iface: &str, args: &[&str]) {
    let mut all = vec![iface];
    all.extend_from_slice(args);
    let output = run(&tool("cangen"), &all, ONE_SHOT);
    assert!(output.status.success(), "cangen {all:?}: {}", text(&output));
}

/// `canplayer -I <log> <iface>=<logged iface>`: replays a candump log onto `iface` at the
/// pace of the log's own timestamps (each frame as long after the first as it was captured).
///
/// Not `-t -g <ms>`: with `-t` canplayer in the TCG VM sent a whole capture as one burst
/// (frames about 25 µs apart, whatever `-g` asked), which the kernel then drops in part at
/// a receiver that is slower than the burst.
///
/// # Panics
/// When canplayer fails.
pub fn canplayer(iface: &str, logged_iface: &str, log: &Path) {
    let map = format!("{iface}={logged_iface}");
    let log = log.display().to_string();
    let args = ["-I", log.as_str(), map.as_str()];
    let output = run(&tool("canplayer"), args, ONE_SHOT);
    assert!(
        output.status.success(),
        "canplayer {args:?}: {}",
        text(&output)
    );
}

/// Runs `peers/operator.py <iface> <args...>`; its stdout.
///
/// # Panics
/// When python fails.
pub fn operator(iface: &str, args: &[&str]) -> String {
    let script = peers_dir().join("operator.py");
    let mut all = vec![script.display().to_string(), iface.to_owned()];
    all.extend(args.iter().map(|a| (*a).to_owned()));
    let output = run(&python(), &all, ONE_SHOT);
    assert!(
        output.status.success(),
        "operator.py {args:?}: {}",
        text(&output)
    );
    String::from_utf8_lossy(&output.stdout).into_owned()
}

/// The python-can E2E monitor (`peers/e2e_monitor.py`) listening on `iface`.
pub struct E2eMonitor {
    process: Process,
    out: PathBuf,
}

impl E2eMonitor {
    /// Starts it and waits until it listens.
    ///
    /// # Panics
    /// When it does not report ready within 60 s.
    pub fn start(iface: &str, dir: &Path) -> Self {
        let out = dir.join("e2e_monitor.json");
        let script = peers_dir().join("e2e_monitor.py");
        let process = Process::spawn(
            "e2e_monitor.py",
            &python(),
            [
                script.display().to_string(),
                iface.to_owned(),
                out.display().to_string(),
            ],
            &dir.join("e2e_monitor.log"),
        );
        let ready = with_suffix(&out, ".ready");
        assert!(
            wait_for_file(&ready, Duration::from_secs(60)),
            "e2e_monitor.py did not start (see {})",
            dir.join("e2e_monitor.log").display()
        );
        Self { process, out }
    }

    /// Stops it; its per-stream statistics.
    ///
    /// # Panics
    /// When it does not write them within 120 s (it first drains its queue).
    pub fn finish(mut self) -> serde_json::Value {
        fs::write(with_suffix(&self.out, ".stop"), b"").expect("write stop file");
        let status = self.process.wait(Duration::from_secs(120));
        assert!(
            status.is_some_and(|s| s.success()),
            "e2e_monitor.py failed: {status:?}"
        );
        let text = fs::read_to_string(&self.out).expect("read e2e_monitor.json");
        serde_json::from_str(&text).expect("e2e_monitor.json is JSON")
    }
}

fn with_suffix(path: &Path, suffix: &str) -> PathBuf {
    let mut name = path.as_os_str().to_owned();
    name.push(suffix);
    PathBuf::from(name)
}

fn wait_for_file(path: &Path, timeout: Duration) -> bool {
    let started = std::time::Instant::now();
    while started.elapsed() < timeout {
        if path.exists() {
            return true;
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    false
}

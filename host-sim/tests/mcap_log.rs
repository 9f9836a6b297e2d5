//! `host-sim run --log mcap` (and `mcap-json`): the MCAP file read back by the `mcap` crate's
//! reader and, independently, by the `mcap` Python package (`mcap-ros2-support` decoding
//! the CDR messages), each checked against the CSV of the same run.
//!
//! The Python check needs python3 with `mcap`, `mcap-ros2-support` and `python-can`
//! (`cargo xtask setup` installs them): without them it says why and returns, and it fails
//! under `AUV_HIL_REQUIRED=1` (`cargo xtask ci`'s `mcap` stage).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("host-sim-mcap-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// Flies 12 s of the heading step with `args`, into `dir`.
fn run(dir: &Path, args: &[&str]) {
    let out = Command::new(env!("CARGO_BIN_EXE_host-sim"))
        .args(["run", "remus_heading_step", "--set", "duration=12"])
        .args(["--no-plots", "--quiet", "--out"])
        .arg(dir)
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn file(dir: &Path, suffix: &str) -> PathBuf {
    dir.join(format!("remus_heading_step.{suffix}"))
}

/// A python3 that imports mcap, mcap_ros2 and can, or `None` after saying why `test` does not
/// run.
fn python(test: &str) -> Option<PathBuf> {
    let program = std::env::var_os("AUV_PYTHON").map_or_else(|| "python3".into(), PathBuf::from);
    let imports = Command::new(&program)
        .args(["-c", "import mcap, mcap_ros2, can"])
        .output();
    let why = match &imports {
        Ok(out) if out.status.success() => return Some(program),
        Ok(out) => String::from_utf8_lossy(&out.stderr).trim().to_owned(),
        Err(e) => format!("{} does not start: {e}", program.display()),
    };
    assert!(
        std::env::var("AUV_HIL_REQUIRED").as_deref() != Ok("1"),
        "{test}: AUV_HIL_REQUIRED=1 but the Python MCAP reader is missing: {why}"
    );
    println!(
        "{test}: python3 with mcap, mcap-ros2-support and python-can is absent ({why}): not \
         run here; `cargo xtask setup` installs them and `cargo xtask ci` runs it"
    );
    None
}

fn check(python: &Path, files: &[PathBuf]) -> std::process::Output {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/mcap_check.py");
    Command::new(python)
        .arg(script)
        .args(files)
        .output()
        .unwrap()
}

#[test]
fn the_python_mcap_reader_finds_the_csv_s_values_and_the_capture_s_frames() {
    let test = "the_python_mcap_reader_finds_the_csv_s_values_and_the_capture_s_frames";
    let Some(python) = python(test) else {
        return;
    };
    let dir = temp("python");
    run(&dir, &["--bus", "memory", "--capture", "--log", "csv,mcap"]);
    let files = [
        file(&dir, "mcap"),
        file(&dir, "csv"),
        file(&dir, "candump.log"),
    ];
    let out = check(&python, &files);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("/plant/state cdr auv_sim/PlantState (ros2msg) 1200"),
        "{stdout}"
    );
    assert!(stdout.contains("ok: 1200 ticks"), "{stdout}");

    // The check is not blind: one value changed in the CSV is found.
    let csv = std::fs::read_to_string(&files[1]).unwrap();
    let mut lines: Vec<String> = csv.lines().map(str::to_owned).collect();
    let mut fields: Vec<String> = lines[600].split(',').map(str::to_owned).collect();
    fields[4] = "10.5".to_owned(); // depth_m
    lines[600] = fields.join(",");
    std::fs::write(&files[1], lines.join("\n") + "\n").unwrap();
    let out = check(&python, &files[..2]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(!out.status.success(), "{stdout}");
    assert!(
        stdout.contains("MISMATCH: /plant/state.depth_m at tick 599"),
        "{stdout}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_python_mcap_reader_reads_the_json_messages_too() {
    let test = "the_python_mcap_reader_reads_the_json_messages_too";
    let Some(python) = python(test) else {
        return;
    };
    let dir = temp("python-json");
    run(&dir, &["--log", "csv,mcap-json"]);
    let out = check(&python, &[file(&dir, "mcap"), file(&dir, "csv")]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{stdout}");
    assert!(
        stdout.contains("/sensors json auv_sim/SensorReading (jsonschema) 1200"),
        "{stdout}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The `mcap` crate's reader: every channel's encoding and schema, one message per tick on
/// the per-tick channels, and the plant state's first fields (CDR: `uint32 tick` at 4,
/// `float64 time_s` at 12) equal to the CSV's.
#[test]
fn the_mcap_crate_reads_back_every_channel_and_the_csv_s_ticks() {
    let dir = temp("rust");
    run(&dir, &["--bus", "memory", "--capture", "--log", "csv,mcap"]);
    let bytes = std::fs::read(file(&dir, "mcap")).unwrap();
    let csv = std::fs::read_to_string(file(&dir, "csv")).unwrap();
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    let frames = std::fs::read_to_string(file(&dir, "candump.log"))
        .unwrap()
        .lines()
        .count();

    let mut counts: BTreeMap<String, usize> = BTreeMap::new();
    for message in mcap::MessageStream::new(&bytes).unwrap() {
        let message = message.unwrap();
        let channel = &message.channel;
        let schema = channel.schema.as_ref().unwrap();
        assert_eq!(channel.message_encoding, "cdr");
        assert_eq!(schema.encoding, "ros2msg");
        assert_eq!(message.publish_time, message.log_time);
        let n = counts.entry(channel.topic.clone()).or_default();
        if channel.topic == "/plant/state" {
            let data = &message.data;
            assert_eq!(data[..4], [0, 1, 0, 0], "CDR little-endian header");
            let tick = u32::from_le_bytes(data[4..8].try_into().unwrap());
            let time = f64::from_le_bytes(data[12..20].try_into().unwrap());
            let row = &rows[*n];
            assert_eq!(tick.to_string(), row[0]);
            assert_eq!(time.to_bits(), row[1].parse::<f64>().unwrap().to_bits());
            assert_eq!(message.log_time, u64::from(tick) * 10_000_000);
            assert!(
                std::str::from_utf8(&schema.data)
                    .unwrap()
                    .starts_with("uint32 tick\nfloat64 time_s\n")
            );
        }
        *n += 1;
    }
    let per_tick = [
        "/plant/state",
        "/commands",
        "/fins",
        "/mode",
        "/faults",
        "/sensors",
    ];
    for topic in per_tick {
        assert_eq!(counts.get(topic), Some(&rows.len()), "{topic}: {counts:?}");
    }
    assert_eq!(counts.get("/can"), Some(&frames), "{counts:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

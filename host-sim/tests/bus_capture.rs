//! `host-sim run --bus memory --capture`: every frame of the run in a candump log, read back
//! line by line and checked against the CSV of the same run.

use host_sim::decode::parse::{Payload, parse_line};
use protocol::Message;
use std::path::PathBuf;
use std::process::Command;

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("host-sim-capture-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn host_sim() -> Command {
    Command::new(env!("CARGO_BIN_EXE_host-sim"))
}

/// The CSV's rows as fields, without the header.
fn rows(csv: &str) -> Vec<Vec<&str>> {
    csv.lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect()
}

/// A CSV field's f32, as bits (the log's floats round-trip exactly).
fn bits(field: &str) -> u32 {
    field.parse::<f32>().unwrap().to_bits()
}

#[test]
fn the_capture_holds_every_tick_s_frames_and_matches_the_csv() {
    let dir = temp("heading");
    let status = host_sim()
        .args(["run", "remus_heading_step", "--bus", "memory", "--capture"])
        .args(["--set", "duration=12", "--no-plots", "--quiet", "--out"])
        .arg(&dir)
        .status()
        .unwrap();
    assert!(status.success());
    let capture = std::fs::read_to_string(dir.join("remus_heading_step.candump.log")).unwrap();
    let csv = std::fs::read_to_string(dir.join("remus_heading_step.csv")).unwrap();
    let rows = rows(&csv);
    assert_eq!(rows.len(), 1200);

    let (mut actuators, mut sensors, mut heartbeats) = (0usize, 0usize, 0usize);
    let mut last_time = 0.0;
    for line in capture.lines() {
        let frame = parse_line(line).unwrap().expect("a frame on every line");
        assert_eq!(frame.iface, "memory");
        let time = frame.time.expect("a timestamp");
        assert!(time >= last_time, "{line}");
        last_time = time;
        let Payload::Data {
            id,
            fd: true,
            extended: false,
            data,
        } = frame.payload
        else {
            panic!("not a CAN FD data frame: {line}");
        };
        let id = u16::try_from(id).unwrap();
        let message = protocol::decode(id, &data).expect("passes E2E").message;
        // The frames of tick k are stamped k·T.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)] // 0..1200
        let tick = (time * 100.0).round() as usize;
        let row = &rows[tick];
        match message {
            Message::Actuator(a) => {
                actuators += 1;
                assert_eq!(a.tick as usize, tick, "{line}");
                assert_eq!(row[0], tick.to_string());
                // fin0_cmd_rad and rpm_cmd, bit for bit.
                assert_eq!(bits(row[23]), a.surfaces[0].to_bits(), "{line}");
                assert_eq!(bits(row[28]), a.rpm.to_bits(), "{line}");
            }
            Message::Sensor(s) => {
                sensors += 1;
                assert_eq!(s.tick as usize, tick, "{line}");
                assert_eq!(row[32], "1");
                assert_eq!(bits(row[35]), s.heading.to_bits(), "{line}");
                assert_eq!(bits(row[37]), s.depth.to_bits(), "{line}");
            }
            Message::Heartbeat(h) if h.node == protocol::NodeId::SIMULATOR => heartbeats += 1,
            _ => {}
        }
    }
    assert_eq!(actuators, rows.len());
    assert_eq!(heartbeats, rows.len());
    assert_eq!(sensors, rows.iter().filter(|r| r[32] == "1").count());
    assert!(sensors > 1000, "{sensors} sensor frames");

    // `host-sim decode` reads the capture as a clean log (exit 0 without --allow-errors).
    let decoded = host_sim()
        .arg("decode")
        .arg(dir.join("remus_heading_step.candump.log"))
        .arg("--quiet")
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&decoded.stdout);
    assert!(decoded.status.success(), "{stdout}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_capture_without_a_bus_is_refused() {
    let dir = temp("no-bus");
    let out = host_sim()
        .args(["run", "remus_heading_step", "--capture", "--quiet", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(stderr.contains("--bus"), "{stderr}");
    assert!(!dir.exists() || std::fs::read_dir(&dir).unwrap().count() == 0);
    let _ = std::fs::remove_dir_all(&dir);
}

//! A CAN tool reads the bus with nothing but `protocol/auv.dbc`: cantools decodes a capture
//! of a closed-loop run (the firmware node behind the in-memory bus, every frame both ways
//! written in candump's format) and every signal of every frame is checked against what the
//! project logged: the run's records (the sensor frame sent and the actuator frame received
//! each tick, the mode and faults after it) and `protocol::decode` of the same frame (every
//! field, the E2E counter and CRC). One frame of each kind the run does not send (manual
//! command, parameter messages, the operator's heartbeat) and the golden frames of
//! `docs/protocol.md` are appended to the capture.
//!
//! Needs `python3` with cantools (`cargo xtask setup` installs it); without them the test
//! says so and returns, except under the HIL runner (`AUV_HIL_REQUIRED=1`), where that is a
//! failure.

// Signal values are whole numbers below 2^32 or f32s, carried exactly in f64.
#![allow(
    clippy::cast_possible_truncation,
    clippy::cast_sign_loss,
    clippy::float_cmp
)]

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::fs;
use std::sync::{Arc, Mutex};
use std::time::Duration;

use auv_bus::{Bus, BusError};
use auv_core::FaultFlags;
use auv_linux::WaitBus;
use host_sim::link::bus::{BusLink, Timing};
use host_sim::link::memory::NodeOnMemory;
use host_sim::scenario::Scenario;
use integration_tests::hil;
use integration_tests::peers::peers_dir;
use integration_tests::scenarios::{HilScenario, workspace};
use protocol::layout::{self, Role};
use protocol::{
    Frame, Heartbeat, ManualCommand, ManualDemand, Message, MessageKind, NodeId, NodeState,
    PROTOCOL_VERSION, ParamAck, ParamGet, ParamSet, ParamStatus, Transmitter, VirtualAxes,
};
use serde_json::Value;

/// A 45° heading step at 2 s, 10 s long: every stream of a closed-loop run, ~1,000 ticks.
const SCENARIO: HilScenario = HilScenario {
    name: "dbc_heading_step",
    source: "remus_heading_step",
    replace: &[
        ("duration =", "duration = 10.0"),
        ("start =", "start = 2.0"),
    ],
};

/// A bus that keeps a copy of every frame that passes, in order.
struct Tap<B> {
    inner: B,
    frames: Arc<Mutex<Vec<Frame>>>,
}

impl<B: Bus> Bus for Tap<B> {
    fn send(&mut self, frame: &Frame) -> Result<(), BusError> {
        self.frames.lock().unwrap().push(*frame);
        self.inner.send(frame)
    }

    fn receive(&mut self) -> Result<Frame, BusError> {
        let frame = self.inner.receive()?;
        self.frames.lock().unwrap().push(frame);
        Ok(frame)
    }
}

impl<B: WaitBus> WaitBus for Tap<B> {
    fn wait(&mut self, timeout: Option<Duration>) -> Result<bool, BusError> {
        self.inner.wait(timeout)
    }
}

/// Python with cantools, or why the test does not run.
fn python_with_cantools() -> Option<std::path::PathBuf> {
    let python = hil::python_available("dbc_capture")?;
    let output = hil::run(&python, ["-c", "import cantools"], Duration::from_secs(60));
    if output.status.success() {
        return Some(python);
    }
    assert!(
        !hil::required(),
        "dbc_capture: AUV_HIL_REQUIRED=1 but {} cannot import cantools: {}",
        python.display(),
        hil::text(&output)
    );
    println!(
        "dbc_capture: cantools is not installed for {}: not run here; `cargo xtask setup` \
         installs it and `cargo xtask ci` runs it",
        python.display()
    );
    None
}

/// The golden frames of `docs/protocol.md` (one per message): a CAN tool reads them too.
fn golden_frames() -> Vec<Frame> {
    let page = fs::read_to_string(workspace().join("docs/protocol.md")).unwrap();
    let golden = page
        .split("## Golden frames")
        .nth(1)
        .expect("a golden frames section");
    let frames: Vec<Frame> = golden
        .lines()
        .filter(|line| line.starts_with("| `"))
        .map(|line| {
            let columns: Vec<&str> = line.rsplitn(4, " | ").collect();
            let id = u16::from_str_radix(columns[1].trim_start_matches("0x"), 16).unwrap();
            let bytes: Vec<u8> = columns[0]
                .trim_matches(|c| c == '`' || c == '|' || c == ' ')
                .split(' ')
                .map(|b| u8::from_str_radix(b, 16).unwrap())
                .collect();
            Frame::new(id, &bytes).unwrap()
        })
        .collect();
    assert!(frames.len() >= MessageKind::ALL.len(), "{frames:?}");
    frames
}

/// Frames of the kinds a heading step does not send.
fn extra_frames() -> Vec<Frame> {
    let mut tx = Transmitter::new();
    let messages = [
        Message::ManualCommand(ManualCommand {
            rpm: 800.0,
            demand: ManualDemand::Surfaces([0.1, -0.2, 0.3, -0.4, 0.05]),
        }),
        Message::ManualCommand(ManualCommand {
            rpm: -250.0,
            demand: ManualDemand::Axes(VirtualAxes {
                roll: 0.01,
                pitch: -0.02,
                yaw: 0.03,
            }),
        }),
        Message::ParamSet(ParamSet {
            key: 513,
            value: 2.5,
        }),
        Message::ParamAck(ParamAck {
            key: 513,
            status: ParamStatus::Inconsistent,
            value: 1.25,
        }),
        Message::ParamAck(ParamAck {
            key: 9999,
            status: ParamStatus::UnknownKey,
            value: f32::NAN,
        }),
        Message::ParamGet(ParamGet { key: 40_000 }),
        Message::Heartbeat(Heartbeat {
            node: NodeId::OPERATOR,
            state: NodeState::Degraded,
            version: PROTOCOL_VERSION,
            uptime_ms: 4_000_000_000,
        }),
    ];
    messages.iter().map(|m| tx.encode(m).unwrap()).collect()
}

fn candump(frames: &[Frame]) -> String {
    let mut out = String::new();
    for (index, frame) in frames.iter().enumerate() {
        let hex: String = frame.payload().iter().map(|b| format!("{b:02X}")).collect();
        // One frame per millisecond; "##0": an FD frame without bit-rate switch.
        let (s, ms) = (index / 1000, index % 1000);
        let _ = writeln!(out, "({s:010}.{ms:03}000) mem {:03X}##0{hex}", frame.id());
    }
    out
}

/// The signal name of each fault bit in the DBC: `fault_` + the flag's name, in lower case.
fn fault_bit(name: &str) -> Option<u32> {
    let flag = name.strip_prefix("fault_")?;
    if let Some(bit) = flag.strip_prefix("reserved_") {
        return bit.parse().ok();
    }
    FaultFlags::ALL
        .iter()
        .find(|(_, n)| n.to_lowercase() == flag)
        .map(|(f, _)| f.bits().trailing_zeros())
}

/// What `protocol` says every signal of `frame` is, by name (faults as one u16).
fn expected_signals(frame: &Frame) -> (Message, BTreeMap<&'static str, f64>) {
    let decoded = protocol::decode(frame.id(), frame.payload()).unwrap();
    let mut signals = BTreeMap::new();
    let crc = u16::from_le_bytes([frame.payload()[0], frame.payload()[1]]);
    signals.insert("e2e_crc", f64::from(crc));
    signals.insert("e2e_counter", f64::from(decoded.counter));
    layout::fields(&decoded.message, &mut |name, value| {
        signals.insert(name, value);
    });
    (decoded.message, signals)
}

fn number(value: &Value, what: &str) -> f64 {
    match value {
        Value::Number(n) => n.as_f64().unwrap(),
        Value::Object(f) => f64::from(f32::from_bits(
            u32::try_from(f["f32"].as_u64().unwrap()).unwrap(),
        )),
        other => panic!("{what}: {other}"),
    }
}

/// Compares cantools' decoding of one frame with `protocol`'s; the cantools values by name.
fn check_frame(frame: &Frame, entry: &Value) -> BTreeMap<String, f64> {
    let (message, expected) = expected_signals(frame);
    let what = format!("{message:?}");
    assert_eq!(entry["id"], u64::from(frame.id()), "{what}");
    assert_eq!(entry["fd"], true, "{what}");
    assert_eq!(entry["len"], frame.len(), "{what}");
    let mut got: BTreeMap<String, f64> = entry["signals"]
        .as_object()
        .unwrap()
        .iter()
        .map(|(name, value)| (name.clone(), number(value, name)))
        .collect();
    // The status's fault bits, one signal each in the DBC, back into the u16.
    let bits: Vec<String> = got
        .keys()
        .filter(|n| n.starts_with("fault_"))
        .cloned()
        .collect();
    if message.kind() == MessageKind::Status {
        assert_eq!(bits.len(), 16, "{what}");
        let mut faults = 0u32;
        for name in &bits {
            let bit = fault_bit(name).unwrap_or_else(|| panic!("no fault bit named {name}"));
            faults |= (got.remove(name).unwrap() as u32) << bit;
        }
        got.insert("faults".to_owned(), f64::from(faults));
    }
    let names: Vec<&str> = got.keys().map(String::as_str).collect();
    let expected_names: Vec<&str> = expected.keys().copied().collect();
    assert_eq!(names, expected_names, "{what}");
    for (name, value) in &expected {
        let cantools = got[*name];
        assert!(
            cantools.to_bits() == value.to_bits() || (cantools.is_nan() && value.is_nan()),
            "{what}: {name} is {cantools} by the DBC, {value} by protocol"
        );
    }
    // Enum signals carry the names of the protocol's value tables.
    for signal in layout::signals(message.kind()) {
        if signal.values.is_empty() || matches!(signal.role, Role::Muxed(_)) {
            continue;
        }
        let index = expected[signal.name] as u8;
        let name = signal.values.iter().find(|(v, _)| *v == index).unwrap().1;
        assert_eq!(
            entry["choices"][signal.name], name,
            "{what}: {}",
            signal.name
        );
    }
    got
}

/// Every field of `logged` (what the run recorded at `tick`) is what cantools decoded.
fn assert_logged(decoded: &BTreeMap<String, f64>, logged: &Message, tick: u32) {
    layout::fields(logged, &mut |name, value| {
        assert_eq!(
            decoded[name].to_bits(),
            value.to_bits(),
            "tick {tick}: {name}"
        );
    });
}

#[test]
fn cantools_decodes_a_closed_loop_capture_with_only_the_dbc() {
    let Some(python) = python_with_cantools() else {
        return;
    };
    let dir = hil::results_dir("dbc_capture");
    let path = SCENARIO.write(&dir);
    let scenario = Scenario::from_file(&path).unwrap();
    let frames = Arc::new(Mutex::new(Vec::new()));
    let bus = Tap {
        inner: NodeOnMemory::new(scenario.preset, scenario.period).unwrap(),
        frames: Arc::clone(&frames),
    };
    let mut link = BusLink::new(
        bus,
        "a tapped in-memory bus".to_owned(),
        Timing::Lockstep,
        scenario.period,
        Duration::from_millis(10),
    )
    .unwrap();
    let (out, _, _) =
        host_sim::cli::run_scenario_reported(&scenario, &mut link, false, None).unwrap();
    let mut frames = frames.lock().unwrap().clone();
    let run_frames = frames.len();
    frames.extend(extra_frames());
    frames.extend(golden_frames());
    let capture = dir.join("capture.log");
    fs::write(&capture, candump(&frames)).unwrap();

    let decoded = dir.join("decoded.jsonl");
    let dbc = workspace().join("protocol/auv.dbc");
    let script = peers_dir().join("dbc_decode.py");
    let output = hil::run(
        &python,
        [
            script.as_os_str(),
            dbc.as_os_str(),
            capture.as_os_str(),
            decoded.as_os_str(),
        ],
        Duration::from_secs(300),
    );
    assert!(
        output.status.success(),
        "dbc_decode.py: {}",
        hil::text(&output)
    );
    let entries: Vec<Value> = fs::read_to_string(&decoded)
        .unwrap()
        .lines()
        .map(|line| serde_json::from_str(line).unwrap())
        .collect();
    assert_eq!(entries.len(), frames.len());

    // Every signal of every frame, against protocol's decoding of the same bytes.
    let mut by_kind: BTreeMap<String, usize> = BTreeMap::new();
    let mut sensors = BTreeMap::new();
    let mut actuators = BTreeMap::new();
    let mut statuses = BTreeMap::new();
    for (frame, entry) in frames.iter().zip(&entries) {
        let values = check_frame(frame, entry);
        let name = entry["name"].as_str().unwrap().to_owned();
        let tick = values.get("tick").map(|&t| t as u32);
        match (name.as_str(), tick) {
            ("SensorFrame", Some(tick)) => {
                sensors.insert(tick, values);
            }
            ("ActuatorFrame", Some(tick)) => {
                actuators.insert(tick, values);
            }
            ("Status", Some(tick)) => {
                statuses.insert(tick, (values, entry.clone()));
            }
            _ => {}
        }
        *by_kind.entry(name).or_default() += 1;
    }
    println!(
        "{run_frames} frames of the run + {} more: {by_kind:?}",
        frames.len() - run_frames
    );
    for kind in [
        "ActuatorFrame",
        "SensorFrame",
        "ModeRequest",
        "ManualCommand",
        "Setpoint",
        "Status",
        "ParamSet",
        "ParamAck",
        "ParamGet",
        "Heartbeat_Autopilot",
        "Heartbeat_Simulator",
        "Heartbeat_Operator",
    ] {
        assert!(
            by_kind.contains_key(kind),
            "no {kind} in the capture: {by_kind:?}"
        );
    }

    // And against the run's own log: what it sent and received each tick.
    assert_eq!(out.records.len(), scenario.ticks as usize);
    for record in &out.records {
        if let Some(sensor) = record.sensor {
            assert_logged(
                &sensors[&sensor.tick],
                &Message::Sensor(sensor),
                record.tick,
            );
        }
        let command = &actuators[&record.command.tick];
        assert_logged(command, &Message::Actuator(record.command), record.tick);
        if let Some((status, entry)) = statuses.get(&record.tick) {
            assert_eq!(
                entry["choices"]["mode"],
                format!("{:?}", record.mode),
                "tick {}",
                record.tick
            );
            assert_eq!(
                status["faults"],
                f64::from(record.faults),
                "tick {}",
                record.tick
            );
        }
    }
    let matched = out
        .records
        .iter()
        .filter(|r| statuses.contains_key(&r.tick))
        .count();
    assert!(
        matched * 2 > out.records.len(),
        "statuses of {matched} ticks only"
    );
}

//! The python peers' E2E code (`peers/e2e.py`, written from the protocol README) agrees
//! with the Rust crate, so when they check the bus in the HIL runs they check the same
//! thing independently. Needs only `python3` (no python-can, no vcan); without it the tests say so and return,
//! except under the HIL runner (`AUV_HIL_REQUIRED=1`), where that is a failure.

use std::path::Path;
use std::time::Duration;

use integration_tests::hil;
use integration_tests::peers::peers_dir;
use protocol::{
    ActuatorFrame, Heartbeat, Message, ModeRequest, NodeId, NodeState, PROTOCOL_VERSION, ParamSet,
    SensorFrame, Status, Transmitter,
};

fn python_says(python: &Path, script: &str) -> String {
    let program = format!(
        "import sys\nsys.path.insert(0, {:?})\nimport e2e\n{script}",
        peers_dir().display().to_string()
    );
    let output = hil::run(python, ["-c", program.as_str()], Duration::from_secs(60));
    assert!(output.status.success(), "python: {}", hil::text(&output));
    String::from_utf8_lossy(&output.stdout).trim().to_owned()
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

#[test]
fn python_accepts_every_frame_rust_writes_and_rejects_a_flipped_bit() {
    let Some(python) = hil::python_available("python_accepts_every_frame") else {
        return;
    };
    let mut tx = Transmitter::new();
    let messages = [
        Message::Sensor(SensorFrame {
            tick: 1 << 30,
            depth: 12.5,
            ..SensorFrame::default()
        }),
        Message::Actuator(ActuatorFrame {
            tick: 77,
            rpm: 900.0,
            ..ActuatorFrame::default()
        }),
        Message::Status(Status::default()),
        Message::ModeRequest(ModeRequest::Surface),
        Message::Heartbeat(Heartbeat {
            node: NodeId::SIMULATOR,
            state: NodeState::Operational,
            version: PROTOCOL_VERSION,
            uptime_ms: 123_456,
        }),
    ];
    let mut checks = String::new();
    for message in &messages {
        let frame = tx.encode(message).unwrap();
        let mut flipped = frame.payload().to_vec();
        flipped[3] ^= 0x10;
        checks.push_str(&format!(
            "print(e2e.check({}, bytes.fromhex('{}')), e2e.check({}, bytes.fromhex('{}')))\n",
            frame.id(),
            hex(frame.payload()),
            frame.id(),
            hex(&flipped)
        ));
    }
    let answer = python_says(&python, &checks);
    let lines: Vec<&str> = answer.lines().collect();
    assert_eq!(lines, vec!["True False"; messages.len()], "{answer}");
}

#[test]
fn rust_decodes_the_frames_python_protects() {
    let Some(python) = hil::python_available("rust_decodes_python_frames") else {
        return;
    };
    // ParamSet { key: 7, value: 1.5 } and ModeRequest::Autopilot (variant 2), counter 0.
    let answer = python_says(
        &python,
        "import struct\n\
         print(e2e.protect(0x050, 0, struct.pack('<Hf', 7, 1.5)).hex())\n\
         print(e2e.protect(0x030, 0, bytes([2])).hex())",
    );
    let mut lines = answer.lines();
    let param = decode_hex(lines.next().unwrap());
    let decoded = protocol::decode(protocol::id::PARAM_SET_ID, &param).unwrap();
    assert_eq!(
        decoded.message,
        Message::ParamSet(ParamSet { key: 7, value: 1.5 })
    );
    // 3-byte header + 2-byte key + 4-byte value = 9 bytes, padded to 12.
    assert_eq!(param.len(), 12);
    let mode = decode_hex(lines.next().unwrap());
    let decoded = protocol::decode(protocol::id::MODE_REQUEST_ID, &mode).unwrap();
    assert_eq!(
        decoded.message,
        Message::ModeRequest(ModeRequest::Autopilot)
    );
    assert_eq!(decoded.counter, 0);
}

fn decode_hex(text: &str) -> Vec<u8> {
    (0..text.len())
        .step_by(2)
        .map(|i| u8::from_str_radix(&text[i..i + 2], 16).unwrap())
        .collect()
}

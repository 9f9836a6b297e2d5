//! Sample messages shared by the integration tests.

#![allow(dead_code)] // each test file uses a different subset

use protocol::{
    ActuatorFrame, Heartbeat, LinkCounters, ManualCommand, ManualDemand, Message, MessageKind,
    Mode, ModeRequest, NodeId, NodeState, PROTOCOL_VERSION, ParamAck, ParamGet, ParamSet,
    ParamStatus, SensorFrame, Setpoint, Status, VirtualAxes,
};

/// One message per kind at its largest encoding (every varint at its maximum), so that its
/// frame has no padding or the least padding the kind allows.
pub fn largest(kind: MessageKind) -> Message {
    let surfaces = [0.35, -0.35, 0.2, -0.2, 0.1];
    match kind {
        MessageKind::Actuator => Message::Actuator(ActuatorFrame {
            tick: u32::MAX,
            surfaces,
            rpm: 1500.0,
            achieved: VirtualAxes {
                roll: 0.01,
                pitch: -0.2,
                yaw: 0.3,
            },
        }),
        MessageKind::Sensor => Message::Sensor(SensorFrame {
            tick: u32::MAX,
            roll: 0.05,
            pitch: -0.1,
            heading: 3.1,
            roll_rate: 0.01,
            pitch_rate: -0.02,
            yaw_rate: 0.17,
            depth: 20.0,
            speed: 1.5,
            surfaces,
            rpm: 1200.0,
        }),
        MessageKind::ModeRequest => Message::ModeRequest(ModeRequest::ResetFaults),
        MessageKind::ManualCommand => Message::ManualCommand(ManualCommand {
            demand: ManualDemand::Surfaces(surfaces),
            rpm: -300.0,
        }),
        MessageKind::Setpoint => Message::Setpoint(Setpoint {
            heading: -1.57,
            depth: 5.0,
            speed: 1.2,
        }),
        MessageKind::Status => Message::Status(Status {
            tick: u32::MAX,
            mode: Mode::Surface,
            faults: u16::MAX,
            overruns: u32::MAX,
            step_time_us: u32::MAX,
            link: LinkCounters {
                errors: u32::MAX,
                wrong_sequence: u32::MAX,
                repeated: u32::MAX,
                lost: u32::MAX,
                timeouts: u32::MAX,
                ignored: u32::MAX,
            },
        }),
        MessageKind::ParamSet => Message::ParamSet(ParamSet {
            key: u16::MAX,
            value: 0.25,
        }),
        MessageKind::ParamAck => Message::ParamAck(ParamAck {
            key: u16::MAX,
            status: ParamStatus::Read,
            value: 0.25,
        }),
        MessageKind::ParamGet => Message::ParamGet(ParamGet { key: u16::MAX }),
        MessageKind::Heartbeat => Message::Heartbeat(Heartbeat {
            node: NodeId::new(NodeId::MAX).unwrap(),
            state: NodeState::Fault,
            version: PROTOCOL_VERSION,
            uptime_ms: u32::MAX,
        }),
    }
}

/// One message per kind with small, typical values (short varints, so padded frames).
pub fn typical(kind: MessageKind) -> Message {
    match largest(kind) {
        Message::Actuator(m) => Message::Actuator(ActuatorFrame { tick: 7, ..m }),
        Message::Sensor(m) => Message::Sensor(SensorFrame { tick: 7, ..m }),
        Message::ModeRequest(_) => Message::ModeRequest(ModeRequest::Idle),
        Message::ManualCommand(m) => Message::ManualCommand(ManualCommand {
            demand: ManualDemand::Axes(VirtualAxes {
                roll: 0.0,
                pitch: 0.0,
                yaw: -0.07,
            }),
            ..m
        }),
        Message::Status(_) => Message::Status(Status {
            tick: 9,
            mode: Mode::Autopilot,
            step_time_us: 180,
            ..Status::default()
        }),
        Message::ParamSet(m) => Message::ParamSet(ParamSet { key: 3, ..m }),
        Message::ParamGet(_) => Message::ParamGet(ParamGet { key: 3 }),
        Message::ParamAck(m) => Message::ParamAck(ParamAck {
            key: 3,
            status: ParamStatus::Accepted,
            ..m
        }),
        Message::Heartbeat(m) => Message::Heartbeat(Heartbeat {
            node: NodeId::AUTOPILOT,
            state: NodeState::Operational,
            uptime_ms: 1000,
            ..m
        }),
        other => other,
    }
}

/// Every kind's largest and typical sample.
pub fn all_samples() -> Vec<Message> {
    MessageKind::ALL
        .iter()
        .flat_map(|&kind| [largest(kind), typical(kind)])
        .collect()
}

/// Re-computes the CRC of `bytes` for the stream of `id` with `counter`, so that a frame
/// with a deliberate length, padding or body fault reaches the check after the CRC.
pub fn reseal(id: u16, counter: u8, bytes: &mut [u8]) {
    let stream = protocol::Stream::from_can_id(id).unwrap();
    protocol::e2e::protect(stream.data_id(), counter, bytes).unwrap();
}

/// Every distinct frame of the samples (counter 0x5A), with the data ID of its stream.
pub fn sample_frames() -> Vec<(protocol::Frame, u16)> {
    let mut frames: Vec<(protocol::Frame, u16)> = Vec::new();
    for message in all_samples() {
        let frame = protocol::encode(&message, 0x5A).unwrap();
        if !frames.iter().any(|(known, _)| *known == frame) {
            frames.push((frame, message.stream().data_id()));
        }
    }
    frames
}

/// Flips bit `bit` (0 = least significant bit of byte 0) of `bytes`.
pub fn flip(bytes: &mut [u8], bit: usize) {
    bytes[bit / 8] ^= 1 << (bit % 8);
}

/// SplitMix64: a small deterministic generator, so statistical tests give the same answer
/// on every run.
pub struct SplitMix64(pub u64);

impl SplitMix64 {
    /// Next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A random byte.
    pub fn byte(&mut self) -> u8 {
        self.next_u64().to_le_bytes()[0]
    }

    /// Uniform in 0..n (n > 0; the modulo bias is below 2^-50 for the n used here).
    pub fn below(&mut self, n: usize) -> usize {
        usize::try_from(self.next_u64() % n as u64).unwrap_or(0)
    }
}

/// Every variant of each wire enum, in declaration (= wire index) order.
pub const MODE_REQUESTS: [ModeRequest; 5] = [
    ModeRequest::Idle,
    ModeRequest::Manual,
    ModeRequest::Autopilot,
    ModeRequest::Surface,
    ModeRequest::ResetFaults,
];
/// See [`MODE_REQUESTS`].
pub const MODES: [Mode; 5] = [
    Mode::Idle,
    Mode::Manual,
    Mode::Autopilot,
    Mode::Failsafe,
    Mode::Surface,
];
/// See [`MODE_REQUESTS`].
pub const PARAM_STATUSES: [ParamStatus; 7] = [
    ParamStatus::Accepted,
    ParamStatus::UnknownKey,
    ParamStatus::OutOfRange,
    ParamStatus::NotAllowed,
    ParamStatus::StorageFailed,
    ParamStatus::Inconsistent,
    ParamStatus::Read,
];
/// See [`MODE_REQUESTS`].
pub const NODE_STATES: [NodeState; 4] = [
    NodeState::Initializing,
    NodeState::Operational,
    NodeState::Degraded,
    NodeState::Fault,
];

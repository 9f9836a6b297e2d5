//! The layout table (`protocol::layout`, the source of the DBC) says where `encode` puts
//! every field: each signal read at its offset gives the field's value (as
//! `layout::fields` takes it from the Rust value), the signals tile the body without gaps
//! or overlaps, and the enum value tables are postcard's indices.

// Exact: every value is read back bit for bit, widened losslessly to f64.
#![allow(clippy::float_cmp)]

mod common;

use protocol::layout::{self, Encoding, HEADER, Role, Signal};
use protocol::{Message, MessageKind, decode, encode};

fn fields(message: &Message) -> Vec<(&'static str, f64)> {
    let mut out = Vec::new();
    layout::fields(message, &mut |name, value| out.push((name, value)));
    out
}

fn read(signal: &Signal, frame: &[u8]) -> f64 {
    let at = &frame[signal.offset..signal.offset + signal.encoding.size()];
    match signal.encoding {
        Encoding::U8 => at[0].into(),
        Encoding::U16 => u16::from_le_bytes([at[0], at[1]]).into(),
        Encoding::U32 => u32::from_le_bytes([at[0], at[1], at[2], at[3]]).into(),
        Encoding::F32 => f32::from_le_bytes([at[0], at[1], at[2], at[3]]).into(),
    }
}

/// The signals of a frame: the plain ones and those of the multiplexer's value.
fn present(kind: MessageKind, frame: &[u8]) -> Vec<Signal> {
    let signals = layout::signals(kind);
    let mux = signals
        .iter()
        .find(|s| s.role == Role::Multiplexer)
        .map(|s| read(s, frame));
    signals
        .iter()
        .filter(|s| match s.role {
            Role::Muxed(value) => Some(f64::from(value)) == mux,
            Role::Plain | Role::Multiplexer => true,
        })
        .copied()
        .collect()
}

fn samples() -> Vec<Message> {
    let mut out = common::all_samples();
    // Every field distinct, so a signal at a wrong offset cannot read the right value.
    for message in &mut out {
        if let Message::Sensor(m) = message {
            m.surfaces = [0.1, 0.2, 0.3, 0.4, 0.5];
        }
    }
    out
}

#[test]
fn every_signal_read_at_its_offset_is_its_field() {
    for message in samples() {
        let frame = encode(&message, 0x5A).unwrap();
        let signals = present(message.kind(), frame.payload());
        let names: Vec<&str> = signals.iter().map(|s| s.name).collect();
        let expected = fields(&message);
        let expected_names: Vec<&str> = expected.iter().map(|(name, _)| *name).collect();
        assert_eq!(names, expected_names, "{message:?}");
        for (signal, (_, value)) in signals.iter().zip(&expected) {
            assert_eq!(read(signal, frame.payload()), *value, "{}", signal.name);
        }
        assert_eq!(read(&HEADER[1], frame.payload()), 0x5A.into());
        let crc = protocol::e2e::frame_crc(message.stream().data_id(), frame.payload());
        assert_eq!(read(&HEADER[0], frame.payload()), crc.into());
    }
}

#[test]
fn the_signals_tile_the_body_and_the_rest_is_padding() {
    for message in samples() {
        let frame = encode(&message, 1).unwrap();
        let mut end = protocol::e2e::HEADER_LEN;
        for signal in present(message.kind(), frame.payload()) {
            assert_eq!(signal.offset, end, "{} of {message:?}", signal.name);
            end += signal.encoding.size();
        }
        assert!(
            frame.payload()[end..].iter().all(|&b| b == 0),
            "{message:?}"
        );
        assert_eq!(frame.len(), layout::frame_len(message.kind()));
        assert!(end <= layout::used_len(message.kind()));
    }
    assert_eq!(
        HEADER[0].offset + HEADER[0].encoding.size(),
        HEADER[1].offset
    );
}

fn check_values<T: Copy + core::fmt::Debug>(
    table: &[(u8, &str)],
    wrap: impl Fn(T) -> Message,
    all: &[T],
    kind: MessageKind,
    offset: usize,
) {
    assert_eq!(table.len(), all.len());
    for (&value, &(index, name)) in all.iter().zip(table) {
        assert_eq!(format!("{value:?}"), name);
        let frame = encode(&wrap(value), 0).unwrap();
        assert_eq!(frame.payload()[offset], index, "{name}");
    }
    // One past the table is not a variant: the table is complete.
    let mut bytes = encode(&wrap(all[0]), 0).unwrap().payload().to_vec();
    bytes[offset] = u8::try_from(table.len()).unwrap();
    protocol::e2e::protect(protocol::Stream::of(kind).data_id(), 0, &mut bytes).unwrap();
    let id = protocol::Stream::of(kind).can_id();
    assert!(decode(id, &bytes).is_err(), "{kind:?} {bytes:?}");
}

#[test]
fn enum_value_tables_are_the_wire_indices_and_complete() {
    use protocol::{Heartbeat, NodeId, PROTOCOL_VERSION, ParamAck, Status};
    check_values(
        &layout::MODE_VALUES,
        |mode| {
            Message::Status(Status {
                mode,
                ..Status::default()
            })
        },
        &common::MODES,
        MessageKind::Status,
        7,
    );
    check_values(
        &layout::MODE_REQUEST_VALUES,
        Message::ModeRequest,
        &common::MODE_REQUESTS,
        MessageKind::ModeRequest,
        3,
    );
    check_values(
        &layout::PARAM_STATUS_VALUES,
        |status| {
            Message::ParamAck(ParamAck {
                key: 1,
                status,
                value: 0.0,
            })
        },
        &common::PARAM_STATUSES,
        MessageKind::ParamAck,
        5,
    );
    let heartbeat = |state| {
        Message::Heartbeat(Heartbeat {
            node: NodeId::new(0).unwrap(),
            state,
            version: PROTOCOL_VERSION,
            uptime_ms: 0,
        })
    };
    check_values(
        &layout::NODE_STATE_VALUES,
        heartbeat,
        &common::NODE_STATES,
        MessageKind::Heartbeat,
        4,
    );
    assert_eq!(layout::MANUAL_DEMAND_VALUES, [(0, "Surfaces"), (1, "Axes")]);
    // Index 2 of the manual demand is not a variant either.
    let manual = common::largest(MessageKind::ManualCommand);
    let mut bytes = encode(&manual, 0).unwrap().payload().to_vec();
    bytes[7] = 2;
    let stream = manual.stream();
    protocol::e2e::protect(stream.data_id(), 0, &mut bytes).unwrap();
    assert!(decode(stream.can_id(), &bytes).is_err());
}

#[test]
fn frame_lengths_are_the_documented_ones() {
    let lengths: Vec<usize> = MessageKind::ALL
        .iter()
        .map(|&k| layout::frame_len(k))
        .collect();
    // Actuator, Sensor, ModeRequest, ManualCommand, Setpoint, Status, ParamSet, ParamAck,
    // ParamGet, Heartbeat.
    assert_eq!(lengths, [48, 64, 4, 32, 16, 48, 12, 12, 5, 12]);
    assert_eq!(layout::Encoding::U16.size(), 2);
}

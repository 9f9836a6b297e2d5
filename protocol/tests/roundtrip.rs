//! Every message survives encode -> decode, with the documented byte layout.

mod common;

use protocol::layout::frame_len as max_frame_len;
use protocol::{
    Decoded, Message, MessageKind, ModeRequest, NodeId, ParamAck, ParamGet, SensorFrame, Setpoint,
    Status, Stream, decode, encode,
};

#[test]
fn every_message_round_trips_with_its_counter_and_stream() {
    for message in common::all_samples() {
        for counter in [0u8, 1, 127, 255] {
            let frame = encode(&message, counter).unwrap();
            let decoded = decode(frame.id(), frame.payload()).unwrap();
            assert_eq!(
                decoded,
                Decoded {
                    message,
                    stream: message.stream(),
                    counter
                }
            );
        }
    }
}

#[test]
fn frames_use_the_table_id_and_their_kinds_one_length() {
    for kind in MessageKind::ALL {
        let frame = encode(&common::largest(kind), 0).unwrap();
        assert_eq!(frame.len(), max_frame_len(kind), "{kind:?}");
        let typical = encode(&common::typical(kind), 0).unwrap();
        assert_eq!(typical.len(), max_frame_len(kind), "{kind:?}");
        let expected_id = match kind {
            MessageKind::Heartbeat => 0x700 + 127,
            other => other.base_id(),
        };
        assert_eq!(frame.id(), expected_id, "{kind:?}");
    }
    // The sensor frame: 3 header + 60 body + 1 byte of padding.
    let sensor = encode(&common::largest(MessageKind::Sensor), 0).unwrap();
    assert_eq!(sensor.len(), 64);
}

#[test]
fn padding_is_zero_and_counter_sits_at_byte_two() {
    // Setpoint: 3 f32 = 12 body bytes, 15 bytes rounded up to 16: one byte of padding.
    let frame = encode(&common::typical(MessageKind::Setpoint), 200).unwrap();
    assert_eq!(frame.len(), 16);
    assert_eq!(frame.payload()[2], 200);
    assert_eq!(frame.payload()[15], 0);
}

#[test]
fn golden_frames_match_an_independent_implementation() {
    // Computed with a bit-by-bit CRC-16/CCITT-FALSE in Python, from the README layout:
    // CRC over [counter, body.., padding.., data ID lo, data ID hi, len lo, len hi].
    // ModeRequest::Autopilot = variant 2, counter 5, CAN 0x030, data ID 0xA030, 4 bytes:
    // CRC([05 02 30 A0 04 00]) = 0x5423, stored little-endian.
    let frame = encode(&Message::ModeRequest(ModeRequest::Autopilot), 5).unwrap();
    assert_eq!(frame.id(), 0x030);
    assert_eq!(frame.payload(), &[0x23, 0x54, 0x05, 0x02]);

    // Setpoint {1.0, 2.0, 0.5}, counter 0: f32 little-endian, 1 byte of padding to 16.
    let setpoint = Message::Setpoint(Setpoint {
        heading: 1.0,
        depth: 2.0,
        speed: 0.5,
    });
    let frame = encode(&setpoint, 0).unwrap();
    let expected: [u8; 16] = [
        0x17, 0x36, 0x00, 0x00, 0x00, 0x80, 0x3f, 0x00, 0x00, 0x00, 0x40, 0x00, 0x00, 0x00, 0x3f,
        0x00,
    ];
    assert_eq!(frame.payload(), &expected);

    // ParamGet {key: 201}, counter 3, CAN 0x052: key as the fixed-size u16 [C9 00], 5 bytes
    // (the peers' e2e.py `protect(0x052, 3, struct.pack("<H", 201))`).
    let frame = encode(&Message::ParamGet(ParamGet { key: 201 }), 3).unwrap();
    assert_eq!(frame.id(), 0x052);
    assert_eq!(frame.payload(), &[0xa4, 0x05, 0x03, 0xc9, 0x00]);
}

#[test]
fn every_enum_variant_round_trips() {
    let (mode_requests, modes) = (common::MODE_REQUESTS, common::MODES);
    let (statuses, states) = (common::PARAM_STATUSES, common::NODE_STATES);
    let mut messages: Vec<Message> = mode_requests.map(Message::ModeRequest).to_vec();
    messages.extend(modes.map(|mode| {
        Message::Status(Status {
            mode,
            ..Status::default()
        })
    }));
    messages.extend(statuses.map(|status| {
        Message::ParamAck(ParamAck {
            key: 1,
            status,
            value: 0.0,
        })
    }));
    messages.extend(
        states.map(|state| match common::typical(MessageKind::Heartbeat) {
            Message::Heartbeat(heartbeat) => {
                Message::Heartbeat(protocol::Heartbeat { state, ..heartbeat })
            }
            other => other,
        }),
    );
    for message in messages {
        let frame = encode(&message, 9).unwrap();
        assert_eq!(
            decode(frame.id(), frame.payload()).unwrap().message,
            message
        );
    }
}

#[test]
fn non_finite_values_pass_through_bit_exact() {
    // The protocol carries floats as they are; the firmware's range checks reject them.
    let nan = f32::from_bits(0x7FC0_1234);
    let message = Message::Sensor(SensorFrame {
        roll: nan,
        pitch: f32::INFINITY,
        heading: f32::NEG_INFINITY,
        depth: -0.0,
        ..SensorFrame::default()
    });
    let frame = encode(&message, 1).unwrap();
    let Message::Sensor(back) = decode(frame.id(), frame.payload()).unwrap().message else {
        panic!("not a sensor frame");
    };
    assert_eq!(back.roll.to_bits(), 0x7FC0_1234);
    assert_eq!(back.pitch.to_bits(), f32::INFINITY.to_bits());
    assert_eq!(back.heading.to_bits(), f32::NEG_INFINITY.to_bits());
    assert_eq!(back.depth.to_bits(), (-0.0f32).to_bits());
}

#[test]
fn heartbeat_of_each_node_goes_on_its_own_id() {
    for raw in [0u8, 1, 2, 64, 127] {
        let node = NodeId::new(raw).unwrap();
        let Message::Heartbeat(template) = common::typical(MessageKind::Heartbeat) else {
            unreachable!()
        };
        let message = Message::Heartbeat(protocol::Heartbeat { node, ..template });
        let frame = encode(&message, 0).unwrap();
        assert_eq!(frame.id(), 0x700 + u16::from(raw));
        let decoded = decode(frame.id(), frame.payload()).unwrap();
        assert_eq!(decoded.stream, Stream::heartbeat(node));
    }
}

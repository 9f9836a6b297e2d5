//! Frames with the wrong data ID, CAN ID, length, padding or body are rejected, each with
//! its own error (docs/faults.md, row 9). Faults behind the CRC are tested on frames whose
//! CRC was recomputed ("resealed"), so each check is shown to work on its own.

mod common;

use protocol::e2e::{self, HEADER_LEN};
use protocol::layout::frame_len as max_frame_len;
use protocol::{
    BodyError, DecodeError, Message, MessageKind, ModeRequest, NodeId, Stream, decode, encode,
};

#[test]
fn a_frame_under_another_known_id_fails_the_crc_or_the_length() {
    // Same length, different data ID: the CRC binds the body to its stream; a kind of
    // another length is refused before the CRC is computed.
    for kind in MessageKind::ALL {
        let frame = encode(&common::typical(kind), 3).unwrap();
        for other in MessageKind::ALL.into_iter().filter(|&other| other != kind) {
            let id = Stream::of(other).can_id();
            let expected = if max_frame_len(other) == frame.len() {
                DecodeError::Crc
            } else {
                DecodeError::BadLength
            };
            assert_eq!(
                decode(id, frame.payload()),
                Err(expected),
                "{kind:?} as {other:?}"
            );
        }
    }
    // The same for another node's heartbeat (12 bytes, like both parameter messages).
    let heartbeat = encode(&common::typical(MessageKind::Heartbeat), 3).unwrap();
    assert_eq!(decode(0x702, heartbeat.payload()), Err(DecodeError::Crc));
}

#[test]
fn a_frame_protected_with_the_wrong_data_id_fails_the_crc() {
    let mut bytes = encode(&common::typical(MessageKind::Actuator), 3)
        .unwrap()
        .payload()
        .to_vec();
    // Right CAN ID, CRC computed with the sensor stream's data ID.
    e2e::protect(Stream::of(MessageKind::Sensor).data_id(), 3, &mut bytes).unwrap();
    assert_eq!(decode(0x010, &bytes), Err(DecodeError::Crc));
    // And with a data ID of another protocol using the same CAN ID (no 0xA000 prefix).
    e2e::protect(0x0010, 3, &mut bytes).unwrap();
    assert_eq!(decode(0x010, &bytes), Err(DecodeError::Crc));
}

#[test]
fn ids_outside_the_table_are_unknown() {
    let frame = encode(&common::typical(MessageKind::Sensor), 0).unwrap();
    for id in [
        0x000u16, 0x011, 0x021, 0x041, 0x6FF, 0x780, 0x7FF, 0x800, 0xFFFF,
    ] {
        assert_eq!(decode(id, frame.payload()), Err(DecodeError::UnknownId(id)));
    }
}

#[test]
fn lengths_that_are_not_fd_sizes_or_shorter_than_the_header_are_bad() {
    let frame = encode(&common::largest(MessageKind::Sensor), 0).unwrap();
    for len in [0usize, 1, 2, 9, 10, 11, 13, 33, 63] {
        let bytes = &frame.payload()[..len];
        assert_eq!(
            decode(frame.id(), bytes),
            Err(DecodeError::BadLength),
            "len {len}"
        );
    }
    let mut long = frame.payload().to_vec();
    long.push(0);
    assert_eq!(decode(frame.id(), &long), Err(DecodeError::BadLength));
}

#[test]
fn truncated_or_extended_frames_are_a_bad_length() {
    // A DLC error on the bus: the receiver sees a different FD size of the same bytes.
    let frame = encode(&common::typical(MessageKind::Setpoint), 0).unwrap(); // 16 bytes
    assert_eq!(
        decode(frame.id(), &frame.payload()[..12]),
        Err(DecodeError::BadLength)
    );
    let mut longer = frame.payload().to_vec();
    longer.resize(20, 0);
    assert_eq!(decode(frame.id(), &longer), Err(DecodeError::BadLength));
}

/// Largest body of a kind, by hand (fixed-size integers, f32 = 4 bytes, enum index 1 byte).
fn largest_body_len(kind: MessageKind) -> usize {
    match kind {
        MessageKind::Actuator => 4 + 5 * 4 + 4 + 3 * 4, // tick, surfaces, rpm, achieved = 40
        MessageKind::Sensor => 4 + 8 * 4 + 5 * 4 + 4,   // tick, 8 states, surfaces, rpm = 60
        MessageKind::ModeRequest => 1,                  // variant index
        MessageKind::ManualCommand => 4 + 1 + 5 * 4,    // rpm, variant Surfaces, 5 angles = 25
        MessageKind::Setpoint => 3 * 4,                 // 12
        MessageKind::Status => 4 + 1 + 2 + 4 + 4 + 6 * 4, // tick, mode, faults, 2 + 6 counts = 39
        MessageKind::ParamSet => 2 + 4,                 // key, value = 6
        MessageKind::ParamAck => 2 + 1 + 4,             // key, status, value = 7
        MessageKind::ParamGet => 2,                     // key
        MessageKind::Heartbeat => 1 + 1 + 2 + 4,        // node, state, version, uptime = 8
    }
}

/// Body length of `common::typical(kind)`: the largest, but for the manual command's axes.
fn typical_body_len(kind: MessageKind) -> usize {
    match kind {
        MessageKind::ManualCommand => 4 + 1 + 3 * 4, // rpm, variant Axes, 3 axes = 17
        other => largest_body_len(other),
    }
}

#[test]
fn every_frame_of_a_kind_has_the_hand_computed_length() {
    for kind in MessageKind::ALL {
        let expected = protocol::dlc::round_up(HEADER_LEN + largest_body_len(kind)).unwrap();
        assert_eq!(max_frame_len(kind), expected, "{kind:?}");
        for message in [common::typical(kind), common::largest(kind)] {
            assert_eq!(encode(&message, 0).unwrap().len(), expected, "{kind:?}");
        }
    }
}

#[test]
fn a_resealed_frame_of_another_fd_size_is_a_bad_length() {
    // Valid CRC, zero padding, but the next FD size up or down: only the kind's size is valid.
    for kind in MessageKind::ALL {
        let frame = encode(&common::typical(kind), 4).unwrap();
        let bigger = protocol::dlc::round_up(frame.len() + 1);
        let smaller = protocol::dlc::FD_LENGTHS
            .iter()
            .map(|&len| usize::from(len))
            .rfind(|&len| len < frame.len() && len >= HEADER_LEN);
        for len in [bigger, smaller].into_iter().flatten() {
            let mut bytes = frame.payload().to_vec();
            bytes.resize(len, 0);
            common::reseal(frame.id(), 4, &mut bytes);
            assert_eq!(
                decode(frame.id(), &bytes),
                Err(DecodeError::BadLength),
                "{kind:?} in {len} bytes"
            );
        }
    }
}

#[test]
fn a_resealed_frame_with_non_zero_padding_is_bad_padding() {
    let mut tested = 0;
    for kind in MessageKind::ALL {
        let frame = encode(&common::typical(kind), 4).unwrap();
        let body_end = HEADER_LEN + typical_body_len(kind);
        for position in body_end..frame.len() {
            let mut bytes = frame.payload().to_vec();
            bytes[position] = 0x01;
            common::reseal(frame.id(), 4, &mut bytes);
            assert_eq!(
                decode(frame.id(), &bytes),
                Err(DecodeError::BadPadding),
                "{kind:?}"
            );
            tested += 1;
        }
    }
    // Padding bytes, in MessageKind order: 5 + 1 + 0 + 12 + 1 + 6 + 3 + 2 + 0 + 1 = 31.
    assert_eq!(tested, 31);
}

#[test]
fn a_resealed_frame_cut_inside_the_body_is_truncated() {
    // A mode request's variant index 0x80 says "a varint byte follows", past the frame.
    let mut bytes = vec![0, 0, 0, 0x80];
    common::reseal(0x030, 0, &mut bytes);
    assert_eq!(
        decode(0x030, &bytes),
        Err(DecodeError::Body(BodyError::Truncated))
    );
}

#[test]
fn a_resealed_unknown_enum_variant_is_a_bad_value() {
    // ModeRequest has variants 0..=4; 5 is not one of them.
    let mut bytes = vec![0, 0, 0, 5];
    common::reseal(0x030, 0, &mut bytes);
    assert_eq!(
        decode(0x030, &bytes),
        Err(DecodeError::Body(BodyError::BadValue))
    );
    let mut good = vec![0, 0, 0, 4];
    common::reseal(0x030, 0, &mut good);
    assert_eq!(
        decode(0x030, &good).map(|d| d.message),
        Ok(Message::ModeRequest(ModeRequest::ResetFaults))
    );
}

#[test]
fn a_resealed_over_long_enum_index_is_non_canonical() {
    // ParamAck {key: 3, Accepted, value}: status as the 2-byte varint [0x80, 0x00] instead of
    // [0x00]; the value after it still fits the 12-byte frame.
    let frame = encode(&common::typical(MessageKind::ParamAck), 0).unwrap();
    let body = &frame.payload()[HEADER_LEN..HEADER_LEN + 7]; // key (2), status (1), f32 (4)
    assert_eq!(body[..3], [0x03, 0x00, 0x00]);
    let mut bytes = vec![0, 0, 0, 0x03, 0x00, 0x80, 0x00];
    bytes.extend_from_slice(&body[3..]);
    bytes.resize(12, 0);
    common::reseal(frame.id(), 0, &mut bytes);
    assert_eq!(decode(frame.id(), &bytes), Err(DecodeError::NonCanonical));
}

#[test]
fn a_resealed_heartbeat_naming_another_node_is_a_node_mismatch() {
    // A heartbeat of node 1 sent under node 2's CAN ID, with a valid CRC for node 2.
    let frame = encode(&common::typical(MessageKind::Heartbeat), 0).unwrap();
    assert_eq!(frame.id(), 0x701);
    let mut bytes = frame.payload().to_vec();
    common::reseal(0x702, 0, &mut bytes);
    assert_eq!(decode(0x702, &bytes), Err(DecodeError::NodeMismatch));
}

#[test]
fn a_resealed_heartbeat_with_node_above_127_is_a_bad_value() {
    let Message::Heartbeat(heartbeat) = common::typical(MessageKind::Heartbeat) else {
        unreachable!()
    };
    let frame = encode(&Message::Heartbeat(heartbeat), 0).unwrap();
    let mut bytes = frame.payload().to_vec();
    assert_eq!(bytes[HEADER_LEN], NodeId::AUTOPILOT.get());
    bytes[HEADER_LEN] = 0x80 | 0x01; // above 127
    common::reseal(frame.id(), 0, &mut bytes);
    assert!(matches!(
        decode(frame.id(), &bytes),
        Err(DecodeError::Body(_))
    ));
}

#[test]
fn largest_frames_are_within_the_fd_limit() {
    for kind in MessageKind::ALL {
        assert!(max_frame_len(kind) <= 64, "{kind:?}");
    }
}

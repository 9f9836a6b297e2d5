//! Frames with the wrong data ID, CAN ID, length, padding or body are rejected, each with
//! its own error (docs/faults.md, row 9). Faults behind the CRC are tested on frames whose
//! CRC was recomputed ("resealed"), so each check is shown to work on its own.

mod common;

use protocol::codec::max_frame_len;
use protocol::e2e::{self, HEADER_LEN};
use protocol::{
    BodyError, DecodeError, Message, MessageKind, ModeRequest, NodeId, Stream, decode, encode,
};

#[test]
fn a_frame_under_another_known_id_fails_the_crc() {
    // Same length, different data ID: the CRC binds the body to its stream.
    let setpoint = encode(&common::typical(MessageKind::Setpoint), 3).unwrap();
    assert_eq!(setpoint.len(), 16);
    for other in [
        0x010u16, 0x020, 0x030, 0x031, 0x040, 0x050, 0x051, 0x700, 0x702,
    ] {
        assert_eq!(
            decode(other, setpoint.payload()),
            Err(DecodeError::Crc),
            "id {other:#x}"
        );
    }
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
fn truncated_or_extended_frames_fail_the_crc() {
    // A DLC error on the bus: the receiver sees a different FD size of the same bytes.
    let frame = encode(&common::typical(MessageKind::Setpoint), 0).unwrap(); // 16 bytes
    assert_eq!(
        decode(frame.id(), &frame.payload()[..12]),
        Err(DecodeError::Crc)
    );
    let mut longer = frame.payload().to_vec();
    longer.resize(20, 0);
    assert_eq!(decode(frame.id(), &longer), Err(DecodeError::Crc));
}

/// Body length of `common::typical(kind)`, by hand (postcard: varints, f32 = 4 bytes).
fn typical_body_len(kind: MessageKind) -> usize {
    match kind {
        MessageKind::Actuator => 1 + 5 * 4 + 4 + 3 * 4, // tick 7, surfaces, rpm, achieved = 37
        MessageKind::Sensor => 1 + 8 * 4 + 5 * 4 + 4,   // tick 7, 8 states, surfaces, rpm = 57
        MessageKind::ModeRequest => 1,                  // variant index
        MessageKind::ManualCommand => 1 + 3 * 4 + 4,    // variant Axes, 3 axes, rpm = 17
        MessageKind::Setpoint => 3 * 4,                 // 12
        MessageKind::Status => 1 + 1 + 1 + 1 + 2 + 6,   // tick 9, mode, 0, 0, 180, six zeros = 12
        MessageKind::ParamSet => 1 + 4,                 // key 3, value = 5
        MessageKind::ParamAck => 1 + 1 + 4,             // key 3, status, value = 6
        MessageKind::ParamGet => 1,                     // key 3
        MessageKind::Heartbeat => 1 + 1 + 2 + 2,        // node, state, version, uptime 1000 = 6
    }
}

#[test]
fn typical_frames_have_the_hand_computed_length() {
    for kind in MessageKind::ALL {
        let frame = encode(&common::typical(kind), 0).unwrap();
        let expected = protocol::dlc::round_up(HEADER_LEN + typical_body_len(kind)).unwrap();
        assert_eq!(frame.len(), expected, "{kind:?}");
    }
}

#[test]
fn a_resealed_frame_longer_than_needed_is_a_bad_length() {
    // Valid CRC, zero padding, but the next FD size up: only the smallest size is valid.
    for kind in MessageKind::ALL {
        let frame = encode(&common::typical(kind), 4).unwrap();
        let Some(bigger) = protocol::dlc::round_up(frame.len() + 1) else {
            continue; // already 64 bytes (Sensor)
        };
        let mut bytes = frame.payload().to_vec();
        bytes.resize(bigger, 0);
        common::reseal(frame.id(), 4, &mut bytes);
        assert_eq!(
            decode(frame.id(), &bytes),
            Err(DecodeError::BadLength),
            "{kind:?}"
        );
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
    // Padding bytes, in MessageKind order: 8 + 4 + 0 + 0 + 1 + 1 + 0 + 3 + 3 = 20.
    assert_eq!(tested, 20);
}

#[test]
fn a_resealed_frame_cut_inside_the_body_is_truncated() {
    // Largest sensor body is 61 bytes: a 48-byte frame holds only 45 of them.
    let frame = encode(&common::largest(MessageKind::Sensor), 0).unwrap();
    let mut bytes = frame.payload()[..48].to_vec();
    common::reseal(frame.id(), 0, &mut bytes);
    assert_eq!(
        decode(frame.id(), &bytes),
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
fn a_resealed_over_long_varint_is_non_canonical() {
    // ParamSet {key: 3, value}: key as the 2-byte varint [0x83, 0x00] instead of [0x03].
    let frame = encode(&common::typical(MessageKind::ParamSet), 0).unwrap();
    let body = &frame.payload()[HEADER_LEN..HEADER_LEN + 5]; // key (1) + f32 (4)
    assert_eq!(body[0], 0x03);
    let mut bytes = vec![0, 0, 0, 0x83, 0x00];
    bytes.extend_from_slice(&body[1..]);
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
    bytes[HEADER_LEN] = 0x80 | 0x01; // varint-looking, and above 127 as a u8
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

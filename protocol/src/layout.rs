//! The byte layout of every message: each field at one constant offset, each kind one frame
//! length.
//!
//! Since protocol 3.0 every integer field is fixed-size little-endian
//! (`postcard::fixint::le`), enums are one byte (postcard's variant index, in declaration
//! order: fewer than 128 variants each) and floats are IEEE 754 little-endian, so a field
//! never moves with the value of the one before it. This table says where each field is;
//! the tests check it against what [`crate::encode`] writes, field by field, and `cargo
//! xtask dbc` turns it into the DBC file (`protocol/auv.dbc`) that CAN tools read.
//!
//! Offsets count from the first byte of the frame: bytes 0-1 are the E2E CRC, byte 2 the
//! counter ([`HEADER`]), the body starts at [`crate::e2e::HEADER_LEN`].

use crate::id::MessageKind;

mod fields;
mod tables;

pub use fields::fields;
use tables::{
    ACTUATOR, HEARTBEAT, MANUAL_COMMAND, MODE_REQUEST, PARAM_ACK, PARAM_GET, PARAM_SET, SENSOR,
    SETPOINT, STATUS,
};
pub use tables::{
    HEADER, MANUAL_DEMAND_VALUES, MODE_REQUEST_VALUES, MODE_VALUES, NODE_STATE_VALUES,
    PARAM_STATUS_VALUES,
};

/// How a signal's bytes are read: little-endian, as postcard writes them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Encoding {
    /// Unsigned 8-bit (also every enum: its variant index).
    U8,
    /// Unsigned 16-bit.
    U16,
    /// Unsigned 32-bit.
    U32,
    /// IEEE 754 single.
    F32,
}

impl Encoding {
    /// Bytes on the wire.
    pub const fn size(self) -> usize {
        match self {
            Self::U8 => 1,
            Self::U16 => 2,
            Self::U32 | Self::F32 => 4,
        }
    }
}

/// What a signal is to the message.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// A field present in every frame of the kind.
    Plain,
    /// The variant index of an enum with data: it says which [`Role::Muxed`] signals follow.
    Multiplexer,
    /// Present only when the message's multiplexer has this value.
    Muxed(u8),
}

/// One field of a message on the wire.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Signal {
    /// Name (snake case; a field path with `_` for nesting and array indices).
    pub name: &'static str,
    /// First byte, counted from the start of the frame.
    pub offset: usize,
    /// How its bytes are read.
    pub encoding: Encoding,
    /// SI unit (empty for counts, enums and keys).
    pub unit: &'static str,
    /// Plain, multiplexer or multiplexed.
    pub role: Role,
    /// The names of its values, for enums (value, name); empty otherwise.
    pub values: &'static [(u8, &'static str)],
    /// What it is.
    pub comment: &'static str,
}

/// The body signals of a kind, in wire order ([`HEADER`] comes before them in every frame).
pub const fn signals(kind: MessageKind) -> &'static [Signal] {
    match kind {
        MessageKind::Sensor => &SENSOR,
        MessageKind::Actuator => &ACTUATOR,
        MessageKind::ModeRequest => &MODE_REQUEST,
        MessageKind::ManualCommand => &MANUAL_COMMAND,
        MessageKind::Setpoint => &SETPOINT,
        MessageKind::Status => &STATUS,
        MessageKind::ParamSet => &PARAM_SET,
        MessageKind::ParamAck => &PARAM_ACK,
        MessageKind::ParamGet => &PARAM_GET,
        MessageKind::Heartbeat => &HEARTBEAT,
    }
}

/// Bytes from the start of the frame to the end of the kind's longest body.
pub const fn used_len(kind: MessageKind) -> usize {
    let mut rest = signals(kind);
    let mut end = crate::e2e::HEADER_LEN;
    while let [signal, tail @ ..] = rest {
        let signal_end = signal.offset + signal.encoding.size();
        if signal_end > end {
            end = signal_end;
        }
        rest = tail;
    }
    end
}

/// The one frame length of a kind: [`used_len`] rounded up to a CAN FD size. Shorter bodies
/// (the axes variant of a manual command) are zero-padded to it.
pub const fn frame_len(kind: MessageKind) -> usize {
    let used = used_len(kind);
    let mut rest = auv_bus::dlc::FD_LENGTHS.as_slice();
    while let [size, tail @ ..] = rest {
        if *size as usize >= used {
            return *size as usize;
        }
        rest = tail;
    }
    // Past every CAN FD size: the assertion below fails the build.
    auv_bus::dlc::MAX_FRAME_LEN + 1
}

const fn every_kind_fits_one_frame() -> bool {
    let mut rest = MessageKind::ALL.as_slice();
    while let [kind, tail @ ..] = rest {
        if frame_len(*kind) > auv_bus::dlc::MAX_FRAME_LEN {
            return false;
        }
        rest = tail;
    }
    true
}

// Compile-time proof that every message, with the E2E header, fits one CAN FD frame.
const _: () = assert!(every_kind_fits_one_frame(), "a message exceeds 64 bytes");

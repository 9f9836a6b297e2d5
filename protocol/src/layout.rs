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

const fn plain(
    name: &'static str,
    offset: usize,
    encoding: Encoding,
    unit: &'static str,
    comment: &'static str,
) -> Signal {
    Signal {
        name,
        offset,
        encoding,
        unit,
        role: Role::Plain,
        values: &[],
        comment,
    }
}

const fn float(
    name: &'static str,
    offset: usize,
    unit: &'static str,
    comment: &'static str,
) -> Signal {
    plain(name, offset, Encoding::F32, unit, comment)
}

const fn count(name: &'static str, offset: usize, comment: &'static str) -> Signal {
    plain(name, offset, Encoding::U32, "", comment)
}

const fn enumerated(
    name: &'static str,
    offset: usize,
    values: &'static [(u8, &'static str)],
    comment: &'static str,
) -> Signal {
    Signal {
        name,
        offset,
        encoding: Encoding::U8,
        unit: "",
        role: Role::Plain,
        values,
        comment,
    }
}

const fn muxed(
    name: &'static str,
    offset: usize,
    unit: &'static str,
    mux: u8,
    comment: &'static str,
) -> Signal {
    Signal {
        role: Role::Muxed(mux),
        ..float(name, offset, unit, comment)
    }
}

/// The E2E header of every frame (before the body).
pub const HEADER: [Signal; 2] = [
    plain(
        "e2e_crc",
        0,
        Encoding::U16,
        "",
        "CRC-16/CCITT-FALSE over bytes 2.., data ID, length",
    ),
    plain(
        "e2e_counter",
        2,
        Encoding::U8,
        "",
        "sequence counter, +1 per frame of the stream",
    ),
];

/// `Mode` (in `Status`): variant index -> name.
pub const MODE_VALUES: [(u8, &str); 5] = [
    (0, "Idle"),
    (1, "Manual"),
    (2, "Autopilot"),
    (3, "Failsafe"),
    (4, "Surface"),
];
/// `ModeRequest`: variant index -> name.
pub const MODE_REQUEST_VALUES: [(u8, &str); 5] = [
    (0, "Idle"),
    (1, "Manual"),
    (2, "Autopilot"),
    (3, "Surface"),
    (4, "ResetFaults"),
];
/// `ParamStatus` (in `ParamAck`): variant index -> name.
pub const PARAM_STATUS_VALUES: [(u8, &str); 7] = [
    (0, "Accepted"),
    (1, "UnknownKey"),
    (2, "OutOfRange"),
    (3, "NotAllowed"),
    (4, "StorageFailed"),
    (5, "Inconsistent"),
    (6, "Read"),
];
/// `NodeState` (in `Heartbeat`): variant index -> name.
pub const NODE_STATE_VALUES: [(u8, &str); 4] = [
    (0, "Initializing"),
    (1, "Operational"),
    (2, "Degraded"),
    (3, "Fault"),
];
/// `ManualDemand` (in `ManualCommand`): variant index -> name.
pub const MANUAL_DEMAND_VALUES: [(u8, &str); 2] = [(0, "Surfaces"), (1, "Axes")];

const SENSOR: [Signal; 15] = [
    count("tick", 3, "control tick of this sample"),
    float("roll", 7, "rad", "phi, positive starboard down"),
    float("pitch", 11, "rad", "theta, positive nose up"),
    float("heading", 15, "rad", "psi, clockwise from north"),
    float("roll_rate", 19, "rad/s", "p"),
    float("pitch_rate", 23, "rad/s", "q"),
    float("yaw_rate", 27, "rad/s", "r, positive turning to starboard"),
    float("depth", 31, "m", "positive down"),
    float("speed", 35, "m/s", "surge speed through the water u"),
    float("surface_0", 39, "rad", "measured angle, tail fin 1"),
    float("surface_1", 43, "rad", "measured angle, tail fin 2"),
    float("surface_2", 47, "rad", "measured angle, tail fin 3"),
    float("surface_3", 51, "rad", "measured angle, tail fin 4"),
    float("surface_4", 55, "rad", "measured angle, sail-plane pair"),
    float("rpm", 59, "rpm", "measured propeller speed"),
];

const ACTUATOR: [Signal; 10] = [
    count("tick", 3, "tick of the sensor frame this command answers"),
    float("surface_0", 7, "rad", "commanded angle, tail fin 1"),
    float("surface_1", 11, "rad", "commanded angle, tail fin 2"),
    float("surface_2", 15, "rad", "commanded angle, tail fin 3"),
    float("surface_3", 19, "rad", "commanded angle, tail fin 4"),
    float("surface_4", 23, "rad", "commanded angle, sail-plane pair"),
    float("rpm", 27, "rpm", "commanded propeller speed"),
    float(
        "achieved_roll",
        31,
        "rad",
        "virtual aileron the surfaces give",
    ),
    float(
        "achieved_pitch",
        35,
        "rad",
        "virtual stern plane the surfaces give",
    ),
    float(
        "achieved_yaw",
        39,
        "rad",
        "virtual rudder the surfaces give",
    ),
];

const MODE_REQUEST: [Signal; 1] = [enumerated(
    "request",
    3,
    &MODE_REQUEST_VALUES,
    "requested mode change",
)];

const MANUAL_COMMAND: [Signal; 10] = [
    float("rpm", 3, "rpm", "propeller speed"),
    Signal {
        role: Role::Multiplexer,
        ..enumerated("demand", 7, &MANUAL_DEMAND_VALUES, "which demand follows")
    },
    muxed("surface_0", 8, "rad", 0, "angle, tail fin 1"),
    muxed("surface_1", 12, "rad", 0, "angle, tail fin 2"),
    muxed("surface_2", 16, "rad", 0, "angle, tail fin 3"),
    muxed("surface_3", 20, "rad", 0, "angle, tail fin 4"),
    muxed("surface_4", 24, "rad", 0, "angle, sail-plane pair"),
    muxed("axes_roll", 8, "rad", 1, "virtual aileron"),
    muxed("axes_pitch", 12, "rad", 1, "virtual stern plane"),
    muxed("axes_yaw", 16, "rad", 1, "virtual rudder"),
];

const SETPOINT: [Signal; 3] = [
    float("heading", 3, "rad", "desired heading, clockwise from north"),
    float("depth", 7, "m", "desired depth, positive down"),
    float("speed", 11, "m/s", "desired surge speed"),
];

const STATUS: [Signal; 11] = [
    count("tick", 3, "control tick of this report"),
    enumerated("mode", 7, &MODE_VALUES, "autopilot mode"),
    plain(
        "faults",
        8,
        Encoding::U16,
        "",
        "latched fault bits (docs/faults.md)",
    ),
    count("overruns", 10, "control steps that overran their period"),
    plain(
        "step_time_us",
        14,
        Encoding::U32,
        "us",
        "duration of the last control step",
    ),
    count("link_errors", 18, "frames failing the E2E or decode checks"),
    count(
        "link_wrong_sequence",
        22,
        "frames whose counter jumped or went back",
    ),
    count("link_repeated", 26, "frames repeating the last counter"),
    count("link_lost", 30, "frames missing in counter gaps"),
    count("link_timeouts", 34, "fresh to NO DATA transitions"),
    count(
        "link_ignored",
        38,
        "unknown IDs, heartbeats of unwatched nodes",
    ),
];

const PARAM_SET: [Signal; 2] = [
    plain(
        "key",
        3,
        Encoding::U16,
        "",
        "parameter key (docs/parameters.md)",
    ),
    float("value", 5, "", "new value, in the parameter's SI unit"),
];

const PARAM_ACK: [Signal; 3] = [
    plain("key", 3, Encoding::U16, "", "key of the request"),
    enumerated("status", 5, &PARAM_STATUS_VALUES, "what happened"),
    float("value", 6, "", "value in effect after the request"),
];

const PARAM_GET: [Signal; 1] = [plain("key", 3, Encoding::U16, "", "parameter key")];

const HEARTBEAT: [Signal; 5] = [
    plain(
        "node",
        3,
        Encoding::U8,
        "",
        "producer, as in the CAN ID (0x700 + node)",
    ),
    enumerated("state", 4, &NODE_STATE_VALUES, "producer's state"),
    plain(
        "version_major",
        5,
        Encoding::U8,
        "",
        "protocol major version",
    ),
    plain(
        "version_minor",
        6,
        Encoding::U8,
        "",
        "protocol minor version",
    ),
    plain(
        "uptime_ms",
        7,
        Encoding::U32,
        "ms",
        "time since the producer started",
    ),
];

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

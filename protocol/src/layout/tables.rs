//! The signal tables: every message's fields, offsets, units and enum values.

use super::{Encoding, Role, Signal};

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

pub(super) const SENSOR: [Signal; 15] = [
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

pub(super) const ACTUATOR: [Signal; 10] = [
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

pub(super) const MODE_REQUEST: [Signal; 1] = [enumerated(
    "request",
    3,
    &MODE_REQUEST_VALUES,
    "requested mode change",
)];

pub(super) const MANUAL_COMMAND: [Signal; 10] = [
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

pub(super) const SETPOINT: [Signal; 3] = [
    float("heading", 3, "rad", "desired heading, clockwise from north"),
    float("depth", 7, "m", "desired depth, positive down"),
    float("speed", 11, "m/s", "desired surge speed"),
];

pub(super) const STATUS: [Signal; 11] = [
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

pub(super) const PARAM_SET: [Signal; 2] = [
    plain(
        "key",
        3,
        Encoding::U16,
        "",
        "parameter key (docs/parameters.md)",
    ),
    float("value", 5, "", "new value, in the parameter's SI unit"),
];

pub(super) const PARAM_ACK: [Signal; 3] = [
    plain("key", 3, Encoding::U16, "", "key of the request"),
    enumerated("status", 5, &PARAM_STATUS_VALUES, "what happened"),
    float("value", 6, "", "value in effect after the request"),
];

pub(super) const PARAM_GET: [Signal; 1] = [plain("key", 3, Encoding::U16, "", "parameter key")];

pub(super) const HEARTBEAT: [Signal; 5] = [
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

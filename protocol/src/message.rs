//! The messages on the bus: wire types, SI units, radians.
//!
//! These are the protocol's own types. The firmware has its own (`auv_core::mode::Mode`,
//! unit newtypes, ...) and maps them at its bus boundary; the dependency goes
//! `protocol <- firmware`, never back. Signs follow the workspace README ("Sign
//! conventions"): SNAME body axes, NED, heading clockwise from north, depth positive down.
//! Floats are sent as they are; range and finiteness checks belong to the receiver's
//! application (a NaN in a sensor frame is a sensor fault, not a bus fault).

use postcard::experimental::max_size::MaxSize;
use serde::{Deserialize, Serialize};

use crate::id::{MessageKind, NodeId, Stream};

/// Number of control surfaces per frame: 4 tail fins then the sail-plane pair (the order of
/// `auv_core::actuation::allocation`, `MAX_SURFACES`; unused surfaces are sent as 0).
pub const SURFACES: usize = 5;

/// Sensors to autopilot, once per control tick: the navigation sample and measured actuators.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize, MaxSize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct SensorFrame {
    /// Control tick this sample belongs to (the actuator frame echoes it).
    #[serde(with = "postcard::fixint::le")]
    pub tick: u32,
    /// φ \[rad\], positive starboard down.
    pub roll: f32,
    /// θ \[rad\], positive nose up.
    pub pitch: f32,
    /// ψ \[rad\], clockwise from north seen from above.
    pub heading: f32,
    /// p \[rad/s\].
    pub roll_rate: f32,
    /// q \[rad/s\].
    pub pitch_rate: f32,
    /// r \[rad/s\], positive turning to starboard.
    pub yaw_rate: f32,
    /// Depth \[m\], positive down.
    pub depth: f32,
    /// Surge speed through the water u \[m/s\].
    pub speed: f32,
    /// Measured surface angles \[rad\] (order of [`SURFACES`]).
    pub surfaces: [f32; SURFACES],
    /// Measured propeller speed \[rpm\].
    pub rpm: f32,
}

/// A demand in the three virtual axes of the tail: equivalent aileron, stern plane and
/// rudder angles \[rad\] (δa, δs, δr), each the angle a single cruciform surface pair would
/// need to give the same moment. Signs as the workspace README's sign table.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize, MaxSize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct VirtualAxes {
    /// δa, roll.
    pub roll: f32,
    /// δs, pitch.
    pub pitch: f32,
    /// δr, yaw.
    pub yaw: f32,
}

/// Autopilot to actuators: the command computed from the sensor frame of `tick`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize, MaxSize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct ActuatorFrame {
    /// Tick of the sensor frame this command answers.
    #[serde(with = "postcard::fixint::le")]
    pub tick: u32,
    /// Commanded surface angles \[rad\] (order of [`SURFACES`]).
    pub surfaces: [f32; SURFACES],
    /// Commanded propeller speed \[rpm\].
    pub rpm: f32,
    /// The virtual demand the commanded surfaces produce (what the allocation achieved
    /// after position and rate limits), for loggers; actuators ignore it.
    pub achieved: VirtualAxes,
}

/// Operator to autopilot: what the loops steer to in Autopilot mode.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize, MaxSize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Setpoint {
    /// Desired heading ψ \[rad\].
    pub heading: f32,
    /// Desired depth \[m\], positive down.
    pub depth: f32,
    /// Desired surge speed \[m/s\].
    pub speed: f32,
}

/// Operator to autopilot: a mode change.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, MaxSize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum ModeRequest {
    /// Go to Idle.
    Idle,
    /// Go to Manual.
    Manual,
    /// Close the loops on the current setpoint.
    Autopilot,
    /// Abort to the surface.
    Surface,
    /// Clear latched faults.
    ResetFaults,
}

/// What a Manual command asks of the surfaces.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, MaxSize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum ManualDemand {
    /// One angle per surface \[rad\] (order of [`SURFACES`]), used as given.
    Surfaces([f32; SURFACES]),
    /// A demand in the virtual axes, turned into per-surface angles by the autopilot's own
    /// allocation (for the tail it flies: cruciform or X).
    Axes(VirtualAxes),
}

impl Default for ManualDemand {
    fn default() -> Self {
        Self::Surfaces([0.0; SURFACES])
    }
}

/// Operator to autopilot: direct surface and rpm command for Manual mode.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize, MaxSize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct ManualCommand {
    /// Propeller speed \[rpm\] (first, so that it has one offset whatever the demand).
    pub rpm: f32,
    /// The surfaces: per surface, or in the virtual axes.
    pub demand: ManualDemand,
}

/// Operator to autopilot: write one parameter. Keys are the firmware's to define (the
/// autopilot's are listed in `docs/parameters.md`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize, MaxSize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct ParamSet {
    /// Parameter key.
    #[serde(with = "postcard::fixint::le")]
    pub key: u16,
    /// New value, in the parameter's SI unit.
    pub value: f32,
}

/// Operator to autopilot: read one parameter; answered by a [`ParamAck`] with
/// [`ParamStatus::Read`] and the value in effect (or [`ParamStatus::UnknownKey`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, MaxSize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct ParamGet {
    /// Parameter key.
    #[serde(with = "postcard::fixint::le")]
    pub key: u16,
}

/// Outcome of a [`ParamSet`] or [`ParamGet`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, MaxSize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum ParamStatus {
    /// Stored and in effect.
    Accepted,
    /// No parameter has this key.
    UnknownKey,
    /// Value non-finite or outside the parameter's range.
    OutOfRange,
    /// Not allowed in the current mode.
    NotAllowed,
    /// Writing to persistent storage failed; the old value is still in effect.
    StorageFailed,
    /// Within the parameter's range, but the whole configuration refuses it (a relation
    /// with another parameter); the old value is still in effect.
    Inconsistent,
    /// The answer to a [`ParamGet`]: the value in effect.
    Read,
}

/// Autopilot to operator: answer to a [`ParamSet`] or a [`ParamGet`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, MaxSize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct ParamAck {
    /// Key of the request.
    #[serde(with = "postcard::fixint::le")]
    pub key: u16,
    /// What happened.
    pub status: ParamStatus,
    /// The value in effect after the request (the old one unless accepted; NaN for an
    /// unknown key).
    pub value: f32,
}

/// Autopilot mode, as reported in [`Status`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, MaxSize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Mode {
    /// Fins neutral, propeller stopped; waiting to be armed.
    #[default]
    Idle,
    /// Operator drives surfaces and rpm directly.
    Manual,
    /// Heading, depth and speed loops closed.
    Autopilot,
    /// A fault is latched: neutral fins, zero thrust.
    Failsafe,
    /// Abort: pitch up and drive to the surface.
    Surface,
}

/// Bus health seen by a receiver, totals since start (saturating).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, MaxSize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct LinkCounters {
    /// Frames of known streams that failed the E2E or decode checks (ERROR).
    #[serde(with = "postcard::fixint::le")]
    pub errors: u32,
    /// Frames whose counter jumped too far or went backwards (WRONG SEQUENCE).
    #[serde(with = "postcard::fixint::le")]
    pub wrong_sequence: u32,
    /// Frames whose counter repeated the last one (REPEATED).
    #[serde(with = "postcard::fixint::le")]
    pub repeated: u32,
    /// Frames missing between accepted ones (sum of counter gaps, OK SOME LOST).
    #[serde(with = "postcard::fixint::le")]
    pub lost: u32,
    /// Times a stream went from fresh to NO DATA (timeout).
    #[serde(with = "postcard::fixint::le")]
    pub timeouts: u32,
    /// Frames ignored: CAN ID not in the table, or a heartbeat of a node nobody watches.
    #[serde(with = "postcard::fixint::le")]
    pub ignored: u32,
}

/// Autopilot to everyone: what the autopilot is doing and how healthy it is.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, MaxSize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Status {
    /// Control tick of this report.
    #[serde(with = "postcard::fixint::le")]
    pub tick: u32,
    /// Current mode.
    pub mode: Mode,
    /// Latched fault bits (`auv_core::fault::FaultFlags`).
    #[serde(with = "postcard::fixint::le")]
    pub faults: u16,
    /// Control steps that overran their period, since start.
    #[serde(with = "postcard::fixint::le")]
    pub overruns: u32,
    /// Duration of the last control step \[µs\].
    #[serde(with = "postcard::fixint::le")]
    pub step_time_us: u32,
    /// E2E counters of the autopilot's receiver.
    pub link: LinkCounters,
}

/// State of a node, as announced in its [`Heartbeat`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, MaxSize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum NodeState {
    /// Starting up; not ready to take part yet.
    #[default]
    Initializing,
    /// Working normally.
    Operational,
    /// Working with reduced function (a fault is latched, a sensor is missing, ...).
    Degraded,
    /// Not working; its other output must not be used.
    Fault,
}

/// Version of this protocol (the byte layout of every message and the ID table).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, MaxSize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct ProtocolVersion {
    /// Incremented on incompatible changes: peers with another major must not talk.
    pub major: u8,
    /// Incremented on compatible additions.
    pub minor: u8,
}

/// The version this crate implements.
pub const PROTOCOL_VERSION: ProtocolVersion = ProtocolVersion { major: 3, minor: 0 };

/// Every node, periodically (≥ 1 Hz): I am alive, in this state, speaking this version.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, MaxSize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Heartbeat {
    /// Producer; must match the node in the CAN ID (`0x700 + node`).
    pub node: NodeId,
    /// Producer's state.
    pub state: NodeState,
    /// Producer's protocol version.
    pub version: ProtocolVersion,
    /// Time since the producer started \[ms\] (wraps after 49.7 days).
    #[serde(with = "postcard::fixint::le")]
    pub uptime_ms: u32,
}

/// Any message of the protocol.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Message {
    /// See [`ActuatorFrame`].
    Actuator(ActuatorFrame),
    /// See [`SensorFrame`].
    Sensor(SensorFrame),
    /// See [`ModeRequest`].
    ModeRequest(ModeRequest),
    /// See [`ManualCommand`].
    ManualCommand(ManualCommand),
    /// See [`Setpoint`].
    Setpoint(Setpoint),
    /// See [`Status`].
    Status(Status),
    /// See [`ParamSet`].
    ParamSet(ParamSet),
    /// See [`ParamAck`].
    ParamAck(ParamAck),
    /// See [`ParamGet`].
    ParamGet(ParamGet),
    /// See [`Heartbeat`].
    Heartbeat(Heartbeat),
}

impl Message {
    /// The kind of this message.
    pub const fn kind(&self) -> MessageKind {
        match self {
            Self::Actuator(_) => MessageKind::Actuator,
            Self::Sensor(_) => MessageKind::Sensor,
            Self::ModeRequest(_) => MessageKind::ModeRequest,
            Self::ManualCommand(_) => MessageKind::ManualCommand,
            Self::Setpoint(_) => MessageKind::Setpoint,
            Self::Status(_) => MessageKind::Status,
            Self::ParamSet(_) => MessageKind::ParamSet,
            Self::ParamAck(_) => MessageKind::ParamAck,
            Self::ParamGet(_) => MessageKind::ParamGet,
            Self::Heartbeat(_) => MessageKind::Heartbeat,
        }
    }

    /// The E2E stream (and so CAN ID and data ID) this message is sent on.
    pub const fn stream(&self) -> Stream {
        match self {
            Self::Heartbeat(heartbeat) => Stream::heartbeat(heartbeat.node),
            other => Stream::of(other.kind()),
        }
    }
}

#![doc = include_str!("../README.md")]
#![warn(missing_docs)]
#![cfg_attr(not(test), no_std)]
#![cfg_attr(
    not(test),
    deny(
        clippy::unwrap_used,
        clippy::expect_used,
        clippy::panic,
        clippy::indexing_slicing
    )
)]

pub mod codec;
pub mod e2e;
pub mod id;
pub mod layout;
pub mod message;
pub mod monitor;
pub mod receiver;
pub mod transmitter;

/// CAN FD lengths and the frame type live in `auv-bus`, the crate a driver implements.
pub use auv_bus::{Frame, dlc};
pub use codec::{BodyError, DecodeError, Decoded, EncodeError, decode, encode};
pub use id::{MessageKind, NodeId, Stream};
pub use message::{
    ActuatorFrame, Heartbeat, LinkCounters, ManualCommand, ManualDemand, Message, Mode,
    ModeRequest, NodeState, PROTOCOL_VERSION, ParamAck, ParamGet, ParamSet, ParamStatus,
    ProtocolVersion, SURFACES, SensorFrame, Setpoint, Status, VirtualAxes,
};
pub use monitor::{E2eStatus, MonitorConfig, StreamCounters, StreamMonitor};
pub use receiver::{Receiver, RxError};
pub use transmitter::Transmitter;

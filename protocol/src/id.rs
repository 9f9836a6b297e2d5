//! CAN identifiers, E2E data IDs and node IDs: the bus's address plan.
//!
//! 11-bit standard IDs; the lower the ID, the higher the arbitration priority. The order is
//! actuator commands > sensor frames > operator commands (mode, manual, setpoint) > status >
//! parameters > heartbeats. IDs 0x000-0x00F are left free for anything that must beat the
//! actuator frame (an emergency stop, CANopen NMT style). The table is repeated in the README.
//!
//! | CAN ID          | message         | producer            | data ID          |
//! |-----------------|-----------------|---------------------|------------------|
//! | 0x010           | ActuatorFrame   | autopilot           | 0xA010           |
//! | 0x020           | SensorFrame     | sensors / simulator | 0xA020           |
//! | 0x030           | ModeRequest     | operator            | 0xA030           |
//! | 0x031           | ManualCommand   | operator            | 0xA031           |
//! | 0x032           | Setpoint        | operator            | 0xA032           |
//! | 0x040           | Status          | autopilot           | 0xA040           |
//! | 0x050           | ParamSet        | operator            | 0xA050           |
//! | 0x051           | ParamAck        | autopilot           | 0xA051           |
//! | 0x052           | ParamGet        | operator            | 0xA052           |
//! | 0x700 + node    | Heartbeat       | every node          | 0xA700 + node    |
//!
//! Only heartbeats have several producers, so only they carry the node ID in the CAN ID
//! (CANopen's 0x700 + node ID; nodes 0..=127), which keeps two nodes from ever arbitrating
//! with the same ID and gives each node its own E2E stream. The E2E data ID of a stream is
//! [`DATA_ID_PREFIX`] | CAN ID: the CRC binds the body to the ID it was sent under, and the
//! prefix keeps a frame of another Profile 5 user of the same IDs from passing as ours.

use serde::{Deserialize, Serialize};

/// Actuator frame (fin angles and rpm command).
pub const ACTUATOR_ID: u16 = 0x010;
/// Sensor frame (navigation sample and measured actuators).
pub const SENSOR_ID: u16 = 0x020;
/// Mode request from the operator.
pub const MODE_REQUEST_ID: u16 = 0x030;
/// Manual surface and rpm command from the operator.
pub const MANUAL_COMMAND_ID: u16 = 0x031;
/// Heading, depth and speed setpoint from the operator.
pub const SETPOINT_ID: u16 = 0x032;
/// Autopilot status.
pub const STATUS_ID: u16 = 0x040;
/// Parameter write request.
pub const PARAM_SET_ID: u16 = 0x050;
/// Parameter write or read acknowledgement.
pub const PARAM_ACK_ID: u16 = 0x051;
/// Parameter read request (after the acknowledgement: added in protocol 2.1, the older IDs
/// kept).
pub const PARAM_GET_ID: u16 = 0x052;
/// Heartbeat of node 0; node n sends on `HEARTBEAT_BASE_ID + n`.
pub const HEARTBEAT_BASE_ID: u16 = 0x700;
/// Largest 11-bit identifier.
pub use auv_bus::MAX_STANDARD_ID;
/// High bits of every E2E data ID (data ID = prefix | CAN ID).
pub const DATA_ID_PREFIX: u16 = 0xA000;

/// A node on the bus, 0..=127 (heartbeat producers).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[serde(try_from = "u8", into = "u8")]
pub struct NodeId(u8);

impl NodeId {
    /// Largest node ID.
    pub const MAX: u8 = 127;
    /// The autopilot (this firmware).
    pub const AUTOPILOT: Self = Self(1);
    /// The plant simulator, standing in for the sensor and actuator nodes.
    pub const SIMULATOR: Self = Self(2);
    /// An operator console or mission computer.
    pub const OPERATOR: Self = Self(3);

    /// `Some` for 0..=127.
    pub const fn new(raw: u8) -> Option<Self> {
        if raw <= Self::MAX {
            Some(Self(raw))
        } else {
            None
        }
    }

    /// The raw value.
    pub const fn get(self) -> u8 {
        self.0
    }
}

/// A node ID above 127.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct InvalidNodeId;

impl core::fmt::Display for InvalidNodeId {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str("node ID above 127")
    }
}

impl core::error::Error for InvalidNodeId {}

impl TryFrom<u8> for NodeId {
    type Error = InvalidNodeId;
    fn try_from(raw: u8) -> Result<Self, Self::Error> {
        Self::new(raw).ok_or(InvalidNodeId)
    }
}

impl From<NodeId> for u8 {
    fn from(node: NodeId) -> u8 {
        node.0
    }
}

impl postcard::experimental::max_size::MaxSize for NodeId {
    const POSTCARD_MAX_SIZE: usize = 1;
}

/// The message types, in priority order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum MessageKind {
    /// [`crate::ActuatorFrame`].
    Actuator,
    /// [`crate::SensorFrame`].
    Sensor,
    /// [`crate::ModeRequest`].
    ModeRequest,
    /// [`crate::ManualCommand`].
    ManualCommand,
    /// [`crate::Setpoint`].
    Setpoint,
    /// [`crate::Status`].
    Status,
    /// [`crate::ParamSet`].
    ParamSet,
    /// [`crate::ParamAck`].
    ParamAck,
    /// [`crate::ParamGet`].
    ParamGet,
    /// [`crate::Heartbeat`] (one stream per node).
    Heartbeat,
}

impl MessageKind {
    /// Every kind, in priority order.
    pub const ALL: [Self; 10] = [
        Self::Actuator,
        Self::Sensor,
        Self::ModeRequest,
        Self::ManualCommand,
        Self::Setpoint,
        Self::Status,
        Self::ParamSet,
        Self::ParamAck,
        Self::ParamGet,
        Self::Heartbeat,
    ];

    /// CAN ID of the kind (for heartbeats, of node 0).
    pub const fn base_id(self) -> u16 {
        match self {
            Self::Actuator => ACTUATOR_ID,
            Self::Sensor => SENSOR_ID,
            Self::ModeRequest => MODE_REQUEST_ID,
            Self::ManualCommand => MANUAL_COMMAND_ID,
            Self::Setpoint => SETPOINT_ID,
            Self::Status => STATUS_ID,
            Self::ParamSet => PARAM_SET_ID,
            Self::ParamAck => PARAM_ACK_ID,
            Self::ParamGet => PARAM_GET_ID,
            Self::Heartbeat => HEARTBEAT_BASE_ID,
        }
    }
}

/// One E2E stream: a message kind and, for heartbeats, the producing node.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Stream {
    /// What the stream carries.
    pub kind: MessageKind,
    /// Producer, for the kinds with several producers (heartbeat); `None` otherwise.
    pub node: Option<NodeId>,
}

impl Stream {
    /// The stream of a single-producer kind (for [`MessageKind::Heartbeat`]: of node 0).
    pub const fn of(kind: MessageKind) -> Self {
        Self { kind, node: None }
    }

    /// The heartbeat stream of `node`.
    pub const fn heartbeat(node: NodeId) -> Self {
        Self {
            kind: MessageKind::Heartbeat,
            node: Some(node),
        }
    }

    /// The stream a received CAN ID belongs to, or `None` for an ID not in the table.
    pub fn from_can_id(id: u16) -> Option<Self> {
        if let Some(offset) = id.checked_sub(HEARTBEAT_BASE_ID) {
            let node = u8::try_from(offset).ok().and_then(NodeId::new)?;
            return Some(Self::heartbeat(node));
        }
        MessageKind::ALL
            .iter()
            .find(|kind| **kind != MessageKind::Heartbeat && kind.base_id() == id)
            .map(|&kind| Self::of(kind))
    }

    /// The CAN ID the stream is sent under.
    pub const fn can_id(self) -> u16 {
        let node = match self.node {
            Some(node) => node.get() as u16,
            None => 0,
        };
        match self.kind {
            MessageKind::Heartbeat => HEARTBEAT_BASE_ID + node,
            kind => kind.base_id(),
        }
    }

    /// The E2E data ID of the stream.
    pub const fn data_id(self) -> u16 {
        DATA_ID_PREFIX | self.can_id()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_node_id_above_127_is_refused_with_a_reason() {
        assert_eq!(NodeId::try_from(128), Err(InvalidNodeId));
        assert_eq!(InvalidNodeId.to_string(), "node ID above 127");
    }

    #[test]
    fn ids_follow_the_priority_order_and_fit_eleven_bits() {
        let ids: Vec<u16> = MessageKind::ALL.iter().map(|k| k.base_id()).collect();
        assert!(ids.windows(2).all(|pair| pair[0] < pair[1]), "{ids:x?}");
        let last = Stream::heartbeat(NodeId::new(NodeId::MAX).unwrap()).can_id();
        assert_eq!(last, 0x77F);
        assert!(last <= MAX_STANDARD_ID);
    }

    #[test]
    fn every_table_id_maps_back_to_its_stream() {
        for kind in MessageKind::ALL {
            let stream = Stream::of(kind);
            let expected = match kind {
                MessageKind::Heartbeat => Stream::heartbeat(NodeId::new(0).unwrap()),
                _ => stream,
            };
            assert_eq!(Stream::from_can_id(stream.can_id()), Some(expected));
        }
        let node = NodeId::SIMULATOR;
        assert_eq!(Stream::from_can_id(0x702), Some(Stream::heartbeat(node)));
    }

    #[test]
    fn ids_outside_the_table_are_unknown() {
        let known = (0..=MAX_STANDARD_ID)
            .filter(|&id| Stream::from_can_id(id).is_some())
            .count();
        // 9 single-producer kinds + 128 heartbeat nodes.
        assert_eq!(known, 9 + 128);
        assert_eq!(Stream::from_can_id(0x780), None);
        assert_eq!(Stream::from_can_id(0x011), None);
        assert_eq!(Stream::from_can_id(0xFFFF), None);
    }

    #[test]
    fn data_ids_are_unique_per_stream() {
        let mut ids: Vec<u16> = (0..=MAX_STANDARD_ID)
            .filter_map(Stream::from_can_id)
            .map(Stream::data_id)
            .collect();
        ids.sort_unstable();
        ids.dedup();
        assert_eq!(ids.len(), 9 + 128);
        assert_eq!(Stream::of(MessageKind::Sensor).data_id(), 0xA020);
    }

    #[test]
    fn node_ids_above_127_are_refused() {
        assert_eq!(NodeId::new(127).map(NodeId::get), Some(127));
        assert_eq!(NodeId::new(128), None);
        assert_eq!(NodeId::try_from(200u8), Err(InvalidNodeId));
    }
}

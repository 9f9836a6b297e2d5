//! Hardware acceptance filters from the protocol's ID table: what the node receives.
//!
//! The node receives every stream of the table ([`protocol::id`]) except those it sends
//! itself ([`SENT_BY_NODE`]) and its own heartbeat; each stream's CAN ID comes from
//! [`Stream::can_id`], so a change to the table changes the filters. Consecutive IDs are
//! merged into ranges (one filter element each); everything else is rejected by the
//! controller before it reaches a FIFO.

use heapless::Vec;
use protocol::{MessageKind, NodeId, Stream};

/// Standard-ID filter elements of an STM32G4 FDCAN (SIDFC: 28).
pub const MAX_FILTERS: usize = 28;

/// The kinds the autopilot node sends: the filters keep them out.
pub const SENT_BY_NODE: [MessageKind; 3] = [
    MessageKind::Actuator,
    MessageKind::Status,
    MessageKind::ParamAck,
];

/// Largest node ID that has a heartbeat stream.
const LAST_NODE: u8 = NodeId::MAX;

/// An inclusive range of standard IDs, stored in FIFO 0.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct IdRange {
    /// First ID accepted.
    pub first: u16,
    /// Last ID accepted (≥ `first`).
    pub last: u16,
}

impl IdRange {
    /// True when `id` is in the range.
    pub const fn contains(&self, id: u16) -> bool {
        self.first <= id && id <= self.last
    }
}

/// More ranges than the controller has filter elements.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct TooManyFilters;

impl core::fmt::Display for TooManyFilters {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(
            f,
            "the receive set needs more than {MAX_FILTERS} filter elements"
        )
    }
}

impl core::error::Error for TooManyFilters {}

/// The filter ranges of node `own`, lowest ID first.
///
/// # Errors
/// [`TooManyFilters`] if the table ever needs more elements than the controller has.
pub fn receive_filters(own: NodeId) -> Result<Vec<IdRange, MAX_FILTERS>, TooManyFilters> {
    let mut ranges: Vec<IdRange, MAX_FILTERS> = Vec::new();
    // Every ID of the table in ascending order: single-producer kinds, then heartbeats.
    let singles = MessageKind::ALL
        .into_iter()
        .filter(|kind| *kind != MessageKind::Heartbeat && !SENT_BY_NODE.contains(kind))
        .map(|kind| Stream::of(kind).can_id());
    let beats = (0..=LAST_NODE)
        .filter(|raw| *raw != own.get())
        .filter_map(NodeId::new)
        .map(|node| Stream::heartbeat(node).can_id());
    let mut ids: Vec<u16, { MessageKind::ALL.len() }> = singles.collect();
    ids.sort_unstable();
    for id in ids.into_iter().chain(beats) {
        match ranges.last_mut() {
            Some(range) if range.last.checked_add(1) == Some(id) => range.last = id,
            _ => ranges
                .push(IdRange {
                    first: id,
                    last: id,
                })
                .map_err(|_| TooManyFilters)?,
        }
    }
    Ok(ranges)
}

/// True when `ranges` let `id` through.
pub fn accepts(ranges: &[IdRange], id: u16) -> bool {
    ranges.iter().any(|range| range.contains(id))
}

#[cfg(test)]
mod tests {
    use super::*;
    use auv_bus::{MAX_STANDARD_ID, MemoryBus};
    use auv_node::{Node, NodeConfig};
    use protocol::{Message, ParamSet, Transmitter};

    #[test]
    fn the_autopilot_receives_sensors_commands_parameter_requests_and_other_heartbeats() {
        let ranges = receive_filters(NodeId::AUTOPILOT).unwrap();
        let expected = [
            IdRange {
                first: 0x020,
                last: 0x020,
            },
            IdRange {
                first: 0x030,
                last: 0x032,
            },
            IdRange {
                first: 0x050,
                last: 0x050,
            },
            IdRange {
                first: 0x052,
                last: 0x052,
            },
            IdRange {
                first: 0x700,
                last: 0x700,
            },
            IdRange {
                first: 0x702,
                last: 0x77F,
            },
        ];
        assert_eq!(ranges.as_slice(), expected);
    }

    #[test]
    fn exactly_the_tables_ids_the_node_does_not_send_pass() {
        let own = NodeId::new(5).unwrap();
        let ranges = receive_filters(own).unwrap();
        for id in 0..=MAX_STANDARD_ID {
            let wanted = Stream::from_can_id(id).is_some_and(|stream| {
                !SENT_BY_NODE.contains(&stream.kind) && stream != Stream::heartbeat(own)
            });
            assert_eq!(accepts(&ranges, id), wanted, "ID {id:#05x}");
        }
    }

    #[test]
    fn nothing_the_node_sends_comes_back_through_the_filters() {
        let config = auv_core::presets::Preset::Remus100.config();
        let mut node = Node::new(config, NodeConfig::new(10_000).unwrap()).unwrap();
        // A parameter request makes it answer (ParamAck) besides its per-step frames.
        let request = Transmitter::new()
            .encode(&Message::ParamSet(ParamSet::default()))
            .unwrap();
        let _ = node.on_frame(request.id(), request.payload(), 0);
        let mut bus = MemoryBus::<16>::new();
        for tick in 0..3 {
            let _ = node.step(tick);
            node.flush(&mut bus).unwrap();
        }
        let ranges = receive_filters(node.config().node).unwrap();
        let mut kinds: Vec<MessageKind, 16> = Vec::new();
        for frame in &bus.sent {
            assert!(
                !accepts(&ranges, frame.id()),
                "own frame {:#05x} accepted",
                frame.id()
            );
            let kind = Stream::from_can_id(frame.id()).unwrap().kind;
            if kind != MessageKind::Heartbeat && !kinds.contains(&kind) {
                kinds.push(kind).unwrap();
            }
        }
        // SENT_BY_NODE is what the node sends, no more, no less.
        kinds.sort_unstable_by_key(|kind| Stream::of(*kind).can_id());
        assert_eq!(kinds.as_slice(), SENT_BY_NODE);
    }

    #[test]
    fn a_range_holds_its_ends_and_nothing_beyond() {
        let range = IdRange {
            first: 0x30,
            last: 0x32,
        };
        assert!(range.contains(0x30) && range.contains(0x32));
        assert!(!range.contains(0x2F) && !range.contains(0x33));
        assert_eq!(
            TooManyFilters.to_string(),
            "the receive set needs more than 28 filter elements"
        );
    }
}

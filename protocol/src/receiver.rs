//! A node's receive path: decode, E2E check and one [`StreamMonitor`] per stream.
//!
//! [`Receiver::receive`] hands out a message only when its frame passed every decode check
//! and its counter check accepted it; everything else is counted and refused with a reason.
//! It is [`Receiver::decode`] then [`Receiver::accept`]: a caller with a check of its own
//! between the two (the node refuses stale ticks before the counter check, so that a replay
//! cannot resynchronise a stream) decodes each frame once. `decode` changes no stream state
//! for a frame that decodes; only `accept` moves a stream's counter.
//! Unknown CAN IDs are counted and ignored. Heartbeats are monitored only for the nodes the
//! owner asked for ([`Receiver::watch_heartbeat`]); others are counted as ignored.

use crate::codec::{self, DecodeError, Decoded};
use crate::id::{MessageKind, NodeId, Stream};
use crate::message::{LinkCounters, Message};
use crate::monitor::{E2eStatus, MonitorConfig, StreamMonitor};

/// How many heartbeat producers one receiver can watch.
pub const MAX_HEARTBEAT_PEERS: usize = 4;

/// Single-producer kinds (all but the heartbeat), each with one stream.
const SINGLE_STREAMS: usize = 9;

/// Why [`Receiver::receive`] gave no message.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[non_exhaustive]
pub enum RxError {
    /// The frame failed a decode check (unknown ID, length, padding, CRC, body, ...).
    Decode(DecodeError),
    /// The counter repeated the last frame's (duplicate or replay).
    Repeated,
    /// The counter jumped or went backwards (resynchronised; the next frame may be OK).
    WrongSequence,
    /// A heartbeat of a node this receiver does not watch.
    NotWatched,
}

impl core::fmt::Display for RxError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Decode(error) => write!(f, "{error}"),
            Self::Repeated => f.write_str("repeated counter"),
            Self::WrongSequence => f.write_str("wrong sequence"),
            Self::NotWatched => f.write_str("heartbeat of an unwatched node"),
        }
    }
}

impl core::error::Error for RxError {}

/// [`Receiver::watch_heartbeat`] found every slot taken.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct PeersFull;

impl core::fmt::Display for PeersFull {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str("every heartbeat slot is taken")
    }
}

impl core::error::Error for PeersFull {}

/// Receive state of one node: a monitor per stream plus counters of ignored frames.
#[derive(Clone, Debug)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Receiver {
    single: [StreamMonitor; SINGLE_STREAMS],
    peers: [Option<(NodeId, StreamMonitor)>; MAX_HEARTBEAT_PEERS],
    unknown_id: u32,
    not_watched: u32,
}

impl Receiver {
    /// A receiver with `config` for every single-producer stream and no heartbeat watched.
    pub const fn new(config: MonitorConfig) -> Self {
        Self {
            single: [StreamMonitor::new(config); SINGLE_STREAMS],
            peers: [None; MAX_HEARTBEAT_PEERS],
            unknown_id: 0,
            not_watched: 0,
        }
    }

    /// Gives `kind` its own parameters (and a fresh, never-started state). No effect for
    /// [`MessageKind::Heartbeat`]: see [`Receiver::watch_heartbeat`].
    pub fn configure(&mut self, kind: MessageKind, config: MonitorConfig) {
        if let Some(monitor) = single_index(kind).and_then(|index| self.single.get_mut(index)) {
            *monitor = StreamMonitor::new(config);
        }
    }

    /// Starts monitoring the heartbeat of `node` (restarts it if already watched).
    ///
    /// # Errors
    /// [`PeersFull`] when [`MAX_HEARTBEAT_PEERS`] other nodes are watched already.
    pub fn watch_heartbeat(
        &mut self,
        node: NodeId,
        config: MonitorConfig,
    ) -> Result<(), PeersFull> {
        let slot = match self
            .peers
            .iter()
            .position(|p| p.is_some_and(|(n, _)| n == node))
        {
            Some(index) => index,
            None => self
                .peers
                .iter()
                .position(Option::is_none)
                .ok_or(PeersFull)?,
        };
        let entry = self.peers.get_mut(slot).ok_or(PeersFull)?;
        *entry = Some((node, StreamMonitor::new(config)));
        Ok(())
    }

    /// Decodes and checks one frame received at tick `now`; the message when it may be used.
    /// The same as [`Receiver::decode`] then [`Receiver::accept`].
    ///
    /// # Errors
    /// Why the frame was refused; every refusal is also counted.
    pub fn receive(&mut self, id: u16, bytes: &[u8], now: u32) -> Result<Message, RxError> {
        let decoded = self.decode(id, bytes, now)?;
        self.accept(&decoded, now)
    }

    /// Decodes one frame received at tick `now` for a stream this receiver monitors, without
    /// the counter check: a frame that decodes changes no stream state.
    ///
    /// # Errors
    /// An unknown CAN ID, a heartbeat not watched, or a decode failure (counted; a decode
    /// failure is reported to the stream's monitor as ERROR).
    pub fn decode(&mut self, id: u16, bytes: &[u8], now: u32) -> Result<Decoded, RxError> {
        let Some(stream) = Stream::from_can_id(id) else {
            self.unknown_id = self.unknown_id.saturating_add(1);
            return Err(RxError::Decode(DecodeError::UnknownId(id)));
        };
        let Some(monitor) = self.monitor_mut(stream) else {
            self.not_watched = self.not_watched.saturating_add(1);
            return Err(RxError::NotWatched);
        };
        codec::decode(id, bytes).map_err(|error| {
            monitor.report_error(now);
            RxError::Decode(error)
        })
    }

    /// The counter check of a frame [`Receiver::decode`] gave, received at tick `now`: its
    /// message when the stream's monitor accepts it (OK, OK SOME LOST).
    ///
    /// # Errors
    /// [`RxError::Repeated`] or [`RxError::WrongSequence`] from the counter check (counted
    /// by the monitor), [`RxError::NotWatched`] for a stream without a monitor.
    pub fn accept(&mut self, decoded: &Decoded, now: u32) -> Result<Message, RxError> {
        let Some(monitor) = self.monitor_mut(decoded.stream) else {
            self.not_watched = self.not_watched.saturating_add(1);
            return Err(RxError::NotWatched);
        };
        match monitor.check(decoded.counter, now) {
            E2eStatus::Ok | E2eStatus::OkSomeLost => Ok(decoded.message),
            E2eStatus::Repeated => Err(RxError::Repeated),
            _ => Err(RxError::WrongSequence),
        }
    }

    /// State of `stream` at tick `now` (see [`StreamMonitor::poll`]); NO DATA for a
    /// heartbeat that is not watched.
    pub fn poll(&mut self, stream: Stream, now: u32) -> E2eStatus {
        self.monitor_mut(stream)
            .map_or(E2eStatus::NoData, |monitor| monitor.poll(now))
    }

    /// The monitor of `stream`, if this receiver has one.
    pub fn monitor(&self, stream: Stream) -> Option<&StreamMonitor> {
        match (stream.kind, stream.node) {
            (MessageKind::Heartbeat, Some(node)) => self
                .peers
                .iter()
                .flatten()
                .find(|(watched, _)| *watched == node)
                .map(|(_, monitor)| monitor),
            (kind, _) => single_index(kind).and_then(|index| self.single.get(index)),
        }
    }

    /// Frames whose CAN ID is not in the table.
    pub const fn unknown_id_count(&self) -> u32 {
        self.unknown_id
    }

    /// Heartbeats of nodes not watched.
    pub const fn not_watched_count(&self) -> u32 {
        self.not_watched
    }

    /// Totals over every stream, as reported in [`crate::Status`].
    pub fn link_counters(&self) -> LinkCounters {
        let monitors = self
            .single
            .iter()
            .chain(self.peers.iter().flatten().map(|(_, monitor)| monitor));
        let mut link = LinkCounters {
            ignored: self.unknown_id.saturating_add(self.not_watched),
            ..LinkCounters::default()
        };
        for counters in monitors.map(StreamMonitor::counters) {
            link.errors = link.errors.saturating_add(counters.error);
            link.wrong_sequence = link.wrong_sequence.saturating_add(counters.wrong_sequence);
            link.repeated = link.repeated.saturating_add(counters.repeated);
            link.lost = link.lost.saturating_add(counters.lost);
            link.timeouts = link.timeouts.saturating_add(counters.timeouts);
        }
        link
    }

    fn monitor_mut(&mut self, stream: Stream) -> Option<&mut StreamMonitor> {
        match (stream.kind, stream.node) {
            (MessageKind::Heartbeat, Some(node)) => self
                .peers
                .iter_mut()
                .flatten()
                .find(|(watched, _)| *watched == node)
                .map(|(_, monitor)| monitor),
            (kind, _) => single_index(kind).and_then(|index| self.single.get_mut(index)),
        }
    }
}

/// Slot of a single-producer kind in `Receiver::single`.
const fn single_index(kind: MessageKind) -> Option<usize> {
    match kind {
        MessageKind::Actuator => Some(0),
        MessageKind::Sensor => Some(1),
        MessageKind::ModeRequest => Some(2),
        MessageKind::ManualCommand => Some(3),
        MessageKind::Setpoint => Some(4),
        MessageKind::Status => Some(5),
        MessageKind::ParamSet => Some(6),
        MessageKind::ParamAck => Some(7),
        MessageKind::ParamGet => Some(8),
        MessageKind::Heartbeat => None,
    }
}

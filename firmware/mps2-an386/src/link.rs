//! The node's bus on a byte stream: `auv_bus::Bus` over `auv-frame-stream` packets.
//!
//! [`StreamBus`] keeps the bytes a [`ByteLink`] delivered and decodes them into a queue of
//! packets ahead of the node ([`StreamBus::prefetch`]: up to and including the frame that
//! closes the tick, or a control packet); [`Bus::receive`] only takes from that queue and
//! never reads the link or decodes bytes. So the runtime decides when to wait and what it
//! measures, and what it measures does not depend on how the host's bytes arrived in
//! chunks (a semihosting read returns what is there). Frames go out as CAN FD frames. Stream errors (bad stuffing, bad layout) are
//! counted in the decoder and reported to the node as [`BusError::Unsupported`] (the node
//! counts it; its Status reports it as ignored):
//! a corrupt frame is lost, like a frame with a bad CRC on a CAN bus, and the stream
//! monitors see the gap.

use auv_bus::{Bus, BusError, Frame};
use auv_frame_stream::{
    ConfigStatus, Decoder, DecoderStats, Format, MAX_ENCODED_LEN, MAX_PRESET_LEN, Packet, Timing,
    encode,
};

/// The link is gone (end of file): the run is over.
#[derive(Clone, Copy, Debug, PartialEq, Eq, defmt::Format)]
pub struct LinkClosed;

/// A byte transport: semihosting files, a UART.
pub trait ByteLink {
    /// Waits until at least one byte arrived, then returns what is there (up to the buffer).
    ///
    /// # Errors
    /// [`LinkClosed`] at the end of the stream.
    fn read(&mut self, buffer: &mut [u8]) -> Result<usize, LinkClosed>;

    /// Sends all of `bytes`.
    ///
    /// # Errors
    /// [`LinkClosed`] when the other end is gone.
    fn write(&mut self, bytes: &[u8]) -> Result<(), LinkClosed>;

    /// True for a link [`Self::read_available`] can poll without waiting (a UART); a link
    /// whose reads stop the CPU until the host writes (semihosting) cannot run in real time.
    const POLLED: bool = false;

    /// Switches to the receive path [`Self::read_available`] uses (a receive interrupt),
    /// before the real-time loop starts.
    fn listen(&mut self) {}

    /// True when [`Self::read_available`] would return bytes.
    fn pending(&self) -> bool {
        false
    }

    /// Bytes lost before [`Self::read_available`] took them (a full receive queue). The
    /// packets they belonged to fail to decode and are counted there too.
    fn dropped(&self) -> u32 {
        0
    }

    /// Takes the bytes that are waiting, without waiting: 0 when none. Only links with
    /// [`Self::POLLED`] implement it; for the others it never reads.
    ///
    /// # Errors
    /// [`LinkClosed`] at the end of the stream.
    fn read_available(&mut self, _buffer: &mut [u8]) -> Result<usize, LinkClosed> {
        Ok(0)
    }
}

/// Bytes kept between reads.
const RECEIVE_BUFFER: usize = 256;
/// Packets decoded ahead of the node: one tick's (operator commands, sensor frame, the
/// simulator's heartbeat) with room to spare.
pub const QUEUE_LEN: usize = 8;

/// A decoded packet waiting for the node.
#[derive(Clone, Copy, Debug)]
enum Item {
    Frame(Frame),
    /// A packet the decoder refused (reported to the node as [`BusError::Unsupported`]).
    Refused,
}

/// Why [`StreamBus::prefetch`] stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, defmt::Format)]
pub enum Prefetched {
    /// The frame that closes the tick is queued (last).
    Tick,
    /// A control packet arrived ([`StreamBus::take_control`]) after the queued frames.
    Control,
    /// The queue is full before either.
    Full,
}

/// A configuration packet, copied out of the decoder.
#[derive(Clone, Copy, Debug, PartialEq, Eq, defmt::Format)]
pub struct BootConfig {
    /// Control period \[µs\].
    pub period_us: u32,
    /// Timing mode.
    pub timing: Timing,
    preset: [u8; MAX_PRESET_LEN],
    preset_len: usize,
}

impl BootConfig {
    /// The preset's name.
    pub fn preset(&self) -> &str {
        let bytes = self.preset.get(..self.preset_len).unwrap_or(&[]);
        core::str::from_utf8(bytes).unwrap_or("")
    }
}

/// A packet that is not a frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq, defmt::Format)]
pub enum Control {
    /// The simulator's configuration.
    Configure(BootConfig),
    /// The simulator ended the run.
    EndOfRun,
}

/// What the next buffered packet was.
enum Next {
    Frame(Frame),
    Control(Control),
    Refused,
    /// Something valid the node has no use for (a `ready` from the other end).
    Ignored,
    Empty,
}

/// The node's [`Bus`] on a [`ByteLink`].
pub struct StreamBus<L: ByteLink> {
    link: L,
    buffer: [u8; RECEIVE_BUFFER],
    start: usize,
    end: usize,
    decoder: Decoder,
    control: Option<Control>,
    closed: bool,
    queue: [Item; QUEUE_LEN],
    /// Index of the oldest queued item.
    head: usize,
    /// Items queued.
    queued: usize,
}

impl<L: ByteLink> StreamBus<L> {
    /// The bus on `link`; opens the stream with a delimiter (flushes a partial packet on the
    /// other side).
    pub fn new(mut link: L) -> Self {
        let closed = link.write(&[auv_frame_stream::DELIMITER]).is_err();
        Self {
            link,
            buffer: [0; RECEIVE_BUFFER],
            start: 0,
            end: 0,
            decoder: Decoder::new(),
            control: None,
            closed,
            queue: [Item::Refused; QUEUE_LEN],
            head: 0,
            queued: 0,
        }
    }

    /// Decodes packets into the queue, reading the link whenever the buffered bytes run out,
    /// until the frame with CAN ID `closes_tick` (the simulator's heartbeat) is queued, a
    /// control packet arrived, or the queue is full. Where it stops depends only on the
    /// packets, never on how the bytes were chunked.
    ///
    /// # Errors
    /// [`LinkClosed`] at the end of the stream.
    pub fn prefetch(&mut self, closes_tick: u16) -> Result<Prefetched, LinkClosed> {
        loop {
            if self.control.is_some() {
                return Ok(Prefetched::Control);
            }
            if self.queued == QUEUE_LEN {
                return Ok(Prefetched::Full);
            }
            match self.next() {
                Next::Frame(frame) => {
                    let last = frame.id() == closes_tick;
                    self.push(Item::Frame(frame));
                    if last {
                        return Ok(Prefetched::Tick);
                    }
                }
                Next::Refused => self.push(Item::Refused),
                Next::Control(control) => self.control = Some(control),
                Next::Ignored => {}
                Next::Empty => {
                    self.fill()?;
                }
            }
        }
    }

    /// Decodes every buffered byte into the queue (never waits), up to a control packet or a
    /// full queue; the packets now queued.
    pub fn decode_buffered(&mut self) -> usize {
        while self.control.is_none() && self.queued < QUEUE_LEN {
            match self.next() {
                Next::Frame(frame) => self.push(Item::Frame(frame)),
                Next::Refused => self.push(Item::Refused),
                Next::Control(control) => self.control = Some(control),
                Next::Ignored => {}
                Next::Empty => break,
            }
        }
        self.queued
    }

    fn push(&mut self, item: Item) {
        if self.queued < QUEUE_LEN {
            let slot = (self.head + self.queued) % QUEUE_LEN;
            if let Some(entry) = self.queue.get_mut(slot) {
                *entry = item;
                self.queued += 1;
            }
        }
    }

    fn pop(&mut self) -> Option<Item> {
        if self.queued == 0 {
            return None;
        }
        let item = self.queue.get(self.head).copied();
        self.head = (self.head + 1) % QUEUE_LEN;
        self.queued -= 1;
        item
    }

    /// When every received byte has been decoded, waits for more from the link; the number
    /// of new bytes (0 while some are still buffered).
    ///
    /// # Errors
    /// [`LinkClosed`] at the end of the stream.
    pub fn fill(&mut self) -> Result<usize, LinkClosed> {
        if self.closed {
            return Err(LinkClosed);
        }
        if self.start < self.end {
            return Ok(0);
        }
        match self.link.read(&mut self.buffer) {
            Ok(count) => {
                self.start = 0;
                self.end = count.min(RECEIVE_BUFFER);
                Ok(count)
            }
            Err(closed) => {
                self.closed = true;
                Err(closed)
            }
        }
    }

    /// Decodes what the link has delivered so far into the queue, never waiting
    /// ([`ByteLink::read_available`]), up to a control packet or a full queue; the packets
    /// now queued. The real-time loop's receive path.
    ///
    /// # Errors
    /// [`LinkClosed`] at the end of the stream.
    pub fn receive_available(&mut self) -> Result<usize, LinkClosed> {
        if self.closed {
            return Err(LinkClosed);
        }
        loop {
            let queued = self.decode_buffered();
            if self.start < self.end || self.control.is_some() || queued == QUEUE_LEN {
                return Ok(queued);
            }
            match self.link.read_available(&mut self.buffer) {
                Ok(0) => return Ok(queued),
                Ok(count) => {
                    self.start = 0;
                    self.end = count.min(RECEIVE_BUFFER);
                }
                Err(closed) => {
                    self.closed = true;
                    return Err(closed);
                }
            }
        }
    }

    /// Adds bytes received elsewhere (an interrupt's queue) to those to decode; the bytes
    /// that did not fit.
    pub fn extend(&mut self, bytes: impl Iterator<Item = u8>) -> usize {
        if self.start == self.end {
            self.start = 0;
            self.end = 0;
        }
        let mut dropped = 0;
        for byte in bytes {
            match self.buffer.get_mut(self.end) {
                Some(slot) => {
                    *slot = byte;
                    self.end += 1;
                }
                None => dropped += 1,
            }
        }
        dropped
    }

    /// The control packet received since the last call, if any (frames are the node's).
    pub fn take_control(&mut self) -> Option<Control> {
        self.control.take()
    }

    /// Decodes buffered bytes up to the next packet.
    fn next(&mut self) -> Next {
        while self.start < self.end {
            let Some(&byte) = self.buffer.get(self.start) else {
                break;
            };
            self.start += 1;
            let Some(result) = self.decoder.push(byte) else {
                continue;
            };
            return match result {
                Ok(Packet::Frame(frame, _)) => Next::Frame(frame),
                Ok(Packet::Configure(config)) => {
                    let mut preset = [0; MAX_PRESET_LEN];
                    let name = config.preset.as_bytes();
                    let len = name.len().min(MAX_PRESET_LEN);
                    if let (Some(to), Some(from)) = (preset.get_mut(..len), name.get(..len)) {
                        to.copy_from_slice(from);
                    }
                    Next::Control(Control::Configure(BootConfig {
                        period_us: config.period_us,
                        timing: config.timing,
                        preset,
                        preset_len: len,
                    }))
                }
                Ok(Packet::EndOfRun(_)) => Next::Control(Control::EndOfRun),
                Ok(Packet::Ready(_)) => Next::Ignored,
                Err(_) => Next::Refused,
            };
        }
        Next::Empty
    }

    /// Waits for the next control packet, dropping frames (queued ones too); `None` when
    /// the link closed.
    pub fn wait_control(&mut self) -> Option<Control> {
        self.head = 0;
        self.queued = 0;
        loop {
            if let Some(control) = self.control.take() {
                return Some(control);
            }
            match self.next() {
                Next::Control(control) => return Some(control),
                Next::Frame(_) | Next::Refused | Next::Ignored => {}
                Next::Empty => {
                    if self.fill().is_err() {
                        return None;
                    }
                }
            }
        }
    }

    /// Sends a `ready` answer.
    pub fn send_ready(&mut self, status: ConfigStatus) -> Result<(), LinkClosed> {
        self.send_packet(&Packet::Ready(status))
    }

    /// Sends the end-of-run marker with `report`.
    pub fn send_end_of_run(&mut self, report: &[u8]) -> Result<(), LinkClosed> {
        self.send_packet(&Packet::EndOfRun(report))
    }

    fn send_packet(&mut self, packet: &Packet<'_>) -> Result<(), LinkClosed> {
        let mut wire = [0; MAX_ENCODED_LEN];
        let len = encode(packet, &mut wire).map_err(|_| LinkClosed)?;
        self.link.write(wire.get(..len).unwrap_or(&[]))
    }

    /// The decoder's counters.
    pub fn stats(&self) -> DecoderStats {
        *self.decoder.stats()
    }

    /// The link.
    pub fn link(&self) -> &L {
        &self.link
    }

    /// The link.
    pub fn link_mut(&mut self) -> &mut L {
        &mut self.link
    }
}

impl<L: ByteLink> Bus for StreamBus<L> {
    fn send(&mut self, frame: &Frame) -> Result<(), BusError> {
        self.send_packet(&Packet::Frame(*frame, Format::Fd))
            .map_err(|_| BusError::LinkDown)
    }

    /// The next queued packet ([`StreamBus::prefetch`], [`StreamBus::decode_buffered`]);
    /// `WouldBlock` when the queue is empty.
    fn receive(&mut self) -> Result<Frame, BusError> {
        match self.pop() {
            Some(Item::Frame(frame)) => Ok(frame),
            Some(Item::Refused) => Err(BusError::Unsupported),
            None => Err(BusError::WouldBlock),
        }
    }
}

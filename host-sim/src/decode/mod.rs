//! `host-sim decode <candump log>`: every frame of a capture, decoded and E2E-checked.
//!
//! Each line of a `candump -L` log (or of candump's default output) becomes one line: time,
//! interface, CAN ID, length, the message (or why it is not one) and the E2E verdict of
//! a `protocol::Receiver` watching every stream, as the autopilot's own receiver would;
//! then the totals. The receiver's freshness window runs on the log's timestamps in
//! milliseconds (frame index when there are none).
//!
//! The input is read as a stream of byte lines of at most [`MAX_LINE`] bytes: a longer line
//! (a file without newlines) is counted and skipped without being held, a line that is not
//! UTF-8 or not a frame is counted as unparsed, each named by its line number, and the
//! decoding goes on. [`DecodeSummary::is_clean`] says whether the log had errors.

pub mod parse;

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::io::{BufRead, Write};

use protocol::{Message, MessageKind, MonitorConfig, NodeId, Receiver, RxError};

use parse::{LogFrame, Payload, parse_line};

/// How the decoder judges streams.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DecodeOptions {
    /// Largest accepted counter step per stream (1 = no frame may be lost).
    pub max_delta: u8,
    /// A stream is stale after this long without an accepted frame \[ms\].
    pub timeout_ms: u32,
}

impl Default for DecodeOptions {
    /// Max delta 3 (the autopilot's sensor window), 1 s freshness.
    fn default() -> Self {
        Self {
            max_delta: 3,
            timeout_ms: 1000,
        }
    }
}

/// Totals of a decoded log.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct DecodeSummary {
    /// Lines that were frames.
    pub frames: u64,
    /// Frames accepted (decoded and in sequence), per message kind.
    pub accepted: BTreeMap<String, u64>,
    /// Frames failing a decode check (CRC, length, body, padding, ...) on a known ID.
    pub errors: u64,
    /// WRONG SEQUENCE verdicts.
    pub wrong_sequence: u64,
    /// REPEATED verdicts.
    pub repeated: u64,
    /// Frames missing in sequence gaps.
    pub lost: u64,
    /// Fresh -> stale transitions.
    pub timeouts: u64,
    /// Unknown IDs and heartbeats of unwatched nodes.
    pub ignored: u64,
    /// Error frames (bus-off among them).
    pub error_frames: u64,
    /// Remote frames and 29-bit IDs (not carried by the protocol).
    pub unsupported: u64,
    /// Lines that were not frames (or not UTF-8).
    pub unparsed: u64,
    /// Lines longer than [`MAX_LINE`] bytes (skipped unread).
    pub too_long: u64,
}

impl DecodeSummary {
    /// Frames accepted over all kinds.
    pub fn accepted_total(&self) -> u64 {
        self.accepted.values().sum()
    }

    /// True when no frame failed a check (decode, CRC, sequence, repetition), no error frame
    /// was captured and every line could be read. Lost frames within the accepted counter
    /// step, stale streams, unknown IDs and frames the protocol does not carry are reported
    /// but are not errors of the log.
    pub fn is_clean(&self) -> bool {
        self.errors == 0
            && self.wrong_sequence == 0
            && self.repeated == 0
            && self.error_frames == 0
            && self.unparsed == 0
            && self.too_long == 0
    }
}

impl std::fmt::Display for DecodeSummary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(
            f,
            "summary: frames={} accepted={} errors={} wrong_sequence={} repeated={} lost={} \
             timeouts={} ignored={} error_frames={} unsupported={} unparsed={} too_long={}",
            self.frames,
            self.accepted_total(),
            self.errors,
            self.wrong_sequence,
            self.repeated,
            self.lost,
            self.timeouts,
            self.ignored,
            self.error_frames,
            self.unsupported,
            self.unparsed,
            self.too_long
        )?;
        let kinds: Vec<String> = self
            .accepted
            .iter()
            .map(|(k, n)| format!("{k}={n}"))
            .collect();
        writeln!(f, "accepted: {}", kinds.join(" "))
    }
}

/// The decoder's state over one log.
pub struct Decoder {
    rx: Receiver,
    start: Option<f64>,
    index: u32,
    summary: DecodeSummary,
}

impl Decoder {
    /// A decoder watching every stream, the heartbeats of the autopilot, the simulator and
    /// the operator.
    ///
    /// # Errors
    /// A message when `options.max_delta` is outside 1..=127.
    pub fn new(options: DecodeOptions) -> Result<Self, String> {
        let config = MonitorConfig::new(options.max_delta, options.timeout_ms)
            .ok_or_else(|| format!("max delta {} outside 1..=127", options.max_delta))?;
        let mut rx = Receiver::new(config);
        for node in [NodeId::AUTOPILOT, NodeId::SIMULATOR, NodeId::OPERATOR] {
            rx.watch_heartbeat(node, config)
                .map_err(|_| "heartbeat slots".to_owned())?;
        }
        Ok(Self {
            rx,
            start: None,
            index: 0,
            summary: DecodeSummary::default(),
        })
    }

    /// The receiver's clock for `frame`: ms since the first frame, else the frame index.
    fn now(&mut self, frame: &LogFrame) -> u32 {
        self.index = self.index.saturating_add(1);
        match frame.time {
            Some(time) => {
                let start = *self.start.get_or_insert(time);
                let ms = ((time - start) * 1000.0)
                    .round()
                    .clamp(0.0, f64::from(u32::MAX));
                // Clamped to the u32 range just above.
                #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
                let ms = ms as u32;
                ms
            }
            None => self.index,
        }
    }

    /// Decodes one frame; the line to print.
    pub fn feed(&mut self, frame: &LogFrame) -> String {
        self.summary.frames += 1;
        let now = self.now(frame);
        let stamp = frame.time.map_or_else(String::new, |t| {
            format!("{:.6} ", t - self.start.unwrap_or(t))
        });
        let head = format!("{stamp}{} ", frame.iface);
        match &frame.payload {
            Payload::Error { class, data } => {
                self.summary.error_frames += 1;
                let bus_off = if class & 0x40 != 0 { " (bus-off)" } else { "" };
                format!("{head}error frame class {class:#x}{bus_off} {data:02X?}")
            }
            Payload::Remote { id } => {
                self.summary.unsupported += 1;
                format!("{head}{id:03X} remote request: not a protocol frame")
            }
            Payload::Data {
                id, extended: true, ..
            } => {
                self.summary.unsupported += 1;
                format!("{head}{id:08X} 29-bit ID: not a protocol frame")
            }
            Payload::Data { id, data, fd, .. } => {
                let id = u16::try_from(*id).unwrap_or(u16::MAX);
                let kind = if *fd { "FD" } else { "classic" };
                let body = self.judge(id, data, now);
                format!("{head}{id:03X} [{}] {kind} {body}", data.len())
            }
        }
    }

    fn judge(&mut self, id: u16, data: &[u8], now: u32) -> String {
        let decoded = protocol::decode(id, data);
        let lost_before = self.rx.link_counters().lost;
        let verdict = self.rx.receive(id, data, now);
        let counters = self.rx.link_counters();
        let lost = counters.lost.saturating_sub(lost_before);
        self.summary.errors = u64::from(counters.errors);
        self.summary.wrong_sequence = u64::from(counters.wrong_sequence);
        self.summary.repeated = u64::from(counters.repeated);
        self.summary.lost = u64::from(counters.lost);
        self.summary.timeouts = u64::from(counters.timeouts);
        self.summary.ignored = u64::from(counters.ignored);
        let (message, counter) = match &decoded {
            Ok(d) => (describe(&d.message), format!(" ctr={}", d.counter)),
            Err(error) => (format!("undecodable ({error})"), String::new()),
        };
        let e2e = match verdict {
            Ok(message) => {
                *self
                    .summary
                    .accepted
                    .entry(kind_name(message.kind()).to_owned())
                    .or_default() += 1;
                if lost > 0 {
                    format!("OK SOME LOST ({lost} lost)")
                } else {
                    "OK".to_owned()
                }
            }
            Err(RxError::Repeated) => "REPEATED".to_owned(),
            Err(RxError::WrongSequence) => "WRONG SEQUENCE".to_owned(),
            Err(RxError::NotWatched) => "heartbeat of an unwatched node (ignored)".to_owned(),
            Err(RxError::Decode(protocol::DecodeError::UnknownId(_))) => {
                "unknown ID (ignored)".to_owned()
            }
            Err(RxError::Decode(error)) => format!("ERROR ({error})"),
            Err(error) => format!("{error}"),
        };
        format!("{message} | E2E {e2e}{counter}")
    }

    /// The totals so far.
    pub const fn summary(&self) -> &DecodeSummary {
        &self.summary
    }
}

fn kind_name(kind: MessageKind) -> &'static str {
    match kind {
        MessageKind::Actuator => "ActuatorFrame",
        MessageKind::Sensor => "SensorFrame",
        MessageKind::ModeRequest => "ModeRequest",
        MessageKind::ManualCommand => "ManualCommand",
        MessageKind::Setpoint => "Setpoint",
        MessageKind::Status => "Status",
        MessageKind::ParamSet => "ParamSet",
        MessageKind::ParamAck => "ParamAck",
        MessageKind::ParamGet => "ParamGet",
        MessageKind::Heartbeat => "Heartbeat",
    }
}

fn degrees(radians: f32) -> f32 {
    radians.to_degrees()
}

/// One line per message, degrees for angles (for people).
pub fn describe(message: &Message) -> String {
    let mut text = String::new();
    let _ = match message {
        Message::Sensor(s) => write!(
            text,
            "SensorFrame tick={} heading={:.2}° pitch={:.2}° roll={:.2}° r={:.3}°/s depth={:.3} m \
             u={:.3} m/s surfaces={:.2?}° rpm={:.0}",
            s.tick,
            degrees(s.heading),
            degrees(s.pitch),
            degrees(s.roll),
            degrees(s.yaw_rate),
            s.depth,
            s.speed,
            s.surfaces.map(degrees),
            s.rpm
        ),
        Message::Actuator(a) => write!(
            text,
            "ActuatorFrame tick={} surfaces={:.2?}° rpm={:.0}",
            a.tick,
            a.surfaces.map(degrees),
            a.rpm
        ),
        Message::Status(s) => write!(
            text,
            "Status tick={} mode={:?} faults={:#06x} overruns={} step={}us link={:?}",
            s.tick, s.mode, s.faults, s.overruns, s.step_time_us, s.link
        ),
        Message::Heartbeat(h) => write!(
            text,
            "Heartbeat node={} {:?} v{}.{} uptime={} ms",
            h.node.get(),
            h.state,
            h.version.major,
            h.version.minor,
            h.uptime_ms
        ),
        Message::Setpoint(s) => write!(
            text,
            "Setpoint heading={:.2}° depth={:.2} m speed={:.2} m/s",
            degrees(s.heading),
            s.depth,
            s.speed
        ),
        Message::ModeRequest(m) => write!(text, "ModeRequest {m:?}"),
        Message::ManualCommand(m) => match m.demand {
            protocol::ManualDemand::Surfaces(surfaces) => write!(
                text,
                "ManualCommand surfaces={:.2?}° rpm={:.0}",
                surfaces.map(degrees),
                m.rpm
            ),
            protocol::ManualDemand::Axes(axes) => write!(
                text,
                "ManualCommand roll={:.2}° pitch={:.2}° yaw={:.2}° rpm={:.0}",
                degrees(axes.roll),
                degrees(axes.pitch),
                degrees(axes.yaw),
                m.rpm
            ),
        },
        Message::ParamSet(p) => write!(text, "ParamSet key={} value={}", p.key, p.value),
        Message::ParamGet(p) => write!(text, "ParamGet key={}", p.key),
        Message::ParamAck(p) => write!(
            text,
            "ParamAck key={} {:?} value={}",
            p.key, p.status, p.value
        ),
    };
    text
}

/// Longest line read, bytes (a candump line of a 64-byte CAN FD frame is under 200).
pub const MAX_LINE: usize = 64 * 1024;

/// Reads one line (up to and without its `\n`) into `line`, keeping at most `limit` bytes;
/// the rest of a longer line is read and dropped. The bytes consumed (0 at the end) and
/// whether the line was longer than `limit`.
fn read_line(
    input: &mut impl BufRead,
    line: &mut Vec<u8>,
    limit: usize,
) -> std::io::Result<(usize, bool)> {
    line.clear();
    let (mut consumed, mut too_long) = (0, false);
    loop {
        let available = match input.fill_buf() {
            Ok(bytes) => bytes,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(e),
        };
        if available.is_empty() {
            return Ok((consumed, too_long));
        }
        let (chunk, done) = match available.iter().position(|&b| b == b'\n') {
            Some(i) => (available.get(..i).unwrap_or_default(), Some(i + 1)),
            None => (available, None),
        };
        if !too_long {
            let room = limit - line.len();
            if chunk.len() > room {
                too_long = true;
                line.clear();
            } else {
                line.extend_from_slice(chunk);
            }
        }
        let used = done.unwrap_or(available.len());
        input.consume(used);
        consumed += used;
        if done.is_some() {
            return Ok((consumed, too_long));
        }
    }
}

/// Decodes a whole log from `input`, writing one line per frame (unless `quiet`) and the
/// totals to `out`, then flushing it. Lines that cannot be read are counted, named by
/// their number and skipped.
///
/// # Errors
/// Reading or writing failed (the output's flush included).
pub fn decode_log(
    mut input: impl BufRead,
    out: &mut impl Write,
    options: DecodeOptions,
    quiet: bool,
) -> std::io::Result<DecodeSummary> {
    let mut decoder = Decoder::new(options).map_err(std::io::Error::other)?;
    let mut bytes = Vec::with_capacity(256);
    let mut number = 0_u64;
    loop {
        let (read, too_long) = read_line(&mut input, &mut bytes, MAX_LINE)?;
        if read == 0 {
            break;
        }
        number += 1;
        if too_long {
            decoder.summary.too_long += 1;
            if !quiet {
                writeln!(out, "line {number}: longer than {MAX_LINE} bytes: skipped")?;
            }
            continue;
        }
        let Ok(line) = std::str::from_utf8(&bytes) else {
            decoder.summary.unparsed += 1;
            if !quiet {
                writeln!(out, "line {number}: not UTF-8: skipped")?;
            }
            continue;
        };
        match parse_line(line.trim_end_matches('\r')) {
            Ok(Some(frame)) => {
                let text = decoder.feed(&frame);
                if !quiet {
                    writeln!(out, "{text}")?;
                }
            }
            Ok(None) => {}
            Err(error) => {
                decoder.summary.unparsed += 1;
                if !quiet {
                    writeln!(out, "line {number}: not a candump frame: {error}")?;
                }
            }
        }
    }
    write!(out, "{}", decoder.summary())?;
    out.flush()?;
    Ok(decoder.summary)
}

#[cfg(test)]
mod tests;

//! The run's bus frames as a candump log (`host-sim run --bus memory --capture`): the bus
//! can be read by can-utils (`canplayer`, `log2asc`), python-can (`can.CanutilsLogReader`),
//! cantools or `host-sim decode` without a vcan interface.
//!
//! One line per frame, in the order the frames crossed the bus, in candump's log format
//! (`candump -L`, the format of the files `candump -l` writes), CAN FD:
//!
//! ```text
//! (0000000000.010000) memory 020##0<64 data bytes in hex>
//! ```
//!
//! The timestamp is **simulated** time, seconds and microseconds: every frame of tick k
//! (the simulator's operator, sensor and heartbeat frames, then the autopilot's actuator
//! and status answer) is stamped k·T, the tick's time. The ID is the 11-bit ID in three hex
//! digits, `##` marks a CAN FD frame and is followed by its flags nibble (0: neither BRS nor
//! ESI, as the simulator sends them), then the payload, two upper-case hex digits a byte.

use std::io::{self, Write};
use std::path::Path;

use crate::link::tap::Tapped;

const HEX: &[u8; 16] = b"0123456789ABCDEF";

/// Bytes buffered before they are written out.
const FLUSH_AT: usize = 60 * 1024;

/// A candump log being written.
pub struct Capture<W: Write> {
    out: W,
    iface: String,
    buf: Vec<u8>,
    frames: u64,
    /// The first write error; later frames are dropped and [`Capture::finish`] returns it.
    error: Option<io::Error>,
}

impl Capture<io::BufWriter<std::fs::File>> {
    /// A capture into a new file at `path`, the frames on interface `iface`.
    ///
    /// # Errors
    /// The file cannot be created.
    pub fn create(path: &Path, iface: &str) -> io::Result<Self> {
        Ok(Self::new(
            io::BufWriter::new(std::fs::File::create(path)?),
            iface,
        ))
    }
}

impl<W: Write> Capture<W> {
    /// A capture into `out`; `iface` names the interface on every line (no spaces).
    pub fn new(out: W, iface: &str) -> Self {
        let iface: String = iface
            .chars()
            .map(|c| if c.is_whitespace() { '_' } else { c })
            .collect();
        Self {
            out,
            iface,
            buf: Vec::with_capacity(FLUSH_AT + 1024),
            frames: 0,
            error: None,
        }
    }

    /// Frames written so far.
    pub const fn frames(&self) -> u64 {
        self.frames
    }

    /// Appends `frames`, all stamped `time` seconds.
    pub fn write(&mut self, time: f64, frames: &[Tapped]) {
        if self.error.is_some() {
            return;
        }
        // Simulated time: finite and ≥ 0, whole microseconds far below 2^64.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let micros = (time * 1e6).round().max(0.0) as u64;
        for tapped in frames {
            self.line(micros, tapped);
        }
        if self.buf.len() >= FLUSH_AT {
            self.flush_buffer();
        }
    }

    fn line(&mut self, micros: u64, tapped: &Tapped) {
        let frame = &tapped.frame;
        let stamp = format!(
            "({:010}.{:06}) {} {:03X}##0",
            micros / 1_000_000,
            micros % 1_000_000,
            self.iface,
            frame.id()
        );
        self.buf.extend_from_slice(stamp.as_bytes());
        for &b in frame.payload() {
            self.buf.push(HEX[usize::from(b >> 4)]);
            self.buf.push(HEX[usize::from(b & 0xF)]);
        }
        self.buf.push(b'\n');
        self.frames += 1;
    }

    fn flush_buffer(&mut self) {
        if let Err(e) = self.out.write_all(&self.buf) {
            self.error = Some(e);
        }
        self.buf.clear();
    }

    /// Writes out what is buffered; the frames written, or the first I/O error.
    ///
    /// # Errors
    /// A write failed (a full disk) at any point of the capture.
    pub fn finish(mut self) -> io::Result<u64> {
        self.flush_buffer();
        match self.error.take() {
            Some(e) => Err(e),
            None => self.out.flush().map(|()| self.frames),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::decode::parse::{Payload, parse_line};
    use crate::link::tap::Direction;
    use protocol::Frame;

    fn tapped(id: u16, payload: &[u8]) -> Tapped {
        Tapped {
            direction: Direction::Sent,
            frame: Frame::new(id, payload).unwrap(),
        }
    }

    #[test]
    fn lines_are_candump_log_format_with_the_ticks_time() {
        let mut out = Vec::new();
        let mut capture = Capture::new(&mut out, "memory");
        capture.write(0.01, &[tapped(0x020, &[0x0A, 0xB1, 0, 0, 0, 0, 0, 0xFF])]);
        capture.write(1234.5, &[tapped(0x7FF, &[1; 12])]);
        assert_eq!(capture.finish().unwrap(), 2);
        let text = String::from_utf8(out).unwrap();
        assert_eq!(
            text,
            "(0000000000.010000) memory 020##00AB10000000000FF\n\
             (0000001234.500000) memory 7FF##0010101010101010101010101\n"
        );
    }

    #[test]
    fn the_decoder_reads_back_every_frame_with_its_time() {
        let frames = [tapped(0x123, &[7; 64]), tapped(0x001, &[0; 8])];
        let mut out = Vec::new();
        let mut capture = Capture::new(&mut out, "mem 0");
        capture.write(2.25, &frames);
        capture.finish().unwrap();
        let text = String::from_utf8(out).unwrap();
        for (line, sent) in text.lines().zip(&frames) {
            let parsed = parse_line(line).unwrap().unwrap();
            assert_eq!(parsed.time, Some(2.25));
            assert_eq!(parsed.iface, "mem_0");
            assert_eq!(
                parsed.payload,
                Payload::Data {
                    id: u32::from(sent.frame.id()),
                    extended: false,
                    fd: true,
                    data: sent.frame.payload().to_vec(),
                }
            );
        }
    }

    #[test]
    fn a_full_disk_is_reported_by_finish() {
        let mut capture = Capture::new(crate::log::worker::FullDisk, "memory");
        capture.write(0.0, &[tapped(0x020, &[0; 64])]);
        let error = capture.finish().unwrap_err();
        assert_eq!(error.kind(), io::ErrorKind::StorageFull);
    }
}

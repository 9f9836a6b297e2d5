//! The run as an MCAP file (`host-sim run --log mcap`): one channel per kind of data
//! ([`super::channels::CHANNELS`]: plant state, sensor readings, commands, setpoint, fins,
//! mode, faults, and a bus run's raw CAN frames), zstd-compressed chunks, every message
//! stamped with **simulated** time (log and publish time, ns: tick k at k·T), so Foxglove
//! and PlotJuggler open it without configuration.
//!
//! Two message encodings, chosen when the stream is made ([`Encoding`]): ROS 2 CDR with
//! `ros2msg` schemas (the default: compact, and both tools decode it natively), or JSON
//! messages with JSON Schema. Like the CSV, the file is written on a background thread
//! while the run goes on; the run only copies its records into batches.

use std::collections::BTreeMap;
use std::io::{self, Seek, Write};
use std::path::Path;

use super::cdr::Cdr;
use super::channels::{CHANNELS, Fields, Source, schema};
use super::json::{Json, json_schema};
use super::worker::Worker;
use crate::link::tap::Tapped;
use crate::runner::Record;

/// How the messages are encoded.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Encoding {
    /// ROS 2 CDR messages (`cdr`), `ros2msg` schemas.
    #[default]
    Cdr,
    /// JSON messages (`json`), JSON Schema (`jsonschema`) schemas.
    Json,
}

/// Uncompressed bytes per chunk.
const CHUNK_SIZE: u64 = 4 << 20;

// Boxed records would cost an allocation a tick; unboxed, one allocation per batch.
#[allow(clippy::large_enum_variant)]
enum Item {
    Record(Record),
    Frame(f64, Tapped),
}

/// A message encoder: [`Cdr`] or [`Json`].
trait Encoder: Fields {
    fn start(&mut self);
    fn end(&mut self) {}
    fn bytes(&self) -> &[u8];
}

impl Encoder for Cdr {
    fn start(&mut self) {
        Self::start(self);
    }
    fn bytes(&self) -> &[u8] {
        &self.buf
    }
}

impl Encoder for Json {
    fn start(&mut self) {
        Self::start(self);
    }
    fn end(&mut self) {
        Self::end(self);
    }
    fn bytes(&self) -> &[u8] {
        &self.buf
    }
}

fn mcap_error(e: mcap::McapError) -> io::Error {
    match e {
        mcap::McapError::Io(e) => e,
        other => io::Error::other(other),
    }
}

/// Simulated seconds → MCAP nanoseconds.
fn nanos(time: f64) -> u64 {
    // Simulated time: finite, ≥ 0, far below 2^64 ns (584 years).
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let ns = (time * 1e9).round().max(0.0) as u64;
    ns
}

/// The writer thread's side: the MCAP writer with its channels.
struct Sink<W: Write + Seek, E: Encoder> {
    writer: mcap::Writer<W>,
    channels: Vec<u16>,
    sequence: Vec<u32>,
    encoder: E,
}

impl<W: Write + Seek, E: Encoder> Sink<W, E> {
    fn new(out: W, encoder: E, encoding: Encoding) -> io::Result<Self> {
        let mut writer = mcap::WriteOptions::new()
            .compression(Some(mcap::Compression::Zstd))
            // zstd's fastest level, on this thread: its worker threads (the default, one per
            // core) took the core the simulation runs on and made the run slower.
            .compression_level(1)
            .compression_threads(0)
            .chunk_size(Some(CHUNK_SIZE))
            .create(out)
            .map_err(mcap_error)?;
        let mut channels = Vec::with_capacity(CHANNELS.len());
        for channel in &CHANNELS {
            let fields = schema(channel);
            let id = match encoding {
                Encoding::Cdr => {
                    let text = fields.ros2msg();
                    writer.add_schema(channel.schema, "ros2msg", text.as_bytes())
                }
                Encoding::Json => {
                    let text = json_schema(&fields, channel.schema);
                    writer.add_schema(channel.schema, "jsonschema", text.as_bytes())
                }
            }
            .map_err(mcap_error)?;
            let message_encoding = match encoding {
                Encoding::Cdr => "cdr",
                Encoding::Json => "json",
            };
            channels.push(
                writer
                    .add_channel(id, channel.topic, message_encoding, &BTreeMap::new())
                    .map_err(mcap_error)?,
            );
        }
        Ok(Self {
            writer,
            sequence: vec![0; channels.len()],
            channels,
            encoder,
        })
    }

    fn item(&mut self, item: &Item) -> io::Result<()> {
        let (source, time) = match item {
            Item::Record(r) => (Source::Record(r), r.time),
            Item::Frame(time, t) => (Source::Frame(t), *time),
        };
        let log_time = nanos(time);
        for ((channel, &channel_id), sequence) in
            CHANNELS.iter().zip(&self.channels).zip(&mut self.sequence)
        {
            self.encoder.start();
            if !(channel.fill)(&source, &mut self.encoder) {
                continue;
            }
            self.encoder.end();
            let header = mcap::records::MessageHeader {
                channel_id,
                sequence: *sequence,
                log_time,
                publish_time: log_time,
            };
            *sequence = sequence.wrapping_add(1);
            self.writer
                .write_to_known_channel(&header, self.encoder.bytes())
                .map_err(mcap_error)?;
        }
        Ok(())
    }

    fn finish(mut self) -> io::Result<()> {
        self.writer.finish().map_err(mcap_error)?;
        self.writer.into_inner().flush()
    }
}

fn write_all<W: Write + Seek, E: Encoder>(
    out: W,
    encoder: E,
    encoding: Encoding,
    batches: std::sync::mpsc::Receiver<Vec<Item>>,
) -> io::Result<()> {
    let mut sink = Sink::new(out, encoder, encoding)?;
    for batch in batches {
        for item in &batch {
            sink.item(item)?;
        }
    }
    sink.finish()
}

/// Writes `records` as an MCAP file to `out` on this thread (what [`McapStream`] writes,
/// without bus frames).
///
/// # Errors
/// A write failed.
pub fn write_mcap(
    records: &[Record],
    out: impl Write + Seek,
    encoding: Encoding,
) -> io::Result<()> {
    fn all<W: Write + Seek, E: Encoder>(
        records: &[Record],
        out: W,
        encoder: E,
        encoding: Encoding,
    ) -> io::Result<()> {
        let mut sink = Sink::new(out, encoder, encoding)?;
        for r in records {
            sink.item(&Item::Record(*r))?;
        }
        sink.finish()
    }
    match encoding {
        Encoding::Cdr => all(records, out, Cdr::default(), encoding),
        Encoding::Json => all(records, out, Json::default(), encoding),
    }
}

/// The MCAP log written on a background thread while the run goes on.
pub struct McapStream(Worker<Item>);

impl McapStream {
    /// Starts the writer thread on `out`.
    pub fn new(out: impl Write + Seek + Send + 'static, encoding: Encoding) -> Self {
        Self(Worker::spawn("MCAP", move |receiver| match encoding {
            Encoding::Cdr => write_all(out, Cdr::default(), encoding, receiver),
            Encoding::Json => write_all(out, Json::default(), encoding, receiver),
        }))
    }

    /// Starts a stream into a new file at `path`.
    ///
    /// # Errors
    /// The file cannot be created.
    pub fn create(path: &Path, encoding: Encoding) -> io::Result<Self> {
        Ok(Self::new(
            io::BufWriter::with_capacity(1 << 20, std::fs::File::create(path)?),
            encoding,
        ))
    }

    /// Logs one record.
    pub fn record(&mut self, record: &Record) {
        self.0.push(Item::Record(*record));
    }

    /// Logs bus frames that crossed at `time` (simulated, s).
    pub fn frames(&mut self, time: f64, frames: &[Tapped]) {
        for f in frames {
            self.0.push(Item::Frame(time, *f));
        }
    }

    /// Writes the last items and the file's summary, and waits for the writer; its I/O
    /// error, if any. A stopped run's file is finished the same way: a complete MCAP file
    /// of the ticks it simulated.
    ///
    /// # Errors
    /// A write failed (a full disk) at any point.
    pub fn finish(self) -> io::Result<()> {
        self.0.finish()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn records() -> Vec<Record> {
        (0..3000u32)
            .map(|k| Record {
                tick: k,
                time: f64::from(k) * 0.01,
                position: [f64::from(k) * 0.1, -1.0, 10.0],
                sensor: (k % 2 == 0).then(protocol::SensorFrame::default),
                ..Record::default()
            })
            .collect()
    }

    fn read(bytes: &[u8]) -> BTreeMap<String, Vec<mcap::Message<'static>>> {
        let mut topics: BTreeMap<String, Vec<_>> = BTreeMap::new();
        for m in mcap::MessageStream::new(bytes).unwrap() {
            let m = m.unwrap();
            topics.entry(m.channel.topic.clone()).or_default().push(m);
        }
        topics
    }

    #[test]
    fn the_streamed_file_reads_back_with_every_record_and_frame() {
        let frame = Tapped {
            direction: crate::link::tap::Direction::Received,
            frame: protocol::Frame::new(0x40, &[1, 2, 3, 4, 5, 6, 7, 8]).unwrap(),
        };
        let path = std::env::temp_dir().join(format!("host-sim-mcap-{}.mcap", std::process::id()));
        let mut stream = McapStream::create(&path, Encoding::Cdr).unwrap();
        for r in records() {
            stream.frames(r.time, &[frame]);
            stream.record(&r);
        }
        stream.finish().unwrap();
        let bytes = std::fs::read(&path).unwrap();
        let _ = std::fs::remove_file(&path);
        let topics = read(&bytes);
        assert_eq!(topics["/plant/state"].len(), 3000);
        assert_eq!(topics["/sensors"].len(), 1500);
        assert_eq!(topics["/can"].len(), 3000);
        assert!(!topics.contains_key("/setpoint"));
        let north = |m: &mcap::Message<'_>| f64::from_le_bytes(m.data[20..28].try_into().unwrap());
        assert_eq!(
            north(&topics["/plant/state"][1234]).to_bits(),
            (1234.0f64 * 0.1).to_bits()
        );
        let can = &topics["/can"][7];
        assert_eq!(can.log_time, 70_000_000);
        // uint16 id, bool received, then uint8[]: length (aligned to 4) and bytes.
        assert_eq!(
            can.data[4..],
            [0x40, 0, 1, 0, 8, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8]
        );
    }

    #[test]
    fn json_messages_parse_and_carry_the_record_s_values() {
        let mut out = io::Cursor::new(Vec::new());
        write_mcap(&records(), &mut out, Encoding::Json).unwrap();
        let topics = read(out.get_ref());
        let m = &topics["/plant/state"][42];
        assert_eq!(m.channel.message_encoding, "json");
        let schema = m.channel.schema.as_ref().unwrap();
        assert_eq!(schema.encoding, "jsonschema");
        let v: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
        assert_eq!(v["tick"], 42);
        assert_eq!(v["depth_m"], 10.0);
        let mode: serde_json::Value = serde_json::from_slice(&topics["/mode"][0].data).unwrap();
        assert_eq!(mode, serde_json::json!({"mode": 0, "name": "idle"}));
    }

    #[test]
    fn a_full_disk_is_reported_by_finish() {
        let mut stream = McapStream::new(crate::log::worker::FullDisk, Encoding::Cdr);
        records().iter().for_each(|r| stream.record(r));
        let error = stream.finish().unwrap_err();
        assert_eq!(error.kind(), io::ErrorKind::StorageFull);
    }
}

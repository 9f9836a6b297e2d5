//! The run's log: one CSV line per control tick, and the summary as JSON.
//!
//! Floats are written in their shortest round-trip form (`ryu`), so the CSV holds every bit
//! of every value: two logs are equal as text exactly when the runs were bit-identical.
//! Nothing in the log depends on the wall clock. Columns (SI units, radians; `_cmd` = what
//! the flight computer commanded, `sensor_` = what it was sent, `sp_` = the operator's
//! setpoint; empty = absent):

pub mod candump;
mod cdr;
pub mod channels;
mod json;
mod logs;
pub mod mcap;
mod worker;

pub use logs::{LogFiles, Logs};

use crate::analysis::Summary;
use crate::runner::Record;
use std::io::{self, Write};
use std::path::Path;

/// The CSV header, in column order.
pub const COLUMNS: [&str; 47] = [
    "tick",
    "time_s",
    "north_m",
    "east_m",
    "depth_m",
    "roll_rad",
    "pitch_rad",
    "heading_rad",
    "u_m_s",
    "v_m_s",
    "w_m_s",
    "p_rad_s",
    "q_rad_s",
    "r_rad_s",
    "u_water_m_s",
    "v_water_m_s",
    "w_water_m_s",
    "fin0_rad",
    "fin1_rad",
    "fin2_rad",
    "fin3_rad",
    "fin4_rad",
    "rpm",
    "fin0_cmd_rad",
    "fin1_cmd_rad",
    "fin2_cmd_rad",
    "fin3_cmd_rad",
    "fin4_cmd_rad",
    "rpm_cmd",
    "aileron_cmd_rad",
    "stern_cmd_rad",
    "rudder_cmd_rad",
    "sensor_valid",
    "sensor_roll_rad",
    "sensor_pitch_rad",
    "sensor_heading_rad",
    "sensor_yaw_rate_rad_s",
    "sensor_depth_m",
    "sensor_speed_m_s",
    "sensor_rpm",
    "sp_heading_rad",
    "sp_depth_m",
    "sp_speed_m_s",
    "mode",
    "faults",
    "speed_m_s",
    "tick_echo",
];

struct Line {
    buf: Vec<u8>,
    ryu: ryu::Buffer,
}

impl Line {
    fn f64(&mut self, v: f64) {
        self.buf.extend_from_slice(self.ryu.format(v).as_bytes());
        self.buf.push(b',');
    }
    fn f32(&mut self, v: f32) {
        self.buf.extend_from_slice(self.ryu.format(v).as_bytes());
        self.buf.push(b',');
    }
    fn int(&mut self, v: u64) {
        let mut digits = [0u8; 20];
        let mut n = v;
        let mut i = digits.len();
        loop {
            i -= 1;
            // n % 10 < 10.
            #[allow(clippy::cast_possible_truncation)]
            let d = (n % 10) as u8;
            digits[i] = b'0' + d;
            n /= 10;
            if n == 0 {
                break;
            }
        }
        self.buf.extend_from_slice(&digits[i..]);
        self.buf.push(b',');
    }
    fn text(&mut self, s: &str) {
        self.buf.extend_from_slice(s.as_bytes());
        self.buf.push(b',');
    }
    fn empty(&mut self, n: usize) {
        for _ in 0..n {
            self.buf.push(b',');
        }
    }
    fn end(&mut self) {
        if let Some(last) = self.buf.last_mut() {
            *last = b'\n';
        }
    }
}

pub(crate) fn mode_name(m: protocol::Mode) -> &'static str {
    match m {
        protocol::Mode::Idle => "idle",
        protocol::Mode::Manual => "manual",
        protocol::Mode::Autopilot => "autopilot",
        protocol::Mode::Failsafe => "failsafe",
        protocol::Mode::Surface => "surface",
    }
}

impl Line {
    fn new() -> Self {
        Self {
            buf: Vec::with_capacity(64 * 1024),
            ryu: ryu::Buffer::new(),
        }
    }

    fn header(&mut self) {
        self.buf.extend_from_slice(COLUMNS.join(",").as_bytes());
        self.buf.push(b'\n');
    }

    fn record(&mut self, r: &Record) {
        self.int(u64::from(r.tick));
        self.f64(r.time);
        for &v in r
            .position
            .iter()
            .chain(&r.euler)
            .chain(&r.velocity)
            .chain(&r.relative)
            .chain(&r.surfaces)
        {
            self.f64(v);
        }
        self.f64(r.rpm);
        r.command.surfaces.iter().for_each(|&v| self.f32(v));
        self.f32(r.command.rpm);
        r.virtual_command.iter().for_each(|&v| self.f32(v));
        match &r.sensor {
            Some(f) => {
                self.int(1);
                for v in [
                    f.roll, f.pitch, f.heading, f.yaw_rate, f.depth, f.speed, f.rpm,
                ] {
                    self.f32(v);
                }
            }
            None => {
                self.int(0);
                self.empty(7);
            }
        }
        match &r.setpoint {
            Some(s) => [s.heading, s.depth, s.speed]
                .iter()
                .for_each(|&v| self.f32(v)),
            None => self.empty(3),
        }
        self.text(mode_name(r.mode));
        self.int(u64::from(r.faults));
        self.f64(r.speed());
        self.int(u64::from(r.command.tick));
        self.end();
    }
}

/// Writes the CSV (header + one line per record) to `out`.
pub fn write_csv(records: &[Record], out: &mut impl Write) -> io::Result<()> {
    let mut line = Line::new();
    line.header();
    for r in records {
        line.record(r);
        if line.buf.len() > 60 * 1024 {
            out.write_all(&line.buf)?;
            line.buf.clear();
        }
    }
    out.write_all(&line.buf)
}

/// The CSV written on a background thread while the run goes on: an
/// [`crate::runner::Observer`] for [`crate::runner::run_observed`]. The text is the same as
/// [`write_csv`]'s; only the wall time differs (formatting overlaps the simulation).
pub struct CsvStream(worker::Worker<Record>);

impl CsvStream {
    /// Starts the writer thread on `out` (the header is written first).
    pub fn new(mut out: impl Write + Send + 'static) -> Self {
        Self(worker::Worker::spawn("CSV", move |receiver| {
            let mut line = Line::new();
            line.header();
            for chunk in receiver {
                for r in &chunk {
                    line.record(r);
                }
                out.write_all(&line.buf)?;
                line.buf.clear();
            }
            out.write_all(&line.buf)?;
            out.flush()
        }))
    }

    /// Starts a stream into a new file at `path`.
    pub fn create(path: &Path) -> io::Result<Self> {
        Ok(Self::new(io::BufWriter::with_capacity(
            1 << 20,
            std::fs::File::create(path)?,
        )))
    }

    /// Flushes the last records and waits for the writer; its I/O error, if any.
    pub fn finish(self) -> io::Result<()> {
        self.0.finish()
    }
}

impl crate::runner::Observer for CsvStream {
    fn record(&mut self, record: &Record) {
        self.0.push(*record);
    }
}

/// Writes the CSV to `path`.
pub fn write_csv_file(records: &[Record], path: &Path) -> io::Result<()> {
    let mut f = io::BufWriter::new(std::fs::File::create(path)?);
    write_csv(records, &mut f)?;
    f.flush()
}

/// Writes the summary as pretty JSON to `path`.
pub fn write_summary_json(summary: &Summary, path: &Path) -> io::Result<()> {
    let text = serde_json::to_string_pretty(summary).map_err(io::Error::other)?;
    std::fs::write(path, text + "\n")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_streamed_csv_is_the_same_text_as_the_written_one() {
        use crate::runner::Observer;
        let records: Vec<Record> = (0..5000u32)
            .map(|k| Record {
                tick: k,
                time: f64::from(k) * 0.01,
                ..Record::default()
            })
            .collect();
        let mut direct = Vec::new();
        write_csv(&records, &mut direct).unwrap();
        let path =
            std::env::temp_dir().join(format!("host-sim-csv-stream-{}.csv", std::process::id()));
        let mut stream = CsvStream::create(&path).unwrap();
        records.iter().for_each(|r| stream.record(r));
        stream.finish().unwrap();
        let streamed = std::fs::read(&path).unwrap();
        let _ = std::fs::remove_file(&path);
        assert!(streamed == direct);
    }

    #[test]
    fn every_line_has_one_field_per_column_and_floats_round_trip() {
        let r = Record {
            tick: 12,
            time: 0.1 + 0.2,
            sensor: None,
            ..Record::default()
        };
        let mut out = Vec::new();
        write_csv(
            &[
                r,
                Record {
                    sensor: Some(protocol::SensorFrame::default()),
                    ..r
                },
            ],
            &mut out,
        )
        .unwrap();
        let text = String::from_utf8(out).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 3);
        for l in &lines {
            assert_eq!(l.split(',').count(), COLUMNS.len(), "{l}");
        }
        let fields: Vec<&str> = lines[1].split(',').collect();
        assert_eq!(fields[0], "12");
        // 0.1 + 0.2 = 0.30000000000000004 in f64: the shortest round-trip form keeps it.
        assert_eq!(
            fields[1].parse::<f64>().unwrap().to_bits(),
            (0.1f64 + 0.2).to_bits()
        );
    }
}

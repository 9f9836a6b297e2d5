//! The logs a run writes while it goes on: the CSV, the MCAP file, the candump capture of a
//! bus run's frames, each into its own file, fed one record (and the frames of its tick) at
//! a time.

use std::path::{Path, PathBuf};

use anyhow::Context;

use super::CsvStream;
use super::candump::Capture;
use super::mcap::{Encoding, McapStream};
use crate::link::FlightComputer;
use crate::link::tap::{Tap, Tapped};
use crate::runner::Record;

/// Where each log goes (`None`: not written).
#[derive(Clone, Debug, Default)]
pub struct LogFiles {
    /// The CSV log.
    pub csv: Option<PathBuf>,
    /// The candump capture and the interface name its lines carry.
    pub capture: Option<(PathBuf, String)>,
    /// The MCAP log and its message encoding (with the bus frames when there is a bus).
    pub mcap: Option<(PathBuf, Encoding)>,
}

impl LogFiles {
    /// The CSV log alone (or nothing).
    pub fn csv(path: Option<&Path>) -> Self {
        Self {
            csv: path.map(Path::to_path_buf),
            ..Self::default()
        }
    }
}

type CaptureFile = Capture<std::io::BufWriter<std::fs::File>>;

/// The open logs of one run.
pub struct Logs {
    files: LogFiles,
    csv: Option<CsvStream>,
    mcap: Option<McapStream>,
    capture: Option<CaptureFile>,
    /// The bus link's frames, when something logs them.
    tap: Option<Tap>,
    frames: Vec<Tapped>,
    /// The last record's time and the step to it from the one before, s: the frames of an
    /// exchange that failed (no record) are stamped one step later.
    time: (f64, f64),
}

fn cannot_write(path: &Path) -> String {
    format!("cannot write {}", path.display())
}

impl Logs {
    /// Creates the files of `files`; taps `computer`'s bus when a log needs its frames.
    ///
    /// # Errors
    /// A file cannot be created; a capture was asked of a flight computer without a bus.
    pub fn open(files: &LogFiles, computer: &mut dyn FlightComputer) -> anyhow::Result<Self> {
        let csv = files
            .csv
            .as_deref()
            .map(|p| CsvStream::create(p).with_context(|| cannot_write(p)))
            .transpose()?;
        let mcap = files
            .mcap
            .as_ref()
            .map(|(p, encoding)| McapStream::create(p, *encoding).with_context(|| cannot_write(p)))
            .transpose()?;
        let tap = if files.capture.is_some() || files.mcap.is_some() {
            let tap = Tap::new();
            let tapped = computer.tap(tap.clone());
            if !tapped && files.capture.is_some() {
                anyhow::bail!(
                    "a capture needs a bus (--bus memory, a SocketCAN interface or qemu): {} has none",
                    computer.describe()
                );
            }
            tapped.then_some(tap)
        } else {
            None
        };
        let capture = files
            .capture
            .as_ref()
            .map(|(p, iface)| Capture::create(p, iface).with_context(|| cannot_write(p)))
            .transpose()?;
        Ok(Self {
            files: files.clone(),
            csv,
            mcap,
            capture,
            tap,
            frames: Vec::with_capacity(16),
            time: (0.0, 0.0),
        })
    }

    /// Logs `record`, and the frames that crossed the bus in its tick's exchange.
    pub fn record(&mut self, record: &Record) {
        use crate::runner::Observer;
        // The tick's frames first: they crossed the bus before its record was made.
        self.time = (record.time, record.time - self.time.0);
        self.frames_at(record.time);
        if let Some(csv) = &mut self.csv {
            csv.record(record);
        }
        if let Some(mcap) = &mut self.mcap {
            mcap.record(record);
        }
    }

    /// The frames the tap holds, stamped `time`.
    fn frames_at(&mut self, time: f64) {
        if let Some(tap) = &self.tap {
            self.frames.clear();
            tap.take(&mut self.frames);
            if let Some(capture) = &mut self.capture {
                capture.write(time, &self.frames);
            }
            if let Some(mcap) = &mut self.mcap {
                mcap.frames(time, &self.frames);
            }
        }
    }

    /// Writes out and closes every log (whether the run finished or not: a stopped run's
    /// logs hold every tick it simulated); the first error, naming its file.
    ///
    /// # Errors
    /// A log could not be written (a full disk).
    pub fn finish(mut self) -> anyhow::Result<()> {
        // An exchange that failed sent frames but made no record: they are the capture's end.
        let (last, step) = self.time;
        self.frames_at(last + step);
        let csv = match (self.csv, &self.files.csv) {
            (Some(stream), Some(p)) => stream.finish().with_context(|| cannot_write(p)),
            _ => Ok(()),
        };
        let capture = match (self.capture, &self.files.capture) {
            (Some(capture), Some((p, _))) => capture
                .finish()
                .map(|_| ())
                .with_context(|| cannot_write(p)),
            _ => Ok(()),
        };
        let mcap = match (self.mcap, &self.files.mcap) {
            (Some(stream), Some((p, _))) => stream.finish().with_context(|| cannot_write(p)),
            _ => Ok(()),
        };
        csv.and(capture).and(mcap)
    }
}

//! A log written on a background thread: items collected into batches on the simulation
//! thread and handed to a writer thread, which formats and writes them while the run goes on.

use std::io;
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};
use std::thread::JoinHandle;

/// Items per batch.
const BATCH: usize = 2048;
/// Batches in flight before the simulation waits for the writer.
const IN_FLIGHT: usize = 8;

/// The simulation's end of a writer thread.
pub struct Worker<T: Send + 'static> {
    batch: Vec<T>,
    sender: Option<SyncSender<Vec<T>>>,
    worker: Option<JoinHandle<io::Result<()>>>,
    /// What the thread writes, for its panic message ("CSV", "MCAP").
    what: &'static str,
}

impl<T: Send + 'static> Worker<T> {
    /// Starts `write` on a thread; it gets every batch, in order, until [`Worker::finish`].
    pub fn spawn(
        what: &'static str,
        write: impl FnOnce(Receiver<Vec<T>>) -> io::Result<()> + Send + 'static,
    ) -> Self {
        let (sender, receiver) = sync_channel::<Vec<T>>(IN_FLIGHT);
        Self {
            batch: Vec::with_capacity(BATCH),
            sender: Some(sender),
            worker: Some(std::thread::spawn(move || write(receiver))),
            what,
        }
    }

    /// Adds one item.
    pub fn push(&mut self, item: T) {
        self.batch.push(item);
        if self.batch.len() >= BATCH {
            self.send();
        }
    }

    fn send(&mut self) {
        if let Some(s) = &self.sender {
            let full = std::mem::replace(&mut self.batch, Vec::with_capacity(BATCH));
            // A failed send means the writer stopped on an I/O error; `finish` reports it.
            if s.send(full).is_err() {
                self.sender = None;
            }
        }
    }

    /// Hands over the last items and waits for the writer; its I/O error, if any.
    ///
    /// # Errors
    /// The writer failed (a full disk), or panicked.
    pub fn finish(mut self) -> io::Result<()> {
        self.send();
        self.sender = None;
        match self.worker.take().map(JoinHandle::join) {
            Some(Ok(result)) => result,
            Some(Err(_)) => Err(io::Error::other(format!(
                "the {} writer thread panicked",
                self.what
            ))),
            None => Ok(()),
        }
    }
}

/// A writer whose every write fails as on a full disk (tests).
#[cfg(test)]
pub struct FullDisk;

#[cfg(test)]
impl io::Write for FullDisk {
    fn write(&mut self, _: &[u8]) -> io::Result<usize> {
        Err(io::Error::from(io::ErrorKind::StorageFull))
    }
    fn flush(&mut self) -> io::Result<()> {
        Ok(())
    }
}

#[cfg(test)]
impl io::Seek for FullDisk {
    fn seek(&mut self, _: io::SeekFrom) -> io::Result<u64> {
        Ok(0)
    }
}

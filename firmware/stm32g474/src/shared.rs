//! What the control loop and the low-priority work tell each other.
//!
//! - a [`Snapshot`] after every step (control → thread mode);
//! - a [`SaveRequest`] while the node wants its parameters saved (control → thread mode),
//!   and the sequence number of the last request saved (thread mode → control).
//!
//! Each is a few hundred bytes at most, copied under a critical section.

use core::cell::Cell;
use core::sync::atomic::{AtomicU32, Ordering};

use auv_core::params::COUNT;
use embassy_sync::blocking_mutex::Mutex;
use embassy_sync::blocking_mutex::raw::CriticalSectionRawMutex;

/// The control loop's state as the background work sees it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, defmt::Format)]
pub struct Snapshot {
    /// Steps done.
    pub steps: u32,
    /// The autopilot is in an armed mode: no flash work may start.
    pub armed: bool,
    /// Steps that ended after the next deadline.
    pub overruns: u32,
    /// Deadlines skipped after overruns.
    pub missed: u64,
    /// Longest step so far \[µs\].
    pub worst_step_us: u32,
    /// Polls that found the link down (bus-off).
    pub link_down: u32,
}

/// The parameter values the node asked to save.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SaveRequest {
    /// Request number (1, 2, ...: 0 is "none saved yet").
    pub seq: u32,
    /// Every parameter's (key, value) in effect when asked.
    pub values: [(u16, f32); COUNT],
}

static SNAPSHOT: Mutex<CriticalSectionRawMutex, Cell<Snapshot>> = Mutex::new(Cell::new(Snapshot {
    steps: 0,
    // Until the first step says otherwise, treat the vehicle as armed: no flash work.
    armed: true,
    overruns: 0,
    missed: 0,
    worst_step_us: 0,
    link_down: 0,
}));

static SAVE: Mutex<CriticalSectionRawMutex, Cell<Option<SaveRequest>>> =
    Mutex::new(Cell::new(None));

static SAVED: AtomicU32 = AtomicU32::new(0);

/// Publishes the control loop's latest state.
pub fn publish(snapshot: Snapshot) {
    SNAPSHOT.lock(|cell| cell.set(snapshot));
}

/// The latest state.
pub fn latest() -> Snapshot {
    SNAPSHOT.lock(Cell::get)
}

/// Asks thread mode to save `request` (replacing an older request not yet taken).
pub fn request_save(request: SaveRequest) {
    SAVE.lock(|cell| cell.set(Some(request)));
}

/// The latest save request.
pub fn save_request() -> Option<SaveRequest> {
    SAVE.lock(Cell::get)
}

/// Thread mode saved request `seq`.
pub fn saved(seq: u32) {
    SAVED.store(seq, Ordering::Release);
}

/// The last request saved (0: none).
pub fn last_saved() -> u32 {
    SAVED.load(Ordering::Acquire)
}

//! What the control loop tells the low-priority work: a snapshot after every step.
//!
//! Written by the high-priority control task, read by thread mode, under a critical
//! section (a few words copied: it never holds up the control step measurably).

use core::cell::Cell;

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

static SNAPSHOT: Mutex<CriticalSectionRawMutex, Cell<Snapshot>> = Mutex::new(Cell::new(Snapshot {
    steps: 0,
    // Until the first step says otherwise, treat the vehicle as armed: no flash work.
    armed: true,
    overruns: 0,
    missed: 0,
    worst_step_us: 0,
    link_down: 0,
}));

/// Publishes the control loop's latest state.
pub fn publish(snapshot: Snapshot) {
    SNAPSHOT.lock(|cell| cell.set(snapshot));
}

/// The latest state.
pub fn latest() -> Snapshot {
    SNAPSHOT.lock(Cell::get)
}

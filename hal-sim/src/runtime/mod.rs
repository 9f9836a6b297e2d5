//! The host firmware's main loops: `auv_node::Node` driven by a bus and a clock.
//!
//! - [`lockstep::run`]: the simulator is the clock. The loop sleeps until frames arrive and
//!   steps once per sync (the simulator's heartbeat closing its tick), as fast as the two
//!   processes can exchange frames. Results do not depend on scheduling.
//! - [`realtime::run`]: the firmware's own fixed-rate timer. Deadline k is start + k·T on
//!   `CLOCK_MONOTONIC` (absolute, so no drift); between deadlines the loop receives frames
//!   as they come; at each deadline it steps with the freshest sensor frame. Wake-up
//!   lateness (jitter), step time and missed deadlines are measured and reported in Status.

pub mod lockstep;
pub mod realtime;
pub mod stats;

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use auv_bus::BusError;
use auv_node::{Node, NodeCounters, StepReport};

use crate::params::SaveParams;
use protocol::{LinkCounters, Status};

pub use stats::{Samples, Summary};

/// When a run ends.
#[derive(Clone, Debug, Default)]
pub struct Limits {
    /// After this many steps.
    pub max_steps: Option<u32>,
    /// Lock-step: when no frame arrived for this long (the simulator is done).
    pub idle_timeout: Option<Duration>,
    /// When this flag is set (SIGTERM, SIGINT, a test).
    pub stop: Arc<AtomicBool>,
}

impl Limits {
    fn stopped(&self) -> bool {
        self.stop.load(Ordering::Relaxed)
    }

    fn reached(&self, steps: u32) -> bool {
        self.max_steps.is_some_and(|max| steps >= max)
    }
}

/// Why a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ended {
    /// `max_steps` reached.
    MaxSteps,
    /// No frame within `idle_timeout` (lock-step).
    Idle,
    /// The stop flag was set.
    Stopped,
}

/// What a run did.
#[derive(Clone, Debug)]
pub struct Report {
    /// Why it ended.
    pub ended: Ended,
    /// Steps done.
    pub steps: u32,
    /// Duration of each step (step + flush).
    pub step_time: Summary,
    /// Real time: wake-up lateness after each deadline (the loop's jitter).
    pub lateness: Option<Summary>,
    /// Real time: deadlines passed before the previous step had finished.
    pub missed_deadlines: u64,
    /// The node's counters.
    pub counters: NodeCounters,
    /// The node's E2E counters (as in Status).
    pub link: LinkCounters,
    /// The last Status.
    pub status: Option<Status>,
    /// Parameter tables saved at the node's request.
    pub param_saves: u32,
    /// Saves that failed (the node asks again after the next step).
    pub param_save_errors: u32,
}

impl Report {
    fn new(node: &Node, ended: Ended, step_time: &Samples) -> Self {
        Self {
            ended,
            steps: node.steps(),
            step_time: step_time.summary(),
            lateness: None,
            missed_deadlines: 0,
            counters: *node.counters(),
            link: node.status().map(|s| s.link).unwrap_or_default(),
            status: node.status(),
            param_saves: 0,
            param_save_errors: 0,
        }
    }
}

/// Where a run saves the parameters, and what it did.
pub struct Persistence<'a> {
    /// The store (`None`: parameters live until the process ends).
    pub store: Option<&'a mut dyn SaveParams>,
    /// Saves done.
    pub saves: u32,
    /// Saves failed.
    pub errors: u32,
}

impl<'a> Persistence<'a> {
    /// Saving to `store`, if any.
    pub fn new(store: Option<&'a mut dyn SaveParams>) -> Self {
        Self {
            store,
            saves: 0,
            errors: 0,
        }
    }

    /// After a step (its frames sent: this is the low-priority part of the loop): saves the
    /// table when the step says a save is wanted, which the node only does while disarmed.
    pub fn after_step(&mut self, node: &mut Node, step: &StepReport) {
        let Some(store) = self.store.as_deref_mut() else {
            return;
        };
        if !step.save_wanted {
            return;
        }
        match store.save(&node.param_values()) {
            Ok(()) => {
                node.params_saved();
                self.saves = self.saves.saturating_add(1);
            }
            Err(error) => {
                self.errors = self.errors.saturating_add(1);
                eprintln!("autopilot: parameter save failed: {error}");
            }
        }
    }

    fn report(&self, report: &mut Report) {
        report.param_saves = self.saves;
        report.param_save_errors = self.errors;
    }
}

/// Why a run failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RuntimeError {
    /// The bus failed in a way the loop cannot continue after.
    #[error("bus: {0}")]
    Bus(BusError),
}

/// Whole microseconds of `d`, saturating.
pub fn micros(d: Duration) -> u32 {
    u32::try_from(d.as_micros()).unwrap_or(u32::MAX)
}

//! The control loop: the node steps at its configured period, at high priority.
//!
//! It runs on an `InterruptExecutor` (see `main.rs` for the interrupt and its priority),
//! woken by embassy-time's timer at each deadline; thread mode (flash, logging) never
//! delays it. The deadline rule is the host's real-time runtime's
//! ([`auv_board_support::schedule`]): a step that ends after the next deadline is an
//! overrun, recorded in the node (which latches `LOOP_OVERRUN` after consecutive ones),
//! and the deadlines already passed are skipped. Each step reads the on-board depth sensor
//! and leak detector and ends by driving the fin servos.

use auv_board_support::schedule::Deadlines;
use auv_bus::Bus;
use auv_node::Node;
use embassy_time::{Instant, Timer};

use crate::can::{FdcanBus, RX_DEPTH};
use crate::onboard::{Fins, Sensors};
use crate::shared::{self, SaveRequest, Snapshot};

/// Runs `node` on `bus` for ever, with the on-board `sensors` read in each step and the
/// step's surface angles on `fins`.
#[embassy_executor::task]
pub async fn run(mut node: Node, mut bus: FdcanBus, mut sensors: Sensors, mut fins: Fins) {
    let period_us = node.config().period_us();
    let Some(mut deadlines) = Deadlines::new(Instant::now().as_micros(), period_us) else {
        // NodeConfig refuses a zero period; nothing to run without one.
        return;
    };
    let mut snapshot = Snapshot::default();
    let mut saving = Saving::default();
    loop {
        Timer::at(Instant::from_micros(deadlines.deadline_us())).await;
        let woke = Instant::now();
        let tick = deadlines.tick();
        receive(&mut node, &mut bus, tick, &mut snapshot);
        let report = node.step_with(tick, &mut sensors);
        fins.command(&report.outputs.surfaces);
        // A frame the bus refuses stays queued in the node (and is counted there).
        let _ = node.flush(&mut bus);
        let done = Instant::now();
        let took_us =
            u32::try_from(done.as_micros().saturating_sub(woke.as_micros())).unwrap_or(u32::MAX);
        let overran = deadlines.finish(done.as_micros());
        node.record_timing(took_us, overran);
        snapshot.steps = node.steps();
        snapshot.armed = node.autopilot().mode().is_armed();
        snapshot.overruns = snapshot.overruns.saturating_add(u32::from(overran));
        snapshot.missed = deadlines.missed();
        snapshot.worst_step_us = snapshot.worst_step_us.max(took_us);
        shared::publish(snapshot);
        saving.follow(&mut node, report.save_wanted);
    }
}

/// The parameter save the control loop has asked thread mode for.
#[derive(Default)]
struct Saving {
    /// The last request published, until thread mode has saved it.
    pending: Option<SaveRequest>,
    /// Requests published so far.
    seq: u32,
}

impl Saving {
    /// Publishes the node's values while it wants them saved (a new request when they
    /// changed since the last one), and tells the node once thread mode saved the latest.
    fn follow(&mut self, node: &mut Node, save_wanted: bool) {
        if let Some(pending) = self.pending
            && shared::last_saved() == pending.seq
        {
            // Saved, unless a change came after the request: then the node still wants
            // a save and the next step publishes the new values.
            if node.param_values() == pending.values {
                node.params_saved();
            }
            self.pending = None;
        }
        if !save_wanted {
            return;
        }
        let values = node.param_values();
        if self.pending.is_some_and(|pending| pending.values == values) {
            return;
        }
        self.seq = self.seq.wrapping_add(1).max(1);
        let request = SaveRequest {
            seq: self.seq,
            values,
        };
        self.pending = Some(request);
        shared::request_save(request);
    }
}

/// Everything received since the last step. `Node::poll` stops after each sync heartbeat
/// (for lock-step runtimes); in real time the loop goes on, at most one round per frame
/// the channel can hold, so a flood cannot keep the step from running.
fn receive<B: Bus>(node: &mut Node, bus: &mut B, tick: u32, snapshot: &mut Snapshot) {
    for _ in 0..RX_DEPTH {
        let poll = node.poll(bus, tick);
        if poll.link_down {
            snapshot.link_down = snapshot.link_down.saturating_add(1);
        }
        if !poll.sync {
            break;
        }
    }
}

//! Lock-step: one step per simulator tick, as fast as the frames go.

use std::time::Duration;

use auv_bus::BusError;
use auv_node::Node;

use super::{Ended, Limits, Persistence, Report, RuntimeError, Samples, micros};
use crate::WaitBus;
use crate::clock::Clock;

/// How long one wait lasts before the stop flag is looked at again.
const WAIT_SLICE: Duration = Duration::from_millis(100);
/// Retries of a send the transmit queue refused, 100 µs apart (lock-step must deliver).
const SEND_RETRIES: u32 = 10_000;

/// Runs `node` on `bus` until `limits` end it: steps on every sync, sends what the step
/// queued, then saves the parameters if the step asks (`persist`). `clock` only times the
/// steps (reported in Status), it never decides anything.
///
/// # Errors
/// [`RuntimeError::Bus`] when a send keeps failing.
pub fn run<B: WaitBus, C: Clock>(
    node: &mut Node,
    bus: &mut B,
    clock: &C,
    limits: &Limits,
    persist: &mut Persistence<'_>,
) -> Result<Report, RuntimeError> {
    let mut step_time = Samples::new();
    let mut idle = Duration::ZERO;
    let ended = loop {
        if limits.stopped() {
            break Ended::Stopped;
        }
        if limits.reached(node.steps()) {
            break Ended::MaxSteps;
        }
        let now = node.steps();
        let poll = node.poll(bus, now);
        if poll.sync {
            idle = Duration::ZERO;
            let started = clock.now();
            let step = node.step(now);
            deliver(node, bus)?;
            let took = clock.now().saturating_sub(started);
            node.record_timing(micros(took), false);
            step_time.push(took);
            persist.after_step(node, &step);
            continue;
        }
        if poll.frames > 0 {
            idle = Duration::ZERO;
            continue;
        }
        if limits.idle_timeout.is_some_and(|limit| idle >= limit) {
            break Ended::Idle;
        }
        let slice = limits.idle_timeout.map_or(WAIT_SLICE, |limit| {
            limit.saturating_sub(idle).min(WAIT_SLICE)
        });
        let before = clock.now();
        match crate::wait_spinning(bus, crate::LOCKSTEP_SPIN, Some(slice)) {
            Ok(true) => idle = Duration::ZERO,
            Ok(false) => idle = idle.saturating_add(clock.now().saturating_sub(before)),
            Err(error) => {
                node.on_bus_error(error);
                idle = idle.saturating_add(slice);
            }
        }
    };
    let mut report = Report::new(node, ended, &step_time);
    persist.report(&mut report);
    Ok(report)
}

/// Sends everything queued, retrying while the transmit queue is full.
fn deliver<B: WaitBus>(node: &mut Node, bus: &mut B) -> Result<(), RuntimeError> {
    for _ in 0..SEND_RETRIES {
        match node.flush(bus) {
            Ok(_) if node.queued() == 0 => return Ok(()),
            Ok(_) => std::thread::sleep(Duration::from_micros(100)),
            Err(error @ (BusError::LinkDown | BusError::Other)) => {
                return Err(RuntimeError::Bus(error));
            }
            Err(_) => std::thread::sleep(Duration::from_micros(100)),
        }
    }
    Err(RuntimeError::Bus(BusError::WouldBlock))
}

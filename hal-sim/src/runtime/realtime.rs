//! Real time: the firmware's own fixed-rate timer, absolute deadlines.

use std::time::Duration;

use auv_node::Node;

use super::{Ended, Limits, Persistence, Report, RuntimeError, Samples, micros};
use crate::WaitBus;
use crate::clock::Clock;

/// Runs `node` on `bus` every `period` of `clock` until `limits` end it.
///
/// Deadline k is start + k·`period` (start = the first reading plus one period). Until a
/// deadline, frames are received as they arrive; at the deadline the node steps and its
/// frames are sent. A step that ends after the next deadline is an overrun: counted, and
/// the deadlines already passed are skipped (not run late in a burst). After the step is
/// timed, the parameters are saved if it asks (`persist`, disarmed only), outside the step's
/// measured time.
///
/// # Errors
/// None at present: send failures stay queued in the node and are counted there.
pub fn run<B: WaitBus, C: Clock>(
    node: &mut Node,
    bus: &mut B,
    clock: &C,
    period: Duration,
    limits: &Limits,
    persist: &mut Persistence<'_>,
) -> Result<Report, RuntimeError> {
    let mut lateness = Samples::new();
    let mut step_time = Samples::new();
    let mut missed = 0_u64;
    let start = clock.now().saturating_add(period);
    // Deadline index: u64, so it never saturates (at one step per microsecond it would
    // take 584,000 years); the node sees its low 32 bits, a tick that wraps as its
    // freshness checks expect.
    let mut k: u64 = 0;
    let ended = loop {
        if limits.stopped() {
            break Ended::Stopped;
        }
        if limits.reached(node.steps()) {
            break Ended::MaxSteps;
        }
        let deadline = deadline_at(start, period, k);
        // The node's tick is the low 32 bits of the deadline index (wrapping on purpose).
        #[allow(clippy::cast_possible_truncation)]
        let tick = k as u32;
        loop {
            let _ = node.poll(bus, tick);
            let now = clock.now();
            if now >= deadline {
                break;
            }
            if let Err(error) = bus.wait(Some(deadline.saturating_sub(now))) {
                node.on_bus_error(error);
                clock.sleep_until(deadline);
            }
        }
        let woke = clock.now();
        lateness.push(woke.saturating_sub(deadline));
        let _ = node.poll(bus, tick);
        let step = node.step(tick);
        let _ = node.flush(bus);
        let done = clock.now();
        let took = done.saturating_sub(woke);
        step_time.push(took);
        let next = deadline.saturating_add(period);
        let overran = done > next;
        node.record_timing(micros(took), overran);
        persist.after_step(node, &step);
        k = if overran {
            // The first deadline still ahead of `done`.
            let elapsed = done.saturating_sub(start).as_nanos();
            let index = elapsed / period.as_nanos().max(1) + 1;
            let index = u64::try_from(index).unwrap_or(u64::MAX);
            missed = missed.saturating_add(index.saturating_sub(k).saturating_sub(1));
            index
        } else {
            k.saturating_add(1)
        };
    };
    let mut report = Report::new(node, ended, &step_time);
    report.lateness = Some(lateness.summary());
    report.missed_deadlines = missed;
    persist.report(&mut report);
    Ok(report)
}

/// Deadline `k`: `start` + `k`·`period`, in 128-bit nanoseconds (no `u32` factor to
/// saturate; `Duration::MAX` only past what any clock reaches).
fn deadline_at(start: Duration, period: Duration, k: u64) -> Duration {
    let offset = period.as_nanos().saturating_mul(u128::from(k));
    let secs = u64::try_from(offset / 1_000_000_000).unwrap_or(u64::MAX);
    // Below 1e9 by the modulo.
    #[allow(clippy::cast_possible_truncation)]
    let nanos = (offset % 1_000_000_000) as u32;
    start.saturating_add(Duration::new(secs, nanos))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deadlines_go_on_past_u32_max_periods() {
        let start = Duration::from_millis(5);
        let period = Duration::from_micros(10);
        let k = u64::from(u32::MAX);
        // The deadline after index u32::MAX is one period later, not the same instant.
        assert_eq!(
            deadline_at(start, period, k + 1) - deadline_at(start, period, k),
            period
        );
        assert_eq!(
            deadline_at(start, period, k + 1),
            start + Duration::from_micros(10 * (k + 1))
        );
        assert_eq!(deadline_at(start, period, 0), start);
    }
}

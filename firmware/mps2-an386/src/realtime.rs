//! Real time: the step paced by a timer interrupt at the control period, the loop a vehicle
//! runs.
//!
//! SysTick counts the core clock down from `period × 25 MHz − 1` and raises its exception
//! at every wrap; the handler counts periods ([`PERIODS`]). Between two periods the loop
//! takes whatever bytes the link has delivered and hands the decoded frames to the node as
//! they arrive (`Node::poll`, never waiting for a simulator sync). When the count moves,
//! the node steps with the period count as its tick, and its frames go out. A step still
//! running when the next period starts is an overrun: counted by the node (`LOOP_OVERRUN`
//! after `overrun_ticks` in a row, as on the host) and the periods it covered are skipped,
//! not run late in a burst. The host's real-time runtime (`auv-linux`) does the same on
//! its wall clock.
//!
//! Not deterministic: under QEMU without `-icount` the periods follow the host's clock and
//! the step's length follows the host's load. A test checks the rate and the overruns,
//! not the bits.

use core::sync::atomic::{AtomicU32, Ordering};

use auv_node::Node;
use cortex_m::peripheral::SYST;
use cortex_m::peripheral::syst::SystClkSource;
use cortex_m_rt::exception;

use crate::cost::{self, TICKS_PER_US};
use crate::link::{ByteLink, Control, StreamBus};
use crate::lockstep::Ended;

/// Periods counted by the SysTick exception since [`run`] started it.
static PERIODS: AtomicU32 = AtomicU32::new(0);

/// Shortest real-time period \[µs\]: below it the exception and the byte polling would
/// take a large share of each period.
pub const MIN_PERIOD_US: u32 = 1_000;

/// SysTick's reload for a period of `period_us`, or `None` outside
/// [`MIN_PERIOD_US`]..=the 24-bit counter's reach (671 ms at 25 MHz).
pub const fn reload(period_us: u32) -> Option<u32> {
    if period_us < MIN_PERIOD_US {
        return None;
    }
    match period_us.checked_mul(TICKS_PER_US) {
        Some(ticks) if ticks - 1 <= cost::SYSTICK_RELOAD => Some(ticks - 1),
        _ => None,
    }
}

/// What a real-time run did.
#[derive(Clone, Copy, Debug, PartialEq, Eq, defmt::Format)]
pub struct Run {
    /// Why it ended.
    pub ended: Ended,
    /// Timer periods from the start to the end.
    pub periods: u32,
    /// Periods no step started in (skipped after overruns).
    pub skipped: u32,
    /// Longest step \[SysTick ticks, 40 ns\].
    pub longest_step_ticks: u32,
    /// Received bytes the link dropped ([`ByteLink::dropped`]).
    pub dropped_bytes: u32,
}

#[exception]
fn SysTick() {
    PERIODS.fetch_add(1, Ordering::Relaxed);
}

fn periods() -> u32 {
    PERIODS.load(Ordering::Relaxed)
}

/// Sleeps until an interrupt (a byte, the timer) unless the period `next` has started or
/// bytes are waiting. The check runs with interrupts masked, so one arriving after it still
/// ends the `wfi` (a pending interrupt wakes it under PRIMASK; it is taken at the unmask).
fn sleep<L: ByteLink>(link: &L, next: u32) {
    cortex_m::interrupt::disable();
    if periods() < next && !link.pending() {
        cortex_m::asm::wfi();
    }
    #[allow(unsafe_code)] // unmasking is `unsafe` because it can break critical sections.
    // SAFETY: masked only for the check above; no critical section is open here.
    unsafe {
        cortex_m::interrupt::enable();
    }
}

/// Steps `node` once per `reload + 1` SysTick ticks ([`reload`]) until the simulator ends
/// the run or the link closes.
pub fn run<L: ByteLink>(
    node: &mut Node,
    bus: &mut StreamBus<L>,
    systick: &mut SYST,
    reload: u32,
) -> Run {
    bus.link_mut().listen();
    systick.disable_counter();
    systick.set_clock_source(SystClkSource::Core);
    systick.set_reload(reload);
    systick.clear_current();
    PERIODS.store(0, Ordering::Relaxed);
    systick.enable_interrupt();
    systick.enable_counter();
    let mut run = Run {
        ended: Ended::Closed,
        periods: 0,
        skipped: 0,
        longest_step_ticks: 0,
        dropped_bytes: 0,
    };
    let mut next = 1_u32;
    run.ended = loop {
        // Until the period starts: frames in as they arrive.
        let now = loop {
            if bus.receive_available().is_err() {
                break None;
            }
            if bus.take_control() == Some(Control::EndOfRun) {
                break Some(Err(Ended::Marker));
            }
            let _ = node.poll(bus, next);
            let now = periods();
            if now >= next {
                break Some(Ok(now));
            }
            sleep(bus.link(), next);
        };
        let start = match now {
            Some(Ok(start)) => start,
            Some(Err(ended)) => break ended,
            None => break Ended::Closed,
        };
        let began = cost::now();
        // The tick is the period count (skipped periods included), as the host runtime's
        // deadline index.
        let _ = node.poll(bus, start);
        node.step(start);
        let sent = node.flush(bus);
        let took = cost::countdown(began, cost::now());
        let after = periods();
        let overran = after != start;
        // A step longer than a period wraps the counter: its length is then unknown
        // beyond "at least the rest of the period".
        let took = if overran { reload } else { took };
        run.longest_step_ticks = run.longest_step_ticks.max(took);
        node.record_timing(took / TICKS_PER_US, overran);
        run.skipped = run.skipped.saturating_add(after.saturating_sub(start));
        next = after.saturating_add(1);
        if sent.is_err() {
            break Ended::Closed;
        }
    };
    systick.disable_interrupt();
    run.periods = periods();
    run.dropped_bytes = bus.link().dropped();
    run
}

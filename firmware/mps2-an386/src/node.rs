//! The node image's program: boot, configure, run, report, exit.

use auv_frame_stream::RunReport;
use cortex_m::peripheral::SYST;

use crate::board;
use crate::boot::{self, Booted, Pace};
use crate::cost::{self, Calibration, Histogram};
use crate::link::{ByteLink, StreamBus};
use crate::lockstep;
use crate::memcpy;
use crate::realtime;
use crate::stack::{self, Painted};

/// Runs the node on `link` and exits (QEMU's exit status 0 after a complete run).
pub fn main<L: ByteLink>(link: L) -> ! {
    let Some(mut peripherals) = cortex_m::Peripherals::take() else {
        defmt::error!("core peripherals already taken");
        board::exit(false)
    };
    if !memcpy::self_test() {
        defmt::error!("memcpy self-test failed");
        board::exit(false)
    }
    cost::start(&mut peripherals.SYST);
    let calibration = cost::calibrate();
    let ok = serve(link, &mut peripherals.SYST, calibration, stack::paint());
    board::exit(ok)
}

/// Everything after the stack is painted (the node lives in this frame).
#[inline(never)]
fn serve<L: ByteLink>(
    link: L,
    systick: &mut SYST,
    calibration: Calibration,
    painted: Painted,
) -> bool {
    let mut bus = StreamBus::new(link);
    let Booted { mut node, pace } = match boot::configure(&mut bus) {
        Ok(booted) => booted,
        Err(error) => {
            defmt::error!("boot: {}", error);
            return false;
        }
    };
    let mut costs = Histogram::new();
    let mut timer_periods = 0;
    let ended = match pace {
        Pace::Lockstep => lockstep::run(&mut node, &mut bus, &calibration, &mut costs),
        Pace::Realtime { reload } => {
            let run = realtime::run(&mut node, &mut bus, systick, reload);
            defmt::info!("real time: {}", run);
            timer_periods = run.periods;
            run.ended
        }
    };
    let stream = bus.stats();
    let report = RunReport {
        steps: node.steps(),
        calibration_instructions: calibration.instructions,
        calibration_ticks: calibration.ticks,
        calibration_overhead: calibration.overhead,
        step_p50: costs.quantile(500),
        step_p99: costs.quantile(990),
        step_max: costs.max(),
        step_sum: costs.sum(),
        stack_bytes: u32::try_from(painted.high_water()).unwrap_or(u32::MAX),
        static_bytes: u32::try_from(stack::static_bytes()).unwrap_or(u32::MAX),
        stream_packets: stream.packets,
        stream_errors: stream.errors,
        overruns: node.status().map_or(0, |status| status.overruns),
        timer_periods,
    };
    let _ = bus.send_end_of_run(&report.to_bytes());
    defmt::info!("run ended ({}): {}", ended, report);
    defmt::info!("node counters: {}", node.counters());
    true
}

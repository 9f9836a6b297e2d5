//! Thread mode, below the control loop: logging, and flash work only while disarmed.
//!
//! Once a second it logs the control loop's snapshot and the stack high-water mark over
//! RTT (defmt). RTT writes go to a RAM buffer the debugger drains; they never wait on the
//! probe, and the control task pre-empts them.

use embassy_time::{Duration, Ticker};

use crate::shared;
use crate::stack;

/// Seconds between two status lines.
const LOG_PERIOD: Duration = Duration::from_secs(1);

/// The low-priority loop.
#[embassy_executor::task]
pub async fn run() {
    let mut ticker = Ticker::every(LOG_PERIOD);
    loop {
        ticker.next().await;
        let snapshot = shared::latest();
        let (stack_used, stack_size) = stack::high_water();
        defmt::info!(
            "control: {}; stack high-water {=usize} of {=usize} B",
            snapshot,
            stack_used,
            stack_size
        );
    }
}

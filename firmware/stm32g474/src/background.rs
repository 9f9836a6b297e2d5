//! Thread mode, below the control loop: logging, and parameter saves only while disarmed.
//!
//! Every [`POLL_PERIOD`] it looks for a save the node asked for; when there is one and the
//! latest snapshot says disarmed, it writes the table to the parameter pages (the control
//! task pre-empts it throughout; the code runs from the other flash bank). Once a second it
//! logs the control loop's snapshot and the stack high-water mark over RTT (defmt). RTT
//! writes go to a RAM buffer the debugger drains; they never wait on the probe.

use embassy_time::{Duration, Instant, Ticker};

use crate::params::Store;
use crate::shared;
use crate::stack;

/// How often a save request is looked for.
const POLL_PERIOD: Duration = Duration::from_millis(100);
/// Between two status lines.
const LOG_PERIOD: Duration = Duration::from_secs(1);
/// After a failed save, the next try waits this long.
const RETRY_AFTER: Duration = Duration::from_secs(5);

/// The low-priority loop; `store` is `None` when the parameter pages could not be opened.
#[embassy_executor::task]
pub async fn run(mut store: Option<Store>) {
    let mut ticker = Ticker::every(POLL_PERIOD);
    let mut next_log = Instant::now();
    let mut next_try = Instant::now();
    loop {
        ticker.next().await;
        if let Some(store) = store.as_mut()
            && Instant::now() >= next_try
        {
            next_try = save_if_wanted(store)
                .await
                .unwrap_or(Instant::now() + RETRY_AFTER);
        }
        if Instant::now() >= next_log {
            next_log += LOG_PERIOD;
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
}

/// Saves the latest request if it is new and the vehicle is disarmed. `None` after a
/// failed save (retry later), else when to look again (now).
async fn save_if_wanted(store: &mut Store) -> Option<Instant> {
    let Some(request) = shared::save_request() else {
        return Some(Instant::now());
    };
    if request.seq == shared::last_saved() || shared::latest().armed {
        return Some(Instant::now());
    }
    match store.save(&request.values).await {
        Ok(generation) => {
            shared::saved(request.seq);
            defmt::info!("parameters saved: generation {=u32}", generation);
            Some(Instant::now())
        }
        Err(error) => {
            defmt::error!("parameter save failed: {}", error);
            None
        }
    }
}

#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

pub mod can;
pub mod clock;
pub mod devices;
pub mod memory;
pub mod params;
pub mod runtime;
pub mod stream;

use std::time::Duration;

use auv_bus::{Bus, BusError};

/// A bus whose owner can sleep until a frame arrives (host runtimes; the MCU waits for an
/// interrupt instead).
pub trait WaitBus: Bus {
    /// Waits up to `timeout` (`None`: forever) until something can be received; true when
    /// it can, false on timeout or a signal.
    ///
    /// # Errors
    /// The bus failed (interface gone, peer gone).
    fn wait(&mut self, timeout: Option<Duration>) -> Result<bool, BusError>;
}

/// How long a lock-step end polls before it sleeps: the other end usually answers within
/// a few tens of microseconds, and a sleep costs a wake-up (one scheduler round trip) each
/// time. Spinning this long first keeps the exchange on the CPU.
pub const LOCKSTEP_SPIN: Duration = Duration::from_micros(50);

/// [`WaitBus::wait`], polling without sleeping for up to `spin` first (never longer than
/// `timeout`). Same results as `wait`.
///
/// # Errors
/// The bus failed (interface gone, peer gone).
pub fn wait_spinning<B: WaitBus>(
    bus: &mut B,
    spin: Duration,
    timeout: Option<Duration>,
) -> Result<bool, BusError> {
    let started = std::time::Instant::now();
    let spin = timeout.map_or(spin, |limit| limit.min(spin));
    while started.elapsed() < spin {
        if bus.wait(Some(Duration::ZERO))? {
            return Ok(true);
        }
        std::hint::spin_loop();
    }
    bus.wait(timeout.map(|limit| limit.saturating_sub(started.elapsed())))
}

#[cfg(test)]
mod tests {
    use super::*;
    use protocol::Frame;
    use std::time::Instant;

    #[test]
    fn a_waiting_frame_ends_the_spin_at_once() {
        let (mut a, mut b) = memory::pair();
        a.send(&Frame::new(0x10, &[1]).unwrap()).unwrap();
        assert_eq!(
            wait_spinning(
                &mut b,
                Duration::from_secs(10),
                Some(Duration::from_secs(10))
            ),
            Ok(true)
        );
    }

    #[test]
    fn an_empty_bus_times_out_after_the_timeout_even_when_it_is_shorter_than_the_spin() {
        let (_a, mut b) = memory::pair();
        let started = Instant::now();
        let result = wait_spinning(
            &mut b,
            Duration::from_secs(10),
            Some(Duration::from_millis(5)),
        );
        assert_eq!(result, Ok(false));
        assert!(
            started.elapsed() < Duration::from_secs(5),
            "{:?}",
            started.elapsed()
        );
    }

    #[test]
    fn a_frame_after_the_spin_wakes_the_blocking_wait() {
        let (mut a, mut b) = memory::pair();
        let sender = std::thread::spawn(move || {
            std::thread::sleep(Duration::from_millis(20));
            a.send(&Frame::new(0x10, &[1]).unwrap()).unwrap();
            a
        });
        let result = wait_spinning(
            &mut b,
            Duration::from_micros(50),
            Some(Duration::from_secs(10)),
        );
        assert_eq!(result, Ok(true));
        drop(sender.join());
    }

    #[test]
    fn a_gone_peer_is_an_error_not_a_spin() {
        let (a, mut b) = memory::pair();
        drop(a);
        assert_eq!(
            wait_spinning(&mut b, Duration::from_secs(10), None),
            Err(BusError::LinkDown)
        );
    }
}

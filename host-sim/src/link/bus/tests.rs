use super::*;
use crate::link::memory;
use auv_bus::Bus;
use auv_core::presets::Preset;
use protocol::SensorFrame;

/// A far end scripted by a closure: each frame sent may queue frames to receive.
struct Scripted<F: FnMut(&Frame) -> Vec<Frame>> {
    answer: F,
    inbox: std::collections::VecDeque<Frame>,
}

impl<F: FnMut(&Frame) -> Vec<Frame>> Bus for Scripted<F> {
    fn send(&mut self, frame: &Frame) -> Result<(), BusError> {
        let answers = (self.answer)(frame);
        self.inbox.extend(answers);
        Ok(())
    }

    fn receive(&mut self) -> Result<Frame, BusError> {
        self.inbox.pop_front().ok_or(BusError::WouldBlock)
    }
}

impl<F: FnMut(&Frame) -> Vec<Frame>> WaitBus for Scripted<F> {
    fn wait(&mut self, timeout: Option<Duration>) -> Result<bool, BusError> {
        if self.inbox.is_empty() {
            std::thread::sleep(
                timeout
                    .unwrap_or(Duration::ZERO)
                    .min(Duration::from_millis(5)),
            );
        }
        Ok(!self.inbox.is_empty())
    }
}

fn scripted<F: FnMut(&Frame) -> Vec<Frame>>(answer: F) -> Scripted<F> {
    Scripted {
        answer,
        inbox: std::collections::VecDeque::new(),
    }
}

fn sensor(tick: u32) -> SensorFrame {
    SensorFrame {
        tick,
        depth: 5.0,
        speed: 1.5,
        ..SensorFrame::default()
    }
}

fn link<B: WaitBus>(bus: B) -> BusLink<B> {
    BusLink::new(
        bus,
        "test".into(),
        Timing::Lockstep,
        0.01,
        Duration::from_millis(50),
    )
    .unwrap()
}

#[test]
fn a_silent_autopilot_is_a_timeout_fault_not_a_hang() {
    let mut link = link(scripted(|_| Vec::new()));
    let error = link.exchange(0, Some(&sensor(0)), &[]).unwrap_err();
    assert_eq!(
        error,
        LinkError::Timeout {
            tick: 0,
            timeout_ms: 50
        }
    );
}

#[test]
fn an_answer_resting_on_another_tick_is_a_mismatch() {
    let mut autopilot = Transmitter::new();
    let mut link = link(scripted(move |frame| {
        if frame.id() >= protocol::id::HEARTBEAT_BASE_ID {
            let wrong = Message::Actuator(ActuatorFrame {
                tick: 99,
                ..ActuatorFrame::default()
            });
            vec![autopilot.encode(&wrong).unwrap()]
        } else {
            Vec::new()
        }
    }));
    let error = link.exchange(0, Some(&sensor(0)), &[]).unwrap_err();
    assert_eq!(
        error,
        LinkError::TickMismatch {
            expected: 0,
            got: 99
        }
    );
}

#[test]
fn the_in_process_node_answers_every_tick_with_or_without_a_sensor_frame() {
    let mut link = memory::open(Preset::Remus100, 0.02).unwrap();
    let first = link.exchange(0, Some(&sensor(0)), &[]).unwrap();
    assert_eq!(first.tick, 0);
    // No sensor frame: the node rests on tick 0's, the runner gets its own tick back.
    let second = link.exchange(1, None, &[]).unwrap();
    assert_eq!(second.tick, 1);
    // Status carries the node's own control tick, which is the runner's in lock-step.
    assert_eq!(link.status().map(|s| s.tick), Some(1));
    assert_eq!(link.bus().node().counters().steps_without_sensor, 1);
    assert_eq!(link.stats().round_trip.len(), 1);
}

#[test]
fn lockstep_refuses_periods_the_sync_cannot_carry() {
    let too_fast = BusLink::new(
        scripted(|_| Vec::new()),
        "test".into(),
        Timing::Lockstep,
        1e-4,
        Duration::from_millis(5),
    );
    assert!(matches!(too_fast, Err(LinkError::Setup(_))));
}

#[test]
fn the_command_lag_is_summed_in_fixed_memory() {
    let mut lag = Lag::default();
    assert!(lag.mean().abs() < f64::MIN_POSITIVE);
    for k in 0..1_000_000_u32 {
        lag.push(k % 3);
    }
    assert_eq!((lag.count, lag.max), (1_000_000, 2));
    assert!((lag.mean() - 0.999_999).abs() < 1e-9, "{}", lag.mean());
    // Its size does not depend on the exchanges counted.
    assert_eq!(std::mem::size_of::<Lag>(), 24);
}

/// A bus that never runs dry (a flood of an unknown ID); panics after `limit` receives, so
/// that a drain that never returns fails the test instead of hanging it.
struct Firehose {
    taken: u64,
    limit: u64,
}

impl Bus for Firehose {
    fn send(&mut self, _frame: &Frame) -> Result<(), BusError> {
        Ok(())
    }

    fn receive(&mut self) -> Result<Frame, BusError> {
        self.taken += 1;
        assert!(self.taken <= self.limit, "the drain never returned");
        Ok(Frame::new(0x001, &[0; 8]).unwrap())
    }
}

impl WaitBus for Firehose {
    fn wait(&mut self, _timeout: Option<Duration>) -> Result<bool, BusError> {
        Ok(true)
    }
}

#[test]
fn a_flood_that_never_runs_dry_ends_the_exchange_by_its_timeout() {
    // 50 ms of flood are far fewer than 10 million frames, even in a debug build.
    let mut link = link(Firehose {
        taken: 0,
        limit: 10_000_000,
    });
    let error = link.exchange(0, Some(&sensor(0)), &[]).unwrap_err();
    assert!(
        matches!(error, LinkError::Timeout { tick: 0, .. }),
        "{error:?}"
    );
}

fn realtime_link<B: WaitBus>(bus: B) -> BusLink<B> {
    BusLink::new(
        bus,
        "test".into(),
        Timing::Realtime,
        0.01,
        Duration::from_millis(50),
    )
    .unwrap()
}

#[test]
fn real_time_tick_zero_fails_clearly_when_no_autopilot_is_heard() {
    let mut link = realtime_link(scripted(|_| Vec::new()));
    let error = link.exchange(0, Some(&sensor(0)), &[]).unwrap_err();
    assert_eq!(error, LinkError::NotHeard { waited_ms: 50 });
    assert!(error.to_string().contains("is it running"), "{error}");
}

/// An autopilot whose first Status appears only after the link has waited three times.
struct LateAutopilot {
    waits: u32,
    status: Option<Frame>,
    inbox: Option<Frame>,
    sent_before_status: u32,
}

impl Bus for LateAutopilot {
    fn send(&mut self, _frame: &Frame) -> Result<(), BusError> {
        if self.status.is_some() {
            self.sent_before_status += 1;
        }
        Ok(())
    }

    fn receive(&mut self) -> Result<Frame, BusError> {
        self.inbox.take().ok_or(BusError::WouldBlock)
    }
}

impl WaitBus for LateAutopilot {
    fn wait(&mut self, _timeout: Option<Duration>) -> Result<bool, BusError> {
        self.waits += 1;
        if self.waits == 3 {
            self.inbox = self.status.take();
        }
        Ok(self.inbox.is_some())
    }
}

#[test]
fn real_time_tick_zero_waits_for_the_autopilots_status_before_sending() {
    let status = Transmitter::new()
        .encode(&Message::Status(Status {
            tick: 7,
            ..Status::default()
        }))
        .unwrap();
    let mut link = realtime_link(LateAutopilot {
        waits: 0,
        status: Some(status),
        inbox: None,
        sent_before_status: 0,
    });
    link.exchange(0, Some(&sensor(0)), &[]).unwrap();
    assert_eq!(link.status().map(|s| s.tick), Some(7));
    assert_eq!(
        link.bus.sent_before_status, 0,
        "frames went out before the autopilot"
    );
}

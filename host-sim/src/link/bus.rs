//! The simulator's end of the vehicle bus, over any [`WaitBus`]: frames out, frames in.
//!
//! [`BusLink`] is the [`FlightComputer`] the runner talks to when the firmware is another
//! node on a bus (SocketCAN, or the in-process node over memory). Per tick it is what the
//! vehicle's sensor nodes and the operator console would put on the bus; what comes back
//! is the autopilot's actuator frame and status.
//!
//! **Lock-step** (deterministic): operator frames, the sensor frame of tick k (unless the
//! sensors produced none), then the simulator's heartbeat with uptime = (k + 1)·T in ms,
//! which closes the tick (`auv_node::Node`'s sync); then wait for the one actuator frame the
//! node answers each sync with. It must rest on the sensor frame of tick k, or, for a tick
//! without one, on the last sensor frame sent ([`LinkError::TickMismatch`] otherwise); it is
//! handed to the runner as the answer to tick k. No answer within the timeout is
//! [`LinkError::Timeout`]: a fault, never a hang.
//!
//! **Real time**: tick k starts at the wall-clock deadline start + k·T; until then frames
//! are received as they come (each timestamped); at the deadline the operator and sensor
//! frames of tick k go out and the actuator command in force is returned: the newest
//! actuator frame received. The firmware steps on its own timer, so that frame answers an
//! earlier tick; it is returned with the tick of the exchange (the runner's lock-step check)
//! and the tick it really answered goes into [`LinkStats::lag`]. The simulator's heartbeat
//! goes out once a second. Tick 0 waits until the autopilot's Status shows it stepping (up
//! to the link's timeout: [`LinkError::NotHeard`]), so either end may start first, and
//! starts half a period after that step, so that sensor frames land mid-period. No
//! actuator frame during 3 exchanges (1 s of grace for the first) means the autopilot is
//! lost: [`LinkError::Timeout`] (docs/faults.md, row 13).
//!
//! Frames from the autopilot pass the E2E receiver; like the firmware node, frames that
//! carry time are judged by it first: an actuator frame must answer a tick not older than
//! the last one answered and a status must be newer than the last status, so a replayed
//! frame neither reaches the runner nor resynchronises the stream.

use std::time::Duration;

use auv_bus::BusError;
use auv_linux::WaitBus;
use auv_linux::clock::{Clock, MonotonicClock};
use auv_linux::runtime::Samples;
use protocol::{
    ActuatorFrame, Frame, Heartbeat, LinkCounters, Message, MonitorConfig, NodeId, NodeState,
    PROTOCOL_VERSION, Receiver, Status, Transmitter,
};

use super::tap::{Direction, Tap};
use super::{FlightComputer, LinkError, OperatorCommand};

/// Sensor frames remembered for real-time latencies (a few periods' worth is enough).
const SENT_AT_LEN: usize = 64;
/// Frames one drain takes at most before the caller looks at its clock again.
const DRAIN_BUDGET: usize = 64;

/// How the two ends keep time.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Timing {
    /// The simulator is the clock; one exchange per tick, as fast as possible.
    #[default]
    Lockstep,
    /// Both on the wall clock.
    Realtime,
}

/// Counters and timings of the simulator's end.
#[derive(Clone, Debug, Default)]
pub struct LinkStats {
    /// Frames sent.
    pub sent: u64,
    /// Frames received and accepted.
    pub accepted: u64,
    /// Actuator frames refused because they answered an older tick than one already seen.
    pub stale_actuator: u64,
    /// Status frames refused because they were not newer than the last.
    pub stale_status: u64,
    /// Frames the bus dropped as unsupported (29-bit IDs, remote frames, bad lengths).
    pub unsupported: u64,
    /// Bus-off / link-down reports.
    pub link_down: u64,
    /// Sensor frame sent -> actuator frame resting on it received: lock-step, every tick
    /// with a sensor frame; real time, the first answer to each sensor frame answered.
    pub round_trip: Samples,
    /// Real time: ticks between the exchange and the tick the returned command answered.
    pub lag: Lag,
}

/// Ticks of command lag, summed as they come (fixed memory however long the run).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Lag {
    /// Exchanges counted.
    pub count: u64,
    /// Sum of their lags, ticks.
    pub sum: u64,
    /// The largest lag, ticks.
    pub max: u32,
}

impl Lag {
    /// Counts one exchange's lag.
    pub fn push(&mut self, ticks: u32) {
        self.count = self.count.saturating_add(1);
        self.sum = self.sum.saturating_add(u64::from(ticks));
        self.max = self.max.max(ticks);
    }

    /// The mean lag, ticks (0 without exchanges).
    #[allow(clippy::cast_precision_loss)] // Below 2^53 exchanges in any run.
    pub fn mean(&self) -> f64 {
        if self.count == 0 {
            0.0
        } else {
            self.sum as f64 / self.count as f64
        }
    }
}

/// The autopilot seen over a bus.
pub struct BusLink<B: WaitBus> {
    bus: B,
    name: String,
    timing: Timing,
    period: Duration,
    timeout: Duration,
    clock: MonotonicClock,
    tx: Transmitter,
    rx: Receiver,
    status: Option<Status>,
    command: Option<ActuatorFrame>,
    /// Actuator frames accepted so far.
    answered: u64,
    /// Tick of the last sensor frame sent (0 before any).
    last_sensor_tick: u32,
    /// Real time: when each recent sensor frame went out (tick, time), for latencies.
    sent_at: std::collections::VecDeque<(u32, Duration)>,
    /// Real time: the last sensor tick whose answer was timed.
    timed_tick: Option<u32>,
    /// Real time: (answers so far, exchange tick) at the last new answer.
    last_answer: (u64, u32),
    /// Real time: the first exchange tick.
    first_tick: Option<u32>,
    /// Real time: exchanges without an answer before the autopilot counts as lost.
    loss_ticks: u32,
    start: Option<Duration>,
    stats: LinkStats,
    /// Where a copy of every frame goes, when tapped ([`FlightComputer::tap`]).
    tap: Option<Tap>,
}

/// Sends `frame`, retrying for up to `timeout` while the transmit queue is full.
fn send<B: WaitBus>(bus: &mut B, frame: &Frame, timeout: Duration) -> Result<(), LinkError> {
    let clock = MonotonicClock;
    let give_up = clock.now().saturating_add(timeout);
    loop {
        match bus.send(frame) {
            Ok(()) => return Ok(()),
            Err(BusError::WouldBlock) if clock.now() < give_up => {
                std::thread::sleep(Duration::from_micros(50));
            }
            Err(error) => {
                return Err(LinkError::Transport(format!(
                    "sending frame {:03X}: {error}",
                    frame.id()
                )));
            }
        }
    }
}

impl<B: WaitBus> BusLink<B> {
    /// The simulator's end on `bus` (named `name` in the run header), for a control period
    /// of `period` seconds; in lock-step an exchange fails after `timeout` without an answer.
    ///
    /// # Errors
    /// [`LinkError::Setup`] for a period that is not finite and positive, or, in lock-step,
    /// below 1 ms (the sync carries the simulated time in whole milliseconds).
    pub fn new(
        bus: B,
        name: String,
        timing: Timing,
        period: f64,
        timeout: Duration,
    ) -> Result<Self, LinkError> {
        if !(period.is_finite() && period > 0.0) {
            return Err(LinkError::Setup(format!("control period {period} s")));
        }
        if timing == Timing::Lockstep && period < 1e-3 {
            return Err(LinkError::Setup(format!(
                "lock-step over a bus needs a control period of at least 1 ms (got {period} s)"
            )));
        }
        // Every stream the autopilot produces: no frame may be lost in lock-step, a few in
        // real time; the freshness window is not used (ticks are ours).
        let config =
            MonitorConfig::new(15, u32::MAX).ok_or_else(|| LinkError::Setup("monitor".into()))?;
        let mut rx = Receiver::new(config);
        let _ = rx.watch_heartbeat(NodeId::AUTOPILOT, config);
        Ok(Self {
            bus,
            name,
            timing,
            period: Duration::from_secs_f64(period),
            timeout,
            clock: MonotonicClock,
            tx: Transmitter::new(),
            rx,
            status: None,
            command: None,
            answered: 0,
            last_sensor_tick: 0,
            sent_at: std::collections::VecDeque::with_capacity(SENT_AT_LEN),
            timed_tick: None,
            last_answer: (0, 0),
            first_tick: None,
            loss_ticks: 3,
            start: None,
            stats: LinkStats::default(),
            tap: None,
        })
    }

    /// Counters and timings so far.
    pub const fn stats(&self) -> &LinkStats {
        &self.stats
    }

    /// The receiver's E2E counters for the autopilot's streams.
    pub fn link_counters(&self) -> LinkCounters {
        self.rx.link_counters()
    }

    /// The bus (for tests that inspect the far end).
    pub const fn bus(&self) -> &B {
        &self.bus
    }

    /// The bus, to send or take what is not a frame (a stream's end-of-run marker).
    pub const fn bus_mut(&mut self) -> &mut B {
        &mut self.bus
    }

    fn send_message(&mut self, message: &Message) -> Result<(), LinkError> {
        let frame = self
            .tx
            .encode(message)
            .map_err(|e| LinkError::Transport(format!("encode {:?}: {e}", message.kind())))?;
        send(&mut self.bus, &frame, self.timeout)?;
        self.stats.sent += 1;
        if let Some(tap) = &self.tap {
            tap.push(Direction::Sent, &frame);
        }
        Ok(())
    }

    fn send_operator(&mut self, operator: &[OperatorCommand]) -> Result<(), LinkError> {
        for command in operator {
            let message = match command {
                OperatorCommand::Setpoint(s) => Message::Setpoint(*s),
                OperatorCommand::Mode(m) => Message::ModeRequest(*m),
                OperatorCommand::Manual(m) => Message::ManualCommand(*m),
            };
            self.send_message(&message)?;
        }
        Ok(())
    }

    /// Our heartbeat with `uptime`; in lock-step it closes the tick.
    fn heartbeat(&mut self, uptime: Duration) -> Result<(), LinkError> {
        let uptime_ms = u32::try_from(uptime.as_millis() % (1 << 32)).unwrap_or(0);
        self.send_message(&Message::Heartbeat(Heartbeat {
            node: NodeId::SIMULATOR,
            state: NodeState::Operational,
            version: PROTOCOL_VERSION,
            uptime_ms,
        }))
    }

    /// Handles the frames waiting now, up to [`DRAIN_BUDGET`].
    fn drain(&mut self) -> Result<(), LinkError> {
        // Bounded, so that a flood faster than we decode cannot hold the caller past its
        // deadline (the callers loop on the clock and drain again).
        for _ in 0..DRAIN_BUDGET {
            match self.bus.receive() {
                Ok(frame) => {
                    if let Some(tap) = &self.tap {
                        tap.push(Direction::Received, &frame);
                    }
                    self.accept(&frame);
                }
                Err(BusError::WouldBlock) => return Ok(()),
                Err(BusError::Unsupported) => self.stats.unsupported += 1,
                Err(BusError::LinkDown) => {
                    // Bus-off or an error frame saying so: counted; the exchange timeout
                    // decides whether the link is really gone.
                    self.stats.link_down += 1;
                    return Ok(());
                }
                Err(error) => {
                    return Err(LinkError::Transport(format!(
                        "{}: receive: {error}",
                        self.name
                    )));
                }
            }
        }
        Ok(())
    }

    /// One received frame: time-carrying frames judged first, then the E2E receiver.
    fn accept(&mut self, frame: &Frame) {
        match protocol::decode(frame.id(), frame.payload()).map(|d| d.message) {
            Ok(Message::Actuator(a)) if self.command.is_some_and(|last| a.tick < last.tick) => {
                self.stats.stale_actuator += 1;
                return;
            }
            Ok(Message::Status(s)) if self.status.is_some_and(|last| s.tick <= last.tick) => {
                self.stats.stale_status += 1;
                return;
            }
            _ => {}
        }
        let now = u32::try_from(self.stats.accepted % (1 << 32)).unwrap_or(0);
        let Ok(message) = self.rx.receive(frame.id(), frame.payload(), now) else {
            // Refused and counted by the receiver (decode, E2E, sequence, not watched).
            return;
        };
        self.stats.accepted += 1;
        match message {
            Message::Actuator(actuator) => {
                self.command = Some(actuator);
                self.answered += 1;
                self.time_answer(actuator.tick);
            }
            Message::Status(status) => self.status = Some(status),
            _ => {}
        }
    }

    /// Real time: the latency of the first answer resting on sensor tick `tick`.
    fn time_answer(&mut self, tick: u32) {
        if self.timing != Timing::Realtime || self.timed_tick.is_some_and(|t| t >= tick) {
            return;
        }
        if let Some(&(_, sent)) = self.sent_at.iter().find(|(t, _)| *t == tick) {
            self.timed_tick = Some(tick);
            let latency = self.clock.now().saturating_sub(sent);
            self.stats.round_trip.push(latency);
        }
    }

    fn lockstep(
        &mut self,
        tick: u32,
        sensor: Option<&protocol::SensorFrame>,
        operator: &[OperatorCommand],
    ) -> Result<ActuatorFrame, LinkError> {
        self.send_operator(operator)?;
        let sent = self.clock.now();
        if let Some(frame) = sensor {
            self.send_message(&Message::Sensor(*frame))?;
            self.last_sensor_tick = frame.tick;
        }
        self.heartbeat(self.period.saturating_mul(tick.saturating_add(1)))?;
        let answered = self.answered;
        let give_up = sent.saturating_add(self.timeout);
        loop {
            self.drain()?;
            if self.answered > answered {
                break;
            }
            let now = self.clock.now();
            if now >= give_up {
                return Err(LinkError::Timeout {
                    tick,
                    timeout_ms: u64::try_from(self.timeout.as_millis()).unwrap_or(u64::MAX),
                });
            }
            let _ = auv_linux::wait_spinning(
                &mut self.bus,
                auv_linux::LOCKSTEP_SPIN,
                Some(give_up.saturating_sub(now)),
            );
        }
        if sensor.is_some() {
            self.stats
                .round_trip
                .push(self.clock.now().saturating_sub(sent));
        }
        let command = self.command.unwrap_or_default();
        // The answer rests on the sensor frame of this tick, or on the last one sent.
        if command.tick != self.last_sensor_tick {
            return Err(LinkError::TickMismatch {
                expected: self.last_sensor_tick,
                got: command.tick,
            });
        }
        Ok(ActuatorFrame { tick, ..command })
    }

    fn realtime(
        &mut self,
        tick: u32,
        sensor: Option<&protocol::SensorFrame>,
        operator: &[OperatorCommand],
    ) -> Result<ActuatorFrame, LinkError> {
        let start = match self.start {
            Some(start) => start,
            None => {
                self.await_autopilot()?;
                // Tick 0 half a period after the autopilot's step: each sensor frame then
                // lands mid-period, as far as can be from both of the autopilot's deadlines,
                // so that scheduling jitter does not move it to the neighbouring step.
                let start = self.clock.now().saturating_add(self.period / 2);
                self.start = Some(start);
                start
            }
        };
        let deadline = start.saturating_add(self.period.saturating_mul(tick));
        loop {
            self.drain()?;
            let now = self.clock.now();
            if now >= deadline {
                break;
            }
            let _ = self.bus.wait(Some(deadline.saturating_sub(now)));
        }
        self.send_operator(operator)?;
        if let Some(frame) = sensor {
            self.send_message(&Message::Sensor(*frame))?;
            if self.sent_at.len() == SENT_AT_LEN {
                let _ = self.sent_at.pop_front();
            }
            self.sent_at.push_back((frame.tick, self.clock.now()));
        }
        let per_second = (1.0 / self.period.as_secs_f64()).round().max(1.0);
        // Whole ticks per second, at least 1: fits u32 for any period ≥ 1 µs.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let per_second = per_second as u32;
        if tick.is_multiple_of(per_second) {
            let uptime = self.clock.now().saturating_sub(start);
            self.heartbeat(uptime)?;
        }
        // Loss of the autopilot: no actuator frame during the last `loss_ticks` ticks (after
        // a grace of one second for the first answer).
        let (seen, _) = self.last_answer;
        if self.answered > seen {
            self.last_answer = (self.answered, tick);
        }
        let silent_since = if self.answered == 0 {
            self.first_tick
                .get_or_insert(tick)
                .saturating_add(per_second)
        } else {
            self.last_answer.1
        };
        if tick.saturating_sub(silent_since) > self.loss_ticks {
            let period_ms = self.period.as_secs_f64() * 1e3;
            // Whole milliseconds of a few periods.
            #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
            let timeout_ms = (f64::from(self.loss_ticks) * period_ms).round() as u64;
            return Err(LinkError::Timeout { tick, timeout_ms });
        }
        let command = self.command.unwrap_or(ActuatorFrame {
            tick,
            ..ActuatorFrame::default()
        });
        self.stats.lag.push(tick.saturating_sub(command.tick));
        Ok(ActuatorFrame { tick, ..command })
    }

    /// Real time, before tick 0: waits (up to the link's timeout) until the autopilot's
    /// Status shows it stepping, so that the first sensor frame meets its boot deadline
    /// however long either process took to start.
    fn await_autopilot(&mut self) -> Result<(), LinkError> {
        let give_up = self.clock.now().saturating_add(self.timeout);
        loop {
            self.drain()?;
            if self.status.is_some() {
                return Ok(());
            }
            let now = self.clock.now();
            if now >= give_up {
                return Err(LinkError::NotHeard {
                    waited_ms: u64::try_from(self.timeout.as_millis()).unwrap_or(u64::MAX),
                });
            }
            let _ = self.bus.wait(Some(give_up.saturating_sub(now)));
        }
    }

    /// Real time: the autopilot counts as lost after `ticks` exchanges without an actuator
    /// frame (default 3: docs/faults.md, row 13, loss detected within 3 T).
    pub const fn with_loss_ticks(mut self, ticks: u32) -> Self {
        self.loss_ticks = ticks;
        self
    }
}

impl<B: WaitBus> FlightComputer for BusLink<B> {
    fn exchange(
        &mut self,
        tick: u32,
        sensor: Option<&protocol::SensorFrame>,
        operator: &[OperatorCommand],
    ) -> Result<ActuatorFrame, LinkError> {
        match self.timing {
            Timing::Lockstep => self.lockstep(tick, sensor, operator),
            Timing::Realtime => self.realtime(tick, sensor, operator),
        }
    }

    fn status(&self) -> Option<Status> {
        self.status
    }

    fn describe(&self) -> String {
        let timing = match self.timing {
            Timing::Lockstep => "lock-step",
            Timing::Realtime => "real time",
        };
        format!("autopilot node over {} ({timing})", self.name)
    }

    fn tap(&mut self, tap: Tap) -> bool {
        self.tap = Some(tap);
        true
    }
}

#[cfg(test)]
mod tests;

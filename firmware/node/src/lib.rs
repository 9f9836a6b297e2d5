#![doc = include_str!("../README.md")]
#![warn(missing_docs)]
//! ## What reaches the autopilot
//!
//! - A frame is decoded (once) and E2E-checked by the receiver; a bad one is counted and
//!   dropped, never decoded into state.
//! - Sensor frames must carry a tick newer than every sensor frame accepted before
//!   ([`newer`]): a duplicate, a replay of an old log or a reordered frame is refused before
//!   its E2E counter is even looked at (so a replay cannot resynchronise the stream onto
//!   itself), counted in [`NodeCounters::stale_sensor`]. The 8-bit E2E counter alone cannot
//!   tell a replay from new data once resynchronised; the 32-bit tick can.
//! - The freshest accepted sensor frame is kept until the next step, which consumes it: a
//!   sample is used at most once and is never older than one control period. A frame
//!   superseded before a step used it is counted ([`NodeCounters::superseded`]).
//! - Setpoint, mode and Manual commands are applied when they arrive, in bus order, through
//!   the autopilot's validating setters; a refusal is counted.
//! - The operator's heartbeat, once heard, must stay fresh (the peer window, 3 s): lost
//!   while armed, the node latches `OPERATOR_LINK` before the step, whose action is Surface.
//!
//! ## Lock-step synchronisation
//!
//! In lock-step the simulator is the clock. Each of its ticks is: operator frames (if any),
//! the sensor frame of the tick (unless the sensors produced none), then the simulator's
//! heartbeat, which closes the tick ([`Received::Sync`]). The runtime steps once per sync,
//! with or without a sensor frame, exactly as the in-process link calls the core with
//! `Some` or `None`. The heartbeat's uptime is the simulated time in ms and must increase
//! ([`NodeCounters::stale_sync`] otherwise), so a replayed heartbeat never causes a step.
//! In real time the same heartbeats are just the simulator's liveness.
//!
//! ## Frames out, per step
//!
//! `Status` (every `status_period` steps) then the `ActuatorFrame`, then the `Heartbeat`
//! (every `heartbeat_period` steps, the first step included). Status goes first so that a
//! peer holding the actuator frame of a step already holds that step's status.
//!
//! - `ActuatorFrame::tick` is the tick of the sensor frame the command was computed from: the
//!   frame this step used, or, for a step without one, the last one used (0 before any).
//!   It never decreases, because accepted sensor ticks only increase.
//! - `Status::tick` is the node's own control tick: the index of the step (0, 1, 2, ...),
//!   strictly increasing. In lock-step it equals the simulator's tick.

#![cfg_attr(not(test), no_std)]
#![cfg_attr(
    not(test),
    deny(
        clippy::unwrap_used,
        clippy::expect_used,
        clippy::panic,
        clippy::indexing_slicing
    )
)]

mod config;
mod events;
pub mod onboard;
mod params;
#[cfg(test)]
mod tests;
pub mod wire;

pub use config::{NodeConfig, NodeConfigError};
pub use events::{NodeCounters, Poll, Received, StepReport};
pub use onboard::{FinPwm, NoPeripherals, Onboard, OnboardDepth, Peripherals, WithFins};

use protocol::{
    E2eStatus, Frame, Heartbeat, Message, MessageKind, NodeId, NodeState, PROTOCOL_VERSION,
    Receiver, SensorFrame, Stream, Transmitter,
};

use crate::wire::NodeHealth;
use auv_bus::{Bus, BusError};
use auv_core::config::{Config, ConfigError};
use auv_core::fault::FaultFlags;
use auv_core::mode::Mode;
use auv_core::units::Seconds;
use auv_core::{Autopilot, Inputs, Outputs};

/// Frames the node can hold for transmission (a step queues at most 3; parameter
/// acknowledgements add one each).
pub const OUTBOX_LEN: usize = 8;

/// Frames one [`Node::poll`] handles at most before it returns. A bus that never runs dry
/// (a flood of frames, faster than the node decodes them) must not hold the runtime in
/// `poll` past its deadline: the real-time loop reads its clock between polls and steps on
/// time, leaving the rest queued (the driver's queue overflows and drops them, counted as
/// lost frames on our streams). A tick carries a handful of frames, so the bound never
/// cuts a normal tick short, and lock-step runtimes simply poll again.
pub const POLL_BUDGET: u32 = 32;

/// Ticks ahead of the last one that still count as newer (half the u32 range: a tick
/// counter may wrap, a replay from 2^31 ticks ago cannot be told from new data).
const NEWER_WINDOW: u32 = 1 << 31;

/// True when `tick` is newer than `last` (wrapping u32 arithmetic, a window of 2^31 ticks).
pub const fn newer(tick: u32, last: u32) -> bool {
    let ahead = tick.wrapping_sub(last);
    ahead != 0 && ahead < NEWER_WINDOW
}

/// The autopilot firmware on the bus.
#[derive(Clone, Debug)]
pub struct Node {
    autopilot: Autopilot,
    config: NodeConfig,
    dt: Seconds,
    receiver: Receiver,
    transmitter: Transmitter,
    pending: Option<SensorFrame>,
    last_sensor_tick: Option<u32>,
    last_sync_uptime: Option<u32>,
    tick: u32,
    steps: u32,
    outbox: heapless::Deque<Frame, OUTBOX_LEN>,
    counters: NodeCounters,
    overruns: u32,
    /// Consecutive overruns so far.
    overrun_run: u32,
    step_time_us: u32,
    status: Option<protocol::Status>,
    /// The operator's heartbeat has been heard (from then on its loss is a fault).
    operator_heard: bool,
    /// A parameter changed since the runtime last saved the table.
    params_unsaved: bool,
}

impl Node {
    /// The autopilot with `config`, on the bus as `node`, stepping every
    /// [`NodeConfig::period_us`] (the autopilot's `dt` is [`NodeConfig::dt`]).
    ///
    /// # Errors
    /// The autopilot's [`ConfigError`] when it refuses `config`.
    pub fn new(config: Config, node: NodeConfig) -> Result<Self, ConfigError> {
        let autopilot = Autopilot::new(config)?;
        Ok(Self {
            autopilot,
            receiver: node.receiver(),
            dt: node.dt(),
            config: node,
            transmitter: Transmitter::new(),
            pending: None,
            last_sensor_tick: None,
            last_sync_uptime: None,
            tick: 0,
            steps: 0,
            outbox: heapless::Deque::new(),
            counters: NodeCounters::default(),
            overruns: 0,
            overrun_run: 0,
            step_time_us: 0,
            status: None,
            operator_heard: false,
            params_unsaved: false,
        })
    }

    /// Handles one received frame (`id`, `bytes`: its CAN ID and payload) at tick `now`.
    pub fn on_frame(&mut self, id: u16, bytes: &[u8], now: u32) -> Received {
        // Decoded once; time-carrying frames are checked for freshness before the E2E
        // counter check, so a replay neither reaches state nor resynchronises the stream.
        let decoded = match self.receiver.decode(id, bytes, now) {
            Ok(decoded) => decoded,
            Err(error) => return Received::Rejected(error),
        };
        match decoded.message {
            Message::Sensor(frame)
                if self.last_sensor_tick.is_some_and(|t| !newer(frame.tick, t)) =>
            {
                self.counters.stale_sensor = self.counters.stale_sensor.saturating_add(1);
                return Received::StaleSensor { tick: frame.tick };
            }
            Message::Heartbeat(beat)
                if beat.node == self.config.sync_source
                    && self
                        .last_sync_uptime
                        .is_some_and(|t| !newer(beat.uptime_ms, t)) =>
            {
                self.counters.stale_sync = self.counters.stale_sync.saturating_add(1);
                return Received::StaleSync;
            }
            _ => {}
        }
        match self.receiver.accept(&decoded, now) {
            Ok(message) => self.accept(message),
            Err(error) => Received::Rejected(error),
        }
    }

    fn accept(&mut self, message: Message) -> Received {
        match message {
            Message::Sensor(frame) => {
                if self.pending.replace(frame).is_some() {
                    self.counters.superseded = self.counters.superseded.saturating_add(1);
                }
                self.last_sensor_tick = Some(frame.tick);
                Received::Sensor { tick: frame.tick }
            }
            Message::Setpoint(setpoint) => {
                let result = self.autopilot.set_setpoint(wire::setpoint(&setpoint));
                self.count_refusal(result.is_err());
                Received::Setpoint(result)
            }
            Message::ModeRequest(request) => {
                let result = self.autopilot.request_mode(wire::mode_request(request));
                self.count_refusal(result.is_err());
                Received::Mode(result)
            }
            Message::ManualCommand(command) => {
                let result = self.autopilot.set_manual(wire::manual_command(&command));
                self.count_refusal(result.is_err());
                Received::Manual(result)
            }
            Message::ParamSet(request) => {
                let (ack, changed) = params::set(&mut self.autopilot, &request);
                self.params_unsaved |= changed;
                self.count_refusal(ack.status != protocol::ParamStatus::Accepted);
                self.queue(&Message::ParamAck(ack));
                Received::Param {
                    key: ack.key,
                    status: ack.status,
                    changed,
                }
            }
            Message::ParamGet(request) => {
                let ack = params::get(&self.autopilot, &request);
                self.queue(&Message::ParamAck(ack));
                Received::Param {
                    key: ack.key,
                    status: ack.status,
                    changed: false,
                }
            }
            Message::Heartbeat(beat) if beat.node == self.config.sync_source => {
                self.last_sync_uptime = Some(beat.uptime_ms);
                Received::Sync {
                    uptime_ms: beat.uptime_ms,
                }
            }
            Message::Heartbeat(beat) => {
                if beat.node == NodeId::OPERATOR {
                    self.operator_heard = true;
                }
                Received::Heartbeat {
                    node: beat.node,
                    state: beat.state,
                }
            }
            Message::Actuator(_) | Message::Status(_) | Message::ParamAck(_) => {
                self.counters.not_for_us = self.counters.not_for_us.saturating_add(1);
                Received::NotForUs
            }
        }
    }

    fn count_refusal(&mut self, refused: bool) {
        if refused {
            self.counters.refused_commands = self.counters.refused_commands.saturating_add(1);
        }
    }

    /// Records a receive error the bus reported (unsupported frame, link down).
    pub fn on_bus_error(&mut self, error: BusError) {
        match error {
            BusError::Unsupported => {
                self.counters.unsupported = self.counters.unsupported.saturating_add(1);
            }
            BusError::LinkDown => {
                self.counters.link_down = self.counters.link_down.saturating_add(1);
            }
            // Transient or unspecified: the stream monitors see what it costs.
            _ => {}
        }
    }

    /// The CAN ID of the frame that closes a lock-step tick: the sync source's heartbeat
    /// (a runtime that decodes ahead of [`Node::poll`] stops there).
    pub const fn sync_id(&self) -> u16 {
        Stream::heartbeat(self.config.sync_source).can_id()
    }

    /// Takes the waiting frames from `bus` (at tick `now`), stopping right after a sync so
    /// that the runtime can step before the next tick's frames are read, or after
    /// [`POLL_BUDGET`] frames ([`Poll::more`]: call again).
    pub fn poll<B: Bus>(&mut self, bus: &mut B, now: u32) -> Poll {
        let mut result = Poll::default();
        // Every item taken counts, frames and errors alike (a driver that reports an error
        // on each call must not hold the loop either).
        for _ in 0..POLL_BUDGET {
            match bus.receive() {
                Ok(frame) => {
                    result.frames = result.frames.saturating_add(1);
                    if let Received::Sync { .. } = self.on_frame(frame.id(), frame.payload(), now) {
                        result.sync = true;
                        return result;
                    }
                }
                Err(BusError::WouldBlock) => return result,
                Err(error @ BusError::LinkDown) => {
                    self.on_bus_error(error);
                    result.link_down = true;
                    return result;
                }
                Err(error) => self.on_bus_error(error),
            }
        }
        result.more = true;
        result
    }

    /// One control step at tick `now`, with the sensor frame received since the last step
    /// (or none); queues Status, ActuatorFrame and Heartbeat as due.
    pub fn step(&mut self, now: u32) -> StepReport {
        self.step_with(now, &mut NoPeripherals)
    }

    /// [`Self::step`] on a board with peripherals of its own: they are read once, before
    /// the core steps ([`onboard`]: an on-board depth replaces the frame's, a leak raises
    /// `LEAK`), and given the surface commands after it (PWM fin servos).
    pub fn step_with<P: Peripherals>(&mut self, now: u32, peripherals: &mut P) -> StepReport {
        let board = peripherals.read();
        if board.leak == auv_drivers::leak::Leak::Wet {
            self.autopilot.raise_fault(FaultFlags::LEAK);
        }
        let sensor = self.pending.take();
        let tick = sensor.as_ref().map_or(self.tick, |frame| frame.tick);
        if sensor.is_none() {
            self.counters.steps_without_sensor =
                self.counters.steps_without_sensor.saturating_add(1);
        }
        if self.operator_lost(now) && self.autopilot.mode().is_armed() {
            self.autopilot.raise_fault(FaultFlags::OPERATOR_LINK);
        }
        let inputs = Inputs {
            nav: onboard::apply(sensor.as_ref().map(wire::nav_sample), board.depth),
        };
        let outputs = self.autopilot.step(&inputs, self.dt);
        peripherals.actuate(&outputs.surfaces);
        // Polling counts the stream timeouts reported in Status.
        let _ = self.receiver.poll(Stream::of(MessageKind::Sensor), now);
        let _ = self
            .receiver
            .poll(Stream::heartbeat(self.config.sync_source), now);
        let index = self.steps;
        self.tick = tick;
        self.steps = self.steps.saturating_add(1);

        let status = wire::status(index, outputs.mode, outputs.faults, &self.health());
        self.status = Some(status);
        if index.is_multiple_of(self.config.status_period()) {
            self.queue(&Message::Status(status));
        }
        self.queue(&Message::Actuator(wire::actuator_frame(tick, &outputs)));
        if index.is_multiple_of(self.config.heartbeat_period()) {
            let beat = Heartbeat {
                node: self.config.node,
                state: self.state(&outputs),
                version: PROTOCOL_VERSION,
                uptime_ms: self.uptime_ms(),
            };
            self.queue(&Message::Heartbeat(beat));
        }
        StepReport {
            tick,
            had_sensor: sensor.is_some(),
            outputs,
            save_wanted: self.params_unsaved && !outputs.mode.is_armed(),
        }
    }

    /// True when the operator's heartbeat was heard once and is not fresh at tick `now`
    /// (the node's peer window; `OPERATOR_LINK`, whose action is Surface, while armed). A
    /// node that is the operator, or is synchronised by it, does not watch it.
    fn operator_lost(&mut self, now: u32) -> bool {
        let stream = Stream::heartbeat(NodeId::OPERATOR);
        if !self.operator_heard || self.receiver.monitor(stream).is_none() {
            return false;
        }
        // Polling counts the timeout (reported in Status) and tells freshness.
        self.receiver.poll(stream, now) == E2eStatus::NoData
    }

    /// Records the runtime's measurement of the last step (reported in the next Status).
    ///
    /// `overrun_ticks` consecutive overruns (a stalled loop, not one late step) latch
    /// `LOOP_OVERRUN` in the autopilot, whose action is Failsafe.
    pub fn record_timing(&mut self, step_time_us: u32, overran: bool) {
        self.step_time_us = step_time_us;
        if !overran {
            self.overrun_run = 0;
            return;
        }
        self.overruns = self.overruns.saturating_add(1);
        self.overrun_run = self.overrun_run.saturating_add(1);
        if self.overrun_run == self.config.overrun_ticks() {
            self.autopilot.raise_fault(FaultFlags::LOOP_OVERRUN);
        }
    }

    /// Sends queued frames in order until the bus would block.
    ///
    /// # Errors
    /// The bus error that stopped it other than `WouldBlock` (the frame stays queued).
    pub fn flush<B: Bus>(&mut self, bus: &mut B) -> Result<u32, BusError> {
        let mut sent = 0_u32;
        while let Some(frame) = self.outbox.front() {
            match bus.send(frame) {
                Ok(()) => {
                    let _ = self.outbox.pop_front();
                    sent = sent.saturating_add(1);
                }
                Err(BusError::WouldBlock) => break,
                Err(error) => {
                    self.on_bus_error(error);
                    return Err(error);
                }
            }
        }
        Ok(sent)
    }

    /// The next queued frame, taken out of the outbox (for runtimes without a [`Bus`]).
    pub fn pop_frame(&mut self) -> Option<Frame> {
        self.outbox.pop_front()
    }

    fn queue(&mut self, message: &Message) {
        let Ok(frame) = self.transmitter.encode(message) else {
            return;
        };
        if self.outbox.is_full() {
            let _ = self.outbox.pop_front();
            self.counters.tx_dropped = self.counters.tx_dropped.saturating_add(1);
        }
        let _ = self.outbox.push_back(frame);
    }

    fn health(&self) -> NodeHealth {
        let mut link = self.receiver.link_counters();
        let stale = self
            .counters
            .stale_sensor
            .saturating_add(self.counters.stale_sync);
        link.wrong_sequence = link.wrong_sequence.saturating_add(stale);
        link.ignored = link.ignored.saturating_add(self.counters.unsupported);
        NodeHealth {
            overruns: self.overruns,
            step_time_us: self.step_time_us,
            link,
        }
    }

    fn state(&self, outputs: &Outputs) -> NodeState {
        if outputs.mode == Mode::Failsafe {
            NodeState::Fault
        } else if !outputs.faults.is_empty() {
            NodeState::Degraded
        } else if outputs.mode == Mode::Idle && !self.autopilot.stream_valid() {
            NodeState::Initializing
        } else {
            NodeState::Operational
        }
    }

    /// Time since start at the current step \[ms\] (steps × period; wraps after 49.7 days).
    pub fn uptime_ms(&self) -> u32 {
        let micros = u64::from(self.steps).saturating_mul(u64::from(self.config.period_us()));
        u32::try_from(micros / 1000 % (1_u64 << 32)).unwrap_or(0)
    }

    /// Every parameter's (key, value) in effect: what the runtime saves when a step reports
    /// [`StepReport::save_wanted`].
    pub fn param_values(&self) -> [(u16, f32); auv_core::params::COUNT] {
        auv_core::params::values(self.autopilot.config())
    }

    /// The runtime saved [`Node::param_values`]: no save wanted until the next change.
    pub const fn params_saved(&mut self) {
        self.params_unsaved = false;
    }

    /// The autopilot.
    pub const fn autopilot(&self) -> &Autopilot {
        &self.autopilot
    }

    /// The node's own counters.
    pub const fn counters(&self) -> &NodeCounters {
        &self.counters
    }

    /// The receiver (E2E state and counters per stream).
    pub const fn receiver(&self) -> &Receiver {
        &self.receiver
    }

    /// The Status of the last step, `None` before the first.
    pub const fn status(&self) -> Option<protocol::Status> {
        self.status
    }

    /// Steps done.
    pub const fn steps(&self) -> u32 {
        self.steps
    }

    /// The configuration.
    pub const fn config(&self) -> &NodeConfig {
        &self.config
    }

    /// Frames waiting in the outbox.
    pub fn queued(&self) -> usize {
        self.outbox.len()
    }
}

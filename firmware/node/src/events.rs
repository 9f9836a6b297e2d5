//! What the node reports: per received frame, per step, per bus poll, and its counters.

use protocol::{NodeId, NodeState, ParamStatus, RxError};

use auv_core::autopilot::Outputs;
use auv_core::mode::{CommandError, Mode};

/// What one received frame did.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Received {
    /// An accepted sensor frame, kept for the next step.
    Sensor {
        /// Its tick.
        tick: u32,
    },
    /// A sensor frame whose tick is not newer than one accepted before: dropped.
    StaleSensor {
        /// Its tick.
        tick: u32,
    },
    /// A setpoint, applied or refused by the autopilot.
    Setpoint(Result<(), CommandError>),
    /// A mode request and the autopilot's answer.
    Mode(Result<Mode, CommandError>),
    /// A Manual command, applied or refused.
    Manual(Result<(), CommandError>),
    /// A parameter write or read; its acknowledgement is queued.
    Param {
        /// The key.
        key: u16,
        /// The answer sent.
        status: ParamStatus,
        /// An accepted write moved the value: the table wants saving.
        changed: bool,
    },
    /// The sync source's heartbeat: in lock-step, the end of a simulator tick.
    Sync {
        /// Its uptime (the simulated time in lock-step) \[ms\].
        uptime_ms: u32,
    },
    /// The sync source's heartbeat with an uptime not newer than the last one: dropped.
    StaleSync,
    /// Another watched node's heartbeat.
    Heartbeat {
        /// The node.
        node: NodeId,
        /// Its state.
        state: NodeState,
    },
    /// A valid message of a kind the autopilot produces itself (another producer on the
    /// bus, or our own frame echoed): ignored.
    NotForUs,
    /// Refused by the receiver (decode, E2E, sequence, unwatched heartbeat); counted there.
    Rejected(RxError),
}

/// What the node counted besides the receiver's E2E counters (saturating).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct NodeCounters {
    /// Sensor frames refused because their tick was not newer (duplicates, replays).
    pub stale_sensor: u32,
    /// Sync heartbeats refused because their uptime was not newer.
    pub stale_sync: u32,
    /// Accepted sensor frames replaced by a newer one before a step used them.
    pub superseded: u32,
    /// Operator commands the autopilot refused (out of range, not allowed now).
    pub refused_commands: u32,
    /// Frames the bus dropped because the protocol cannot carry them.
    pub unsupported: u32,
    /// Valid messages of kinds the autopilot produces itself.
    pub not_for_us: u32,
    /// Link-down reports from the bus (bus-off, interface down).
    pub link_down: u32,
    /// Frames dropped because the outbox was full (the oldest goes first).
    pub tx_dropped: u32,
    /// Steps that had no sensor frame.
    pub steps_without_sensor: u32,
}

/// What one step did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepReport {
    /// Tick the actuator frame answers (of the sensor frame used, or the last one used).
    pub tick: u32,
    /// A sensor frame was used.
    pub had_sensor: bool,
    /// The autopilot's outputs.
    pub outputs: Outputs,
    /// Parameters changed since the last save and the autopilot is disarmed: the runtime
    /// should save [`Node::param_values`](super::Node::param_values) (at low priority) and
    /// call [`Node::params_saved`](super::Node::params_saved).
    pub save_wanted: bool,
}

/// Result of draining a bus with [`Node::poll`](super::Node::poll).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Poll {
    /// Frames handled.
    pub frames: u32,
    /// Stopped at a sync (lock-step: step now).
    pub sync: bool,
    /// The bus reported the link down.
    pub link_down: bool,
    /// Stopped after [`POLL_BUDGET`](super::POLL_BUDGET) frames: more may be waiting.
    pub more: bool,
}

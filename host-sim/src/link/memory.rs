//! The firmware node in this process, behind an in-memory bus: the whole bus path (encode,
//! E2E, decode, the node's freshness checks, the sync) without a second process or vcan.
//!
//! [`NodeOnMemory`] is a [`Bus`] whose far end is a `auv_node::Node`: a frame sent to it
//! is handed to the node at once; a sync makes the node step, and the frames it queued are
//! what the simulator receives next. Everything happens inside `send`, so a run is as
//! deterministic as the in-process link, and its log must be bit-identical to it.

use std::collections::VecDeque;
use std::time::Duration;

use auv_bus::{Bus, BusError};
use auv_linux::WaitBus;
use auv_linux::devices::{BoardPeripherals, SimBoard};
use auv_node::{Node, NodeConfig, Received};
use protocol::Frame;

use super::LinkError;
use super::bus::{BusLink, Timing};
use auv_core::presets::Preset;

/// The node, stepped by the frames sent to it.
pub struct NodeOnMemory {
    node: Node,
    inbox: VecDeque<Frame>,
    /// The board's own peripherals (on-board depth, leak), when simulated.
    peripherals: Option<BoardPeripherals>,
}

impl NodeOnMemory {
    /// The node with `preset`'s configuration, stepping every `period` seconds.
    ///
    /// # Errors
    /// [`LinkError::Setup`] when the period or the preset is refused.
    pub fn new(preset: Preset, period: f64) -> Result<Self, LinkError> {
        let micros = (period * 1e6).round();
        if !(1.0..=1e6).contains(&micros) {
            return Err(LinkError::Setup(format!("control period {period} s")));
        }
        // Within 1..=1e6 after the check above.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let config =
            NodeConfig::new(micros as u32).map_err(|e| LinkError::Setup(format!("node: {e}")))?;
        let node = Node::new(preset.config(), config)
            .map_err(|e| LinkError::Setup(format!("{} preset: {e}", preset.name())))?;
        Ok(Self {
            node,
            inbox: VecDeque::new(),
            peripherals: None,
        })
    }

    /// The node (its counters, its autopilot).
    pub const fn node(&self) -> &Node {
        &self.node
    }
}

impl Bus for NodeOnMemory {
    fn send(&mut self, frame: &Frame) -> Result<(), BusError> {
        let now = self.node.steps();
        if let Received::Sync { .. } = self.node.on_frame(frame.id(), frame.payload(), now) {
            match self.peripherals.as_mut() {
                Some(board) => self.node.step_with(now, board),
                None => self.node.step(now),
            };
            self.inbox
                .extend(std::iter::from_fn(|| self.node.pop_frame()));
        }
        Ok(())
    }

    fn receive(&mut self) -> Result<Frame, BusError> {
        self.inbox.pop_front().ok_or(BusError::WouldBlock)
    }
}

impl WaitBus for NodeOnMemory {
    /// Never sleeps: the node answered inside `send` or will not answer at all.
    fn wait(&mut self, _timeout: Option<Duration>) -> Result<bool, BusError> {
        Ok(!self.inbox.is_empty())
    }
}

/// The simulator's end of a lock-step link to the in-process node.
///
/// # Errors
/// As [`NodeOnMemory::new`] and [`BusLink::new`].
pub fn open(preset: Preset, period: f64) -> Result<BusLink<NodeOnMemory>, LinkError> {
    let bus = NodeOnMemory::new(preset, period)?;
    // No answer inside `send` is no answer at all: a short timeout is enough.
    let timeout = Duration::from_millis(10);
    BusLink::new(
        bus,
        "an in-memory bus (node in this process)".to_owned(),
        Timing::Lockstep,
        period,
        timeout,
    )
}

/// [`open`] with the board's own peripherals: the node reads its depth and leak detector
/// through the drivers from `board`'s simulated devices, and drives its fin servos onto
/// the board's PWM outputs when it has them.
///
/// # Errors
/// As [`open`]; [`LinkError::Setup`] for a leak debounce of 0.
pub fn open_onboard(
    preset: Preset,
    period: f64,
    board: &SimBoard,
) -> Result<BusLink<NodeOnMemory>, LinkError> {
    let mut bus = NodeOnMemory::new(preset, period)?;
    bus.peripherals = Some(
        board
            .peripherals()
            .map_err(|e| LinkError::Setup(format!("leak detector: {e:?}")))?,
    );
    let timeout = Duration::from_millis(10);
    let fins = if board.fins().is_some() {
        ", fins through PWM"
    } else {
        ""
    };
    BusLink::new(
        bus,
        format!("an in-memory bus (node in this process, MS5837 depth on its I2C{fins})"),
        Timing::Lockstep,
        period,
        timeout,
    )
}

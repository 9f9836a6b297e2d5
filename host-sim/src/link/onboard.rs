//! The node with simulated on-board peripherals: [`memory::open_onboard`]'s link together
//! with the plant's end of the board, which the runner sets every tick
//! ([`FlightComputer::board`]).

use auv_linux::devices::SimBoard;

use super::bus::BusLink;
use super::memory::{self, NodeOnMemory};
use super::{FinishReport, FlightComputer, LinkError, OperatorCommand};
use auv_core::presets::Preset;

/// The in-process node reading its own depth sensor and leak probe.
pub struct Onboard {
    link: BusLink<NodeOnMemory>,
    board: SimBoard,
}

impl Onboard {
    /// The node with `preset`, stepping every `period` s, on `board`.
    ///
    /// # Errors
    /// As [`memory::open_onboard`].
    pub fn open(preset: Preset, period: f64, board: SimBoard) -> Result<Self, LinkError> {
        Ok(Self {
            link: memory::open_onboard(preset, period, &board)?,
            board,
        })
    }
}

impl FlightComputer for Onboard {
    fn exchange(
        &mut self,
        tick: u32,
        sensor: Option<&protocol::SensorFrame>,
        operator: &[OperatorCommand],
    ) -> Result<protocol::ActuatorFrame, LinkError> {
        self.link.exchange(tick, sensor, operator)
    }

    fn status(&self) -> Option<protocol::Status> {
        self.link.status()
    }

    fn tap(&mut self, tap: super::tap::Tap) -> bool {
        self.link.tap(tap)
    }

    fn describe(&self) -> String {
        self.link.describe()
    }

    fn finish(&mut self) -> Result<Option<FinishReport>, LinkError> {
        self.link.finish()
    }

    fn board(&self) -> Option<&SimBoard> {
        Some(&self.board)
    }
}

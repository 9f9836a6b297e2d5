//! The simulator's side of the vehicle bus: one exchange with "the flight computer" per tick.
//!
//! The runner never calls the autopilot directly. It hands the flight computer the sensor
//! frame of tick k (or nothing, when the sensors produced no frame) together with the
//! operator's commands for that tick, and gets back the actuator frame answering tick k. The
//! currency is the `protocol` wire types, so the same runner drives the control core
//! in-process ([`InProcess`], the default) or the firmware node over a bus ([`BusLink`]:
//! SocketCAN in [`can`], the in-process node behind an in-memory bus in [`memory`]): the
//! log depends only on what crosses this trait, which is why all give bit-identical logs in
//! lock-step.

pub mod bus;
pub mod can;
pub mod in_process;
pub mod memory;
pub mod onboard;
pub mod qemu;
pub mod tap;

pub use bus::{BusLink, Timing};
pub use in_process::InProcess;

use std::fmt;

/// An operator (or scenario) command, delivered before the control step of its tick, in the
/// order given.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum OperatorCommand {
    /// New autopilot setpoint.
    Setpoint(protocol::Setpoint),
    /// Mode change request.
    Mode(protocol::ModeRequest),
    /// Direct surface/rpm command for Manual mode.
    Manual(protocol::ManualCommand),
}

impl fmt::Display for OperatorCommand {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Setpoint(s) => write!(
                f,
                "setpoint (heading {:.1}°, depth {:.2} m, speed {:.2} m/s)",
                s.heading.to_degrees(),
                s.depth,
                s.speed
            ),
            Self::Mode(m) => write!(f, "mode request {m:?}"),
            Self::Manual(m) => {
                let deg = |a: f32| (a.to_degrees() * 10.0).round() / 10.0;
                match m.demand {
                    protocol::ManualDemand::Surfaces(surfaces) => write!(
                        f,
                        "manual command (surfaces {:?}°, {:.0} rpm)",
                        surfaces.map(deg),
                        m.rpm
                    ),
                    protocol::ManualDemand::Axes(a) => write!(
                        f,
                        "manual command (aileron {}°, stern {}°, rudder {}°, {:.0} rpm)",
                        deg(a.roll),
                        deg(a.pitch),
                        deg(a.yaw),
                        m.rpm
                    ),
                }
            }
        }
    }
}

/// Why an exchange failed. Every variant ends the run: lock-step has no retries.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LinkError {
    /// The flight computer refused a setpoint or Manual command (in-process only: over a bus
    /// a refused command is silent). Refused mode requests are not errors: they show in the
    /// reported mode.
    #[error("tick {tick}: the flight computer refused the {command}: {reason}")]
    Refused {
        /// Tick of the exchange.
        tick: u32,
        /// What was refused.
        command: String,
        /// The firmware's reason.
        reason: String,
    },
    /// The actuator frame answers another tick than the one asked.
    #[error("tick {expected}: the actuator frame answers tick {got}")]
    TickMismatch {
        /// Tick of the sensor frame sent.
        expected: u32,
        /// Tick echoed.
        got: u32,
    },
    /// No answer within the link's timeout.
    #[error("tick {tick}: no actuator frame within {timeout_ms} ms")]
    Timeout {
        /// Tick of the exchange.
        tick: u32,
        /// The timeout.
        timeout_ms: u64,
    },
    /// Real time: the autopilot was not heard before the first tick.
    #[error("no Status frame from the autopilot within {waited_ms} ms: is it running on this bus?")]
    NotHeard {
        /// How long the link waited.
        waited_ms: u64,
    },
    /// The transport itself failed (socket error, peer gone, ...).
    #[error("link: {0}")]
    Transport(String),
    /// The flight computer could not be set up (e.g. its configuration was refused).
    #[error("cannot start the flight computer: {0}")]
    Setup(String),
}

/// The flight computer, seen from the bus.
pub trait FlightComputer {
    /// One lock-step exchange: deliver `operator` (in order), then the sensor frame of
    /// `tick` (`None`: no frame was produced this tick), and return the actuator frame
    /// answering `tick`.
    fn exchange(
        &mut self,
        tick: u32,
        sensor: Option<&protocol::SensorFrame>,
        operator: &[OperatorCommand],
    ) -> Result<protocol::ActuatorFrame, LinkError>;

    /// The latest status the flight computer reported (in lock-step: the one for the tick
    /// just exchanged), `None` before the first. `step_time_us` and `overruns` are wall-clock
    /// figures: the runner does not log them, so logs stay deterministic.
    fn status(&self) -> Option<protocol::Status>;

    /// A short description for the run header, e.g. "in-process (REMUS 100 preset)".
    fn describe(&self) -> String;

    /// Ends the run after the last exchange; what the flight computer reported about itself
    /// (an MCU image's step costs and memory), if it reports anything.
    ///
    /// # Errors
    /// The flight computer did not end cleanly (no report, a failed exit).
    fn finish(&mut self) -> Result<Option<FinishReport>, LinkError> {
        Ok(None)
    }

    /// The plant's end of the flight computer's simulated on-board devices (depth sensor,
    /// leak probe), when it reads its own: the runner sets them from the plant every tick.
    fn board(&self) -> Option<&auv_linux::devices::SimBoard> {
        None
    }

    /// Hands every frame this flight computer sends and receives from now on to `tap`;
    /// false when there is no bus to tap (the in-process core).
    fn tap(&mut self, _tap: tap::Tap) -> bool {
        false
    }
}

/// What a flight computer reported at the end of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct FinishReport {
    /// Lines for the run's printed summary.
    pub lines: Vec<String>,
    /// The same, as JSON (written beside the run's summary).
    pub json: serde_json::Value,
}

/// Which flight computer to talk to (the CLI's `--bus` chooses; in-process by default).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum Kind {
    /// The control core called directly in this process (no bus).
    #[default]
    InProcess,
    /// The firmware node in this process behind an in-memory bus: the whole bus path
    /// (encode, E2E, decode, sync) in lock-step, no second process ([`memory`]).
    Memory,
    /// The autopilot on a SocketCAN interface, another process ([`can`]).
    Can {
        /// Interface (`vcan0`, `can0`).
        iface: String,
        /// Lock-step or real time.
        timing: Timing,
        /// Lock-step: an exchange without an answer for this long is a fault.
        timeout: std::time::Duration,
        /// Real time: exchanges without an actuator frame before the autopilot counts as
        /// lost (`None`: 3, docs/faults.md row 13).
        loss_ticks: Option<u32>,
    },
    /// The MCU node image under QEMU `mps2-an386`, over a byte stream ([`qemu`]).
    Qemu(qemu::QemuOptions),
}

/// The flight computer for a scenario with simulated on-board devices (`[onboard]`): the
/// firmware node, in this process behind the in-memory bus, reading its depth sensor and
/// leak probe through the drivers ([`onboard::Onboard`]). The in-process core alone has no
/// peripherals, so `InProcess` and `Memory` both give this node; the other links run the
/// node elsewhere, where these simulated devices are not, and are refused.
///
/// # Errors
/// [`LinkError::Setup`] for another link, or as [`memory::open_onboard`].
pub fn open_onboard(
    kind: &Kind,
    preset: auv_core::presets::Preset,
    period: f64,
    spec: auv_linux::devices::BoardSpec,
) -> Result<Box<dyn FlightComputer>, LinkError> {
    match kind {
        Kind::InProcess | Kind::Memory => Ok(Box::new(onboard::Onboard::open(
            preset,
            period,
            auv_linux::devices::SimBoard::new(spec),
        )?)),
        _ => Err(LinkError::Setup(
            "simulated on-board devices ([onboard]) are flown by the node in this process only (the default link or --bus memory)".to_owned(),
        )),
    }
}

/// [`open`] with `config` in place of the preset's own configuration when given (a
/// scenario's heading design). Only the in-process flight computer takes one: the others
/// load their configuration by preset name, so a changed one is refused there.
pub fn open_configured(
    kind: &Kind,
    preset: auv_core::presets::Preset,
    config: Option<auv_core::Config>,
    period: f64,
) -> Result<Box<dyn FlightComputer>, LinkError> {
    match (kind, config) {
        (_, None) => open(kind, preset, period),
        (Kind::InProcess, Some(config)) => Ok(Box::new(InProcess::with_config(preset, config, period)?)),
        (_, Some(_)) => Err(LinkError::Setup(
            "a heading design is flown by the in-process flight computer only (the bus and MCU nodes take their configuration by preset name)".to_owned(),
        )),
    }
}

/// Opens the flight computer of `kind`, configured with `preset` and stepping at `period`.
pub fn open(
    kind: &Kind,
    preset: auv_core::presets::Preset,
    period: f64,
) -> Result<Box<dyn FlightComputer>, LinkError> {
    match kind {
        Kind::InProcess => Ok(Box::new(InProcess::new(preset, period)?)),
        Kind::Memory => Ok(Box::new(memory::open(preset, period)?)),
        Kind::Can {
            iface,
            timing,
            timeout,
            loss_ticks,
        } => {
            let link = can::open(iface, *timing, period, *timeout)?;
            Ok(Box::new(match loss_ticks {
                Some(ticks) => link.with_loss_ticks(*ticks),
                None => link,
            }))
        }
        Kind::Qemu(options) => Ok(Box::new(qemu::open(options, preset, period)?)),
    }
}

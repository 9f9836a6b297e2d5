//! The boot-time configuration: the simulator says what to fly, the node answers.
//!
//! Before any frame the simulator sends a `configure` packet (preset by name, control
//! period, timing); the node builds `auv_node::Node` from it exactly as the host build does
//! (`Preset::config`, `NodeConfig::new(period_us)`, whose dt is the period in f32) and answers
//! `ready`. Nothing about the vehicle or the rate is compiled in.

use auv_core::presets::Preset;
use auv_frame_stream::{ConfigStatus, Timing};
use auv_node::{Node, NodeConfig};

use crate::link::{ByteLink, Control, StreamBus};
use crate::realtime;

/// A configured node.
pub struct Booted {
    /// The node.
    pub node: Node,
    /// How it is to be stepped.
    pub pace: Pace,
}

/// How a configured node is stepped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pace {
    /// Once per sync frame of the simulator.
    Lockstep,
    /// Once per SysTick period of `reload + 1` ticks ([`realtime::reload`]).
    Realtime {
        /// SysTick's reload value for the control period.
        reload: u32,
    },
}

/// Why the node did not start.
#[derive(Clone, Copy, Debug, PartialEq, Eq, defmt::Format)]
pub enum BootError {
    /// The stream ended (or ended the run) before a configuration arrived.
    NoConfiguration,
    /// The configuration was refused (and the answer sent).
    Refused(ConfigStatus),
}

/// Waits for the simulator's configuration and answers it. Real time needs a link that can
/// be polled ([`ByteLink::POLLED`]: the UART, not semihosting) and a period the timer
/// reaches ([`realtime::reload`]); otherwise it is refused (`ConfigStatus::Timing`,
/// `ConfigStatus::Period`).
///
/// # Errors
/// [`BootError`] when no configuration came or it was refused.
pub fn configure<L: ByteLink>(bus: &mut StreamBus<L>) -> Result<Booted, BootError> {
    let config = loop {
        match bus.wait_control() {
            Some(Control::Configure(config)) => break config,
            Some(Control::EndOfRun) | None => return Err(BootError::NoConfiguration),
        }
    };
    defmt::info!(
        "configure: preset {=str}, period {=u32} us, {}",
        config.preset(),
        config.period_us,
        config.timing
    );
    let built = build(config.preset(), config.period_us, config.timing, L::POLLED);
    let status = built
        .as_ref()
        .err()
        .copied()
        .unwrap_or(ConfigStatus::Accepted);
    // An answer that cannot be sent changes nothing: the run fails at its first frame.
    let _ = bus.send_ready(status);
    built.map_err(BootError::Refused)
}

fn build(
    preset: &str,
    period_us: u32,
    timing: Timing,
    polled: bool,
) -> Result<Booted, ConfigStatus> {
    let preset = Preset::from_name(preset).ok_or(ConfigStatus::UnknownPreset)?;
    let pace = match timing {
        Timing::Lockstep => Pace::Lockstep,
        Timing::Realtime if !polled => return Err(ConfigStatus::Timing),
        Timing::Realtime => Pace::Realtime {
            reload: realtime::reload(period_us).ok_or(ConfigStatus::Period)?,
        },
    };
    // The node derives dt from the period as the host builds do (`NodeConfig::dt`), so the
    // two step with the same bits.
    let node_config = NodeConfig::new(period_us).map_err(|_| ConfigStatus::Period)?;
    let node = Node::new(preset.config(), node_config).map_err(|_| ConfigStatus::Refused)?;
    Ok(Booted { node, pace })
}

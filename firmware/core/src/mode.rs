//! Operating modes and the transitions between them.
//!
//! ```text
//!            ┌────────── Idle ◄──────────── ResetFaults (conditions gone)
//!   arm: valid stream,   │  ▲                      ▲
//!   no fault (+setpoint) ▼  │ Idle                 │
//!        Manual ◄──────► Autopilot ──► Surface ──► (surfaced: fins neutral, 0 rpm)
//!            │               │            ▲
//!            └── any fault ──┴────────────┴── Failsafe-action fault ──► Failsafe (latched)
//!                          depth envelope ──► Surface (latched)
//! ```
//!
//! Requests are checked by [`request`]; the faults force the mode through [`forced`] in every
//! step. Failsafe is left only by `ResetFaults` once no fault condition is present.

use crate::actuation::allocation::{MAX_SURFACES, VirtualDemand};
use crate::fault::{FaultAction, FaultFlags};
use crate::units::{Meters, MetersPerSecond, Radians, Rpm};

/// What the autopilot is doing.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Mode {
    /// Fins neutral, propeller stopped; waiting to be armed.
    #[default]
    Idle,
    /// Operator drives surfaces and rpm directly (still position/rate limited).
    Manual,
    /// Heading, depth and speed loops closed.
    Autopilot,
    /// A fault is latched: neutral fins, zero thrust, until an explicit reset.
    Failsafe,
    /// Abort: pitch up and drive to the surface with thrust.
    Surface,
}

impl Mode {
    /// True in the modes that drive the vehicle (Manual, Autopilot, Surface).
    pub const fn is_armed(self) -> bool {
        matches!(self, Self::Manual | Self::Autopilot | Self::Surface)
    }
}

/// Operator request (from the bus or the scenario).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum ModeRequest {
    /// Go to Idle.
    Idle,
    /// Go to Manual.
    Manual,
    /// Close the loops on the current [`Setpoint`].
    Autopilot,
    /// Abort to the surface.
    Surface,
    /// Clear latched faults (returns to Idle when no fault is still present).
    ResetFaults,
}

/// Autopilot setpoint.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Setpoint {
    /// Desired heading ψ (any value; wrapped internally).
    pub heading: Radians,
    /// Desired depth, positive down.
    pub depth: Meters,
    /// Desired surge speed through the water.
    pub speed: MetersPerSecond,
}

/// What a Manual command asks of the surfaces.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum ManualDemand {
    /// Per-surface angles, each within its Δ (zero on a surface the tail lacks).
    Surfaces([Radians; MAX_SURFACES]),
    /// A virtual demand, allocated to the tail without propeller-torque compensation (in
    /// Manual the operator owns roll); refused when the tail cannot give it unsaturated.
    Virtual(VirtualDemand),
}

impl Default for ManualDemand {
    fn default() -> Self {
        Self::Surfaces([Radians::ZERO; MAX_SURFACES])
    }
}

/// Direct surface and rpm command in Manual mode.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct ManualCommand {
    /// The surfaces (limited in position and rate like every command).
    pub demand: ManualDemand,
    /// Propeller rpm (limited in range and rate).
    pub rpm: Rpm,
}

/// Why a command was refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[non_exhaustive]
pub enum CommandError {
    /// A value was NaN or ±Inf.
    NonFinite,
    /// A value was outside its configured range.
    OutOfRange,
    /// Not allowed now (e.g. arming before the sensor stream is valid, or a fault latched).
    NotAllowed,
}

impl core::fmt::Display for CommandError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::NonFinite => f.write_str("a value is not finite"),
            Self::OutOfRange => f.write_str("a value is outside its configured range"),
            Self::NotAllowed => f.write_str(
                "not allowed now (arming needs a valid sensor stream and no latched fault)",
            ),
        }
    }
}

impl core::error::Error for CommandError {}

/// What a mode request is judged by.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ModeContext {
    /// Latched faults.
    pub faults: FaultFlags,
    /// Fault conditions present now.
    pub present: FaultFlags,
    /// The sensor stream has been valid long enough to arm.
    pub stream_valid: bool,
    /// A setpoint has been accepted.
    pub has_setpoint: bool,
}

/// The outcome of a request: the new mode and the faults left latched.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Transition {
    /// Mode after the request.
    pub mode: Mode,
    /// Latched faults after the request.
    pub faults: FaultFlags,
}

/// Judges `request` in `mode`. Arming (Manual, Autopilot) needs a valid stream and no latched
/// fault, Autopilot also a setpoint; Surface needs a valid stream and no Failsafe-action
/// fault; Idle is refused while a fault is latched; `ResetFaults` keeps the faults whose
/// condition is still present and, if none is, returns to Idle (from Failsafe or a
/// fault-forced Surface; other modes are kept).
pub fn request(
    mode: Mode,
    request: ModeRequest,
    context: &ModeContext,
) -> Result<Transition, CommandError> {
    let faults = context.faults;
    let ok = |mode| Ok(Transition { mode, faults });
    match request {
        ModeRequest::Idle if faults.is_empty() => ok(Mode::Idle),
        ModeRequest::Manual if faults.is_empty() && context.stream_valid => ok(Mode::Manual),
        ModeRequest::Autopilot
            if faults.is_empty() && context.stream_valid && context.has_setpoint =>
        {
            ok(Mode::Autopilot)
        }
        ModeRequest::Surface
            if context.stream_valid && faults.action() != FaultAction::Failsafe =>
        {
            ok(Mode::Surface)
        }
        ModeRequest::ResetFaults => {
            let remaining = faults.intersection(context.present);
            if !remaining.is_empty() {
                return Err(CommandError::NotAllowed);
            }
            let mode = if faults.is_empty() { mode } else { Mode::Idle };
            Ok(Transition {
                mode,
                faults: remaining,
            })
        }
        _ => Err(CommandError::NotAllowed),
    }
}

/// The mode the latched faults force: Failsafe for any Failsafe-action fault, Surface for a
/// Surface-action fault (unless already in Failsafe), else `mode` unchanged.
pub const fn forced(mode: Mode, faults: FaultFlags) -> Mode {
    match faults.action() {
        FaultAction::Failsafe => Mode::Failsafe,
        FaultAction::Surface if !matches!(mode, Mode::Failsafe) => Mode::Surface,
        _ => mode,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn context(faults: FaultFlags, present: FaultFlags, stream_valid: bool) -> ModeContext {
        ModeContext {
            faults,
            present,
            stream_valid,
            has_setpoint: true,
        }
    }

    #[test]
    fn arming_needs_a_valid_stream_and_no_fault() {
        let invalid = context(FaultFlags::NONE, FaultFlags::NONE, false);
        assert_eq!(
            request(Mode::Idle, ModeRequest::Autopilot, &invalid),
            Err(CommandError::NotAllowed)
        );
        assert_eq!(
            request(Mode::Idle, ModeRequest::Manual, &invalid),
            Err(CommandError::NotAllowed)
        );
        let faulted = context(FaultFlags::SENSOR_FROZEN, FaultFlags::NONE, true);
        assert!(request(Mode::Idle, ModeRequest::Autopilot, &faulted).is_err());
        let no_setpoint = ModeContext {
            has_setpoint: false,
            ..context(FaultFlags::NONE, FaultFlags::NONE, true)
        };
        assert!(request(Mode::Idle, ModeRequest::Autopilot, &no_setpoint).is_err());
        let good = context(FaultFlags::NONE, FaultFlags::NONE, true);
        assert_eq!(
            request(Mode::Idle, ModeRequest::Autopilot, &good).map(|t| t.mode),
            Ok(Mode::Autopilot)
        );
    }

    #[test]
    fn reset_clears_only_faults_whose_condition_is_gone() {
        let still_stale = context(FaultFlags::SENSOR_STALE, FaultFlags::SENSOR_STALE, false);
        assert_eq!(
            request(Mode::Failsafe, ModeRequest::ResetFaults, &still_stale),
            Err(CommandError::NotAllowed)
        );
        let gone = context(FaultFlags::SENSOR_STALE, FaultFlags::NONE, true);
        let t = request(Mode::Failsafe, ModeRequest::ResetFaults, &gone);
        assert_eq!(
            t,
            Ok(Transition {
                mode: Mode::Idle,
                faults: FaultFlags::NONE
            })
        );
    }

    #[test]
    fn failsafe_wins_over_surface_and_is_not_left_by_idle() {
        let both = FaultFlags::DEPTH_ENVELOPE | FaultFlags::SENSOR_STALE;
        assert_eq!(forced(Mode::Autopilot, both), Mode::Failsafe);
        let deep = FaultFlags::DEPTH_ENVELOPE;
        assert_eq!(forced(Mode::Autopilot, deep), Mode::Surface);
        assert_eq!(forced(Mode::Failsafe, deep), Mode::Failsafe);
        let c = context(FaultFlags::SENSOR_STALE, FaultFlags::NONE, true);
        assert!(request(Mode::Failsafe, ModeRequest::Idle, &c).is_err());
        assert!(request(Mode::Failsafe, ModeRequest::Surface, &c).is_err());
    }

    #[test]
    fn disarming_to_idle_is_accepted_from_any_mode_when_no_fault_is_latched() {
        let clear = context(FaultFlags::NONE, FaultFlags::NONE, false);
        for mode in [Mode::Idle, Mode::Manual, Mode::Autopilot, Mode::Surface] {
            assert_eq!(
                request(mode, ModeRequest::Idle, &clear),
                Ok(Transition {
                    mode: Mode::Idle,
                    faults: FaultFlags::NONE
                })
            );
        }
    }

    #[test]
    fn surface_is_accepted_with_a_valid_stream_unless_a_failsafe_fault_is_latched() {
        for faults in [
            FaultFlags::NONE,
            FaultFlags::DEPTH_ENVELOPE,
            FaultFlags::LEAK | FaultFlags::OPERATOR_LINK,
        ] {
            let c = context(faults, faults, true);
            assert_eq!(
                request(Mode::Autopilot, ModeRequest::Surface, &c),
                Ok(Transition {
                    mode: Mode::Surface,
                    faults
                })
            );
        }
        let no_stream = context(FaultFlags::NONE, FaultFlags::NONE, false);
        assert!(request(Mode::Autopilot, ModeRequest::Surface, &no_stream).is_err());
    }

    #[test]
    fn every_command_error_says_what_was_wrong() {
        use core::fmt::Write;
        struct Text([u8; 128], usize);
        impl Write for Text {
            fn write_str(&mut self, s: &str) -> core::fmt::Result {
                let end = self.1 + s.len();
                self.0
                    .get_mut(self.1..end)
                    .ok_or(core::fmt::Error)?
                    .copy_from_slice(s.as_bytes());
                self.1 = end;
                Ok(())
            }
        }
        for (error, words) in [
            (CommandError::NonFinite, "not finite"),
            (CommandError::OutOfRange, "outside its configured range"),
            (
                CommandError::NotAllowed,
                "arming needs a valid sensor stream",
            ),
        ] {
            let mut text = Text([0; 128], 0);
            write!(text, "{error}").unwrap();
            let text = core::str::from_utf8(&text.0[..text.1]).unwrap();
            assert!(text.contains(words), "{error:?}: {text:?}");
        }
    }
}

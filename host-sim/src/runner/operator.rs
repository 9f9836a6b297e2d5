//! The operator: arms the flight computer, then flies the manoeuvre.
//!
//! Arming is the same for every manoeuvre: from the first tick the preset allows, the
//! operator asks for Manual (surfaces at zero) or, for the closed-loop kinds, sends the
//! initial setpoint and asks for Autopilot, every tick until the status reports the mode.
//! From the manoeuvre's start on, each kind's own logic ([`crate::manoeuvre`]) decides.
//! Manoeuvres that react to the vehicle (zig-zag, spiral, hard-over) decide from the
//! **sensor frame** the flight computer also receives (the measured heading and yaw rate,
//! f32 as sent), as a trials engineer with the vehicle's own compass would; a tick without a
//! frame leaves the decision for the next. All open-loop surfaces go to the firmware as a
//! Manual command, a rudder demand in the virtual axes: the firmware's own allocation turns
//! it into fin angles for its tail, so the firmware path (allocation, limits, slew) is
//! exercised on every run.

use crate::link::OperatorCommand;
use crate::manoeuvre::{Manoeuvre, Orders, Pilot, Surfaces};
use crate::record::{Mark, MarkKind};
use crate::scenario::Scenario;

/// Ticks the operator keeps asking to arm before the run fails.
pub const ARM_ATTEMPTS: u32 = 100;

/// Why the operator gave up.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OperatorError {
    /// The flight computer never reported the armed mode.
    #[error(
        "the flight computer did not enter {wanted:?} within {ARM_ATTEMPTS} ticks (mode {got:?}, faults {faults:#06x})"
    )]
    NotArmed {
        /// Mode asked for.
        wanted: protocol::Mode,
        /// Mode reported.
        got: protocol::Mode,
        /// Latched faults reported.
        faults: u16,
    },
}

// The wire is f32 by definition.
#[allow(clippy::cast_possible_truncation)]
fn f32_of(v: f64) -> f32 {
    v as f32
}

/// The operator of one run.
#[derive(Clone, Debug)]
pub struct Operator {
    manoeuvre: Manoeuvre,
    period: f64,
    start_tick: u32,
    arm_tick: u32,
    armed: bool,
    arm_mode: protocol::Mode,
    rpm: f32,
    setpoint: protocol::Setpoint,
    pilot: Pilot,
    /// Ticks the last new setpoint is still to be sent again ([`SETPOINT_REPEATS`]).
    resend: u8,
}

/// A new setpoint goes out on this many more ticks after the first: a setpoint is sent on
/// change only, and one lost frame (1 % loss on a bus) would otherwise leave the vehicle on
/// the old one for the rest of the run. The core stores a repeated setpoint unchanged.
const SETPOINT_REPEATS: u8 = 2;

impl Operator {
    /// The operator of `scenario`, arming at the first tick the preset allows.
    pub fn new(scenario: &Scenario) -> Result<Self, OperatorError> {
        let config = scenario.preset.config();
        let init = &scenario.initial;
        let closed = scenario.manoeuvre.closed_loop();
        Ok(Self {
            manoeuvre: scenario.manoeuvre.clone(),
            period: scenario.period,
            start_tick: scenario.tick_at(scenario.manoeuvre.start()),
            arm_tick: u32::from(config.failsafe.arm_valid_ticks),
            armed: false,
            arm_mode: if closed {
                protocol::Mode::Autopilot
            } else {
                protocol::Mode::Manual
            },
            rpm: f32_of(scenario.manual_rpm),
            setpoint: protocol::Setpoint {
                heading: f32_of(init.heading),
                depth: f32_of(init.depth),
                speed: f32_of(init.speed),
            },
            pilot: Pilot::Waiting,
            resend: 0,
        })
    }

    /// Commands for `tick`, appended to `out`; marks appended to `marks`.
    pub fn commands(
        &mut self,
        tick: u32,
        frame: Option<&protocol::SensorFrame>,
        out: &mut Vec<OperatorCommand>,
        marks: &mut Vec<Mark>,
    ) {
        if !self.armed && tick >= self.arm_tick {
            if self.arm_mode == protocol::Mode::Autopilot {
                out.push(OperatorCommand::Setpoint(self.setpoint));
                out.push(OperatorCommand::Mode(protocol::ModeRequest::Autopilot));
            } else {
                out.push(OperatorCommand::Manual(protocol::ManualCommand {
                    demand: Surfaces::default(),
                    rpm: self.rpm,
                }));
                out.push(OperatorCommand::Mode(protocol::ModeRequest::Manual));
            }
        }
        if self.pilot == Pilot::Waiting && tick < self.start_tick {
            return;
        }
        let before = out.len();
        let mut orders = Orders {
            tick,
            period: self.period,
            rpm: self.rpm,
            setpoint: &mut self.setpoint,
            commands: out,
            marks,
        };
        self.manoeuvre.fly(&mut self.pilot, frame, &mut orders);
        let sent = out.get(before..).is_some_and(|new| {
            new.iter()
                .any(|c| matches!(c, OperatorCommand::Setpoint(_)))
        });
        if sent {
            self.resend = SETPOINT_REPEATS;
        } else if self.resend > 0 {
            self.resend -= 1;
            out.push(OperatorCommand::Setpoint(self.setpoint));
        }
    }

    /// Reads the status after the exchange of `tick`: marks arming, fails if arming takes
    /// too long.
    pub fn observe(
        &mut self,
        tick: u32,
        status: Option<&protocol::Status>,
        marks: &mut Vec<Mark>,
    ) -> Result<(), OperatorError> {
        if self.armed || tick < self.arm_tick {
            return Ok(());
        }
        let (mode, faults) = status.map_or((protocol::Mode::Idle, 0), |s| (s.mode, s.faults));
        if mode == self.arm_mode {
            self.armed = true;
            marks.push(Mark {
                tick,
                time: f64::from(tick) * self.period,
                kind: MarkKind::Armed,
            });
            return Ok(());
        }
        if tick - self.arm_tick >= ARM_ATTEMPTS {
            return Err(OperatorError::NotArmed {
                wanted: self.arm_mode,
                got: mode,
                faults,
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn setpoints(commands: &[OperatorCommand]) -> Vec<f32> {
        commands
            .iter()
            .filter_map(|c| match c {
                OperatorCommand::Setpoint(s) => Some(s.heading),
                _ => None,
            })
            .collect()
    }

    #[test]
    fn a_new_setpoint_goes_out_on_three_ticks_in_a_row_and_then_stops() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("scenarios")
            .join("remus_heading_step.toml");
        let scenario = Scenario::from_file(&path).unwrap();
        let mut operator = Operator::new(&scenario).unwrap();
        let step = operator.start_tick;
        let mut marks = Vec::new();
        let mut sent = Vec::new();
        for tick in step - 5..step + 10 {
            let mut out = Vec::new();
            operator.commands(tick, None, &mut out, &mut marks);
            // Armed long before the step (the arming commands are not looked at here).
            operator.armed = true;
            sent.push((tick, setpoints(&out)));
        }
        let with_setpoint: Vec<u32> = sent
            .iter()
            .filter(|(tick, s)| *tick >= step - 1 && !s.is_empty())
            .map(|(tick, _)| *tick)
            .collect();
        assert_eq!(with_setpoint, vec![step, step + 1, step + 2], "{sent:?}");
        let headings: Vec<f32> = sent.iter().flat_map(|(_, s)| s.clone()).collect();
        let target = headings.last().copied().unwrap();
        assert!((target - 45_f32.to_radians()).abs() < 1e-6, "{headings:?}");
    }
}

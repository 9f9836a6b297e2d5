//! What the runner records every tick, and the operator's marks.

use crate::vehicle::MAX_SURFACES;

/// One control tick: the plant's true state at the tick (before the step), what the sensors
/// sent, what the flight computer commanded, and its mode.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Record {
    /// Control tick.
    pub tick: u32,
    /// Time, s.
    pub time: f64,
    /// NED position (north, east, depth), m.
    pub position: [f64; 3],
    /// Roll, pitch, heading, rad.
    pub euler: [f64; 3],
    /// Body velocity over ground (u, v, w, p, q, r).
    pub velocity: [f64; 6],
    /// Body velocity through the water (u, v, w), m/s.
    pub relative: [f64; 3],
    /// Actual surface angles, rad.
    pub surfaces: [f64; MAX_SURFACES],
    /// Actual shaft speed, rpm.
    pub rpm: f64,
    /// The sensor frame sent this tick (`None`: no frame).
    pub sensor: Option<protocol::SensorFrame>,
    /// The actuator frame received.
    pub command: protocol::ActuatorFrame,
    /// The surface commands the plant's servos read from the autopilot's PWM outputs
    /// (`[onboard] fins = "pwm"`), rad, in place of the frame's; `None`: from the frame.
    /// Not written to the CSV log (the frame's commands are).
    pub pwm_surfaces: Option<[f64; MAX_SURFACES]>,
    /// Virtual (δa, δs, δr) of the commanded surfaces (the preset's allocator, inverse map), rad.
    pub virtual_command: [f32; 3],
    /// The setpoint the operator last sent, if any.
    pub setpoint: Option<protocol::Setpoint>,
    /// Mode reported after this tick.
    pub mode: protocol::Mode,
    /// Latched fault bits reported after this tick.
    pub faults: u16,
}

impl Record {
    /// Horizontal speed through the water, m/s.
    pub fn speed(&self) -> f64 {
        self.relative[0].hypot(self.relative[1])
    }
}

/// Something the operator did, for the analysis (zig-zag executes, spiral steps, ...).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mark {
    /// Tick it happened at.
    pub tick: u32,
    /// Time, s.
    pub time: f64,
    /// What.
    pub kind: MarkKind,
}

/// Kinds of [`Mark`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MarkKind {
    /// The flight computer reported the armed mode.
    Armed,
    /// The manoeuvre started (first rudder, new setpoint).
    Start {
        /// Virtual rudder ordered, rad; `None` where no rudder is ordered (a setpoint, or
        /// per-surface angles).
        rudder: Option<f64>,
    },
    /// Rudder reversed (zig-zag, hard-over): the new virtual rudder ordered, rad.
    Execute {
        /// Virtual rudder ordered, rad.
        rudder: f64,
    },
    /// Spiral: the step with `rudder` ended with `yaw_rate` (windowed mean of the measured
    /// yaw rate), steady or not.
    SpiralStep {
        /// Virtual rudder, rad.
        rudder: f64,
        /// Mean measured yaw rate over the last window, rad/s.
        yaw_rate: f64,
        /// True if it met the steadiness tolerance before the maximum hold.
        steady: bool,
    },
}

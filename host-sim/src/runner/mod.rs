//! The lock-step runner: sensors → flight computer → plant, one exchange per control tick.
//!
//! Per tick k (time k·T): the sensors sample the plant → sensor frame k (f64 → f32 once, in
//! [`frame`]) → the operator's commands for k (scenario events first, then the manoeuvre's
//! [`operator`]) → [`FlightComputer::exchange`] → actuator frame k (its echoed tick is
//! checked; with PWM fins, `[onboard] fins = "pwm"`, the surface commands are read from
//! the board's PWM outputs instead, `board`) → the scenario's actuator faults due at k jam
//! their actuators → the plant integrates `substeps` steps with those surfaces and that rpm. The
//! record of tick k holds the true state at k·T, before the step. Nothing here reads a clock
//! (except the optional per-phase profile, which is never logged), so the same scenario gives
//! the same records bit for bit whatever the link.

mod board;
pub mod frame;
pub mod operator;
pub mod store;

pub use crate::record::{Mark, MarkKind, Record};
pub use operator::{Operator, OperatorError};

use crate::link::{FlightComputer, LinkError, OperatorCommand};
use crate::plant::{ActuatorCommand, Plant, PlantError};
use crate::scenario::Scenario;
use crate::sensors::Sensors;
use frame::FrameBuilder;
use std::time::{Duration, Instant};

/// Why a run stopped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RunError {
    /// The plant could not be built or diverged.
    #[error(transparent)]
    Plant(#[from] PlantError),
    /// The exchange with the flight computer failed.
    #[error(transparent)]
    Link(#[from] LinkError),
    /// The operator gave up (e.g. could not arm).
    #[error(transparent)]
    Operator(#[from] OperatorError),
    /// The observer asked to stop ([`Observer::stopped`]: SIGINT) before `tick` was run.
    #[error("interrupted before tick {tick}")]
    Interrupted {
        /// The first tick not run (the records of ticks before it were made).
        tick: u32,
    },
}

/// Wall time per phase of the loop (benchmarks only; never in the log).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PhaseTimes {
    /// Sensor sampling and the frame.
    pub sensors: Duration,
    /// Operator logic and the exchange with the flight computer (the firmware step).
    pub flight_computer: Duration,
    /// Plant integration.
    pub plant: Duration,
    /// Building the record.
    pub record: Duration,
}

/// Run options.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RunOptions {
    /// Measure wall time per phase ([`RunOutput::profile`]).
    pub profile: bool,
    /// Records kept in memory at most ([`store::Records`]; `None`:
    /// [`store::DEFAULT_LIMIT`]). The observer sees every record whatever this is.
    pub max_records: Option<usize>,
}

/// What a run produced.
#[derive(Clone, Debug, Default)]
pub struct RunOutput {
    /// One record per tick, or, for a run longer than [`RunOptions::max_records`] ticks,
    /// every [`RunOutput::stride`]-th and the last ([`store::Records`]).
    pub records: Vec<Record>,
    /// Ticks between two of [`RunOutput::records`] (1: every tick; 0 only in a default).
    pub stride: u32,
    /// The operator's marks.
    pub marks: Vec<Mark>,
    /// Which flight computer flew it.
    pub link: String,
    /// Per-phase wall times, if asked for.
    pub profile: Option<PhaseTimes>,
}

fn elapsed(clock: &mut Option<Instant>, into: &mut Duration) {
    if let Some(t) = clock {
        let now = Instant::now();
        *into += now - *t;
        *t = now;
    }
}

// Plant values go to the f32 wire as commands; the reverse widens losslessly.
fn widen(v: f32) -> f64 {
    f64::from(v)
}

/// Watches a run as it goes.
pub trait Observer {
    /// Called with every record as soon as it is made (e.g. to stream the log).
    fn record(&mut self, _record: &Record) {}
    /// Called every 1000 ticks and at the end with the ticks done.
    fn progress(&mut self, _ticks: u32) {}
    /// Asked before every tick: true ends the run with [`RunError::Interrupted`] (the
    /// records already made were all given to [`Observer::record`]).
    fn stopped(&mut self) -> bool {
        false
    }
}

struct Progress<'a>(&'a mut dyn FnMut(u32));

impl Observer for Progress<'_> {
    fn progress(&mut self, ticks: u32) {
        (self.0)(ticks);
    }
}

/// Runs `scenario` against `computer`; `progress(ticks)` is called every 1000 ticks.
pub fn run(
    scenario: &Scenario,
    computer: &mut dyn FlightComputer,
    options: RunOptions,
    progress: &mut dyn FnMut(u32),
) -> Result<RunOutput, RunError> {
    run_observed(scenario, computer, options, &mut Progress(progress))
}

/// [`run`], with an [`Observer`] that sees every record as it is made.
pub fn run_observed(
    scenario: &Scenario,
    computer: &mut dyn FlightComputer,
    options: RunOptions,
    observer: &mut dyn Observer,
) -> Result<RunOutput, RunError> {
    let mut plant = Plant::with_options(
        &scenario.vehicle,
        scenario.environment.clone(),
        scenario.initial.state,
        scenario.plant_options,
    )?;
    let mut sensors = Sensors::new(scenario.sensors, scenario.period);
    let mut frames = FrameBuilder::new();
    let mut operator = Operator::new(scenario)?;
    let mut out = RunOutput {
        link: computer.describe(),
        ..RunOutput::default()
    };
    let mut records = store::Records::new(
        scenario.ticks,
        options.max_records.unwrap_or(store::DEFAULT_LIMIT),
    );
    let mut times = PhaseTimes::default();
    let mut clock = options.profile.then(Instant::now);
    let mut commands: Vec<OperatorCommand> = Vec::with_capacity(8);
    let mut events = scenario.events.iter().peekable();
    let mut actuator_faults = scenario.actuator_faults.iter().peekable();
    let mut setpoint = None;
    let mut pwm_held = [0.0; crate::vehicle::MAX_SURFACES];
    for tick in 0..scenario.ticks {
        if observer.stopped() {
            return Err(RunError::Interrupted { tick });
        }
        let reading = sensors.sample(&plant);
        let sensor = frames.frame(tick, &reading);
        elapsed(&mut clock, &mut times.sensors);

        commands.clear();
        while let Some(e) = events.next_if(|e| e.tick <= tick) {
            commands.extend_from_slice(&e.commands);
        }
        operator.commands(tick, sensor.as_ref(), &mut commands, &mut out.marks);
        for c in &commands {
            if let OperatorCommand::Setpoint(s) = c {
                setpoint = Some(*s);
            }
        }
        if let Some(board) = computer.board() {
            board::set(board, scenario, tick, &plant)?;
        }
        let command = computer.exchange(tick, sensor.as_ref(), &commands)?;
        if command.tick != tick {
            return Err(LinkError::TickMismatch {
                expected: tick,
                got: command.tick,
            }
            .into());
        }
        let pwm_surfaces = computer
            .board()
            .and_then(|b| b.fins())
            .map(|fins| board::pwm_surfaces(fins, &mut pwm_held));
        let status = computer.status();
        operator.observe(tick, status.as_ref(), &mut out.marks)?;
        elapsed(&mut clock, &mut times.flight_computer);

        let s = plant.state();
        let record = Record {
            tick,
            time: scenario.time(tick),
            position: s.position.into(),
            euler: [s.euler.roll, s.euler.pitch, s.euler.heading],
            velocity: s.velocity.into(),
            relative: [
                s.relative_velocity[0],
                s.relative_velocity[1],
                s.relative_velocity[2],
            ],
            surfaces: s.surfaces,
            rpm: s.rpm,
            sensor,
            command,
            pwm_surfaces,
            virtual_command: [
                command.achieved.roll,
                command.achieved.pitch,
                command.achieved.yaw,
            ],
            setpoint,
            mode: status.map_or(protocol::Mode::Idle, |s| s.mode),
            faults: status.map_or(0, |s| s.faults),
        };
        observer.record(&record);
        records.push(record, tick + 1 == scenario.ticks);
        elapsed(&mut clock, &mut times.record);

        let actuators = ActuatorCommand {
            surfaces: pwm_surfaces.unwrap_or_else(|| command.surfaces.map(widen)),
            rpm: widen(command.rpm),
        };
        while let Some(fault) = actuator_faults.next_if(|f| f.tick <= tick) {
            // Checked against the tail when the scenario was loaded.
            let _ = plant.jam(fault.jam);
        }
        for _ in 0..scenario.substeps {
            plant.step(&actuators, scenario.plant_step)?;
        }
        elapsed(&mut clock, &mut times.plant);
        if tick % 1000 == 999 {
            observer.progress(tick + 1);
        }
    }
    observer.progress(scenario.ticks);
    out.stride = records.stride();
    out.records = records.into_vec();
    out.profile = options.profile.then_some(times);
    Ok(out)
}

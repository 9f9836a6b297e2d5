//! One fixed-step autopilot: the `step(inputs, dt) -> outputs` of the firmware.
//!
//! Order inside [`Autopilot::step`]:
//!
//! 1. `dt` is validated (`BAD_TIMESTEP` otherwise: Failsafe, nothing integrates);
//! 2. [`FaultMonitor::observe`] validates the navigation sample (a bad one is dropped and
//!    raises its fault) and runs the stream/frozen/envelope detectors, and
//!    [`ActuatorMonitor::observe`] compares the measured surfaces and rpm with the last
//!    command; faults are latched and may force the mode ([`crate::mode::forced`]);
//! 3. the [`Estimator`] takes in the accepted sample (every mode; restarted from the sample
//!    when the vehicle is armed): the loops see its [`NavEstimate`], never the raw sample;
//! 4. the mode's command: neutral (Idle, Failsafe, surfaced), the operator's surfaces and rpm
//!    (Manual), or the loops (Autopilot: heading + depth + speed + roll; Surface: heading
//!    hold, pitch-up command, surface speed, then neutral and 0 rpm once at
//!    `surfaced_depth`); on a tick without a valid sample the armed modes hold their last
//!    command and no loop state changes;
//! 5. thrust → rpm by the [`PropellerInverter`] (or the mode's rpm), limited in range and
//!    rate by its shaft limiter, then [`Allocator::allocate`] with that command's propeller
//!    torque;
//! 6. every surface through its [`SlewLimiter`]: the limited angles are the outputs.

use crate::actuation::allocation::{Allocator, Axis, MAX_SURFACES, VirtualDemand};
use crate::actuation::propeller::{PropellerCommand, PropellerInverter, Quadrant};
use crate::actuation::slew::SlewLimiter;
use crate::config::{Config, ConfigError};
use crate::control::depth::{DepthController, DepthState, PitchState};
use crate::control::heading::{HeadingController, HeadingGains};
use crate::control::roll::roll_demand;
use crate::control::speed::{Delivery, SpeedController};
use crate::estimator::{Estimator, NavEstimate};
use crate::fault::{ActuatorMonitor, Commanded, FaultFlags, FaultMonitor};
use crate::mode::{self, Mode, Setpoint};
use crate::sample::Inputs;
use crate::units::{Meters, MetersPerSecond, Newtons, Radians, Rpm, Seconds};

pub use crate::mode::CommandError;
pub use limits::VirtualLimits;

mod commands;
mod limits;

/// Outputs of one step: what goes on the bus, plus telemetry.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Outputs {
    /// Surface angles after allocation and position/rate limiting: the command.
    pub surfaces: [Radians; MAX_SURFACES],
    /// Propeller rpm after range and rate limiting: the command.
    pub rpm: Rpm,
    /// Mode after this step.
    pub mode: Mode,
    /// Latched faults.
    pub faults: FaultFlags,
    /// Virtual demand requested by the loops.
    pub demand: VirtualDemand,
    /// Virtual demand the limited surfaces produce.
    pub achieved: VirtualDemand,
    /// Thrust demanded by the speed loop.
    pub thrust: Newtons,
    /// Pitch command from the depth loop.
    pub pitch_command: Radians,
    /// Heading reference after the turn-rate limit.
    pub heading_reference: Radians,
}

/// What one mode asks for in one tick, before allocation and limits.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Command {
    /// Surface targets (before slew limiting).
    targets: [Radians; MAX_SURFACES],
    /// The propeller command.
    propeller: PropellerCommand,
    /// The loops' virtual demand (or the Manual surfaces' equivalent).
    demand: VirtualDemand,
    /// Thrust demand.
    thrust: Newtons,
    /// Pitch command.
    pitch_command: Radians,
    /// Heading reference.
    heading_reference: Radians,
}

/// An accepted Manual command, resolved to per-surface angles.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct ManualTarget {
    /// Surface targets (before slew limiting).
    surfaces: [Radians; MAX_SURFACES],
    /// Propeller rpm target.
    rpm: Rpm,
}

/// The autopilot: configuration plus all loop state.
#[derive(Clone, Debug)]
pub struct Autopilot {
    config: Config,
    allocator: Allocator,
    limits: VirtualLimits,
    mode: Mode,
    /// The mode whose loops were last engaged (loop state is reset on a change).
    engaged: Mode,
    faults: FaultFlags,
    bad_timestep: bool,
    monitor: FaultMonitor,
    actuators: ActuatorMonitor,
    estimator: Estimator,
    setpoint: Option<Setpoint>,
    manual: ManualTarget,
    heading: HeadingController,
    depth: DepthController,
    speed: SpeedController,
    propeller: PropellerInverter,
    slew: [SlewLimiter; MAX_SURFACES],
    last: Command,
    surface_heading: Radians,
    /// Surface mode reached `surfaced_depth` (latched until the mode changes, so waves
    /// around that depth do not restart the propeller).
    surfaced: bool,
    gains: HeadingGains,
}

impl Autopilot {
    /// Validates `config` and starts in Idle.
    pub fn new(config: Config) -> Result<Self, ConfigError> {
        config.validate()?;
        let allocator = Allocator::new(&config.vehicle.tail).map_err(ConfigError::Tail)?;
        let limits = VirtualLimits::probe(&allocator);
        let fitted = core::array::from_fn(|index| config.vehicle.tail.limits(index).is_some());
        Ok(Self {
            config,
            allocator,
            limits,
            mode: Mode::Idle,
            engaged: Mode::Idle,
            faults: FaultFlags::NONE,
            bad_timestep: false,
            monitor: FaultMonitor::new(),
            actuators: ActuatorMonitor::new(fitted),
            estimator: Estimator::new(),
            setpoint: None,
            manual: ManualTarget::default(),
            heading: HeadingController::new(),
            depth: DepthController::new(),
            speed: SpeedController::new(),
            propeller: PropellerInverter::new(),
            slew: [SlewLimiter::new(Radians::ZERO); MAX_SURFACES],
            last: Command::default(),
            surface_heading: Radians::ZERO,
            surfaced: false,
            gains: HeadingGains::default(),
        })
    }

    /// The validated configuration.
    pub const fn config(&self) -> &Config {
        &self.config
    }

    /// Replaces the configuration (a parameter change, [`crate::params::apply`]), keeping
    /// mode, faults and loop state: the loops read their parameters afresh each step.
    ///
    /// # Errors
    /// [`ConfigError`] when `config` fails [`Config::validate`], or when it changes the tail
    /// (fin limits and rates) while armed: the allocation is rebuilt only when disarmed. The
    /// configuration in effect is unchanged then.
    pub fn reconfigure(&mut self, config: Config) -> Result<(), ConfigError> {
        config.validate()?;
        if config.vehicle.tail != self.config.vehicle.tail {
            if self.mode.is_armed() {
                return Err(ConfigError::OutOfRange("vehicle.tail"));
            }
            self.allocator = Allocator::new(&config.vehicle.tail).map_err(ConfigError::Tail)?;
            self.limits = VirtualLimits::probe(&self.allocator);
        }
        self.config = config;
        Ok(())
    }

    /// Current mode.
    pub const fn mode(&self) -> Mode {
        self.mode
    }

    /// Latched faults.
    pub const fn faults(&self) -> FaultFlags {
        self.faults
    }

    /// The accepted setpoint, if any.
    pub const fn setpoint(&self) -> Option<Setpoint> {
        self.setpoint
    }

    /// Per-axis virtual limits the loops are clamped to.
    pub const fn virtual_limits(&self) -> &VirtualLimits {
        &self.limits
    }

    /// The heading gains of the last Autopilot/Surface step (seed 000 eqs 36-38).
    pub const fn heading_gains(&self) -> HeadingGains {
        self.gains
    }

    /// The navigation estimate the loops use (`None` before the first valid sample).
    pub fn estimate(&self) -> Option<NavEstimate> {
        self.estimator.estimate()
    }

    /// True when the sensor stream is valid long enough to arm.
    pub const fn stream_valid(&self) -> bool {
        self.monitor
            .stream_valid(self.config.failsafe.arm_valid_ticks)
    }

    /// One fixed tick.
    pub fn step(&mut self, inputs: &Inputs, dt: Seconds) -> Outputs {
        let dt_ok =
            dt.is_finite() && dt.get() > 0.0 && dt.get() <= self.config.failsafe.max_dt.get();
        self.bad_timestep = !dt_ok;
        if !dt_ok {
            self.faults.insert(FaultFlags::BAD_TIMESTEP);
            self.mode = Mode::Failsafe;
            return self.outputs();
        }
        let observation = self.monitor.observe(
            inputs.nav.as_ref(),
            self.mode.is_armed(),
            self.config.thresholds(),
            dt,
        );
        self.faults.insert(observation.raised);
        let commanded = self.commanded();
        if self.actuators.observe(
            &self.config.failsafe.actuator,
            observation.sample.as_ref(),
            &commanded,
            self.mode.is_armed(),
            dt,
        ) {
            self.faults.insert(FaultFlags::ACTUATOR_MISMATCH);
        }
        self.mode = mode::forced(self.mode, self.faults);
        let sample = observation.sample;
        let arming = self.engaged != self.mode && !self.engaged.is_armed() && self.mode.is_armed();
        match sample {
            _ if arming => {
                if let Some(s) = sample.or(self.monitor.last_sample()) {
                    self.estimator.reset(&s);
                }
            }
            Some(s) => self.estimator.update(&self.config.estimator, &s, dt),
            None => self.estimator.skip(dt),
        }
        if self.engaged != self.mode {
            self.engage(arming);
        }
        // The loops run on a tick with a fresh sample, from the estimate.
        let estimate = sample.and(self.estimator.estimate());
        let command = match self.mode {
            Mode::Idle | Mode::Failsafe => self.neutral(dt),
            Mode::Manual => self.manual_command(dt),
            Mode::Autopilot => match (estimate, self.setpoint) {
                (Some(e), Some(setpoint)) => self.closed_loop(&e, &setpoint, dt),
                _ => self.last,
            },
            Mode::Surface => match estimate {
                _ if self.surfaced => self.neutral(dt),
                Some(e) if e.depth.get() <= self.config.failsafe.surfaced_depth.get() => {
                    self.surfaced = true;
                    self.neutral(dt)
                }
                Some(e) => {
                    let setpoint = Setpoint {
                        heading: self.surface_heading,
                        depth: Meters::ZERO,
                        speed: self.config.failsafe.surface_speed,
                    };
                    self.closed_loop(&e, &setpoint, dt)
                }
                None => self.last,
            },
        };
        self.last = command;
        self.apply_limits(dt);
        self.outputs()
    }

    /// Resets the loop state for the mode just entered (bumpless: integrators at zero, the
    /// heading reference at the current heading estimate, the inverter at the current rpm).
    /// When `arming` (from Idle or Failsafe) the current rpm is the measured shaft speed, not
    /// the Idle command: a propeller still turning is picked up where it is.
    fn engage(&mut self, arming: bool) {
        let heading = self
            .estimator
            .estimate()
            .map(|e| e.heading)
            .or(self.monitor.last_sample().map(|s| s.heading))
            .unwrap_or(Radians::ZERO);
        let shaft = &self.config.vehicle.propeller.shaft;
        match self.monitor.last_sample() {
            Some(s) if arming => {
                self.propeller.reset(s.rpm, shaft);
                self.last.propeller.rpm = self.propeller.last_rpm();
                self.last.propeller.quadrant = Quadrant::of(self.last.propeller.rpm);
            }
            _ => self.propeller.reset(self.last.propeller.rpm, shaft),
        }
        self.heading.reset(heading);
        self.depth.reset();
        self.speed.reset();
        self.surface_heading = heading;
        self.surfaced = false;
        self.engaged = self.mode;
    }

    /// The estimated speed, for the modes that run without a fresh sample.
    fn speed(&self) -> MetersPerSecond {
        self.estimator
            .estimate()
            .map_or(MetersPerSecond::ZERO, |e| e.speed)
    }

    /// The shaft driven toward `target` (Idle, Failsafe, Manual) through the shaft limiter,
    /// with the resulting thrust and torque for telemetry and allocation.
    fn ramped_rpm(&mut self, target: Rpm, dt: Seconds) -> PropellerCommand {
        let speed = self.speed();
        self.propeller
            .drive(&self.config.vehicle.propeller, target, speed, dt)
    }

    fn neutral(&mut self, dt: Seconds) -> Command {
        Command {
            propeller: self.ramped_rpm(Rpm::ZERO, dt),
            heading_reference: self.last.heading_reference,
            ..Command::default()
        }
    }

    fn manual_command(&mut self, dt: Seconds) -> Command {
        let targets = self.manual.surfaces;
        Command {
            targets,
            propeller: self.ramped_rpm(self.manual.rpm, dt),
            demand: self.allocator.achieved(&targets),
            heading_reference: self.last.heading_reference,
            ..Command::default()
        }
    }

    /// Heading, depth (or the Surface pitch command), speed and roll, then the propeller and
    /// the allocation.
    fn closed_loop(&mut self, s: &NavEstimate, setpoint: &Setpoint, dt: Seconds) -> Command {
        let c = &self.config;
        let (yaw_limit, yaw_rate) = self.limits.axis(Axis::Yaw);
        let (pitch_limit, _) = self.limits.axis(Axis::Pitch);
        let constants = c.yaw_constants(yaw_limit, yaw_rate);
        let heading = self.heading.update(
            &c.heading,
            &constants,
            setpoint.heading,
            s.heading,
            s.yaw_rate,
            s.speed,
            yaw_limit,
            dt,
        );
        self.gains = heading.gains;
        let state = PitchState {
            pitch: s.pitch,
            pitch_rate: s.pitch_rate,
            speed: s.speed,
        };
        let depth = if self.mode == Mode::Surface {
            self.depth.pitch_update(
                &c.depth,
                c.failsafe.surface_pitch,
                &state,
                Radians::ZERO,
                pitch_limit,
                dt,
            )
        } else {
            self.depth.update(
                &c.depth,
                &c.vehicle.planes,
                c.vehicle.propeller.water_density,
                setpoint.depth,
                &DepthState {
                    depth: s.depth,
                    depth_rate: s.depth_rate,
                },
                &state,
                pitch_limit,
                dt,
            )
        };
        let roll = roll_demand(&c.roll, s.roll, s.roll_rate);
        let (roll_limit, _) = self.limits.axis(Axis::Roll);
        let demand = VirtualDemand {
            roll: roll.clamp_symmetric(roll_limit),
            pitch: depth.plane,
            yaw: heading.rudder,
        };
        // How the propeller answered the last demand (the speed integral holds while the rpm
        // ramps or sits at a limit).
        let last = Delivery::of(
            self.last.propeller.limited,
            self.last.propeller.thrust,
            self.last.thrust,
        );
        let thrust = self.speed.update(
            &c.speed,
            c.vehicle.axial_drag,
            setpoint.speed,
            s.speed,
            last,
            dt,
        );
        let propeller = self
            .propeller
            .update(&c.vehicle.propeller, thrust, s.speed, dt);
        let allocation = self.allocator.allocate(&demand, propeller.torque, s.speed);
        Command {
            targets: allocation.surfaces,
            propeller,
            demand,
            thrust,
            pitch_command: depth.pitch_command,
            heading_reference: heading.reference,
        }
    }

    /// Slews every surface toward its target (surfaces the tail lacks stay at zero).
    fn apply_limits(&mut self, dt: Seconds) {
        let tail = self.config.vehicle.tail;
        for (index, (limiter, target)) in self
            .slew
            .iter_mut()
            .zip(self.last.targets.iter())
            .enumerate()
        {
            match tail.limits(index) {
                Some(limits) => {
                    limiter.update(*target, &limits, dt);
                }
                None => *limiter = SlewLimiter::new(Radians::ZERO),
            }
        }
    }

    /// The rpm on the bus: the last command within the shaft's range (0 if not finite).
    fn commanded_rpm(&self) -> Rpm {
        self.config
            .vehicle
            .propeller
            .shaft
            .clamp(self.last.propeller.rpm)
    }

    /// What the last step commanded, for the actuator feedback check.
    fn commanded(&self) -> Commanded {
        Commanded {
            surfaces: self.slew.map(|l| l.position()),
            rpm: self.commanded_rpm(),
        }
    }

    fn outputs(&self) -> Outputs {
        let surfaces = self.slew.map(|l| l.position());
        Outputs {
            surfaces,
            rpm: self.commanded_rpm(),
            mode: self.mode,
            faults: self.faults,
            demand: self.last.demand,
            achieved: self.allocator.achieved(&surfaces),
            thrust: self.last.thrust,
            pitch_command: self.last.pitch_command,
            heading_reference: self.last.heading_reference,
        }
    }
}

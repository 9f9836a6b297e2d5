//! # host-sim: the plant simulator
//!
//! The vehicle the firmware flies: a 6-DOF rigid body in water, with per-fin lift and drag,
//! a propeller, servos, currents, waves, the free surface's suction, and sensors. `f64`,
//! fixed-step RK4, nothing allocated per step, bit-reproducible. Equations and tables are
//! cited from the project's seed papers ("seed 004 eq 11"); `docs/bibliography.md` names
//! them by authors, title and year.
//!
//! ## Frames and state
//! SNAME body axes (x forward, y starboard, z down) about each vehicle's body origin (stated
//! in its file: REMUS at the centre of buoyancy, MUN Explorer at mid-length, the generic
//! torpedo at the centre of buoyancy), NED earth frame, SI units, radians. Attitude is a unit
//! quaternion (earth-from-body), so ±90° pitch is an ordinary attitude; Euler angles
//! (heading ψ, pitch θ, roll φ, ZYX) are derived for output with atan2 only and never
//! fail. Velocities ν = (u, v, w, p, q, r) are over ground; the hydrodynamics use ν − ν_f
//! (seed 004 eq 11), the water's own velocity from currents and wave orbits.
//!
//! ## API
//! ```no_run
//! use host_sim::{ActuatorCommand, Environment, InitialState, Plant, SensorConfig, Sensors, Vehicle};
//!
//! let vehicle = Vehicle::from_toml_file("host-sim/vehicles/remus100.toml")?;
//! let rpm = host_sim::openloop::trim_rpm(&vehicle, 1.5).unwrap_or(0.0);
//! let mut plant = Plant::new(&vehicle, Environment::calm(), InitialState::straight(10.0, 1.5, rpm))?;
//! let mut sensors = Sensors::new(SensorConfig::typical(42), 0.01); // sampled every 10 ms
//! // Surfaces in the vehicle file's fin order; index 4 = sail/bow-plane pair.
//! let cmd = ActuatorCommand { surfaces: [0.07, 0.0, -0.07, 0.0, 0.0], rpm };
//! for _ in 0..1000 {
//!     let reading = sensors.sample(&plant); // what the autopilot sees at this tick
//!     let _ = reading;
//!     plant.step(&cmd, 0.01)?;
//! }
//! let s = plant.state(); // position, attitude, velocities, fin angles, rpm
//! let f = plant.forces(); // forces by source at the current state
//! # let _ = (s, f);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//! - [`Vehicle::from_toml_file`] / [`Vehicle::from_toml_str`] → `Result<Vehicle,
//!   FileError>`; errors name the file, the field and what is wrong.
//! - [`Plant::new`] / [`Plant::with_options`] (e.g. [`PlantOptions::horizontal_plane`] for
//!   comparisons with 3-DOF seed models); [`Plant::step`] `(&ActuatorCommand, dt)`;
//!   [`Plant::state`] → [`PlantState`]; [`Plant::forces`] → [`ForceBreakdown`].
//! - [`Sensors::sample`] → [`SensorReading`] (noise, bias, dropout, latency; seeded).
//! - [`openloop`]: fixed-command runs and steady-turn figures; [`openloop::trim_rpm`].
//! - [`Environment`]: [`Current`], [`Waves`], [`SuctionModel`].
//!
//! ## Surfaces and fins
//! A command is one angle per *surface* (up to [`MAX_SURFACES`] = 5, the order of
//! `auv_core::actuation::allocation`). Each fin in the vehicle file names the surface that
//! drives it and a sign; its force comes from its own local angle of attack (README sign
//! convention: a fin at hull angle φ deflected positively lifts along n = (0, cos φ, sin φ)).
//! The plant does not know about virtual rudder/elevator demands; allocation is the
//! firmware's job, so allocation errors show up as wrong forces here.

//! ## Vehicles
//! `host-sim/vehicles/`: `remus100.toml` (seed 002 + Prestero 2001), `mun_explorer.toml`
//! (seed 001), `generic_torpedo.toml` (seed 000 Table 2, dimensionalised). Every number says
//! where it comes from; assumptions are marked ASSUMED in the files.
//!
//! ## Validation (tests/validation_*.rs; numbers from `cargo test -p host-sim -- --nocapture`)
//! - REMUS 100, 4° rudder from 1.5 m/s, planar as seed 002 eq 3.13: R = 8.55 m, r = 9.83°/s
//!   (seed: about 8 m, just below 10°/s); free 6-DOF 8.45 m, 9.47°/s. The linearized model
//!   reproduces Table A.1 to 0.1 %.
//! - REMUS 100 vertical plane (axial symmetry + Prestero's hydrostatics, 6.8 N positive,
//!   CG 1.96 cm below the CB): straight and level at 1.5 m/s needs θ = −2.99° nose down and
//!   δs = −1.27° (hand derivation: −2.99°, −1.28°; [`openloop::level_trim`]); with the planes
//!   at zero it glides down at θ = −10.5°, 0.17 m/s: the Munk moment of the angle of attack
//!   that carries the buoyancy, against the CG-below-CB couple. Physical, not a sign error.
//! - MUN Explorer: 120 rpm → 1.0185 m/s, 98 % after 133 s (seed: 1.03 m/s in about 3 min);
//!   Table 1 turning circles e_R = +27…+38 % (mean 30 %), uncalibrated. Calibrated
//!   (`host-sim calibrate trials/mun_holyrood_2006.toml`, [`calibrate`]: x_G fitted to five
//!   runs, each flown at the trials' 1 m/s held): held-out runs mean |e_R| 4.1 %, |e_r| 3.8 %
//!   (`vehicles/mun_explorer_calibrated.toml`; `docs/validation-mun.md`).
//! - Generic torpedo: linearized coefficients equal Table 2; R/l = 5.00 at 30° rudder
//!   (calibrated quadratic tail lift, seed 000 Fig 5).
//! - Step halving: radius change 3e-13; energy drift without damping 3.5e-8 over 60 s;
//!   same seed → bit-identical states and readings.
//!
//! ## Design tools
//! `host-sim design <vehicle file | description>` ([`design`]): seed 000's yaw model, J, η,
//! Ω and recommended heading gains (finite and infinite slew), seed 003's Gv and Gh, seed
//! 002's C, x_r/x_AC and critical rudder, the normalised turning model's Figs 10 and 14
//! (SVG), JSON; `--heading-file` writes the recommended gains as a file a scenario flies
//! (`heading_design`). Descriptions of hulls the simulator does not fly are in
//! `vehicles/coefficients/`; `docs/design-tools.md` has every figure against its seed.
//!
//! ## Cost
//! One step is four evaluations of [`plant::Model::derivative`]: per evaluation one
//! quaternion → rotation (no square root), the hull (18 cross-flow stations for REMUS, one
//! square root each, two at a time), per fin one `atan2` ([`vehicle::atan`], table-reduced
//! series, about one ulp), the propeller, the Coriolis terms from one momentum product
//! (M ν in still water), one 6×6 product M⁻¹ τ; waves add one sine/cosine pair and one
//! exponential per component ([`environment::fastmath`]). The observable state (Euler
//! angles, relative velocity) is derived once per step; sensor noise uses xoshiro256++ and
//! the ziggurat method ([`sensors::gauss`]). No heap allocation happens in [`Plant::step`]
//! or [`Sensors::sample`] (fixed-size nalgebra types and arrays; the vehicle's fin list is
//! only read). Instructions per step at dt = 0.01 s (callgrind, x86-64 baseline): REMUS
//! 8.6k for the plant, 9.8k with a sensor sample (13.9k and 16.8k before the optimization);
//! MUN Explorer 12.9k (20.1k), generic torpedo 8.8k (15.0k), REMUS in a 20-component sea
//! 35.1k (49.4k), all with sensors. See `benches/plant_step.rs`.
//!
//! ## Scenarios, the runner and the main command
//! `cargo run --release -p host-sim -- run <scenario.toml | name>` ([`cli`]) loads a
//! [`scenario::Scenario`] (TOML in `scenarios/`; errors name the file and the field), opens
//! the flight computer through [`link::FlightComputer`] ([`link::InProcess`]: the control
//! core in this process, the default), and [`runner::run`]s it in lock-step: per control
//! tick, sensors → `protocol::SensorFrame` → exchange → `protocol::ActuatorFrame` → plant
//! substeps. Open-loop manoeuvres go through the firmware's Manual mode; zig-zag, spiral and
//! hard-over decisions are the operator's, taken on the sensor frame: each manoeuvre kind is
//! one module of [`manoeuvre`] (its file schema, check, operator logic and figures), the
//! arming is [`runner::operator`]'s.
//! A scenario may jam a fin or the shaft at a time (`[[actuator_faults]]`: `time`, `jam =
//! "surface"` with `surface = <index>`, or `jam = "shaft"`): the actuator then holds where it
//! is, and the autopilot's actuator feedback check must catch it (`tests/actuator_faults.rs`).
//! Out come the CSV log ([`log`], every tick, lossless floats, no wall clock), the summary
//! with the manoeuvring figures ([`analysis`], also as JSON) and SVG/PNG plots ([`plot`]).
//! See `benches/closed_loop.rs` for the closed-loop cost.
//!
//! ## Campaigns
//! `host-sim sweep <campaign.toml>` ([`campaign`]) flies a scenario many times with varied
//! inputs (distributions or grids over any scenario or vehicle key), on every core, and
//! writes one results table, a summary with percentiles, failures and the worst runs, and
//! plots; `--shard i/N` and `sweep merge` split it across machines (Slurm scripts in
//! `campaigns/slurm/`), `run --campaign c.toml --index i` replays one run and `run --set
//! key=value` overrides one value. `docs/campaigns.md` has the file format.

#![warn(missing_docs)]

pub mod actuators;
pub mod analysis;
pub mod calibrate;
pub mod campaign;
pub mod cli;
pub mod decode;
pub mod design;
pub mod environment;
pub mod input;
pub mod link;
pub mod log;
pub mod manoeuvre;
pub mod openloop;
pub mod plant;
pub mod plot;
pub mod record;
pub mod runner;
pub mod scenario;
pub mod sensors;
pub mod vehicle;

pub use environment::{Current, Environment, SuctionModel, Waves};
pub use input::FileError;
pub use plant::{
    ActuatorCommand, Euler, ForceBreakdown, InitialState, Plant, PlantError, PlantOptions,
    PlantState,
};
pub use sensors::{SensorConfig, SensorReading, Sensors};
pub use vehicle::{MAX_SURFACES, Vehicle};

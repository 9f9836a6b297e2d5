//! From the file's types to a checked [`Scenario`]: every value is checked here, once, and
//! every error names the field.

use super::file::{
    ActuatorFaultFile, CurrentFile, EnvironmentFile, EventFile, NoiseFile, RpmFile, ScenarioFile,
    SensorsFile, WavesFile,
};
use super::{ActuatorFault, Event, Initial, Preset, Scenario};
use crate::actuators::Jam;
use crate::design::heading_file::HeadingDesign;
use crate::environment::{Current, Environment, SuctionModel, Waves};
use crate::input::{Checker, FileError, Ticks};
use crate::link::OperatorCommand;
use crate::manoeuvre::{self, demand};
use crate::plant::{InitialState, PlantOptions};
use crate::sensors::{Noise, SensorConfig};
use crate::vehicle::Vehicle;
use auv_core::Autopilot;
use auv_core::actuation::allocation::TailGeometry;
use std::path::Path;

/// Most plant steps per control tick.
const MAX_SUBSTEPS: f64 = 1e6;

pub(super) fn scenario(
    raw: ScenarioFile,
    path: &Path,
    vehicle: Option<toml::Table>,
) -> Result<Scenario, FileError> {
    let file = path.display().to_string();
    let c = Checker::new(&file);
    let base = path.parent().unwrap_or_else(|| Path::new("."));
    let vehicle_path = base.join(&raw.vehicle);
    let vehicle = match vehicle {
        None => Vehicle::from_toml_file(&vehicle_path),
        Some(table) => Vehicle::from_toml_table(table, &vehicle_path),
    };
    let vehicle = vehicle.map_err(|source| FileError::Named {
        file: file.clone(),
        field: "vehicle".to_owned(),
        source: Box::new(source),
    })?;
    let preset = Preset::from_name(&raw.preset).ok_or_else(|| {
        let names: Vec<&str> = Preset::ALL.iter().map(|p| p.name()).collect();
        c.invalid(
            "preset",
            format!(
                "unknown preset `{}`; known: {}",
                raw.preset,
                names.join(", ")
            ),
        )
    })?;
    let heading_design = match &raw.heading_design {
        Some(name) => {
            let design =
                HeadingDesign::from_file(&base.join(name)).map_err(|source| FileError::Named {
                    file: file.clone(),
                    field: "heading_design".to_owned(),
                    source: Box::new(source),
                })?;
            let config = design
                .apply(preset)
                .map_err(|e| c.invalid("heading_design", e))?;
            Some((design, config))
        }
        None => None,
    };
    let config = heading_design
        .as_ref()
        .map_or_else(|| preset.config(), |(_, config)| *config);
    let mut warnings = Vec::new();
    matches_preset(&c, &vehicle, preset, &mut warnings)?;
    // The flight code itself judges the Manual commands the scenario will send.
    let mut flight = Autopilot::new(config)
        .map_err(|e| c.invalid("preset", format!("the preset is refused: {e}")))?;

    let duration = c.positive("duration", raw.duration)?;
    let rate = c.positive("control_rate", raw.control_rate)?;
    let period = 1.0 / rate;
    let plant_step = c.positive("plant_step", raw.plant_step)?;
    let ratio = period / plant_step;
    if (ratio - ratio.round()).abs() > 1e-6 * ratio || ratio.round() < 1.0 {
        return Err(c.invalid(
            "plant_step",
            format!(
                "the control period {period} s must be an integer multiple of the plant step \
                 {plant_step} s (got {ratio:.4} steps per tick)"
            ),
        ));
    }
    if ratio.round() > MAX_SUBSTEPS {
        return Err(c.invalid(
            "plant_step",
            format!(
                "{:.0} plant steps per control tick (period {period} s / step {plant_step} s); \
                 at most {MAX_SUBSTEPS:.0}",
                ratio.round()
            ),
        ));
    }
    // Rounded, in [1, 1e6] after the checks above.
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let substeps = ratio.round() as u32;
    let exact_ticks = duration / period;
    let ticks_f = exact_ticks.round();
    if ticks_f < 1.0 || (exact_ticks - ticks_f).abs() > 1e-6 * ticks_f {
        return Err(c.invalid(
            "duration",
            format!(
                "{duration} s is not a whole number of control periods ({period} s): \
                 {exact_ticks} ticks"
            ),
        ));
    }
    if ticks_f > f64::from(u32::MAX / 2) {
        return Err(c.invalid("duration", "too many control ticks for a u32 tick counter"));
    }
    // Checked just above: in [1, u32::MAX / 2].
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let ticks = ticks_f as u32;
    let timeline = Ticks {
        period,
        count: ticks,
    };

    let speed = c.non_negative("initial.speed", raw.initial.speed)?;
    let depth = c.finite("initial.depth", raw.initial.depth)?;
    let heading = c
        .finite("initial.heading_deg", raw.initial.heading_deg)?
        .to_radians();
    let rpm = rpm(
        &c,
        "initial.rpm",
        raw.initial.rpm.as_ref(),
        &vehicle,
        speed,
        None,
    )?;
    let max_rpm = f64::from(config.vehicle.propeller.shaft.max_rpm.get());
    if rpm.abs() > max_rpm {
        return Err(c.invalid(
            "initial.rpm",
            format!("{rpm:.1} rpm is beyond the preset's {max_rpm} rpm"),
        ));
    }
    let mut state = InitialState::straight(depth, speed, rpm);
    state.attitude.heading = heading;
    let initial = Initial {
        state,
        depth,
        speed,
        heading,
        rpm,
    };

    let manual_rpm = rpm_checked(
        &c,
        "manoeuvre.rpm",
        raw.manoeuvre.rpm(),
        &vehicle,
        speed,
        rpm,
        max_rpm,
    )?;
    let limits = *flight.virtual_limits();
    let manoeuvre = raw.manoeuvre.check(&mut manoeuvre::Context {
        checker: c,
        duration,
        ticks: timeline,
        limits,
        flight: &mut flight,
        warnings: &mut warnings,
    })?;
    let environment = environment(&c, &raw.environment, &vehicle)?;
    let plant_options = match raw.degrees_of_freedom.as_deref() {
        None | Some("six") => PlantOptions::free(),
        Some("horizontal_plane") => PlantOptions::horizontal_plane(),
        Some(other) => {
            return Err(c.invalid(
                "degrees_of_freedom",
                format!("unknown `{other}`; known: six, horizontal_plane"),
            ));
        }
    };
    let sensors = sensors(&c, &raw.sensors)?;
    let mut events = Vec::with_capacity(raw.events.len());
    for (i, e) in raw.events.iter().enumerate() {
        let tick = tick_of(
            &c,
            &format!("events[{i}].time"),
            e.time,
            timeline,
            &mut warnings,
        )?;
        let commands = event(&c, i, e, &mut flight, &vehicle, speed, rpm, max_rpm)?;
        events.push(Event { tick, commands });
    }
    events.sort_by_key(|e| e.tick);
    let mut actuator_faults = Vec::with_capacity(raw.actuator_faults.len());
    for (i, f) in raw.actuator_faults.iter().enumerate() {
        let field = format!("actuator_faults[{i}].time");
        let tick = tick_of(&c, &field, f.time, timeline, &mut warnings)?;
        let jam = actuator_fault(&c, i, f, &config.vehicle.tail)?;
        actuator_faults.push(ActuatorFault { tick, jam });
    }
    actuator_faults.sort_by_key(|f| f.tick);
    let onboard = match &raw.onboard {
        Some(o) => Some(super::onboard::Onboard {
            spec: super::onboard::spec(&c, o, &vehicle)?,
            leak_tick: match o.leak_time {
                Some(t) => Some(tick_of(
                    &c,
                    "onboard.leak_time",
                    t,
                    timeline,
                    &mut warnings,
                )?),
                None => None,
            },
        }),
        None => None,
    };
    Ok(Scenario {
        path: path.to_path_buf(),
        name: raw.name,
        description: raw.description,
        vehicle,
        vehicle_path,
        preset,
        heading_design,
        ticks,
        period,
        substeps,
        plant_step: period / f64::from(substeps),
        plant_options,
        environment,
        sensors,
        initial,
        manual_rpm,
        manoeuvre,
        events,
        actuator_faults,
        onboard,
        warnings,
    })
}

/// Largest relative difference between the vehicle's length and the preset's.
const LENGTH_TOLERANCE: f64 = 0.1;

/// The preset is for this vehicle: the same length (within 10 %) and a fin on each surface
/// the preset commands. A vehicle's surface the preset does not command (the MUN
/// Explorer's bow planes under its preset) is held at zero: a warning says so.
fn matches_preset(
    c: &Checker<'_>,
    vehicle: &Vehicle,
    preset: Preset,
    warnings: &mut Vec<String>,
) -> Result<(), FileError> {
    let config = preset.config();
    let length = f64::from(config.vehicle.length.get());
    if ((vehicle.length - length) / length).abs() > LENGTH_TOLERANCE {
        return Err(c.invalid(
            "preset",
            format!(
                "preset `{}` is for a vehicle {length:.2} m long; `{}` is {:.2} m long",
                preset.name(),
                vehicle.name,
                vehicle.length
            ),
        ));
    }
    let tail = config.vehicle.tail;
    for surface in 0..vehicle.surfaces_present.len() {
        let fins: Vec<String> = vehicle
            .fins
            .iter()
            .enumerate()
            .filter(|(_, f)| f.surface == surface)
            .map(|(i, f)| format!("fins[{i}] `{}`", f.name))
            .collect();
        if !fins.is_empty() && tail.limits(surface).is_none() {
            warnings.push(format!(
                "preset: `{}` does not command surface {surface} ({}): held at 0°",
                preset.name(),
                fins.join(", ")
            ));
        }
    }
    for (surface, present) in vehicle.surfaces_present.iter().enumerate() {
        if !present && tail.limits(surface).is_some() {
            return Err(c.invalid(
                "preset",
                format!(
                    "preset `{}` commands surface {surface}, but no fin of `{}` is on it",
                    preset.name(),
                    vehicle.name
                ),
            ));
        }
    }
    Ok(())
}

/// The tick of `time` (field `field`), warning when it falls between ticks.
fn tick_of(
    c: &Checker<'_>,
    field: &str,
    time: f64,
    ticks: Ticks,
    warnings: &mut Vec<String>,
) -> Result<u32, FileError> {
    let tick = c.tick(field, time, ticks)?;
    warnings.extend(tick.warning(field, time, ticks));
    Ok(tick.index)
}

fn actuator_fault(
    c: &Checker<'_>,
    index: usize,
    f: &ActuatorFaultFile,
    tail: &TailGeometry,
) -> Result<Jam, FileError> {
    let p = format!("actuator_faults[{index}].");
    match (f.jam.as_str(), f.surface) {
        ("shaft", None) => Ok(Jam::Shaft),
        ("surface", Some(surface)) if tail.limits(surface).is_some() => Ok(Jam::Surface(surface)),
        ("surface", Some(surface)) => Err(c.invalid(
            &format!("{p}surface"),
            format!("the preset's tail has no surface {surface}"),
        )),
        ("surface", None) => Err(c.invalid(
            &format!("{p}surface"),
            "`jam = \"surface\"` needs the surface's index",
        )),
        ("shaft", Some(_)) => Err(c.invalid(
            &format!("{p}surface"),
            "a surface index with `jam = \"shaft\"`",
        )),
        (other, _) => Err(c.invalid(
            &format!("{p}jam"),
            format!("unknown `{other}`; known: surface, shaft"),
        )),
    }
}

fn rpm(
    c: &Checker<'_>,
    field: &str,
    value: Option<&RpmFile>,
    vehicle: &Vehicle,
    speed: f64,
    default: Option<f64>,
) -> Result<f64, FileError> {
    match (value, default) {
        (Some(RpmFile::Value(v)), _) => c.finite(field, *v),
        (None, Some(d)) => Ok(d),
        (Some(RpmFile::Keyword(k)), _) if k == "trim" => trim(c, field, vehicle, speed),
        (None, None) => trim(c, field, vehicle, speed),
        (Some(RpmFile::Keyword(k)), _) => {
            Err(c.invalid(field, format!("expected a number or \"trim\", got \"{k}\"")))
        }
    }
}

fn trim(c: &Checker<'_>, field: &str, vehicle: &Vehicle, speed: f64) -> Result<f64, FileError> {
    if speed <= 0.0 {
        return Ok(0.0);
    }
    crate::openloop::trim_rpm(vehicle, speed).ok_or_else(|| {
        c.invalid(
            field,
            format!("the propeller cannot hold {speed} m/s (no trim rpm below max_rpm)"),
        )
    })
}

fn rpm_checked(
    c: &Checker<'_>,
    field: &str,
    value: Option<&RpmFile>,
    vehicle: &Vehicle,
    speed: f64,
    default: f64,
    max_rpm: f64,
) -> Result<f64, FileError> {
    let r = rpm(c, field, value, vehicle, speed, Some(default))?;
    if r.abs() > max_rpm {
        return Err(c.invalid(
            field,
            format!("{r:.1} rpm is beyond the preset's {max_rpm} rpm"),
        ));
    }
    Ok(r)
}

fn environment(
    c: &Checker<'_>,
    e: &EnvironmentFile,
    vehicle: &Vehicle,
) -> Result<Environment, FileError> {
    let current = match &e.current {
        None => Current::default(),
        Some(CurrentFile {
            speed,
            toward_deg,
            profile,
        }) => {
            let mut cur = Current::uniform(
                c.non_negative("environment.current.speed", *speed)?,
                c.finite("environment.current.toward_deg", *toward_deg)?
                    .to_radians(),
            );
            let mut last = f64::NEG_INFINITY;
            for row in profile {
                if !row.iter().all(|v| v.is_finite()) || row[0] <= last {
                    return Err(c.invalid(
                        "environment.current.profile",
                        "rows are [depth, north, east], finite, depth increasing",
                    ));
                }
                last = row[0];
                cur.profile.push((row[0], row[1], row[2]));
            }
            cur
        }
    };
    let g = vehicle.gravity;
    let waves = match &e.waves {
        None => Waves::none(),
        Some(WavesFile::Regular {
            height,
            period,
            toward_deg,
        }) => Waves::regular(
            c.positive("environment.waves.height", *height)?,
            c.positive("environment.waves.period", *period)?,
            c.finite("environment.waves.toward_deg", *toward_deg)?
                .to_radians(),
            g,
        ),
        Some(WavesFile::Irregular {
            significant_height,
            peak_period,
            toward_deg,
            components,
            seed,
        }) => {
            if *components == 0 || *components > 500 {
                return Err(c.invalid("environment.waves.components", "must be in 1..=500"));
            }
            Waves::irregular(
                c.positive("environment.waves.significant_height", *significant_height)?,
                c.positive("environment.waves.peak_period", *peak_period)?,
                c.finite("environment.waves.toward_deg", *toward_deg)?
                    .to_radians(),
                *components,
                *seed,
                g,
            )
        }
    };
    let suction = e
        .suction
        .then(|| SuctionModel::new(vehicle.length, vehicle.diameter));
    Ok(Environment {
        current,
        waves,
        suction,
    })
}

fn sensors(c: &Checker<'_>, s: &SensorsFile) -> Result<SensorConfig, FileError> {
    let mut cfg = match s.model.as_str() {
        "typical" => SensorConfig::typical(s.seed),
        "ideal" => SensorConfig {
            seed: s.seed,
            ..SensorConfig::ideal()
        },
        other => {
            return Err(c.invalid(
                "sensors.model",
                format!("unknown model `{other}`; known: typical, ideal"),
            ));
        }
    };
    if let Some(l) = s.latency {
        let l = c.non_negative("sensors.latency", l)?;
        if l > 1.0 {
            return Err(c.invalid("sensors.latency", "at most 1 s"));
        }
        cfg.latency = l;
    }
    if let Some(p) = s.dropout_probability {
        cfg.dropout_probability = c.probability("sensors.dropout_probability", p)?;
    }
    let noise = |field: &str,
                 n: Option<NoiseFile>,
                 scale: f64,
                 into: &mut Noise|
     -> Result<(), FileError> {
        if let Some(n) = n {
            into.bias = c.finite(&format!("sensors.{field}.bias"), n.bias)? * scale;
            into.std_dev = c.non_negative(&format!("sensors.{field}.std_dev"), n.std_dev)? * scale;
        }
        Ok(())
    };
    let deg = 1f64.to_radians();
    noise("roll_pitch", s.roll_pitch, deg, &mut cfg.roll_pitch)?;
    noise("heading", s.heading, deg, &mut cfg.heading)?;
    noise("rates", s.rates, deg, &mut cfg.rates)?;
    noise("pressure", s.pressure, 1.0, &mut cfg.pressure)?;
    noise("speed", s.speed, 1.0, &mut cfg.speed)?;
    noise("surfaces", s.surfaces, deg, &mut cfg.surfaces)?;
    noise("rpm", s.rpm, 1.0, &mut cfg.rpm)?;
    Ok(cfg)
}

#[allow(clippy::too_many_arguments)] // one event needs the whole context it is checked against
fn event(
    c: &Checker<'_>,
    index: usize,
    e: &EventFile,
    flight: &mut Autopilot,
    vehicle: &Vehicle,
    speed: f64,
    initial_rpm: f64,
    max_rpm: f64,
) -> Result<Vec<OperatorCommand>, FileError> {
    let p = format!("events[{index}].");
    let mut out = Vec::new();
    // Wire values are f32 by definition of the protocol.
    #[allow(clippy::cast_possible_truncation)]
    let f = |v: f64| v as f32;
    if let Some(s) = &e.setpoint {
        out.push(OperatorCommand::Setpoint(protocol::Setpoint {
            heading: f(c
                .finite(&format!("{p}setpoint.heading_deg"), s.heading_deg)?
                .to_radians()),
            depth: f(c.non_negative(&format!("{p}setpoint.depth"), s.depth)?),
            speed: f(c.non_negative(&format!("{p}setpoint.speed"), s.speed)?),
        }));
    }
    if let Some(m) = &e.manual {
        let surfaces = demand::surfaces(c, &format!("{p}manual."), &m.surfaces(), flight)?;
        let rpm = rpm_checked(
            c,
            &format!("{p}manual.rpm"),
            m.rpm.as_ref(),
            vehicle,
            speed,
            initial_rpm,
            max_rpm,
        )?;
        out.push(OperatorCommand::Manual(protocol::ManualCommand {
            demand: surfaces,
            rpm: f(rpm),
        }));
    }
    if let Some(mode) = &e.mode {
        let request = match mode.as_str() {
            "idle" => protocol::ModeRequest::Idle,
            "manual" => protocol::ModeRequest::Manual,
            "autopilot" => protocol::ModeRequest::Autopilot,
            "surface" => protocol::ModeRequest::Surface,
            "reset_faults" => protocol::ModeRequest::ResetFaults,
            other => {
                return Err(c.invalid(&format!("{p}mode"), format!(
                    "unknown mode `{other}`; known: idle, manual, autopilot, surface, reset_faults"
                )));
            }
        };
        out.push(OperatorCommand::Mode(request));
    }
    if out.is_empty() {
        return Err(c.invalid(
            &format!("{p}time"),
            "the event has no setpoint, manual or mode",
        ));
    }
    Ok(out)
}

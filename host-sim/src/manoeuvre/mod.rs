//! Manoeuvres: what the operator flies. One module per kind, each holding its `[manoeuvre]`
//! schema, its check, what the operator does and the figures it reports.
//!
//! | kind | flown in | the operator | figures |
//! |---|---|---|---|
//! | [`open_loop`] | Manual | only the scenario's events | none |
//! | [`turning_circle`] | Manual | holds the surfaces from `start` | steady radius, yaw rate, drift angle β = −atan2(v, u), speed, speed loss, advance, transfer, tactical diameter |
//! | [`zigzag`] | Manual | reverses ±δ at each heading change ψ_c | time to first execute, first and second overshoot angles, period |
//! | [`spiral`] | Manual | each rudder step until the yaw rate is steady | steady yaw rate per rudder step, hysteresis |
//! | [`hard_over`] | Manual | δ at a rate, −δ when the heading change equals δ | time to second execute, yaw and lateral overshoot, largest lateral deviation |
//! | [`step`] | Autopilot | a new setpoint at `start` | overshoot, rise and 2 % settling time, steady error per stepped channel |
//! | [`depth_keeping`] | Autopilot | holds the initial setpoint | depth error RMS and largest, pitch RMS, stern-plane RMS |
//!
//! The file's `kind` picks the schema ([`ManoeuvreFile`], a tagged enum whose variants deny
//! unknown fields), so a field of another kind (`rudder_deg` under a step) is an error that
//! names it. Figures are read from the plant's **true** state in the records (the sensors'
//! noise is what the autopilot fights, not what the trial measures); executes and spiral
//! steps come from the operator's marks. Angles are reported in degrees.
//!
//! Shared here: what a check is judged against ([`Context`]), what the operator can do on a
//! tick ([`Orders`]) and how far the manoeuvre is ([`Pilot`]); surface demands in [`demand`],
//! response metrics in [`response`], the figures' types in [`figures`]. Arming is the
//! runner's operator's job, done the same way for every kind.

pub mod demand;
pub mod depth_keeping;
pub mod figures;
pub mod hard_over;
pub mod open_loop;
pub mod response;
pub mod spiral;
pub mod step;
pub mod turning_circle;
pub mod zigzag;

pub use demand::{RpmFile, Surfaces, SurfacesFile};
pub use figures::{Figure, Figures, SpiralPoint};

use crate::input::{Checker, FileError, Ticks};
use crate::link::OperatorCommand;
use crate::record::{Mark, MarkKind, Record};
use auv_core::actuation::allocation::Axis;
use auv_core::{Autopilot, VirtualLimits};
use serde::Deserialize;

/// `[manoeuvre]` as written: `kind` names the variant, the other keys are its fields.
#[derive(Clone, Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ManoeuvreFile {
    /// `kind = "open_loop"`.
    OpenLoop(open_loop::File),
    /// `kind = "turning_circle"`.
    TurningCircle(turning_circle::File),
    /// `kind = "zigzag"`.
    #[serde(rename = "zigzag")]
    ZigZag(zigzag::File),
    /// `kind = "spiral"`.
    Spiral(spiral::File),
    /// `kind = "hard_over"`.
    HardOver(hard_over::File),
    /// `kind = "step"`.
    Step(step::File),
    /// `kind = "depth_keeping"`.
    DepthKeeping(depth_keeping::File),
}

impl ManoeuvreFile {
    /// Shaft speed in Manual mode (`rpm`), for the kinds flown in Manual.
    pub fn rpm(&self) -> Option<&RpmFile> {
        match self {
            Self::OpenLoop(f) => f.rpm.as_ref(),
            Self::TurningCircle(f) => f.rpm.as_ref(),
            Self::ZigZag(f) => f.rpm.as_ref(),
            Self::Spiral(f) => f.rpm.as_ref(),
            Self::HardOver(f) => f.rpm.as_ref(),
            Self::Step(_) | Self::DepthKeeping(_) => None,
        }
    }

    /// Checks every field against `context`.
    ///
    /// # Errors
    /// [`FileError::Invalid`] naming the field (`manoeuvre.rudder_deg`).
    pub fn check(&self, context: &mut Context<'_>) -> Result<Manoeuvre, FileError> {
        Ok(match self {
            Self::OpenLoop(_) => Manoeuvre::OpenLoop,
            Self::TurningCircle(f) => Manoeuvre::TurningCircle(f.check(context)?),
            Self::ZigZag(f) => Manoeuvre::ZigZag(f.check(context)?),
            Self::Spiral(f) => Manoeuvre::Spiral(f.check(context)?),
            Self::HardOver(f) => Manoeuvre::HardOver(f.check(context)?),
            Self::Step(f) => Manoeuvre::Step(f.check(context)?),
            Self::DepthKeeping(f) => Manoeuvre::DepthKeeping(f.check(context)?),
        })
    }
}

/// What the operator does, checked and in SI units.
#[derive(Clone, Debug, PartialEq)]
pub enum Manoeuvre {
    /// Only the scenario's events (Manual mode, initial rpm, surfaces at zero).
    OpenLoop,
    /// Steady turn: surfaces held from `start`.
    TurningCircle(turning_circle::TurningCircle),
    /// Zig-zag.
    ZigZag(zigzag::ZigZag),
    /// Dieudonné spiral.
    Spiral(spiral::Spiral),
    /// Hard-over to hard-over.
    HardOver(hard_over::HardOver),
    /// Closed loop: a setpoint step.
    Step(step::Step),
    /// Closed loop: hold the initial setpoint.
    DepthKeeping(depth_keeping::DepthKeeping),
}

impl Manoeuvre {
    /// True when the autopilot's loops fly the manoeuvre (armed in Autopilot), false when the
    /// operator drives the surfaces (armed in Manual).
    pub fn closed_loop(&self) -> bool {
        matches!(self, Self::Step(_) | Self::DepthKeeping(_))
    }

    /// The kind's name as written in scenario files.
    pub fn kind(&self) -> &'static str {
        match self {
            Self::OpenLoop => "open_loop",
            Self::TurningCircle(_) => "turning_circle",
            Self::ZigZag(_) => "zigzag",
            Self::Spiral(_) => "spiral",
            Self::HardOver(_) => "hard_over",
            Self::Step(_) => "step",
            Self::DepthKeeping(_) => "depth_keeping",
        }
    }

    /// When the operator starts it, s (0 for the kinds without a start).
    pub fn start(&self) -> f64 {
        match self {
            Self::OpenLoop | Self::DepthKeeping(_) => 0.0,
            Self::TurningCircle(m) => m.start,
            Self::ZigZag(m) => m.start,
            Self::Spiral(m) => m.start,
            Self::HardOver(m) => m.start,
            Self::Step(m) => m.start,
        }
    }

    /// One tick of the operator from the manoeuvre's start on: starts it (`pilot` is
    /// [`Pilot::Waiting`]) or carries it on, deciding from the sensor `frame` the flight
    /// computer also receives (a tick without one leaves the decision for the next).
    pub fn fly(
        &self,
        pilot: &mut Pilot,
        frame: Option<&protocol::SensorFrame>,
        orders: &mut Orders<'_>,
    ) {
        if *pilot == Pilot::Waiting {
            let heading = frame.map(|f| f64::from(f.heading));
            let next = match self {
                Self::OpenLoop | Self::DepthKeeping(_) => Some(Pilot::Holding),
                Self::TurningCircle(m) => Some(m.start_turn(orders)),
                // Zig-zag and hard-over wait for a frame to know the initial heading.
                Self::ZigZag(m) => heading.map(|h| m.first_leg(h, orders)),
                Self::HardOver(m) => heading.map(|h| m.first_rudder(h, orders)),
                Self::Spiral(m) => Some(m.first_step(orders)),
                Self::Step(m) => Some(m.new_setpoint(orders)),
            };
            if let Some(next) = next {
                *pilot = next;
            }
            return;
        }
        let Some(frame) = frame else { return };
        let done = match (self, &mut *pilot) {
            (Self::ZigZag(m), Pilot::ZigZag(leg)) => {
                m.fly(leg, frame, orders);
                false
            }
            (Self::HardOver(m), Pilot::HardOver(progress)) => {
                m.fly(progress, frame, orders);
                false
            }
            (Self::Spiral(m), Pilot::Spiral(progress)) => m.fly(progress, frame, orders),
            _ => false,
        };
        if done {
            *pilot = Pilot::Holding;
        }
    }

    /// The manoeuvre's figures from the run's `records` and the operator's `marks`.
    pub fn figures(&self, records: &[Record], marks: &[Mark]) -> Figures {
        let mut figures = Figures::default();
        let f = &mut figures;
        match self {
            Self::OpenLoop => {}
            Self::TurningCircle(m) => m.figures(f, records),
            Self::ZigZag(m) => m.figures(f, records, marks),
            Self::Spiral(_) => spiral::figures(f, marks),
            Self::HardOver(m) => m.figures(f, records, marks),
            Self::Step(m) => m.figures(f, records),
            Self::DepthKeeping(m) => m.figures(f, records),
        }
        figures
    }
}

/// How far the operator has flown the manoeuvre.
#[derive(Clone, Debug, PartialEq)]
pub enum Pilot {
    /// Before the start, or waiting for the first sensor frame the start needs.
    Waiting,
    /// Nothing more to do: the surfaces or the setpoint are held.
    Holding,
    /// A zig-zag leg.
    ZigZag(zigzag::Leg),
    /// Hard-over progress.
    HardOver(hard_over::Progress),
    /// The spiral step being held.
    Spiral(spiral::Progress),
}

// The wire is f32 by definition.
#[allow(clippy::cast_possible_truncation)]
fn f32_of(v: f64) -> f32 {
    v as f32
}

/// What the operator can do on one tick: send commands, change the setpoint, leave marks.
pub struct Orders<'a> {
    /// The control tick.
    pub tick: u32,
    /// Control period, s.
    pub period: f64,
    /// Shaft speed of the Manual commands, rpm.
    pub rpm: f32,
    /// The operator's setpoint (sent with [`Self::send_setpoint`]).
    pub setpoint: &'a mut protocol::Setpoint,
    /// Commands for this tick, in delivery order.
    pub commands: &'a mut Vec<OperatorCommand>,
    /// The operator's marks.
    pub marks: &'a mut Vec<Mark>,
}

impl Orders<'_> {
    /// Time of this tick, s.
    pub fn time(&self) -> f64 {
        f64::from(self.tick) * self.period
    }

    /// A Manual command with `demand` and the manoeuvre's rpm.
    pub fn manual(&mut self, demand: Surfaces) {
        self.commands
            .push(OperatorCommand::Manual(protocol::ManualCommand {
                demand,
                rpm: self.rpm,
            }));
    }

    /// A Manual command of virtual rudder `rudder` (rad), the other axes at zero.
    pub fn rudder(&mut self, rudder: f64) {
        self.manual(Surfaces::Axes(protocol::VirtualAxes {
            yaw: f32_of(rudder),
            ..protocol::VirtualAxes::default()
        }));
    }

    /// Sends the setpoint.
    pub fn send_setpoint(&mut self) {
        self.commands
            .push(OperatorCommand::Setpoint(*self.setpoint));
    }

    /// Marks `kind` at this tick.
    pub fn mark(&mut self, kind: MarkKind) {
        let time = self.time();
        self.marks.push(Mark {
            tick: self.tick,
            time,
            kind,
        });
    }
}

/// What a manoeuvre's fields are checked against.
pub struct Context<'a> {
    /// Names the file in errors.
    pub checker: Checker<'a>,
    /// Length of the run, s.
    pub duration: f64,
    /// The run's control ticks.
    pub ticks: Ticks,
    /// What the preset's tail can give per virtual axis.
    pub limits: VirtualLimits,
    /// The flight code, which judges the Manual commands the scenario will send.
    pub flight: &'a mut Autopilot,
    /// Where a check that lets a value through with a remark leaves it.
    pub warnings: &'a mut Vec<String>,
}

impl Context<'_> {
    /// `manoeuvre.start`: ≥ 0 and at or before the last tick (a warning when it falls
    /// between ticks: the operator starts at the next).
    fn start(&mut self, start: f64) -> Result<f64, FileError> {
        let field = "manoeuvre.start";
        let tick = self.checker.tick(field, start, self.ticks)?;
        self.warnings.extend(tick.warning(field, start, self.ticks));
        Ok(start)
    }

    /// `manoeuvre.steady_from` (or `default`): ≥ 0 and at or before the last tick (the
    /// figures are read from the records from then on).
    fn steady_from(&self, value: Option<f64>, default: f64) -> Result<f64, FileError> {
        let t = value.unwrap_or(default);
        self.checker.tick("manoeuvre.steady_from", t, self.ticks)?;
        Ok(t)
    }

    /// The preset's rudder (virtual yaw) limit, rad.
    fn yaw_limit(&self) -> f64 {
        f64::from(self.limits.axis(Axis::Yaw).0.get())
    }

    /// A rudder of `kind` in degrees (`field`): given, non-zero and within the preset's
    /// rudder range; in rad.
    fn rudder(&self, kind: &str, field: &str, value: Option<f64>) -> Result<f64, FileError> {
        let c = &self.checker;
        let v = value.ok_or_else(|| c.invalid(field, format!("required for kind = \"{kind}\"")))?;
        let r = c.finite(field, v)?.to_radians();
        let limit = self.yaw_limit();
        if r.abs() > limit * (1.0 + 1e-6) || r == 0.0 {
            return Err(c.invalid(
                field,
                format!(
                    "{v}° must be non-zero and within the preset's rudder range ±{:.2}°",
                    limit.to_degrees()
                ),
            ));
        }
        Ok(r)
    }
}

/// The checked manoeuvre of a 20 s REMUS 100 scenario whose `[manoeuvre]` table is `table`.
#[cfg(test)]
fn load(table: &str) -> Result<Manoeuvre, FileError> {
    test_scenario(table).map(|s| s.manoeuvre)
}

/// A 20 s REMUS 100 scenario whose `[manoeuvre]` table is `table`.
#[cfg(test)]
pub(crate) fn test_scenario(table: &str) -> Result<crate::scenario::Scenario, FileError> {
    let text = format!(
        r#"
name = "test"
vehicle = "../vehicles/remus100.toml"
preset = "remus100"
duration = 20.0
control_rate = 100.0
plant_step = 0.01

[initial]
depth = 10.0
speed = 1.5
rpm = "trim"

[manoeuvre]
{table}
"#
    );
    // The text pretends to live in the scenario directory, so that the vehicle path resolves.
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join("manoeuvre_for_test.toml");
    crate::scenario::Scenario::from_toml_str(&text, &path)
}

/// The value of figure `key` in `s` (`None`: undetermined); panics when there is no such
/// figure (tests' helper).
#[cfg(test)]
fn value(s: &Figures, key: &str) -> Option<f64> {
    s.figures
        .iter()
        .find(|f| f.key == key)
        .unwrap_or_else(|| panic!("no {key} in {s:?}"))
        .value
}

/// The preset's (rudder limit, rudder rate) of the virtual yaw axis, rad and rad/s.
#[cfg(test)]
fn remus_rudder() -> (f64, f64) {
    let flight = Autopilot::new(auv_core::presets::remus100()).expect("the preset is valid");
    let (limit, rate) = flight.virtual_limits().axis(Axis::Yaw);
    (f64::from(limit.get()), f64::from(rate.get()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn loaded(table: &str) -> Manoeuvre {
        load(table).unwrap_or_else(|e| panic!("{table}: {e}"))
    }

    fn refused(table: &str) -> String {
        match load(table) {
            Err(e) => e.to_string(),
            Ok(m) => panic!("{table}: accepted as {m:?}"),
        }
    }

    #[test]
    fn each_kind_is_named_as_written_started_when_given_and_flown_by_whom_it_says() {
        let kinds = [
            ("kind = \"open_loop\"", "open_loop", 0.0, false),
            (
                "kind = \"turning_circle\"\nstart = 1.5\nrudder_deg = 5.0",
                "turning_circle",
                1.5,
                false,
            ),
            (
                "kind = \"zigzag\"\nstart = 2.5\nrudder_deg = 5.0",
                "zigzag",
                2.5,
                false,
            ),
            (
                "kind = \"spiral\"\nstart = 3.5\nrudder_steps_deg = [5.0]",
                "spiral",
                3.5,
                false,
            ),
            ("kind = \"hard_over\"\nstart = 4.5", "hard_over", 4.5, false),
            (
                "kind = \"step\"\nstart = 5.5\ndepth = 12.0",
                "step",
                5.5,
                true,
            ),
            ("kind = \"depth_keeping\"", "depth_keeping", 0.0, true),
        ];
        for (table, kind, start, closed_loop) in kinds {
            let m = loaded(table);
            assert_eq!(m.kind(), kind);
            assert!((m.start() - start).abs() < 1e-12, "{kind}: {}", m.start());
            assert_eq!(m.closed_loop(), closed_loop, "{kind}");
        }
    }

    #[test]
    fn the_rpm_is_that_of_the_kinds_flown_in_manual() {
        let rpm = |table: &str| {
            let file: ManoeuvreFile = toml::from_str(table).unwrap_or_else(|e| panic!("{e}"));
            match file.rpm() {
                Some(RpmFile::Value(v)) => Some(*v),
                Some(RpmFile::Keyword(k)) => panic!("{k}"),
                None => None,
            }
        };
        for kind in [
            "open_loop",
            "turning_circle",
            "zigzag",
            "spiral",
            "hard_over",
        ] {
            assert_eq!(
                rpm(&format!("kind = \"{kind}\"\nrpm = 900.0")),
                Some(900.0),
                "{kind}"
            );
            assert_eq!(rpm(&format!("kind = \"{kind}\"")), None, "{kind}");
        }
        assert_eq!(rpm("kind = \"step\"\ndepth = 5.0"), None);
        assert_eq!(rpm("kind = \"depth_keeping\""), None);
    }

    #[test]
    fn a_rudder_must_be_given_non_zero_and_within_the_presets_range() {
        let (limit, _) = remus_rudder();
        assert!(refused("kind = \"zigzag\"").contains("required for kind = \"zigzag\""));
        assert!(refused("kind = \"zigzag\"\nrudder_deg = 0.0").contains("non-zero"));
        let beyond = format!(
            "kind = \"zigzag\"\nrudder_deg = {}",
            -1.5 * limit.to_degrees()
        );
        assert!(refused(&beyond).contains("rudder range"));
        // Just inside the range, and a hard-over's given rudder goes through the same check.
        let inside = format!(
            "kind = \"zigzag\"\nrudder_deg = {}",
            0.99 * limit.to_degrees()
        );
        assert!(
            matches!(loaded(&inside), Manoeuvre::ZigZag(z) if (z.rudder - 0.99 * limit).abs() < 1e-9)
        );
        let hard_over = format!(
            "kind = \"hard_over\"\nrudder_deg = {}",
            1.5 * limit.to_degrees()
        );
        assert!(refused(&hard_over).contains("manoeuvre.rudder_deg"));
    }

    fn orders<'a>(
        setpoint: &'a mut protocol::Setpoint,
        commands: &'a mut Vec<OperatorCommand>,
        marks: &'a mut Vec<Mark>,
    ) -> Orders<'a> {
        Orders {
            tick: 10,
            period: 0.1,
            rpm: 1000.0,
            setpoint,
            commands,
            marks,
        }
    }

    #[test]
    fn the_operator_starts_each_kind_and_waits_for_a_heading_where_it_needs_one() {
        let frame = protocol::SensorFrame {
            heading: 0.5,
            ..protocol::SensorFrame::default()
        };
        let (mut setpoint, mut commands, mut marks) = Default::default();
        for (table, without_frame) in [
            ("kind = \"open_loop\"", Pilot::Holding),
            ("kind = \"depth_keeping\"", Pilot::Holding),
            (
                "kind = \"turning_circle\"\nrudder_deg = 5.0",
                Pilot::Holding,
            ),
            ("kind = \"step\"\ndepth = 12.0", Pilot::Holding),
            ("kind = \"zigzag\"\nrudder_deg = 5.0", Pilot::Waiting),
            ("kind = \"hard_over\"", Pilot::Waiting),
        ] {
            let m = loaded(table);
            let mut o = orders(&mut setpoint, &mut commands, &mut marks);
            let mut pilot = Pilot::Waiting;
            m.fly(&mut pilot, None, &mut o);
            assert_eq!(pilot, without_frame, "{table}");
            m.fly(&mut pilot, Some(&frame), &mut o);
            let started = !matches!(pilot, Pilot::Waiting);
            assert!(started, "{table}: {pilot:?}");
            if m.kind() == "zigzag" {
                assert!(matches!(pilot, Pilot::ZigZag(_)), "{pilot:?}");
            }
            if m.kind() == "hard_over" {
                assert!(matches!(pilot, Pilot::HardOver(_)), "{pilot:?}");
            }
        }
        // A spiral's first step; a step ends it, which holds from then on.
        let spiral = loaded(
            "kind = \"spiral\"\nrudder_steps_deg = [5.0]\nmin_hold = 0.2\nmax_hold = 0.2\nwindow = 0.1",
        );
        let mut o = orders(&mut setpoint, &mut commands, &mut marks);
        let mut pilot = Pilot::Waiting;
        spiral.fly(&mut pilot, None, &mut o);
        assert!(matches!(pilot, Pilot::Spiral(_)), "{pilot:?}");
        o.tick = 11;
        spiral.fly(&mut pilot, Some(&frame), &mut o);
        spiral.fly(&mut pilot, None, &mut o);
        assert!(
            matches!(pilot, Pilot::Spiral(_)),
            "a tick without a frame decides nothing"
        );
        o.tick = 12;
        spiral.fly(&mut pilot, Some(&frame), &mut o);
        assert_eq!(pilot, Pilot::Holding);
        // The zig-zag and the hard-over fly their legs on each frame: the hard-over ramps
        // its rudder at once, the zig-zag reverses once the heading has fallen by 5°.
        let turned = protocol::SensorFrame {
            heading: 0.3,
            ..frame
        };
        for table in [
            "kind = \"zigzag\"\nrudder_deg = 5.0",
            "kind = \"hard_over\"",
        ] {
            let m = loaded(table);
            let mut o = orders(&mut setpoint, &mut commands, &mut marks);
            let mut pilot = Pilot::Waiting;
            m.fly(&mut pilot, Some(&frame), &mut o);
            o.commands.clear();
            o.tick = 11;
            m.fly(&mut pilot, Some(&turned), &mut o);
            assert!(!o.commands.is_empty(), "{table}: the rudder is ordered");
            assert!(!matches!(pilot, Pilot::Holding), "{table}");
        }
    }

    #[test]
    fn the_figures_are_those_of_the_kind() {
        let records: Vec<Record> = (0..=200u32)
            .map(|k| Record {
                time: 0.1 * f64::from(k),
                position: [0.15 * f64::from(k), 0.0, 10.0],
                relative: [1.5, 0.0, 0.0],
                setpoint: Some(protocol::Setpoint {
                    heading: 0.0,
                    depth: 10.0,
                    speed: 1.5,
                }),
                ..Record::default()
            })
            .collect();
        let has = |table: &str, key: &str| {
            loaded(table)
                .figures(&records, &[])
                .figures
                .iter()
                .any(|f| f.key == key)
        };
        assert_eq!(
            loaded("kind = \"open_loop\"").figures(&records, &[]),
            Figures::default()
        );
        assert!(has(
            "kind = \"turning_circle\"\nrudder_deg = 5.0",
            "approach_speed_m_s"
        ));
        assert!(has(
            "kind = \"zigzag\"\nrudder_deg = 5.0",
            "time_to_first_execute_s"
        ));
        assert!(has(
            "kind = \"spiral\"\nrudder_steps_deg = [5.0]",
            "spiral_steps"
        ));
        assert!(has("kind = \"hard_over\"", "max_lateral_deviation_m"));
        assert!(has("kind = \"depth_keeping\"", "depth_error_rms_m"));
        assert!(has(
            "kind = \"step\"\nstart = 5.0\ndepth = 12.0",
            "max_pitch_deg"
        ));
    }
}

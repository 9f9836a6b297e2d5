//! The MCAP log's channels: what each carries, written once as a list of fields that both
//! declares the schema and encodes the messages, so the two cannot disagree.
//!
//! Each channel's `fill` calls a [`Fields`] once per field, in order. The schema is the
//! list those calls make ([`Schema`]); a message is the same calls on an encoder
//! (the CDR and JSON encoders of `super::cdr` and `super::json`).

use crate::link::tap::{Direction, Tapped};
use crate::runner::Record;

/// A field's type (its ROS 2 message name: [`Kind::ros2`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// `float64`.
    F64,
    /// `float32`.
    F32,
    /// `uint32`.
    U32,
    /// `uint16`.
    U16,
    /// `uint8`.
    U8,
    /// `bool`.
    Bool,
    /// `string`.
    Str,
    /// `uint8[]`: bytes.
    Bytes,
}

impl Kind {
    /// The ROS 2 message (`ros2msg`) type.
    pub const fn ros2(self) -> &'static str {
        match self {
            Self::F64 => "float64",
            Self::F32 => "float32",
            Self::U32 => "uint32",
            Self::U16 => "uint16",
            Self::U8 => "uint8",
            Self::Bool => "bool",
            Self::Str => "string",
            Self::Bytes => "uint8[]",
        }
    }
}

/// Receives a message's fields in order.
pub trait Fields {
    /// A `float64` field.
    fn f64(&mut self, name: &'static str, v: f64);
    /// A `float32` field.
    fn f32(&mut self, name: &'static str, v: f32);
    /// A `uint32` field.
    fn u32(&mut self, name: &'static str, v: u32);
    /// A `uint16` field.
    fn u16(&mut self, name: &'static str, v: u16);
    /// A `uint8` field.
    fn u8(&mut self, name: &'static str, v: u8);
    /// A `bool` field.
    fn bool(&mut self, name: &'static str, v: bool);
    /// A `string` field.
    fn str(&mut self, name: &'static str, v: &str);
    /// A `uint8[]` field.
    fn bytes(&mut self, name: &'static str, v: &[u8]);
}

/// The field list of a schema, made by running a channel's `fill` once.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Schema(pub Vec<(&'static str, Kind)>);

impl Fields for Schema {
    fn f64(&mut self, name: &'static str, _: f64) {
        self.0.push((name, Kind::F64));
    }
    fn f32(&mut self, name: &'static str, _: f32) {
        self.0.push((name, Kind::F32));
    }
    fn u32(&mut self, name: &'static str, _: u32) {
        self.0.push((name, Kind::U32));
    }
    fn u16(&mut self, name: &'static str, _: u16) {
        self.0.push((name, Kind::U16));
    }
    fn u8(&mut self, name: &'static str, _: u8) {
        self.0.push((name, Kind::U8));
    }
    fn bool(&mut self, name: &'static str, _: bool) {
        self.0.push((name, Kind::Bool));
    }
    fn str(&mut self, name: &'static str, _: &str) {
        self.0.push((name, Kind::Str));
    }
    fn bytes(&mut self, name: &'static str, _: &[u8]) {
        self.0.push((name, Kind::Bytes));
    }
}

impl Schema {
    /// The ROS 2 message definition (`ros2msg`): one `<type> <name>` line a field.
    pub fn ros2msg(&self) -> String {
        self.0
            .iter()
            .map(|(name, kind)| format!("{} {name}\n", kind.ros2()))
            .collect()
    }
}

/// The message the channels are filled from: one record, or one bus frame.
pub enum Source<'a> {
    /// A control tick.
    Record(&'a Record),
    /// A frame that crossed the bus.
    Frame(&'a Tapped),
}

/// One channel: topic, schema name, what it says, and how a message is filled (`None`: no
/// message for this source).
pub struct Channel {
    /// The topic.
    pub topic: &'static str,
    /// The schema's name (`package/Type`, as ROS 2 names them).
    pub schema: &'static str,
    /// Fills one message from `source`; false when the channel has none for it.
    pub fill: fn(&Source<'_>, &mut dyn Fields) -> bool,
}

const AXES: [&str; 3] = ["aileron_cmd_rad", "stern_cmd_rad", "rudder_cmd_rad"];
const FINS: [&str; 5] = ["fin0_rad", "fin1_rad", "fin2_rad", "fin3_rad", "fin4_rad"];
const FIN_CMDS: [&str; 5] = [
    "fin0_cmd_rad",
    "fin1_cmd_rad",
    "fin2_cmd_rad",
    "fin3_cmd_rad",
    "fin4_cmd_rad",
];

fn plant(source: &Source<'_>, f: &mut dyn Fields) -> bool {
    let Source::Record(r) = source else {
        return false;
    };
    f.u32("tick", r.tick);
    f.f64("time_s", r.time);
    // The CSV's names for the same values.
    let names = super::COLUMNS
        .iter()
        .skip_while(|c| **c != "north_m")
        .take(15);
    let values = r
        .position
        .iter()
        .chain(&r.euler)
        .chain(&r.velocity)
        .chain(&r.relative);
    for (name, &v) in names.zip(values) {
        f.f64(name, v);
    }
    f.f64("speed_m_s", r.speed());
    true
}

fn sensors(source: &Source<'_>, f: &mut dyn Fields) -> bool {
    let Source::Record(Record {
        sensor: Some(s), ..
    }) = source
    else {
        return false;
    };
    f.u32("tick", s.tick);
    f.f32("roll_rad", s.roll);
    f.f32("pitch_rad", s.pitch);
    f.f32("heading_rad", s.heading);
    f.f32("yaw_rate_rad_s", s.yaw_rate);
    f.f32("depth_m", s.depth);
    f.f32("speed_m_s", s.speed);
    f.f32("rpm", s.rpm);
    true
}

fn commands(source: &Source<'_>, f: &mut dyn Fields) -> bool {
    let Source::Record(r) = source else {
        return false;
    };
    f.u32("tick", r.command.tick);
    for (name, &v) in FIN_CMDS.into_iter().zip(&r.command.surfaces) {
        f.f32(name, v);
    }
    f.f32("rpm_cmd", r.command.rpm);
    for (name, &v) in AXES.into_iter().zip(&r.virtual_command) {
        f.f32(name, v);
    }
    true
}

fn setpoint(source: &Source<'_>, f: &mut dyn Fields) -> bool {
    let Source::Record(Record {
        setpoint: Some(s), ..
    }) = source
    else {
        return false;
    };
    f.f32("heading_rad", s.heading);
    f.f32("depth_m", s.depth);
    f.f32("speed_m_s", s.speed);
    true
}

fn fins(source: &Source<'_>, f: &mut dyn Fields) -> bool {
    let Source::Record(r) = source else {
        return false;
    };
    for (name, &v) in FINS.into_iter().zip(&r.surfaces) {
        f.f64(name, v);
    }
    f.f64("rpm", r.rpm);
    true
}

fn mode(source: &Source<'_>, f: &mut dyn Fields) -> bool {
    let Source::Record(r) = source else {
        return false;
    };
    f.u8("mode", r.mode as u8);
    f.str("name", super::mode_name(r.mode));
    true
}

/// The fault flags' names in lower case (ROS 2 field names must be).
static FAULT_NAMES: std::sync::LazyLock<Vec<String>> = std::sync::LazyLock::new(|| {
    auv_core::FaultFlags::ALL
        .iter()
        .map(|(_, name)| name.to_ascii_lowercase())
        .collect()
});

fn faults(source: &Source<'_>, f: &mut dyn Fields) -> bool {
    let Source::Record(r) = source else {
        return false;
    };
    f.u16("bits", r.faults);
    let flags = auv_core::FaultFlags::from_bits(r.faults);
    for ((flag, _), name) in auv_core::FaultFlags::ALL.iter().zip(FAULT_NAMES.iter()) {
        f.bool(name.as_str(), flags.contains(*flag));
    }
    true
}

fn can(source: &Source<'_>, f: &mut dyn Fields) -> bool {
    let Source::Frame(t) = source else {
        return false;
    };
    f.u16("id", t.frame.id());
    f.bool("received", t.direction == Direction::Received);
    f.bytes("data", t.frame.payload());
    true
}

/// Every channel, in the order of their IDs in the file.
pub const CHANNELS: [Channel; 8] = [
    Channel {
        topic: "/plant/state",
        schema: "auv_sim/PlantState",
        fill: plant,
    },
    Channel {
        topic: "/sensors",
        schema: "auv_sim/SensorReading",
        fill: sensors,
    },
    Channel {
        topic: "/commands",
        schema: "auv_sim/Commands",
        fill: commands,
    },
    Channel {
        topic: "/setpoint",
        schema: "auv_sim/Setpoint",
        fill: setpoint,
    },
    Channel {
        topic: "/fins",
        schema: "auv_sim/Actuators",
        fill: fins,
    },
    Channel {
        topic: "/mode",
        schema: "auv_sim/Mode",
        fill: mode,
    },
    Channel {
        topic: "/faults",
        schema: "auv_sim/Faults",
        fill: faults,
    },
    Channel {
        topic: "/can",
        schema: "auv_sim/CanFrame",
        fill: can,
    },
];

/// The schema of `channel` (its fields, from one fill of a record or a frame).
pub fn schema(channel: &Channel) -> Schema {
    let record = Record {
        sensor: Some(protocol::SensorFrame::default()),
        setpoint: Some(protocol::Setpoint::default()),
        ..Record::default()
    };
    let mut schema = Schema::default();
    if !(channel.fill)(&Source::Record(&record), &mut schema)
        && let Some(frame) = protocol::Frame::new(0, &[0])
    {
        let tapped = Tapped {
            direction: Direction::Sent,
            frame,
        };
        let _ = (channel.fill)(&Source::Frame(&tapped), &mut schema);
    }
    schema
}

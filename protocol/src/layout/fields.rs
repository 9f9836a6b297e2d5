//! A message's field values by signal name, taken from the Rust value.

use crate::message::{ManualDemand, Message};

/// Every field of `message` with its signal name (as in [`super::signals`]), in wire order, widened
/// to f64 (exactly: every u32 and f32 is an f64); enums as their index, the manual demand's
/// variant as `demand`. For loggers and tools that want the values by name; the tests check
/// that each equals the bytes at its signal's offset.
pub fn fields(message: &Message, out: &mut dyn FnMut(&'static str, f64)) {
    const SURFACES: [&str; 5] = [
        "surface_0",
        "surface_1",
        "surface_2",
        "surface_3",
        "surface_4",
    ];
    let surfaces = |values: &[f32; crate::SURFACES], out: &mut dyn FnMut(&'static str, f64)| {
        for (name, value) in SURFACES.iter().zip(values) {
            out(name, f64::from(*value));
        }
    };
    match message {
        Message::Sensor(m) => {
            out("tick", f64::from(m.tick));
            for (name, value) in [
                ("roll", m.roll),
                ("pitch", m.pitch),
                ("heading", m.heading),
                ("roll_rate", m.roll_rate),
                ("pitch_rate", m.pitch_rate),
                ("yaw_rate", m.yaw_rate),
                ("depth", m.depth),
                ("speed", m.speed),
            ] {
                out(name, f64::from(value));
            }
            surfaces(&m.surfaces, out);
            out("rpm", f64::from(m.rpm));
        }
        Message::Actuator(m) => {
            out("tick", f64::from(m.tick));
            surfaces(&m.surfaces, out);
            out("rpm", f64::from(m.rpm));
            out("achieved_roll", f64::from(m.achieved.roll));
            out("achieved_pitch", f64::from(m.achieved.pitch));
            out("achieved_yaw", f64::from(m.achieved.yaw));
        }
        Message::ModeRequest(m) => out("request", f64::from(*m as u8)),
        Message::ManualCommand(m) => {
            out("rpm", f64::from(m.rpm));
            match &m.demand {
                ManualDemand::Surfaces(values) => {
                    out("demand", 0.0);
                    surfaces(values, out);
                }
                ManualDemand::Axes(axes) => {
                    out("demand", 1.0);
                    out("axes_roll", f64::from(axes.roll));
                    out("axes_pitch", f64::from(axes.pitch));
                    out("axes_yaw", f64::from(axes.yaw));
                }
            }
        }
        Message::Setpoint(m) => {
            out("heading", f64::from(m.heading));
            out("depth", f64::from(m.depth));
            out("speed", f64::from(m.speed));
        }
        Message::Status(m) => {
            out("tick", f64::from(m.tick));
            out("mode", f64::from(m.mode as u8));
            out("faults", f64::from(m.faults));
            for (name, value) in [
                ("overruns", m.overruns),
                ("step_time_us", m.step_time_us),
                ("link_errors", m.link.errors),
                ("link_wrong_sequence", m.link.wrong_sequence),
                ("link_repeated", m.link.repeated),
                ("link_lost", m.link.lost),
                ("link_timeouts", m.link.timeouts),
                ("link_ignored", m.link.ignored),
            ] {
                out(name, f64::from(value));
            }
        }
        Message::ParamSet(m) => {
            out("key", f64::from(m.key));
            out("value", f64::from(m.value));
        }
        Message::ParamAck(m) => {
            out("key", f64::from(m.key));
            out("status", f64::from(m.status as u8));
            out("value", f64::from(m.value));
        }
        Message::ParamGet(m) => out("key", f64::from(m.key)),
        Message::Heartbeat(m) => {
            out("node", f64::from(m.node.get()));
            out("state", f64::from(m.state as u8));
            out("version_major", f64::from(m.version.major));
            out("version_minor", f64::from(m.version.minor));
            out("uptime_ms", f64::from(m.uptime_ms));
        }
    }
}

//! `cargo xtask dbc [--check]`: `protocol/auv.dbc`, the bus described for CAN tools
//! (cantools, SavvyCAN, Vector tools, loggers), generated from the Rust definitions.
//!
//! Every message of `protocol` with its CAN ID, its one frame length and its producer; every
//! signal at the offset, type and unit of `protocol::layout` (which the protocol's tests
//! check against `encode`), the E2E CRC and counter included; the enum value tables
//! (`VAL_`); the status's fault bits as one 1-bit signal each, named by
//! `auv_core::FaultFlags::ALL`; CAN FD frames (`BusType` "CAN FD", `VFrameFormat`
//! StandardCAN_FD). Heartbeats are listed for the three named nodes (autopilot, simulator,
//! operator); every other node's has the same layout at `0x700 + node`.
//! The same command writes `docs/protocol.md` (`protocol_doc`). `--check` fails when a
//! committed file differs from what would be written (the CI's `layers` stage runs it).

use std::fmt::Write as _;
use std::fs;

use anyhow::{Context, Result, bail};
use auv_core::FaultFlags;
use protocol::layout::{self, Encoding, HEADER, Role, Signal};
use protocol::{MessageKind, NodeId, PROTOCOL_VERSION, Stream};

use crate::repo::Repo;

/// Where the file lives, from the repository root.
pub const PATH: &str = "protocol/auv.dbc";

/// The bus's nodes, as DBC names.
const NODES: [&str; 3] = ["Autopilot", "Simulator", "Operator"];

/// One DBC message: a kind on one CAN ID.
struct Message {
    id: u16,
    name: String,
    kind: MessageKind,
    producer: &'static str,
    comment: &'static str,
}

fn messages() -> Vec<Message> {
    let mut out = Vec::new();
    for kind in MessageKind::ALL {
        let (name, producer, comment) = describe(kind);
        if kind == MessageKind::Heartbeat {
            for (node, producer) in [
                (NodeId::AUTOPILOT, "Autopilot"),
                (NodeId::SIMULATOR, "Simulator"),
                (NodeId::OPERATOR, "Operator"),
            ] {
                out.push(Message {
                    id: Stream::heartbeat(node).can_id(),
                    name: format!("{name}_{producer}"),
                    kind,
                    producer,
                    comment,
                });
            }
        } else {
            out.push(Message {
                id: Stream::of(kind).can_id(),
                name: name.to_owned(),
                kind,
                producer,
                comment,
            });
        }
    }
    out
}

/// (message name, producer, comment) of a kind.
pub const fn describe(kind: MessageKind) -> (&'static str, &'static str, &'static str) {
    match kind {
        MessageKind::Actuator => (
            "ActuatorFrame",
            "Autopilot",
            "autopilot to actuators, once per tick",
        ),
        MessageKind::Sensor => (
            "SensorFrame",
            "Simulator",
            "sensors to autopilot, once per tick",
        ),
        MessageKind::ModeRequest => ("ModeRequest", "Operator", "operator: a mode change"),
        MessageKind::ManualCommand => (
            "ManualCommand",
            "Operator",
            "operator: surfaces and rpm in Manual mode",
        ),
        MessageKind::Setpoint => ("Setpoint", "Operator", "operator: what the loops steer to"),
        MessageKind::Status => (
            "Status",
            "Autopilot",
            "autopilot mode, faults and link health",
        ),
        MessageKind::ParamSet => ("ParamSet", "Operator", "operator: write one parameter"),
        MessageKind::ParamAck => ("ParamAck", "Autopilot", "answer to ParamSet or ParamGet"),
        MessageKind::ParamGet => ("ParamGet", "Operator", "operator: read one parameter"),
        MessageKind::Heartbeat => ("Heartbeat", "", "every node, at least 1 Hz"),
    }
}

/// The 16 fault bits: (bit, signal name), named from `FaultFlags::ALL`.
fn fault_bits() -> Vec<(u32, String)> {
    (0..16)
        .map(|bit| {
            let name = FaultFlags::ALL
                .iter()
                .find(|(flag, _)| flag.bits() == 1 << bit)
                .map_or_else(
                    || format!("fault_reserved_{bit}"),
                    |(_, name)| format!("fault_{}", name.to_lowercase()),
                );
            (bit, name)
        })
        .collect()
}

fn signal_line(out: &mut String, signal: &Signal) {
    let bits = signal.encoding.size() * 8;
    let start = signal.offset * 8;
    let (sign, range) = match signal.encoding {
        Encoding::F32 => ('-', "[-3.4E+038|3.4E+038]".to_owned()),
        _ => ('+', format!("[0|{}]", (1u64 << bits) - 1)),
    };
    let mux = match signal.role {
        Role::Plain => String::new(),
        Role::Multiplexer => " M".to_owned(),
        Role::Muxed(value) => format!(" m{value}"),
    };
    let _ = writeln!(
        out,
        " SG_ {}{mux} : {start}|{bits}@1{sign} (1,0) {range} \"{}\" Vector__XXX",
        signal.name, signal.unit
    );
}

/// The whole file.
pub fn render() -> String {
    let messages = messages();
    let faults = fault_bits();
    let mut out = String::new();
    let _ = writeln!(
        out,
        "VERSION \"auv-protocol {}.{}\"\n",
        PROTOCOL_VERSION.major, PROTOCOL_VERSION.minor
    );
    out.push_str("NS_ :\n\tCM_\n\tBA_DEF_\n\tBA_\n\tVAL_\n\tBA_DEF_DEF_\n\tSIG_VALTYPE_\n\n");
    out.push_str("BS_:\n\n");
    let _ = writeln!(out, "BU_: {}\n", NODES.join(" "));
    for message in &messages {
        let len = layout::frame_len(message.kind);
        let _ = writeln!(
            out,
            "BO_ {} {}: {len} {}",
            message.id, message.name, message.producer
        );
        for signal in &HEADER {
            signal_line(&mut out, signal);
        }
        for signal in layout::signals(message.kind) {
            if message.kind == MessageKind::Status && signal.name == "faults" {
                for (bit, name) in &faults {
                    let start = signal.offset * 8 + *bit as usize;
                    let _ = writeln!(
                        out,
                        " SG_ {name} : {start}|1@1+ (1,0) [0|1] \"\" Vector__XXX"
                    );
                }
            } else {
                signal_line(&mut out, signal);
            }
        }
        out.push('\n');
    }
    let _ = writeln!(
        out,
        "CM_ \"AUV autopilot bus, protocol {}.{}: generated by cargo xtask dbc from protocol::layout; do not edit. \
         E2E: CRC-16/CCITT-FALSE over bytes 2.., data ID (0xA000 | CAN ID) and frame length, little-endian (protocol/README.md).\";",
        PROTOCOL_VERSION.major, PROTOCOL_VERSION.minor
    );
    for message in &messages {
        let _ = writeln!(out, "CM_ BO_ {} \"{}\";", message.id, message.comment);
        for signal in HEADER.iter().chain(layout::signals(message.kind)) {
            if message.kind == MessageKind::Status && signal.name == "faults" {
                for (bit, name) in &faults {
                    let _ = writeln!(
                        out,
                        "CM_ SG_ {} {name} \"fault bit {bit} (docs/faults.md)\";",
                        message.id
                    );
                }
            } else {
                let _ = writeln!(
                    out,
                    "CM_ SG_ {} {} \"{}\";",
                    message.id, signal.name, signal.comment
                );
            }
        }
    }
    out.push_str("BA_DEF_ \"BusType\" STRING ;\n");
    out.push_str(
        "BA_DEF_ BO_ \"VFrameFormat\" ENUM \"StandardCAN\",\"ExtendedCAN\",\"reserved\",\"reserved\",\
         \"reserved\",\"reserved\",\"reserved\",\"reserved\",\"reserved\",\"reserved\",\"reserved\",\
         \"reserved\",\"reserved\",\"reserved\",\"StandardCAN_FD\",\"ExtendedCAN_FD\";\n",
    );
    out.push_str("BA_DEF_ BO_ \"CANFD_BRS\" ENUM \"0\",\"1\";\n");
    out.push_str("BA_DEF_DEF_ \"BusType\" \"CAN FD\";\n");
    out.push_str("BA_DEF_DEF_ \"VFrameFormat\" \"StandardCAN_FD\";\n");
    out.push_str("BA_DEF_DEF_ \"CANFD_BRS\" \"1\";\n");
    out.push_str("BA_ \"BusType\" \"CAN FD\";\n");
    for message in &messages {
        let _ = writeln!(out, "BA_ \"VFrameFormat\" BO_ {} 14;", message.id);
    }
    for message in &messages {
        for signal in layout::signals(message.kind)
            .iter()
            .filter(|s| !s.values.is_empty())
        {
            let _ = write!(out, "VAL_ {} {}", message.id, signal.name);
            for (value, name) in signal.values {
                let _ = write!(out, " {value} \"{name}\"");
            }
            out.push_str(" ;\n");
        }
    }
    for message in &messages {
        for signal in layout::signals(message.kind) {
            if signal.encoding == Encoding::F32 {
                let _ = writeln!(out, "SIG_VALTYPE_ {} {} : 1;", message.id, signal.name);
            }
        }
    }
    out
}

/// Writes the DBC and `docs/protocol.md`, or (`check`) fails when a committed one is stale.
pub fn run(repo: &Repo, check: bool) -> Result<()> {
    for (file, wanted) in [
        (PATH, render()),
        (crate::protocol_doc::PATH, crate::protocol_doc::render()),
    ] {
        let path = repo.root().join(file);
        if check {
            let committed = fs::read_to_string(&path).with_context(|| format!("read {file}"))?;
            if committed != wanted {
                bail!("{file} is stale: run `cargo xtask dbc` and commit it");
            }
            println!("dbc: {file} matches the protocol's definitions");
        } else {
            fs::write(&path, wanted).with_context(|| format!("write {file}"))?;
            println!("dbc: wrote {file}");
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_kind_is_described_once_per_can_id() {
        let messages = messages();
        assert_eq!(messages.len(), MessageKind::ALL.len() + 2);
        let mut ids: Vec<u16> = messages.iter().map(|m| m.id).collect();
        ids.dedup();
        assert_eq!(ids.len(), messages.len());
        assert!(messages.iter().all(|m| NODES.contains(&m.producer)));
    }

    #[test]
    fn fault_bits_follow_the_core_flags() {
        let bits = fault_bits();
        assert_eq!(bits[0].1, "fault_sensor_stale");
        assert_eq!(bits[10].1, "fault_leak");
        assert_eq!(bits[15].1, "fault_reserved_15");
    }

    #[test]
    fn floats_are_ieee_signals_and_enums_have_value_tables() {
        let dbc = render();
        assert!(dbc.contains(" SG_ depth : 248|32@1- "), "{dbc}");
        assert!(dbc.contains("SIG_VALTYPE_ 32 depth : 1;"));
        assert!(dbc.contains(
            "VAL_ 64 mode 0 \"Idle\" 1 \"Manual\" 2 \"Autopilot\" 3 \"Failsafe\" 4 \"Surface\" ;"
        ));
        assert!(dbc.contains(" SG_ demand M : 56|8@1+ "));
        assert!(dbc.contains(" SG_ axes_yaw m1 : 128|32@1- "));
        assert!(dbc.contains("BA_ \"VFrameFormat\" BO_ 1793 14;"));
    }
}

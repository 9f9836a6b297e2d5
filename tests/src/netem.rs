//! Bus faults injected by the kernel: `tc qdisc … netem` (loss, delay) on a vcan loaded
//! with `echo=1`, and what a receiver should have counted, judged from a capture.
//!
//! With `echo=1` the vcan driver loops frames back after the interface's queueing
//! discipline, so a frame netem drops reaches no socket at all: candump sees exactly the
//! frames the autopilot sees, and the capture is the ground truth of what was lost.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;

use protocol::{Decoded, Message, MessageKind, NodeId, Stream};

use crate::hil::{required, text, tool};

/// A netem discipline on an interface, removed when dropped (also when the test fails), so
/// that the next test on the bus starts clean.
pub struct Netem {
    iface: String,
}

impl Netem {
    /// `tc qdisc replace dev <iface> root netem <spec...>` (`["loss", "10%"]`).
    ///
    /// # Panics
    /// When tc fails (no `sch_netem` module, not root).
    pub fn apply(iface: &str, spec: &[&str]) -> Self {
        let mut args = vec!["qdisc", "replace", "dev", iface, "root", "netem"];
        args.extend_from_slice(spec);
        tc(&args);
        Self {
            iface: iface.to_owned(),
        }
    }
}

impl Drop for Netem {
    fn drop(&mut self) {
        let _ = Command::new(tool("tc"))
            .args(["qdisc", "del", "dev", &self.iface, "root"])
            .output();
    }
}

fn tc(args: &[&str]) {
    let output = Command::new(tool("tc"))
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("start tc: {e}"));
    assert!(
        output.status.success(),
        "tc {}: {}",
        args.join(" "),
        text(&output)
    );
}

/// True when netem on vcan reaches local sockets (vcan loaded with `echo=1`: the HIL runner
/// says so in `AUV_VCAN_ECHO`); otherwise says why `test` does not run.
///
/// # Panics
/// When `AUV_HIL_REQUIRED=1` and it does not: a fault that cannot be injected is a failure.
pub fn available(test: &str) -> bool {
    let echo = std::env::var("AUV_VCAN_ECHO").is_ok_and(|v| v == "1");
    assert!(
        echo || !required(),
        "{test}: AUV_HIL_REQUIRED=1 but vcan was not loaded with echo=1 (netem would drop nothing \
         local sockets see)"
    );
    if !echo {
        println!("{test}: vcan without echo=1: netem cannot drop local frames; not run here");
    }
    echo
}

/// Largest counter step a receiver with the node's windows accepts on `stream`, or `None`
/// for a stream it does not receive (its own).
pub type Window = dyn Fn(Stream) -> Option<u8>;

/// What an AUTOSAR E2E Profile 5 receiver (docs: `protocol/src/monitor.rs`) counts over the
/// frames of a capture, stream by stream, worked out here independently of the node's code.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Expected {
    /// Frames missing between accepted ones (delta 2 ..= window: delta − 1 each).
    pub lost: u32,
    /// Frames refused for a jump beyond the window (or a first counter other than 0).
    pub wrong_sequence: u32,
    /// Frames repeating the last counter.
    pub repeated: u32,
    /// The sensor frames accepted, by their tick.
    pub accepted_sensor_ticks: Vec<u32>,
}

/// Counts `frames` (decoded, in bus order) as a receiver with `window` would.
pub fn expected(frames: &[Decoded], window: &Window) -> Expected {
    let mut last: BTreeMap<u16, u8> = BTreeMap::new();
    let mut out = Expected::default();
    for frame in frames {
        let Some(max_delta) = window(frame.stream) else {
            continue;
        };
        let id = frame.stream.can_id();
        let accepted = match last.insert(id, frame.counter) {
            // A stream's first frame is in sequence only with counter 0 (Profile 5 starts
            // from 0xFF).
            None => frame.counter == 0,
            Some(previous) => match frame.counter.wrapping_sub(previous) {
                0 => {
                    out.repeated += 1;
                    // A repeat keeps the reference counter (it is the same anyway).
                    continue;
                }
                1 => true,
                delta if delta <= max_delta => {
                    out.lost += u32::from(delta - 1);
                    true
                }
                _ => false,
            },
        };
        if !accepted {
            out.wrong_sequence += 1;
            continue;
        }
        if let Message::Sensor(sensor) = frame.message {
            out.accepted_sensor_ticks.push(sensor.tick);
        }
    }
    out
}

/// The node's windows (`auv_node::NodeConfig::new`), for the streams the autopilot
/// receives: sensor frames, operator commands and the heartbeats it watches.
pub fn autopilot_window(stream: Stream) -> Option<u8> {
    let config = auv_node::NodeConfig::new(10_000).expect("a valid period");
    match stream.kind {
        MessageKind::Sensor => Some(config.sensor.max_delta_counter()),
        MessageKind::ModeRequest
        | MessageKind::ManualCommand
        | MessageKind::Setpoint
        | MessageKind::ParamSet
        | MessageKind::ParamGet => Some(config.operator.max_delta_counter()),
        MessageKind::Heartbeat
            if stream.node == Some(NodeId::OPERATOR) || stream.node == Some(NodeId::SIMULATOR) =>
        {
            Some(config.peer.max_delta_counter())
        }
        _ => None,
    }
}

/// The decoded frames of a candump log, in bus order (frames that fail to decode, such as
/// a flood with bad CRCs, are left out: they never reach a stream's counter check).
///
/// # Panics
/// When the log cannot be read.
pub fn captured_frames(log: &Path) -> Vec<Decoded> {
    let text = std::fs::read_to_string(log).expect("read the candump capture");
    text.lines()
        .filter_map(crate::peers::decode_frame)
        .collect()
}

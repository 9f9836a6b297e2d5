//! The autopilot binary in real time over vcan, with this test (or python-can) as the other
//! nodes, and the loss of either end:
//!
//! - the sensor stream stops: SENSOR_STALE 3 ticks after the last sample used, Failsafe,
//!   fins slewing back to neutral (docs/faults.md, row 2);
//! - the operator's heartbeat stops while armed: OPERATOR_LINK after the 3 s peer window,
//!   Surface;
//! - the simulator never starts: the autopilot refuses to arm (python-can's request) and
//!   raises SENSOR_STALE at its boot deadline, within 1 s (row 3);
//! - python-can writes a parameter and gets the acknowledgement, E2E-checked by its own code;
//! - the autopilot process is stopped (SIGSTOP): the simulator's link reports it lost within
//!   3 ticks in real time (row 13), and a lock-step exchange fails by its timeout, not a hang.
//!
//! Detection is judged in control ticks (the Status tick), never in wall time. `candump`
//! (can-utils) records every run, and each test checks its capture too: a peer we did not
//! write sees the same fault.

use std::collections::BTreeMap;
use std::fs;
use std::path::Path;
use std::time::Duration;

use auv_bus::Bus;
use auv_core::FaultFlags;
use auv_linux::WaitBus;
use auv_linux::can::SocketCanBus;
use auv_linux::clock::{Clock, MonotonicClock};
use host_sim::link::{BusLink, FlightComputer, LinkError, Timing};
use integration_tests::hil::{self, Process, Vcan};
use integration_tests::peers::{self, Candump, captured};
use protocol::{
    ActuatorFrame, Message, Mode, ModeRequest, NodeId, NodeState, SensorFrame, Setpoint, Status,
    Transmitter,
};

/// Thresholds of this file.
struct Options {
    /// Control rate of the autopilot. The checks are in ticks, so any rate proves the logic;
    /// 10 Hz keeps the TCG VM's scheduling jitter (tens of ms) well inside one period.
    rate_hz: u32,
    /// Ticks the simulator's link may take to call the autopilot lost (3 + frames in flight).
    loss_detection_ticks: u32,
}

const OPTIONS: Options = Options {
    rate_hz: 10,
    loss_detection_ticks: 6,
};

/// `FailsafeParams::stale_ticks` of the remus100 preset the autopilot flies.
fn stale_ticks() -> u32 {
    u32::from(auv_core::presets::remus100().failsafe.stale_ticks)
}

/// `FailsafeParams::boot_deadline` of the preset, in ticks at [`Options::rate_hz`].
fn boot_deadline_ticks() -> u32 {
    let seconds = f64::from(auv_core::presets::remus100().failsafe.boot_deadline.get());
    // A few seconds at 10 Hz: a small positive whole number.
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let ticks = (seconds * f64::from(OPTIONS.rate_hz)).round() as u32;
    ticks
}

fn period() -> Duration {
    Duration::from_secs(1) / OPTIONS.rate_hz
}

fn autopilot(vcan: &Vcan, mode: &str, name: &str) -> Process {
    let rate = OPTIONS.rate_hz.to_string();
    let args = [
        "--mode",
        mode,
        "--rate",
        rate.as_str(),
        "--preset",
        "remus100",
    ];
    hil::start_autopilot(&vcan.iface, &vcan.results, name, &args)
}

fn report(vcan: &Vcan, name: &str) -> serde_json::Value {
    hil::autopilot_report(&vcan.results, name)
}

/// One step of the autopilot as seen on the bus: its Status and the actuator frame after it.
#[derive(Clone, Copy, Debug)]
struct Step {
    status: Status,
    actuator: Option<ActuatorFrame>,
}

/// The simulator's and operator's side, played by this test.
struct Peer {
    bus: SocketCanBus,
    tx: Transmitter,
    /// The operator console's own transmitter (its heartbeat).
    operator: Transmitter,
    steps: BTreeMap<u32, Step>,
    last_status: Option<u32>,
    heartbeats: Vec<NodeState>,
}

impl Peer {
    fn open(iface: &str) -> Self {
        Self {
            bus: SocketCanBus::open(iface).expect("open the bus"),
            tx: Transmitter::new(),
            operator: Transmitter::new(),
            steps: BTreeMap::new(),
            last_status: None,
            heartbeats: Vec::new(),
        }
    }

    fn send(&mut self, message: &Message) {
        let frame = self.tx.encode(message).expect("encode");
        self.bus.send(&frame).expect("send");
    }

    /// The operator console's heartbeat at its tick `k`.
    fn send_operator_heartbeat(&mut self, k: u32) {
        let beat = Message::Heartbeat(protocol::Heartbeat {
            node: NodeId::OPERATOR,
            state: NodeState::Operational,
            version: protocol::PROTOCOL_VERSION,
            uptime_ms: k * 1000 / OPTIONS.rate_hz,
        });
        let frame = self.operator.encode(&beat).expect("encode");
        self.bus.send(&frame).expect("send");
    }

    /// [`sensor`] on healthy actuators: the measured surfaces and rpm are the last command
    /// seen on the bus.
    fn echoed_sensor(&self, tick: u32) -> SensorFrame {
        let mut frame = sensor(tick);
        if let Some(a) = self.steps.values().rev().find_map(|s| s.actuator) {
            frame.surfaces = a.surfaces;
            frame.rpm = a.rpm;
        }
        frame
    }

    /// Receives until `deadline` (monotonic clock).
    fn pump(&mut self, deadline: Duration) {
        let clock = MonotonicClock;
        loop {
            while let Ok(frame) = self.bus.receive() {
                let Ok(decoded) = protocol::decode(frame.id(), frame.payload()) else {
                    continue;
                };
                match decoded.message {
                    Message::Status(status) => {
                        self.last_status = Some(status.tick);
                        self.steps.insert(
                            status.tick,
                            Step {
                                status,
                                actuator: None,
                            },
                        );
                    }
                    Message::Actuator(actuator) => {
                        if let Some(step) = self.last_status.and_then(|t| self.steps.get_mut(&t)) {
                            step.actuator = Some(actuator);
                        }
                    }
                    Message::Heartbeat(beat) if beat.node == NodeId::AUTOPILOT => {
                        self.heartbeats.push(beat.state);
                    }
                    _ => {}
                }
            }
            let now = clock.now();
            if now >= deadline {
                return;
            }
            let _ = self.bus.wait(Some(deadline.saturating_sub(now)));
        }
    }

    /// The operator's part of tick `k`: a setpoint at tick 10, then Autopilot requested
    /// every 4 ticks from tick 12 until the autopilot is armed.
    fn operate(&mut self, k: u32) {
        if k == 10 {
            self.send(&Message::Setpoint(Setpoint {
                heading: 0.1,
                depth: 5.0,
                speed: 1.5,
            }));
        }
        if k >= 12 && k.is_multiple_of(4) && !self.armed() {
            self.send(&Message::ModeRequest(ModeRequest::Autopilot));
        }
    }

    /// The steps seen, in tick order, also written to `steps.txt` in `results`.
    fn steps(&self, results: &Path) -> Vec<Step> {
        let steps: Vec<Step> = self.steps.values().copied().collect();
        fs::write(results.join("steps.txt"), format!("{steps:#?}")).expect("write steps");
        steps
    }

    fn armed(&self) -> bool {
        self.steps
            .values()
            .any(|s| s.status.mode == Mode::Autopilot)
    }
}

/// The autopilot's Status frames in a capture.
fn captured_statuses(log: &Path) -> Vec<Status> {
    captured(log)
        .into_iter()
        .filter_map(|m| match m {
            Message::Status(status) => Some(status),
            _ => None,
        })
        .collect()
}

fn sensor(tick: u32) -> SensorFrame {
    hil::drifting_sensor(tick, 0.1, 1e-4)
}

/// A real-time autopilot on vcan (results under `name`), `candump` recording, this test's
/// peer on the bus, and the monotonic time of the peer's tick 0 (one period from now);
/// `None` where vcan is absent (said by [`hil::vcan`]).
fn realtime_run(name: &str) -> Option<(Vcan, Candump, Process, Peer, Duration)> {
    let vcan = hil::vcan(name)?;
    let candump = Candump::start(&vcan.iface, &vcan.results, "candump");
    let process = autopilot(&vcan, "realtime", "autopilot");
    let peer = Peer::open(&vcan.iface);
    let start = MonotonicClock.now() + period();
    Some((vcan, candump, process, peer, start))
}

/// Listens until `until`, then stops the autopilot and candump: the steps seen (the
/// autopilot must have armed) and the Status frames candump captured.
fn finish(
    mut process: Process,
    candump: Candump,
    peer: &mut Peer,
    results: &Path,
    until: Duration,
) -> (Vec<Step>, Vec<Status>) {
    peer.pump(until);
    let _ = process.stop();
    let capture = candump.stop();
    let steps = peer.steps(results);
    assert!(peer.armed(), "never armed (see steps.txt)");
    (steps, captured_statuses(&capture))
}

/// The step that used the sensor frame of `tick`.
fn step_using(steps: &[Step], tick: u32) -> &Step {
    steps
        .iter()
        .find(|s| s.actuator.is_some_and(|a| a.tick == tick))
        .unwrap_or_else(|| panic!("no step used the sensor frame of tick {tick}"))
}

/// candump (a peer we did not write) saw `status` too.
fn assert_captured(seen: &[Status], status: &Status) {
    assert!(
        seen.contains(status),
        "the capture lacks the Status of tick {} ({} statuses captured)",
        status.tick,
        seen.len()
    );
}

fn stale(status: &Status) -> bool {
    FaultFlags::from_bits(status.faults).contains(FaultFlags::SENSOR_STALE)
}

#[test]
fn a_silent_sensor_stream_trips_the_stale_fault_three_ticks_after_the_last_sample() {
    let Some((vcan, candump, process, mut peer, start)) = realtime_run("silent_sensor_stream")
    else {
        return;
    };
    let last_sample = 40_u32;
    for k in 0..=last_sample {
        peer.pump(start + period() * k);
        peer.send(&Message::Sensor(sensor(k)));
        peer.operate(k);
    }
    // Two more seconds without sensor frames: the trip comes 3 ticks after the last sample
    // and the heartbeat once every `rate_hz` steps, so at least one heartbeat after the trip
    // lands inside the window whatever the phase of the autopilot's heartbeat (with one
    // second the beat after the trip could fall just past the window's end).
    let until = start + period() * (last_sample + 2 * OPTIONS.rate_hz);
    let (steps, seen) = finish(process, candump, &mut peer, &vcan.results, until);
    let used_last = step_using(&steps, last_sample);
    let tripped = steps
        .iter()
        .find(|s| stale(&s.status) && s.status.tick > used_last.status.tick)
        .expect("SENSOR_STALE after the stream stopped");
    assert!(
        !steps
            .iter()
            .any(|s| stale(&s.status) && s.status.tick <= used_last.status.tick),
        "stale before the stream stopped (jitter?): see steps.txt"
    );
    assert_eq!(
        tripped.status.tick - used_last.status.tick,
        stale_ticks(),
        "detection delay in ticks"
    );
    assert_eq!(tripped.status.mode, Mode::Failsafe);
    // From the trip on, every fin slews toward neutral and ends there; the rpm ramps down.
    let after: Vec<ActuatorFrame> = steps
        .iter()
        .filter(|s| s.status.tick >= tripped.status.tick)
        .filter_map(|s| s.actuator)
        .collect();
    for pair in after.windows(2) {
        for (a, b) in pair[0].surfaces.iter().zip(pair[1].surfaces.iter()) {
            assert!(
                b.abs() <= a.abs(),
                "a fin moved away from neutral: {pair:?}"
            );
        }
        assert!(pair[1].rpm <= pair[0].rpm, "rpm rose in Failsafe: {pair:?}");
    }
    let last = after.last().expect("actuator frames after the trip");
    assert!(last.surfaces.iter().all(|a| *a == 0.0), "{last:?}");
    // The heartbeat (every 10 steps) announces the fault.
    assert!(
        peer.heartbeats.contains(&NodeState::Fault),
        "{:?}",
        peer.heartbeats
    );
    // candump saw the same Status frame: the same tick, stale and in Failsafe.
    assert_captured(&seen, &tripped.status);
    assert!(
        !seen
            .iter()
            .any(|s| stale(s) && s.tick <= used_last.status.tick),
        "candump saw SENSOR_STALE before the stream stopped"
    );
}

#[test]
fn a_silent_operator_heartbeat_raises_operator_link_and_surfaces() {
    let Some((vcan, candump, process, mut peer, start)) = realtime_run("silent_operator") else {
        return;
    };
    // NodeConfig::new: a peer's heartbeat is stale 3 s after the last one.
    let window = 3 * OPTIONS.rate_hz;
    let last_beat = 20_u32;
    let end = last_beat + window + 15;
    for k in 0..=end {
        peer.pump(start + period() * k);
        peer.send(&Message::Sensor(peer.echoed_sensor(k)));
        if k <= last_beat && k.is_multiple_of(OPTIONS.rate_hz) {
            peer.send_operator_heartbeat(k);
        }
        peer.operate(k);
    }
    let until = start + period() * (end + 2);
    let (steps, seen) = finish(process, candump, &mut peer, &vcan.results, until);
    // The step that used the sensor frame sent just before the last heartbeat.
    let beat_step = step_using(&steps, last_beat).status.tick;
    let operator_link =
        |s: &Status| FaultFlags::from_bits(s.faults).contains(FaultFlags::OPERATOR_LINK);
    let tripped = steps
        .iter()
        .find(|s| operator_link(&s.status))
        .expect("OPERATOR_LINK after the operator fell silent (see steps.txt)");
    // Stale when more than `window` ticks passed since the beat was received (in the step
    // before `beat_step` or the one after it): the trip comes window + 1 ± 1 ticks later.
    let delay = tripped.status.tick - beat_step;
    assert!(
        (window..=window + 3).contains(&delay),
        "OPERATOR_LINK {delay} ticks after the last heartbeat (window {window}): see steps.txt"
    );
    assert_eq!(tripped.status.mode, Mode::Surface, "{:?}", tripped.status);
    assert_eq!(
        FaultFlags::from_bits(tripped.status.faults),
        FaultFlags::OPERATOR_LINK,
        "only the operator link: {:?}",
        tripped.status
    );
    // Armed and fault-free until then (healthy actuators, a live sensor stream).
    assert!(
        steps
            .iter()
            .filter(|s| s.status.tick < tripped.status.tick)
            .all(|s| s.status.faults == 0),
        "a fault before the operator link was lost: see steps.txt"
    );
    // candump saw the same Status frame.
    assert_captured(&seen, &tripped.status);
}

#[test]
fn the_autopilot_refuses_to_arm_and_faults_when_the_simulator_never_starts() {
    let Some(vcan) = hil::vcan("simulator_never_starts") else {
        return;
    };
    let mut process = autopilot(&vcan, "realtime", "autopilot");
    let mut peer = Peer::open(&vcan.iface);
    let clock = MonotonicClock;
    peer.pump(clock.now() + Duration::from_millis(500));
    // An independent operator console asks to arm before any sensor frame: refused.
    let _ = peers::operator(&vcan.iface, &["mode", "autopilot"]);
    let deadline = boot_deadline_ticks();
    let ticks = 10 * deadline;
    let started = clock.now();
    while peer.steps.keys().next_back().is_none_or(|t| *t < ticks) {
        assert!(
            clock.now() - started < Duration::from_secs(120),
            "no status frames"
        );
        peer.pump(clock.now() + Duration::from_millis(100));
    }
    let _ = process.stop();
    let steps: Vec<Step> = peer.steps.values().copied().collect();
    assert!(
        steps
            .iter()
            .all(|s| !matches!(s.status.mode, Mode::Autopilot | Mode::Manual))
    );
    let tripped = steps
        .iter()
        .find(|s| stale(&s.status))
        .expect("SENSOR_STALE without a simulator");
    // Raised at the boot deadline (the steps' dt summed in f32: one tick either way).
    assert!(
        (deadline - 1..=deadline + 1).contains(&tripped.status.tick),
        "tripped at step {} (deadline {deadline} ticks)",
        tripped.status.tick
    );
    let ap = report(&vcan, "autopilot");
    assert!(ap["node"]["refused_commands"].as_u64() >= Some(1), "{ap:#}");
}

#[test]
fn an_independent_peer_writes_a_parameter_and_gets_its_acknowledgement() {
    let Some(vcan) = hil::vcan("parameter_write") else {
        return;
    };
    let mut process = autopilot(&vcan, "realtime", "autopilot");
    let answer = peers::operator(&vcan.iface, &["param", "7", "1.5"]);
    let _ = process.stop();
    let ack: serde_json::Value = serde_json::from_str(answer.trim()).expect("operator.py JSON");
    // ParamStatus::UnknownKey is variant 1: no parameter has key 7 (docs/parameters.md).
    assert_eq!(ack["crc_ok"], true, "{ack}");
    assert_eq!(ack["key"], 7, "{ack}");
    assert_eq!(ack["status"], 1, "{ack}");
    assert_eq!(ack["value"], "nan", "{ack}");
    assert_eq!(ack["len"], 12, "{ack}");
}

#[test]
fn a_stopped_autopilot_is_detected_by_the_realtime_link_within_three_ticks() {
    let Some(vcan) = hil::vcan("autopilot_stopped_realtime") else {
        return;
    };
    let candump = Candump::start(&vcan.iface, &vcan.results, "candump");
    let mut process = autopilot(&vcan, "realtime", "autopilot");
    let bus = SocketCanBus::open(&vcan.iface).expect("open the bus");
    let mut link = BusLink::new(
        bus,
        vcan.iface.clone(),
        Timing::Realtime,
        period().as_secs_f64(),
        Duration::from_secs(2),
    )
    .expect("link");
    let stop_at = 30;
    let mut failure = None;
    for k in 0..stop_at + 20 {
        if k == stop_at {
            process.signal("STOP");
        }
        match link.exchange(k, Some(&sensor(k)), &[]) {
            Ok(_) => {}
            Err(error) => {
                failure = Some((k, error));
                break;
            }
        }
    }
    let capture = candump.stop();
    process.signal("CONT");
    let _ = process.stop();
    let stats = link.stats();
    println!(
        "real-time round trip over {} ({}): {}",
        vcan.iface,
        vcan.place,
        stats.round_trip.summary()
    );
    let (k, error) = failure.expect("the link never noticed the stopped autopilot");
    assert!(matches!(error, LinkError::Timeout { .. }), "{error}");
    assert!(
        k > stop_at && k <= stop_at + OPTIONS.loss_detection_ticks,
        "lost at exchange {k} (stopped at {stop_at}): {error}"
    );
    // candump, in bus order (stopped before the autopilot was continued): its Status frames
    // were there before the stop; after the sensor frame sent right after the stop, at most
    // the frames already in flight.
    let messages = captured(&capture);
    assert!(
        messages.iter().any(|m| matches!(m, Message::Status(_))),
        "candump saw no Status before the stop"
    );
    let after_the_stop = messages
        .iter()
        .position(|m| matches!(m, Message::Sensor(s) if s.tick == stop_at))
        .expect("candump saw the sensor frame sent after the stop");
    let answers = messages[after_the_stop..]
        .iter()
        .filter(|m| matches!(m, Message::Status(_)))
        .count();
    let in_flight = usize::try_from(OPTIONS.loss_detection_ticks - 3).unwrap_or(usize::MAX);
    assert!(
        answers <= in_flight,
        "candump saw the stopped autopilot step {answers} times"
    );
}

#[test]
fn a_stopped_autopilot_fails_a_lockstep_run_by_its_timeout_not_a_hang() {
    let Some(vcan) = hil::vcan("autopilot_stopped_lockstep") else {
        return;
    };
    let candump = Candump::start(&vcan.iface, &vcan.results, "candump");
    let mut process = autopilot(&vcan, "lockstep", "autopilot");
    process.signal("STOP");
    let scenario = integration_tests::scenarios::HEADING_STEP.write(&vcan.results);
    let output = hil::run(
        &hil::bin("host-sim"),
        [
            "run",
            &scenario.display().to_string(),
            "--bus",
            vcan.iface.as_str(),
            "--out",
            &vcan.results.join("out").display().to_string(),
            "--no-plots",
            "--bus-timeout-ms",
            "3000",
        ],
        Duration::from_secs(300),
    );
    // Stopped before the autopilot continues: what it sends then is not an answer.
    let capture = candump.stop();
    process.signal("CONT");
    let _ = process.stop();
    let text = hil::text(&output);
    assert!(
        !output.status.success(),
        "the run succeeded without an autopilot: {text}"
    );
    assert!(text.contains("no actuator frame within 3000 ms"), "{text}");
    // candump: the simulator's first exchange went out and nothing ever answered it.
    let messages = captured(&capture);
    assert!(
        messages.iter().any(|m| matches!(m,
            Message::Heartbeat(beat) if beat.node == NodeId::SIMULATOR)),
        "candump did not see the simulator's sync"
    );
    assert!(
        !messages.iter().any(|m| matches!(m, Message::Actuator(_))),
        "an actuator frame from a stopped autopilot"
    );
}

//! Frame loss, delay and a flood on the bus, with the `autopilot` binary in real time over
//! vcan (the fault matrix's bus rows, docs/faults.md):
//!
//! - 1 %, 10 % and 50 % loss (`tc qdisc … netem loss`), this test playing simulator and
//!   operator: the node's E2E counters equal what a Profile 5 receiver counts over candump's
//!   capture (netem drops a frame before any socket sees it), and SENSOR_STALE trips on the
//!   third step without an accepted sample, or never when no such run occurred;
//! - 1 % loss and 2 ms delay with the plant (`host-sim run --mode realtime`): the heading
//!   step still meets its figures, and the node's counters again match the capture;
//! - a flood (`cangen -g 0`) of a high-priority ID outside the table and of the sensor ID with
//!   bad CRCs while the plant flies: the loop keeps its period, the flood is counted, and the
//!   vehicle stays in Autopilot or the test names the failsafe it entered (`flood.txt`).
//!
//! Real-time runs use the release binaries: a debug plant is slower than real time in the
//! TCG VM.

use std::fs;
use std::path::Path;
use std::time::Duration;

use auv_bus::Bus;
use auv_core::FaultFlags;
use auv_linux::WaitBus;
use auv_linux::can::SocketCanBus;
use auv_linux::clock::{Clock, MonotonicClock};
use integration_tests::hil::{self, Process, Vcan};
use integration_tests::netem::{self, Expected, Netem};
use integration_tests::peers::Candump;
use integration_tests::scenarios::HEADING_STEP;
use protocol::{
    Message, Mode, ModeRequest, NodeId, NodeState, SensorFrame, Setpoint, Status, Transmitter,
};

/// Thresholds and sizes of this file.
struct Options {
    /// Control rate of the peer-driven runs (10 Hz: the peer answers each Status about a
    /// period before the next step, so the VM's jitter of tens of ms stays well inside it).
    peer_rate_hz: u32,
    /// Steps flown under loss in the peer-driven runs.
    lossy_steps: u32,
    /// Control rate of the flights with the plant: the scenario's own. Real time over a bus
    /// adds a period of transport delay to the sensor's 10 ms; the REMUS heading loop keeps
    /// its figures up to about 40 ms in all and limit-cycles (±2.5°, rudder saturating) from
    /// about 50 ms, so at 50 Hz (10 + 20 ms + jitter) it is at the edge, at 100 Hz it is not.
    flight_rate_hz: u32,
    heading_overshoot_percent: f64,
    heading_settling_s: f64,
    heading_steady_error_deg: f64,
    /// The flood starts this long after the simulator and lasts `flood_s`.
    flood_start_s: u64,
    flood_s: u64,
    /// `autopilot --overrun-steps`: the TCG VM on a shared host stalls for tens of ms now
    /// and then, which is not what these tests are about (10 steps: 100 ms at 100 Hz, 1 s at
    /// 10 Hz). The flood test judges the period by the deadlines missed instead.
    overrun_steps: &'static str,
    /// Deadlines the loop may miss during the flood flight, in % of its steps (a few VM
    /// stalls; a loop held by the flood misses every deadline of it).
    missing_steps_percent: f64,
    run_timeout: Duration,
}

const OPTIONS: Options = Options {
    peer_rate_hz: 10,
    lossy_steps: 150,
    flight_rate_hz: 100,
    heading_overshoot_percent: 5.0,
    heading_settling_s: 10.0,
    heading_steady_error_deg: 0.5,
    flood_start_s: 8,
    flood_s: 4,
    overrun_steps: "10",
    missing_steps_percent: 2.0,
    run_timeout: Duration::from_secs(300),
};

fn peer_period() -> Duration {
    Duration::from_secs(1) / OPTIONS.peer_rate_hz
}

/// `FailsafeParams::stale_ticks` of the remus100 preset.
fn stale_ticks() -> u32 {
    u32::from(auv_core::presets::remus100().failsafe.stale_ticks)
}

fn stale(status: &Status) -> bool {
    FaultFlags::from_bits(status.faults).contains(FaultFlags::SENSOR_STALE)
}

/// A real-time autopilot (release build) on `vcan` at `rate_hz`, through `launcher`.
fn autopilot(vcan: &Vcan, dir: &Path, rate_hz: u32, launcher: &[&str]) -> Process {
    let rate = rate_hz.to_string();
    let args = [
        "--mode",
        "realtime",
        "--rate",
        rate.as_str(),
        "--preset",
        "remus100",
        "--overrun-steps",
        OPTIONS.overrun_steps,
    ];
    hil::start_autopilot_with(
        launcher,
        &hil::release_bin("autopilot"),
        &vcan.iface,
        dir,
        "autopilot",
        &args,
    )
}

/// The test as simulator and operator, answering the autopilot's steps: each Status of
/// step `t` (the newest seen) is answered at once with the sensor frame for step `t + 1`,
/// carrying tick `t + 1`, with the operator's heartbeat (and until armed the setpoint and
/// the Autopilot request). Sent after step `t` and a period before step `t + 1`, the frame
/// is used by step `t + 1` or, lost, by none; a step whose predecessor's Status was lost
/// gets no frame at all. So which step used which sample is known from the capture alone,
/// whatever the VM's scheduling does to the phase.
struct ReactivePeer {
    bus: SocketCanBus,
    tx: Transmitter,
    operator: Transmitter,
    /// The newest step whose Status was seen.
    last_step: Option<u32>,
    armed: bool,
    /// Sensor frames sent.
    samples_sent: u32,
    /// A Status showed a latched fault.
    faulted: bool,
}

impl ReactivePeer {
    fn open(iface: &str) -> Self {
        Self {
            bus: SocketCanBus::open(iface).expect("open the bus"),
            tx: Transmitter::new(),
            operator: Transmitter::new(),
            last_step: None,
            armed: false,
            samples_sent: 0,
            faulted: false,
        }
    }

    fn send(&mut self, message: &Message) {
        let frame = self.tx.encode(message).expect("encode");
        self.bus.send(&frame).expect("send");
    }

    /// Waits for a Status newer than the last one seen and answers it; the step answered.
    ///
    /// # Panics
    /// When the autopilot is silent for 5 s.
    fn answer_next(&mut self) -> u32 {
        let clock = MonotonicClock;
        let give_up = clock.now() + Duration::from_secs(5);
        let step = loop {
            let mut newest = None;
            while let Ok(frame) = self.bus.receive() {
                if let Ok(decoded) = protocol::decode(frame.id(), frame.payload())
                    && let Message::Status(status) = decoded.message
                    && self.last_step.is_none_or(|last| status.tick > last)
                {
                    self.armed |= status.mode == Mode::Autopilot;
                    self.faulted |= status.faults != 0;
                    newest = Some(status.tick);
                }
            }
            if let Some(step) = newest {
                break step;
            }
            let now = clock.now();
            assert!(now < give_up, "no Status from the autopilot for 5 s");
            let _ = self.bus.wait(Some(give_up.saturating_sub(now)));
        };
        self.last_step = Some(step);
        let next = step + 1;
        let beat = Message::Heartbeat(protocol::Heartbeat {
            node: NodeId::OPERATOR,
            state: NodeState::Operational,
            version: protocol::PROTOCOL_VERSION,
            uptime_ms: next * 1000 / OPTIONS.peer_rate_hz,
        });
        let frame = self.operator.encode(&beat).expect("encode");
        self.bus.send(&frame).expect("send");
        self.send(&Message::Sensor(hil::drifting_sensor(next, 0.1, 1e-4)));
        self.samples_sent += 1;
        if !self.armed && next.is_multiple_of(4) {
            self.send(&Message::Setpoint(Setpoint {
                heading: 0.1,
                depth: 5.0,
                speed: 1.5,
            }));
            self.send(&Message::ModeRequest(ModeRequest::Autopilot));
        }
        step
    }
}

/// The node's counters in its report equal what a Profile 5 receiver counts over the
/// capture.
fn assert_counters_match(report: &serde_json::Value, expected: &Expected) {
    let link = &report["link"];
    assert_eq!(
        link["lost"].as_u64(),
        Some(u64::from(expected.lost)),
        "{report:#}"
    );
    assert_eq!(
        link["wrong_sequence"].as_u64(),
        Some(u64::from(expected.wrong_sequence)),
        "{report:#}"
    );
    assert_eq!(
        link["repeated"].as_u64(),
        Some(u64::from(expected.repeated)),
        "{report:#}"
    );
}

/// The first step of a run of `stale_ticks` consecutive steps without an accepted sample,
/// counted from the first accepted one, among the steps up to `last_step`.
fn predicted_trip(accepted: &[u32], last_step: u32) -> Option<u32> {
    let first = *accepted.first()?;
    let mut missing = 0;
    for step in first + 1..=last_step {
        if accepted.binary_search(&step).is_ok() {
            missing = 0;
        } else {
            missing += 1;
            if missing == stale_ticks() {
                return Some(step);
            }
        }
    }
    None
}

/// One peer-driven run under loss: what the checks need.
struct Flown {
    capture: std::path::PathBuf,
    report: serde_json::Value,
    samples_sent: u32,
    lossy_from: u32,
    tail_from: u32,
    last_sample: u32,
}

/// Boots and arms the autopilot, flies [`Options::lossy_steps`] steps at `loss_percent`,
/// then a clean tail; `None` when a fault was latched before the loss began.
fn fly_lossy(vcan: &Vcan, dir: &Path, loss_percent: u32) -> Option<Flown> {
    fs::create_dir_all(dir).expect("create attempt directory");
    let candump = Candump::start(&vcan.iface, dir, "candump");
    let mut process = autopilot(vcan, dir, OPTIONS.peer_rate_hz, &[]);
    let mut peer = ReactivePeer::open(&vcan.iface);
    let mut step = peer.answer_next();
    let arming_ends = step + 100;
    while !peer.armed {
        assert!(step < arming_ends, "not armed within 100 steps");
        step = peer.answer_next();
    }
    if peer.faulted {
        println!("a fault latched before the loss phase (a VM stall): flying again");
        let _ = process.stop();
        let _ = candump.stop();
        return None;
    }
    let loss = format!("{loss_percent}%");
    let lossy = Netem::apply(&vcan.iface, &["loss", &loss]);
    let lossy_from = step + 1;
    while step < lossy_from + OPTIONS.lossy_steps {
        step = peer.answer_next();
    }
    drop(lossy);
    // A clean tail: the streams' last counters arrive, so every gap is closed.
    let tail_from = step + 1;
    while step < tail_from + 5 {
        step = peer.answer_next();
    }
    std::thread::sleep(peer_period() * 2);
    let _ = process.stop();
    let capture = candump.stop();
    Some(Flown {
        capture,
        report: hil::autopilot_report(dir, "autopilot"),
        samples_sent: peer.samples_sent,
        lossy_from,
        tail_from,
        last_sample: step + 1,
    })
}

/// Flies the peer-driven run at `loss_percent` and checks counters and failsafe timing.
fn loss_run(name: &str, loss_percent: u32) {
    let Some(vcan) = hil::vcan(name) else {
        return;
    };
    if !netem::available(name) {
        return;
    }
    // A VM stall before the loss phase can latch a fault that has nothing to do with the
    // loss (the run then proves nothing): such an attempt is flown again, up to 3 times.
    let flown = (1..=3)
        .find_map(|attempt| {
            fly_lossy(
                &vcan,
                &vcan.results.join(format!("attempt-{attempt}")),
                loss_percent,
            )
        })
        .expect("a fault latched before the loss phase in 3 attempts (see attempt-*/)");
    let Flown {
        capture,
        report,
        samples_sent,
        lossy_from,
        tail_from,
        last_sample,
    } = flown;
    let frames = netem::captured_frames(&capture);
    let expected = netem::expected(&frames, &netem::autopilot_window);
    assert_counters_match(&report, &expected);
    assert_eq!(report["link"]["errors"].as_u64(), Some(0), "{report:#}");

    // The statuses, and the tick each actuator frame rests on, paired with its step's
    // Status: the node sends one of each per step, so their E2E counters are equal (a lost
    // frame on either side leaves its partner unpaired).
    let mut statuses: Vec<Status> = Vec::new();
    let mut pairs: Vec<(u32, u32)> = Vec::new();
    let mut open_status = None;
    for frame in &frames {
        match frame.message {
            Message::Status(status) => {
                statuses.push(status);
                open_status = Some((status.tick, frame.counter));
            }
            Message::Actuator(actuator) => {
                if let Some((step, counter)) = open_status.take()
                    && counter == frame.counter
                {
                    pairs.push((step, actuator.tick));
                }
            }
            _ => {}
        }
    }
    let accepted = &expected.accepted_sensor_ticks;
    assert!(
        accepted.windows(2).all(|w| w[0] < w[1]),
        "sensor ticks out of order"
    );
    // Each accepted sample was used by its step, and the other steps rested on an older
    // one (a sample late by a whole period would break this: the VM stalled too long).
    let first_accepted = accepted.first().copied().expect("an accepted sample");
    for &(step, rests_on) in &pairs {
        if step < first_accepted || step > last_sample {
            continue;
        }
        if accepted.binary_search(&step).is_ok() {
            assert_eq!(
                rests_on, step,
                "step {step} did not use its sample (a VM stall?)"
            );
        } else {
            assert!(rests_on < step, "step {step} rests on sample {rests_on}");
        }
    }
    // Judged while the peer was sending (after its last sample the stream stops, and the
    // trip that follows is the silent-stream case of vcan_realtime.rs).
    statuses.retain(|s| s.tick <= last_sample);
    let last_step = statuses.iter().map(|s| s.tick).max().expect("statuses");
    let trip = predicted_trip(accepted, last_step);
    let first_stale = statuses.iter().find(|s| stale(s));
    let lossy_steps = tail_from - lossy_from;
    let summary = format!(
        "loss {loss_percent} %: {lossy_steps} steps under loss; {} sensor frames sent, {} \
         accepted; lost={} wrong_sequence={} (node and capture agree); trip predicted at \
         step {trip:?}, first stale Status {:?}\n",
        samples_sent,
        accepted.len(),
        expected.lost,
        expected.wrong_sequence,
        first_stale.map(|s| s.tick),
    );
    fs::write(vcan.results.join("loss.txt"), &summary).expect("write loss.txt");
    print!("{summary}");
    match trip {
        Some(trip) => {
            let before = statuses.iter().filter(|s| s.tick < trip).find(|s| stale(s));
            assert!(before.is_none(), "stale before step {trip}: {before:?}");
            let at = statuses
                .iter()
                .find(|s| s.tick >= trip)
                .expect("a status after the trip");
            assert!(stale(at), "no SENSOR_STALE at step {}: {at:?}", at.tick);
            assert_eq!(at.mode, Mode::Failsafe, "{at:?}");
        }
        None => assert!(
            first_stale.is_none(),
            "SENSOR_STALE without three steps in a row lacking a sample: {first_stale:?}"
        ),
    }
    let operator_link = statuses
        .iter()
        .any(|s| FaultFlags::from_bits(s.faults).contains(FaultFlags::OPERATOR_LINK));
    assert!(
        !operator_link,
        "the operator's heartbeat every step was called lost"
    );
}

#[test]
fn one_percent_loss_is_counted_exactly_and_trips_no_failsafe_without_cause() {
    loss_run("loss_1_percent", 1);
}

#[test]
fn ten_percent_loss_is_counted_exactly_and_the_failsafe_timing_holds() {
    loss_run("loss_10_percent", 10);
}

#[test]
fn fifty_percent_loss_is_counted_exactly_and_trips_the_stale_failsafe_on_time() {
    loss_run("loss_50_percent", 50);
}

/// A real-time flight of `scenario` with the plant; `during` runs on a thread while the
/// simulator flies. Returns the summary JSON, the CSV text and the autopilot's report.
fn fly_realtime(
    vcan: &Vcan,
    tag: &str,
    launcher: &[&str],
    during: impl FnOnce(String) + Send + 'static,
) -> (
    serde_json::Value,
    String,
    serde_json::Value,
    std::path::PathBuf,
) {
    let dir = vcan.results.join(tag);
    fs::create_dir_all(&dir).expect("create flight directory");
    let path = HEADING_STEP.write(&dir);
    // Both binaries once before the flight: a cold start in the VM (page cache) is slow.
    for program in ["autopilot", "host-sim"] {
        let output = hil::run(
            &hil::release_bin(program),
            ["--version"],
            OPTIONS.run_timeout,
        );
        assert!(output.status.success(), "{program} --version");
    }
    let candump = Candump::start(&vcan.iface, &dir, "candump");
    let receivers = can_receivers(&vcan.iface);
    // The simulator first: in real time its tick 0 waits for the autopilot's first Status,
    // so the autopilot's 1 s boot deadline holds however long the VM takes to start either.
    let out = dir.join("out");
    let sim_log = dir.join("host-sim.log");
    let mut sim = Process::spawn(
        "host-sim",
        &hil::release_bin("host-sim"),
        [
            "run",
            &path.display().to_string(),
            "--bus",
            &vcan.iface,
            "--mode",
            "realtime",
            "--bus-timeout-ms",
            "60000",
            "--loss-ticks",
            OPTIONS.overrun_steps,
            "--out",
            &out.display().to_string(),
            "--no-plots",
        ],
        &sim_log,
    );
    // The autopilot once the simulator listens (one more CAN receiver on the interface):
    // its 1 s boot deadline starts with it.
    let listening = (0..200).any(|_| {
        std::thread::sleep(Duration::from_millis(50));
        can_receivers(&vcan.iface) > receivers
    });
    assert!(listening, "host-sim never opened {}", vcan.iface);
    let mut process = autopilot(vcan, &dir, OPTIONS.flight_rate_hz, launcher);
    let iface = vcan.iface.clone();
    let thread = std::thread::spawn(move || during(iface));
    let status = sim.wait(OPTIONS.run_timeout);
    thread.join().expect("injector thread");
    let _ = process.stop();
    let capture = candump.stop();
    let log = fs::read_to_string(&sim_log).unwrap_or_default();
    assert!(
        status.is_some_and(|s| s.success()),
        "host-sim run failed ({status:?}):\n{log}"
    );
    let read = |p: &Path| fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    let stem = HEADING_STEP.name;
    let summary: serde_json::Value =
        serde_json::from_str(&read(&out.join(format!("{stem}.summary.json")))).expect("summary");
    let csv = read(&out.join(format!("{stem}.csv")));
    (
        summary,
        csv,
        hil::autopilot_report(&dir, "autopilot"),
        capture,
    )
}

/// Raw CAN sockets receiving on `iface` (the kernel's `/proc/net/can/rcvlist_all`).
fn can_receivers(iface: &str) -> usize {
    let list = fs::read_to_string("/proc/net/can/rcvlist_all").expect("read rcvlist_all");
    list.lines()
        .filter(|l| l.split_whitespace().next() == Some(iface))
        .count()
}

fn figure(summary: &serde_json::Value, key: &str) -> f64 {
    summary["figures"]
        .as_array()
        .and_then(|f| f.iter().find(|f| f["key"] == key))
        .and_then(|f| f["value"].as_f64())
        .unwrap_or_else(|| panic!("figure {key} missing: {summary:#}"))
}

/// The modes and fault words of a CSV log, in order of first appearance.
fn modes_and_faults(csv: &str) -> Vec<(String, String)> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let column = |name: &str| header.iter().position(|c| *c == name).expect(name);
    let (mode, faults) = (column("mode"), column("faults"));
    let mut seen: Vec<(String, String)> = Vec::new();
    for line in lines {
        let fields: Vec<&str> = line.split(',').collect();
        let entry = (fields[mode].to_owned(), fields[faults].to_owned());
        if !seen.contains(&entry) {
            seen.push(entry);
        }
    }
    seen
}

#[test]
fn one_percent_loss_and_delay_with_the_plant_still_meet_the_heading_figures() {
    let name = "loss_delay_flight";
    let Some(vcan) = hil::vcan(name) else {
        return;
    };
    if !netem::available(name) {
        return;
    }
    let netem = Netem::apply(&vcan.iface, &["loss", "1%", "delay", "2ms"]);
    let (summary, csv, report, capture) = fly_realtime(&vcan, "flight", &[], |_| {});
    drop(netem);
    let overshoot = figure(&summary, "heading_overshoot_percent");
    let settling = figure(&summary, "heading_settling_time_s");
    let steady = figure(&summary, "heading_steady_error_deg");
    let line = format!(
        "1 % loss, 2 ms delay: overshoot {overshoot:.2} %, settling {settling:.2} s, steady \
         error {steady:.3}°; node {}; modes {:?}\n",
        report["link"],
        modes_and_faults(&csv)
    );
    fs::write(vcan.results.join("flight.txt"), &line).expect("write flight.txt");
    print!("{line}");
    assert!(overshoot <= OPTIONS.heading_overshoot_percent, "{line}");
    assert!(settling <= OPTIONS.heading_settling_s, "{line}");
    assert!(steady.abs() <= OPTIONS.heading_steady_error_deg, "{line}");
    let frames = netem::captured_frames(&capture);
    assert_counters_match(&report, &netem::expected(&frames, &netem::autopilot_window));
}

/// Frames of a capture (`candump -L`) with each CAN ID of `ids` (three hex digits), read
/// in one pass (a flood's capture runs to megabytes).
fn count_ids<const N: usize>(capture: &Path, ids: [&str; N]) -> [u64; N] {
    let text = fs::read_to_string(capture).expect("read capture");
    let needles = ids.map(|id| format!(" {id}#"));
    let mut counts = [0; N];
    for line in text.lines() {
        for (count, needle) in counts.iter_mut().zip(&needles) {
            *count += u64::from(line.contains(needle.as_str()));
        }
    }
    counts
}

#[test]
fn a_flood_of_frames_keeps_the_loop_on_period_and_is_counted() {
    let name = "flood_flight";
    let Some(vcan) = hil::vcan(name) else {
        return;
    };
    // The sensor frame's length, so that the flood on its ID fails the CRC, not the length
    // check. Incrementing data: the zeros after the counter decode as tick 0, which is
    // refused as stale even in the 1 in 65,536 case where the CRC bytes happen to match.
    let sensor_len = Transmitter::new()
        .encode(&Message::Sensor(SensorFrame::default()))
        .expect("encode")
        .payload()
        .len()
        .to_string();
    let sensor_id = format!("{:03X}", protocol::id::SENSOR_ID);
    let flood_id = sensor_id.clone();
    let flood = move |iface: String| {
        std::thread::sleep(Duration::from_secs(OPTIONS.flood_start_s));
        let cangen = hil::tool("cangen");
        let log = |n: &str| std::env::temp_dir().join(format!("cangen-{n}.log"));
        let unknown = Process::spawn(
            "cangen-unknown",
            &cangen,
            [iface.as_str(), "-g", "0", "-i", "-I", "001", "-L", "8"],
            &log("unknown"),
        );
        let ours = Process::spawn(
            "cangen-sensor",
            &cangen,
            [
                iface.as_str(),
                "-g",
                "0",
                "-i",
                "-f",
                "-I",
                &flood_id,
                "-L",
                &sensor_len,
                "-D",
                "i",
            ],
            &log("sensor"),
        );
        std::thread::sleep(Duration::from_secs(OPTIONS.flood_s));
        drop(unknown);
        drop(ours);
    };
    // The control loop at a real-time priority, as on a vehicle computer.
    let launcher = ["chrt", "-f", "50"];
    let (summary, csv, report, capture) = fly_realtime(&vcan, "flight", &launcher, flood);
    let [unknown, on_sensor_id] = count_ids(&capture, ["001", &sensor_id]);
    let modes = modes_and_faults(&csv);
    let link = &report["link"];
    let line = format!(
        "flood: candump saw {unknown} frames of ID 001 and {on_sensor_id} on the sensor ID; \
         the autopilot received {} and counted ignored={} errors={} lost={}; missed \
         deadlines {}, lateness {}; \
         modes {modes:?}; heading overshoot {:.2} %\n",
        report["adapter"]["received"],
        link["ignored"],
        link["errors"],
        link["lost"],
        report["missed_deadlines"],
        report["lateness"],
        figure(&summary, "heading_overshoot_percent"),
    );
    fs::write(vcan.results.join("flood.txt"), &line).expect("write flood.txt");
    print!("{line}");
    // The loop kept its period: it stepped all along (a loop held in its receive path by
    // the flood misses the 400 deadlines of the 4 s), and no stall latched LOOP_OVERRUN.
    let steps = report["steps"].as_f64().expect("steps");
    let missed = report["missed_deadlines"]
        .as_f64()
        .expect("missed deadlines");
    assert!(
        missed <= steps * OPTIONS.missing_steps_percent / 100.0,
        "{missed} deadlines missed in {steps} steps: {line}"
    );
    // The flood was counted: the unknown ID as ignored, the sensor ID's bad CRCs as
    // errors, none of it more than the adapter received. (candump itself cannot keep up
    // with the flood, so its counts are only a lower bound of what was on the bus; what
    // overflows a socket's queue the kernel drops.)
    let ignored = link["ignored"].as_u64().expect("ignored");
    let errors = link["errors"].as_u64().expect("errors");
    let received = report["adapter"]["received"].as_u64().expect("received");
    assert!(
        unknown > 1000 && on_sensor_id > 1000,
        "the flood did not happen: {line}"
    );
    assert!(ignored > 1000 && errors > 1000, "{line}");
    assert!(ignored + errors <= received, "{received} received: {line}");
    // Autopilot throughout, or a stated failsafe: the sensor stream starved (SENSOR_STALE,
    // Failsafe).
    let stale_bit = format!("{}", FaultFlags::SENSOR_STALE.bits());
    let overrun_bit = FaultFlags::LOOP_OVERRUN.bits();
    for (mode, faults) in &modes {
        assert!(
            faults.parse::<u16>().is_ok_and(|f| f & overrun_bit == 0),
            "LOOP_OVERRUN: {line}"
        );
        let allowed = mode == "idle"
            || (mode == "autopilot" && faults == "0")
            || (mode == "failsafe" && faults == &stale_bit);
        assert!(
            allowed,
            "unexpected mode {mode} with faults {faults}: {line}"
        );
    }
}

use super::*;

mod params;
use auv_bus::MemoryBus;
use auv_core::mode::CommandError;
use auv_core::presets;
use protocol::{ModeRequest, NodeId, ParamSet, Setpoint};

/// 50 Hz, the presets' rate.
const PERIOD_US: u32 = 20_000;
/// The same period in seconds, for the core called directly.
const DT: Seconds = Seconds::new(0.02);

fn node() -> Node {
    Node::new(presets::remus100(), NodeConfig::new(PERIOD_US).unwrap()).unwrap()
}

/// A plausible, slowly varying sample (not frozen), at 5 m, 1.5 m/s.
fn sensor(tick: u32) -> SensorFrame {
    #[allow(clippy::cast_precision_loss)]
    let t = tick as f32 * 0.02;
    SensorFrame {
        tick,
        heading: 0.1 + 0.01 * t,
        depth: 5.0 + 0.001 * t,
        speed: 1.5,
        rpm: 1200.0,
        ..SensorFrame::default()
    }
}

/// [`sensor`] with healthy actuators: the measured surfaces and rpm are the last command.
fn echo(tick: u32, last: &Outputs) -> SensorFrame {
    SensorFrame {
        surfaces: last.surfaces.map(|a| a.get()),
        rpm: last.rpm.get(),
        ..sensor(tick)
    }
}

/// The simulator's and the operator's side of the bus.
struct Peers {
    simulator: Transmitter,
    operator: Transmitter,
}

impl Peers {
    fn new() -> Self {
        Self {
            simulator: Transmitter::new(),
            operator: Transmitter::new(),
        }
    }

    fn sensor(&mut self, tick: u32) -> Frame {
        self.sensor_frame(&sensor(tick))
    }

    fn sensor_frame(&mut self, frame: &SensorFrame) -> Frame {
        self.simulator.encode(&Message::Sensor(*frame)).unwrap()
    }

    /// The sync closing tick `tick` (uptime = simulated time at the end of the tick).
    fn sync(&mut self, tick: u32) -> Frame {
        self.simulator
            .encode(&Message::Heartbeat(Heartbeat {
                node: NodeId::SIMULATOR,
                state: NodeState::Operational,
                version: PROTOCOL_VERSION,
                uptime_ms: (tick + 1) * 20,
            }))
            .unwrap()
    }

    /// The operator console's heartbeat.
    fn operator_heartbeat(&mut self, tick: u32) -> Frame {
        self.operator(Message::Heartbeat(Heartbeat {
            node: NodeId::OPERATOR,
            state: NodeState::Operational,
            version: PROTOCOL_VERSION,
            uptime_ms: tick * 20,
        }))
    }

    fn operator(&mut self, message: Message) -> Frame {
        self.operator.encode(&message).unwrap()
    }
}

fn feed(node: &mut Node, frame: &Frame, now: u32) -> Received {
    node.on_frame(frame.id(), frame.payload(), now)
}

fn decode_all(node: &mut Node) -> Vec<Message> {
    core::iter::from_fn(|| node.pop_frame())
        .map(|frame| {
            protocol::decode(frame.id(), frame.payload())
                .unwrap()
                .message
        })
        .collect()
}

fn actuator(messages: &[Message]) -> protocol::ActuatorFrame {
    messages
        .iter()
        .find_map(|m| match m {
            Message::Actuator(a) => Some(*a),
            _ => None,
        })
        .expect("an actuator frame")
}

fn setpoint() -> Message {
    Message::Setpoint(Setpoint {
        heading: 0.5,
        depth: 8.0,
        speed: 1.5,
    })
}

#[test]
fn the_sync_id_is_the_id_of_the_frame_that_syncs() {
    let node = node();
    let mut peers = Peers::new();
    assert_eq!(peers.sync(0).id(), node.sync_id());
    assert_ne!(peers.sensor(0).id(), node.sync_id());
}

#[test]
fn one_sensor_frame_and_sync_give_one_step_echoing_the_tick() {
    let mut node = node();
    let mut peers = Peers::new();
    assert_eq!(
        feed(&mut node, &peers.sensor(0), 0),
        Received::Sensor { tick: 0 }
    );
    assert!(matches!(
        feed(&mut node, &peers.sync(0), 0),
        Received::Sync { uptime_ms: 20 }
    ));
    let report = node.step(0);
    assert!(report.had_sensor);
    let out = decode_all(&mut node);
    // Status, actuator, heartbeat (first step), in that order.
    assert!(
        matches!(out.as_slice(), [Message::Status(s), Message::Actuator(a), Message::Heartbeat(h)]
        if s.tick == 0 && a.tick == 0 && h.node == NodeId::AUTOPILOT)
    );
    assert_eq!(node.steps(), 1);
}

/// The scripted exchange, run through the node over a memory bus and directly on an
/// autopilot: every actuator frame must be bit-identical. The measured surfaces and rpm
/// echo the last command (healthy actuators, so no `ACTUATOR_MISMATCH`).
#[test]
fn node_over_a_bus_matches_the_core_called_directly() {
    let mut node = node();
    let mut direct = Autopilot::new(presets::remus100()).unwrap();
    let mut peers = Peers::new();
    let mut bus = MemoryBus::<8>::new();
    // The sensor tick each command rests on (39 during the dropout at 40-41).
    let mut answered = 0;
    let mut last = Outputs::default();
    for tick in 0..200_u32 {
        let mut commands = Vec::new();
        if tick == 5 {
            commands.push(setpoint());
            commands.push(Message::ModeRequest(ModeRequest::Autopilot));
        }
        // Sensor dropouts at ticks 40 and 41: steps without a sample.
        let has_sensor = !(40..=41).contains(&tick);
        for command in &commands {
            bus.inject(Ok(peers.operator(*command))).unwrap();
            match command {
                Message::Setpoint(s) => direct.set_setpoint(wire::setpoint(s)).unwrap(),
                Message::ModeRequest(r) => {
                    direct.request_mode(wire::mode_request(*r)).unwrap();
                }
                _ => unreachable!(),
            }
        }
        if has_sensor {
            bus.inject(Ok(peers.sensor_frame(&echo(tick, &last))))
                .unwrap();
        }
        bus.inject(Ok(peers.sync(tick))).unwrap();
        let poll = node.poll(&mut bus, tick);
        assert!(poll.sync, "tick {tick}");
        let report = node.step(tick);
        node.flush(&mut bus).unwrap();
        let frames: Vec<Frame> = bus.sent.iter().copied().collect();
        bus.sent.clear();
        let messages: Vec<Message> = frames
            .iter()
            .map(|f| protocol::decode(f.id(), f.payload()).unwrap().message)
            .collect();
        let inputs = Inputs {
            nav: has_sensor.then(|| wire::nav_sample(&echo(tick, &last))),
        };
        let expected = direct.step(&inputs, DT);
        last = expected;
        if has_sensor {
            answered = tick;
        }
        assert_eq!(
            actuator(&messages),
            wire::actuator_frame(answered, &expected)
        );
        assert_eq!(report.outputs, expected);
    }
    assert_eq!(node.autopilot().mode(), Mode::Autopilot);
    assert_eq!(node.counters().steps_without_sensor, 2);
}

#[test]
fn garbage_wrong_lengths_and_unknown_ids_are_counted_and_change_nothing() {
    let mut clean = node();
    let mut dirty = node();
    let mut peers = Peers::new();
    let good = peers.sensor(0);
    let sync = peers.sync(0);
    let mut corrupted = good.payload().to_vec();
    corrupted[10] ^= 0x01;
    let injected: [(u16, &[u8]); 5] = [
        (protocol::id::SENSOR_ID, &corrupted),
        (protocol::id::SENSOR_ID, &good.payload()[..48]),
        (protocol::id::SENSOR_ID, &[0xFF; 7]),
        (0x123, &[0xDE, 0xAD, 0xBE, 0xEF]),
        (protocol::id::SETPOINT_ID, &[0; 16]),
    ];
    for (id, bytes) in injected {
        assert!(matches!(
            dirty.on_frame(id, bytes, 0),
            Received::Rejected(_)
        ));
    }
    dirty.on_bus_error(BusError::Unsupported);
    for n in [&mut clean, &mut dirty] {
        feed(n, &good, 0);
        feed(n, &sync, 0);
    }
    assert_eq!(clean.step(0).outputs, dirty.step(0).outputs);
    let link = dirty.status().unwrap().link;
    // Corrupted, truncated, 7 x 0xFF on the sensor ID, zeros on the setpoint ID: 4 errors.
    assert_eq!(link.errors, 4);
    // 0x123 (not in the table) plus the unsupported frame.
    assert_eq!(link.ignored, 2);
    // The good frame after the garbage was accepted as the stream's first (counter 0).
    assert_eq!(
        dirty
            .receiver()
            .monitor(Stream::of(MessageKind::Sensor))
            .unwrap()
            .counters()
            .ok,
        1
    );
}

#[test]
fn replayed_sensor_frames_are_never_used_and_do_not_resynchronise_the_stream() {
    let mut node = node();
    let mut peers = Peers::new();
    let old = peers.sensor(0);
    feed(&mut node, &old, 0);
    feed(&mut node, &peers.sync(0), 0);
    node.step(0);
    feed(&mut node, &peers.sensor(1), 1);
    // The exact old frame again, and an old tick re-encoded with a fresh-looking counter.
    assert_eq!(feed(&mut node, &old, 1), Received::StaleSensor { tick: 0 });
    let mut replayer = Transmitter::new();
    for _ in 0..2 {
        let _ = replayer.encode(&Message::Sensor(sensor(0)));
    }
    let forged = replayer.encode(&Message::Sensor(sensor(0))).unwrap();
    assert_eq!(
        feed(&mut node, &forged, 1),
        Received::StaleSensor { tick: 0 }
    );
    feed(&mut node, &peers.sync(1), 1);
    assert_eq!(node.step(1).tick, 1);
    // The stream was not resynchronised onto the replay: the next frame is in sequence.
    assert_eq!(
        feed(&mut node, &peers.sensor(2), 2),
        Received::Sensor { tick: 2 }
    );
    assert_eq!(node.counters().stale_sensor, 2);
}

#[test]
fn a_stale_sensor_frame_or_sync_leaves_the_stream_monitors_untouched() {
    let mut node = node();
    let mut peers = Peers::new();
    let (old_sensor, old_sync) = (peers.sensor(0), peers.sync(0));
    feed(&mut node, &old_sensor, 0);
    feed(&mut node, &old_sync, 0);
    node.step(0);
    feed(&mut node, &peers.sensor(1), 1);
    feed(&mut node, &peers.sync(1), 1);
    let sensor_stream = Stream::of(MessageKind::Sensor);
    let sync_stream = Stream::heartbeat(NodeId::SIMULATOR);
    let before = (
        *node.receiver().monitor(sensor_stream).unwrap(),
        *node.receiver().monitor(sync_stream).unwrap(),
        node.receiver().link_counters(),
    );
    // A replay of tick 0 with a counter that would pass the check (one ahead of the last).
    let mut replayer = Transmitter::new();
    for _ in 0..2 {
        let _ = replayer.encode(&Message::Sensor(sensor(0)));
    }
    let forged = replayer.encode(&Message::Sensor(sensor(0))).unwrap();
    assert_eq!(
        feed(&mut node, &forged, 2),
        Received::StaleSensor { tick: 0 }
    );
    assert_eq!(
        feed(&mut node, &old_sensor, 2),
        Received::StaleSensor { tick: 0 }
    );
    assert_eq!(feed(&mut node, &old_sync, 2), Received::StaleSync);
    let after = (
        *node.receiver().monitor(sensor_stream).unwrap(),
        *node.receiver().monitor(sync_stream).unwrap(),
        node.receiver().link_counters(),
    );
    // Counter, freshness and every outcome count as they were: the replay was never checked.
    assert_eq!(after, before);
}

#[test]
fn a_replayed_sync_causes_no_step() {
    let mut node = node();
    let mut peers = Peers::new();
    let sync = peers.sync(0);
    assert!(matches!(feed(&mut node, &sync, 0), Received::Sync { .. }));
    assert_eq!(feed(&mut node, &sync, 0), Received::StaleSync);
    let mut bus = MemoryBus::<4>::new();
    bus.inject(Ok(sync)).unwrap();
    assert!(!node.poll(&mut bus, 0).sync);
    assert_eq!(node.counters().stale_sync, 2);
}

#[test]
fn only_the_freshest_sensor_frame_is_used_and_at_most_once() {
    let mut node = node();
    let mut peers = Peers::new();
    feed(&mut node, &peers.sensor(0), 0);
    feed(&mut node, &peers.sensor(1), 0);
    let report = node.step(0);
    assert_eq!((report.tick, report.had_sensor), (1, true));
    assert_eq!(node.counters().superseded, 1);
    // Nothing new: the next step has no sample; its command still rests on tick 1.
    let report = node.step(1);
    assert_eq!((report.tick, report.had_sensor), (1, false));
    // The status counts the node's own control ticks: 0, then 1.
    assert_eq!(node.status().map(|s| s.tick), Some(1));
}

#[test]
fn a_silent_sensor_stream_latches_the_stale_fault_in_status() {
    let mut node = node();
    let mut peers = Peers::new();
    for tick in 0..5 {
        feed(&mut node, &peers.sensor(tick), tick);
        node.step(tick);
    }
    // remus100: stale after 3 consecutive ticks without a sample.
    for tick in 5..8 {
        node.step(tick);
    }
    let status = node.status().unwrap();
    assert!(
        auv_core::FaultFlags::from_bits(status.faults).contains(auv_core::FaultFlags::SENSOR_STALE)
    );
    // The sensor window is 2 ticks: fresh -> stale once.
    assert_eq!(status.link.timeouts, 1);
}

#[test]
fn commands_are_applied_or_refused_through_the_autopilot() {
    let mut node = node();
    let mut peers = Peers::new();
    // Arming before the sensor stream is valid is refused.
    let arm = peers.operator(Message::ModeRequest(ModeRequest::Manual));
    assert_eq!(
        feed(&mut node, &arm, 0),
        Received::Mode(Err(CommandError::NotAllowed))
    );
    let bad = peers.operator(Message::Setpoint(Setpoint {
        heading: 0.0,
        depth: -3.0,
        speed: 1.0,
    }));
    assert_eq!(
        feed(&mut node, &bad, 0),
        Received::Setpoint(Err(CommandError::OutOfRange))
    );
    assert_eq!(
        feed(&mut node, &peers.operator(setpoint()), 0),
        Received::Setpoint(Ok(()))
    );
    assert_eq!(node.counters().refused_commands, 2);
}

#[test]
fn own_kinds_are_ignored() {
    let mut node = node();
    let foreign = Transmitter::new()
        .encode(&Message::Actuator(protocol::ActuatorFrame::default()))
        .unwrap();
    assert_eq!(feed(&mut node, &foreign, 0), Received::NotForUs);
    let ack = Transmitter::new()
        .encode(&Message::ParamAck(protocol::ParamAck {
            key: 201,
            status: protocol::ParamStatus::Read,
            value: 0.0,
        }))
        .unwrap();
    assert_eq!(feed(&mut node, &ack, 0), Received::NotForUs);
    assert_eq!(node.counters().not_for_us, 2);
}

#[test]
fn status_and_heartbeat_follow_their_periods() {
    let config = NodeConfig::new(PERIOD_US)
        .unwrap()
        .with_status_period(2)
        .unwrap()
        .with_heartbeat_period(3)
        .unwrap();
    let mut node = Node::new(presets::remus100(), config).unwrap();
    let mut kinds = Vec::new();
    for tick in 0..6 {
        node.step(tick);
        kinds.push(
            decode_all(&mut node)
                .iter()
                .map(Message::kind)
                .collect::<Vec<_>>(),
        );
    }
    use MessageKind::{Actuator as A, Heartbeat as H, Status as S};
    assert_eq!(
        kinds,
        [
            vec![S, A, H],
            vec![A],
            vec![S, A],
            vec![A, H],
            vec![S, A],
            vec![A]
        ]
    );
    // 6 steps of 20 ms.
    assert_eq!(node.uptime_ms(), 120);
}

#[test]
fn a_full_outbox_drops_the_oldest_frame_and_counts_it() {
    let mut node = node();
    // Each step queues status + actuator (+ heartbeat on the first): 3 + 2 + 2 + 2 = 9 > 8.
    for tick in 0..4 {
        node.step(tick);
    }
    assert_eq!(node.queued(), OUTBOX_LEN);
    assert_eq!(node.counters().tx_dropped, 1);
    let mut bus = MemoryBus::<4>::new();
    // The bus takes 4, then would block: the rest stays queued.
    assert_eq!(node.flush(&mut bus), Ok(4));
    assert_eq!(node.queued(), 4);
    bus.fault = Some(BusError::LinkDown);
    assert_eq!(node.flush(&mut bus), Err(BusError::LinkDown));
    assert!(node.poll(&mut bus, 4).link_down);
    assert_eq!(node.counters().link_down, 2);
}

#[test]
fn newer_ticks_wrap_and_old_ones_do_not() {
    assert!(newer(1, 0));
    assert!(!newer(0, 0));
    assert!(!newer(0, 1));
    assert!(newer(0, u32::MAX));
    assert!(newer(5, u32::MAX - 5));
    assert!(!newer(0, 1 << 31));
}

#[test]
fn the_step_is_the_configured_period_in_seconds() {
    // The f32 nearest each period, exactly what a period in seconds converts to.
    for (period_us, seconds) in [
        (20_000, 0.02_f64),
        (10_000, 0.01),
        (1, 1e-6),
        (1_000_000, 1.0),
    ] {
        let dt = NodeConfig::new(period_us).unwrap().dt();
        #[allow(clippy::cast_possible_truncation)]
        let expected = seconds as f32;
        assert_eq!(dt.get().to_bits(), expected.to_bits(), "{period_us} µs");
    }
    assert_eq!(NodeConfig::new(PERIOD_US).unwrap().dt(), DT);
}

/// The state the node's last queued heartbeat reported (the outbox is emptied).
fn heartbeat_state(node: &mut Node) -> NodeState {
    decode_all(node)
        .into_iter()
        .rev()
        .find_map(|message| match message {
            Message::Heartbeat(beat) => Some(beat.state),
            _ => None,
        })
        .expect("a heartbeat every step")
}

#[test]
fn the_heartbeat_state_follows_the_stream_the_faults_and_the_mode() {
    let config = NodeConfig::new(PERIOD_US)
        .unwrap()
        .with_heartbeat_period(1)
        .unwrap();
    let mut node = Node::new(presets::remus100(), config).unwrap();
    let mut peers = Peers::new();
    // Idle without a valid sensor stream: initializing.
    node.step(0);
    assert_eq!(heartbeat_state(&mut node), NodeState::Initializing);
    // Three valid samples make the stream valid (remus100: 3 ticks): operational.
    let mut last = Outputs::default();
    feed(&mut node, &peers.operator_heartbeat(1), 1);
    for tick in 1..=3 {
        feed(&mut node, &peers.sensor_frame(&echo(tick, &last)), tick);
        last = node.step(tick).outputs;
    }
    assert_eq!(node.steps(), 4);
    assert_eq!(heartbeat_state(&mut node), NodeState::Operational);
    // Armed, then the operator's heartbeat (heard at tick 1) is lost after the 3 s window
    // (150 ticks): OPERATOR_LINK, whose action is Surface: degraded.
    feed(&mut node, &peers.operator(setpoint()), 4);
    let arm = peers.operator(Message::ModeRequest(ModeRequest::Autopilot));
    assert_eq!(
        feed(&mut node, &arm, 4),
        Received::Mode(Ok(Mode::Autopilot))
    );
    for tick in 4..=160 {
        feed(&mut node, &peers.sensor_frame(&echo(tick, &last)), tick);
        last = node.step(tick).outputs;
        if tick == 10 {
            assert_eq!(heartbeat_state(&mut node), NodeState::Operational);
        }
    }
    assert_eq!(last.mode, Mode::Surface, "{:?}", last.faults);
    assert_eq!(heartbeat_state(&mut node), NodeState::Degraded);
    // Three overruns in a row latch LOOP_OVERRUN, whose action is Failsafe: fault.
    for _ in 0..3 {
        node.record_timing(30_000, true);
    }
    node.step(161);
    assert_eq!(node.autopilot().mode(), Mode::Failsafe);
    assert_eq!(heartbeat_state(&mut node), NodeState::Fault);
}

#[test]
fn the_operator_heartbeat_is_watched_unless_the_node_is_or_follows_the_operator() {
    let watched = |node, sync| {
        NodeConfig::new(PERIOD_US)
            .unwrap()
            .with_nodes(node, sync)
            .unwrap()
            .receiver()
            .monitor(Stream::heartbeat(NodeId::OPERATOR))
            .is_some()
    };
    assert!(watched(NodeId::AUTOPILOT, NodeId::SIMULATOR));
    // The operator does not watch itself; a node synchronised by it watches it as its sync.
    assert!(!watched(NodeId::OPERATOR, NodeId::SIMULATOR));
    assert!(watched(NodeId::AUTOPILOT, NodeId::OPERATOR));
}

#[test]
fn node_config_errors_say_what_is_wrong() {
    assert_eq!(
        NodeConfigError::Period.to_string(),
        "the control period must be in (0, 1 s]"
    );
    assert_eq!(
        NodeConfigError::FramePeriod.to_string(),
        "a frame period or the overrun count is zero"
    );
    assert_eq!(
        NodeConfigError::SyncSource.to_string(),
        "the node cannot be its own sync source"
    );
}

#[test]
fn node_config_refuses_bad_periods_and_self_sync() {
    assert_eq!(NodeConfig::new(0), Err(NodeConfigError::Period));
    assert_eq!(NodeConfig::new(1_000_001), Err(NodeConfigError::Period));
    let config = NodeConfig::new(10_000).unwrap();
    // 100 Hz: heartbeat every 100 steps, peers offline after 300 ticks.
    assert_eq!(config.heartbeat_period(), 100);
    assert_eq!(config.peer.timeout_ticks(), 300);
    assert_eq!(
        config.with_status_period(0),
        Err(NodeConfigError::FramePeriod)
    );
    assert_eq!(
        config.with_overrun_ticks(0),
        Err(NodeConfigError::FramePeriod)
    );
    assert_eq!(config.with_overrun_ticks(5).unwrap().overrun_ticks(), 5);
    assert_eq!(
        config.with_nodes(NodeId::SIMULATOR, NodeId::SIMULATOR),
        Err(NodeConfigError::SyncSource)
    );
}

#[test]
fn three_consecutive_overruns_latch_the_loop_overrun_fault() {
    let mut node = node();
    // Two overruns, an on-time step, two more: never 3 in a row, no fault.
    for overran in [true, true, false, true, true] {
        node.record_timing(25_000, overran);
    }
    assert!(
        !node
            .autopilot()
            .faults()
            .contains(auv_core::FaultFlags::LOOP_OVERRUN)
    );
    node.record_timing(25_000, true);
    assert!(
        node.autopilot()
            .faults()
            .contains(auv_core::FaultFlags::LOOP_OVERRUN)
    );
    assert_eq!(node.autopilot().mode(), Mode::Failsafe);
    let status = node.step(0).outputs;
    assert_eq!(status.mode, Mode::Failsafe);
    // Every overrun is counted in Status: 5 of the 6 steps recorded.
    assert_eq!(node.status().map(|s| s.overruns), Some(5));
}

/// Flies the node armed in Autopilot from tick 5 for `ticks` ticks on healthy actuators,
/// with the operator's heartbeat at the ticks `beats` gives; the first tick whose Status
/// carries `OPERATOR_LINK`, and the mode then.
fn operator_link_trip(ticks: u32, beats: impl Fn(u32) -> bool) -> Option<(u32, Mode)> {
    let mut node = node();
    let mut peers = Peers::new();
    let mut last = Outputs::default();
    for tick in 0..ticks {
        if beats(tick) {
            feed(&mut node, &peers.operator_heartbeat(tick), tick);
        }
        if tick == 5 {
            feed(&mut node, &peers.operator(setpoint()), tick);
            let arm = peers.operator(Message::ModeRequest(ModeRequest::Autopilot));
            assert_eq!(
                feed(&mut node, &arm, tick),
                Received::Mode(Ok(Mode::Autopilot))
            );
        }
        feed(&mut node, &peers.sensor_frame(&echo(tick, &last)), tick);
        last = node.step(tick).outputs;
        let status = node.status().unwrap();
        if auv_core::FaultFlags::from_bits(status.faults)
            .contains(auv_core::FaultFlags::OPERATOR_LINK)
        {
            return Some((tick, last.mode));
        }
        if tick >= 5 {
            assert_eq!(last.mode, Mode::Autopilot, "tick {tick}: {:?}", last.faults);
        }
    }
    None
}

#[test]
fn a_lost_operator_heartbeat_latches_operator_link_and_surfaces() {
    // 50 Hz: the peer window is 3 s = 150 ticks. Heartbeats at 0, 50 and 100: fresh up to
    // tick 250, lost at 251.
    let trip = operator_link_trip(400, |tick| tick <= 100 && tick % 50 == 0);
    assert_eq!(trip, Some((251, Mode::Surface)));
}

#[test]
fn an_operator_never_heard_or_heard_in_time_is_no_fault() {
    // No operator heartbeat at all (the simulator is the only source of setpoints).
    assert_eq!(operator_link_trip(400, |_| false), None);
    // A heartbeat every 2 s (inside the 3 s window).
    assert_eq!(operator_link_trip(400, |tick| tick % 100 == 0), None);
}

#[test]
fn a_disarmed_node_does_not_fault_on_a_lost_operator() {
    let mut node = node();
    let mut peers = Peers::new();
    feed(&mut node, &peers.operator_heartbeat(0), 0);
    let mut last = Outputs::default();
    for tick in 0..400 {
        feed(&mut node, &peers.sensor_frame(&echo(tick, &last)), tick);
        last = node.step(tick).outputs;
    }
    assert_eq!(last.mode, Mode::Idle);
    assert!(last.faults.is_empty(), "{:?}", last.faults);
}

/// A bus that never runs dry: every receive returns `item` (a flood). Panics past `limit`
/// receives, so a poll that would never return fails instead of hanging the test.
struct Firehose {
    item: Result<Frame, BusError>,
    taken: u32,
    limit: u32,
}

impl Bus for Firehose {
    fn send(&mut self, _frame: &Frame) -> Result<(), BusError> {
        Ok(())
    }

    fn receive(&mut self) -> Result<Frame, BusError> {
        self.taken += 1;
        assert!(self.taken <= self.limit, "poll never returned from a flood");
        self.item
    }
}

#[test]
fn a_flood_of_frames_returns_from_poll_after_the_budget() {
    let mut node = node();
    // 0x001: a high-priority ID outside the table (cangen -g 0 -I 001).
    let flood = Frame::new(0x001, &[0_u8; 8]).unwrap();
    let mut bus = Firehose {
        item: Ok(flood),
        taken: 0,
        limit: 10 * POLL_BUDGET,
    };
    let poll = node.poll(&mut bus, 0);
    assert_eq!(poll.frames, POLL_BUDGET);
    assert!(poll.more && !poll.sync && !poll.link_down);
    assert_eq!(bus.taken, POLL_BUDGET);
    // Every frame was handled and counted, none lost on the way out of poll.
    assert_eq!(node.receiver().link_counters().ignored, POLL_BUDGET);
    // The next poll goes on where this one stopped.
    assert_eq!(node.poll(&mut bus, 0).frames, POLL_BUDGET);
    assert_eq!(node.receiver().link_counters().ignored, 2 * POLL_BUDGET);
}

#[test]
fn a_driver_reporting_an_error_on_every_call_returns_from_poll_after_the_budget() {
    let mut node = node();
    let mut bus = Firehose {
        item: Err(BusError::Unsupported),
        taken: 0,
        limit: 10 * POLL_BUDGET,
    };
    let poll = node.poll(&mut bus, 0);
    assert_eq!((poll.frames, poll.more), (0, true));
    assert_eq!(bus.taken, POLL_BUDGET);
}

#[test]
fn a_poll_that_drains_the_bus_says_nothing_more_is_waiting() {
    let mut node = node();
    let mut bus = MemoryBus::<4>::new();
    bus.inject(Ok(Frame::new(0x001, &[0_u8; 8]).unwrap()))
        .unwrap();
    let poll = node.poll(&mut bus, 0);
    assert_eq!((poll.frames, poll.more), (1, false));
}

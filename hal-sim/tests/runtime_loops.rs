//! The host main loops against a scripted peer over the in-memory bus (no vcan needed).

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::thread;
use std::time::Duration;

use auv_bus::Bus;
use auv_linux::WaitBus;
use auv_linux::clock::MonotonicClock;
use auv_linux::memory::{self, MemoryPort};
use auv_linux::runtime::{self, Ended, Limits, Persistence};
use auv_node::{Node, NodeConfig};
use protocol::{Heartbeat, Message, NodeId, NodeState, PROTOCOL_VERSION, SensorFrame, Transmitter};

/// 100 Hz.
const PERIOD_US: u32 = 10_000;

fn node() -> Node {
    let config = NodeConfig::new(PERIOD_US).unwrap();
    Node::new(auv_core::presets::remus100(), config).unwrap()
}

fn sensor(tick: u32) -> Message {
    #[allow(clippy::cast_precision_loss)]
    let drift = tick as f32 * 1e-4;
    Message::Sensor(SensorFrame {
        tick,
        heading: 0.2 + drift,
        depth: 4.0,
        speed: 1.4,
        ..SensorFrame::default()
    })
}

fn sync(tick: u32) -> Message {
    Message::Heartbeat(Heartbeat {
        node: NodeId::SIMULATOR,
        state: NodeState::Operational,
        version: PROTOCOL_VERSION,
        uptime_ms: (tick + 1) * 10,
    })
}

/// Waits for the next message of the peer on `port` (1 s at most).
fn next(port: &mut MemoryPort) -> Message {
    assert_eq!(
        port.wait(Some(Duration::from_secs(1))),
        Ok(true),
        "no frame"
    );
    let frame = port.receive().unwrap();
    protocol::decode(frame.id(), frame.payload())
        .unwrap()
        .message
}

#[test]
fn lockstep_steps_once_per_sync_and_answers_every_tick() {
    let (mut firmware_end, mut simulator) = memory::pair();
    let limits = Limits {
        max_steps: Some(30),
        ..Limits::default()
    };
    let runner = thread::spawn(move || {
        let mut node = node();
        runtime::lockstep::run(
            &mut node,
            &mut firmware_end,
            &MonotonicClock,
            &limits,
            &mut Persistence::new(None),
        )
        .unwrap()
    });
    let mut tx = Transmitter::new();
    let mut answered = 0;
    for tick in 0..30_u32 {
        // Every fifth tick without a sensor frame: the sync alone makes the step, and its
        // command rests on the previous tick's sample.
        if tick % 5 != 4 {
            simulator.send(&tx.encode(&sensor(tick)).unwrap()).unwrap();
            answered = tick;
        }
        simulator.send(&tx.encode(&sync(tick)).unwrap()).unwrap();
        loop {
            match next(&mut simulator) {
                Message::Actuator(a) => {
                    assert_eq!(a.tick, answered);
                    break;
                }
                Message::Status(s) => assert_eq!(s.tick, tick),
                _ => {}
            }
        }
    }
    let report = runner.join().unwrap();
    assert_eq!(report.ended, Ended::MaxSteps);
    assert_eq!(report.steps, 30);
    // Ticks 4, 9, ..., 29: six steps without a sample.
    assert_eq!(report.counters.steps_without_sensor, 6);
    assert_eq!(report.link.errors, 0);
}

#[test]
fn lockstep_ends_when_the_simulator_goes_quiet() {
    let (mut firmware_end, _simulator) = memory::pair();
    let limits = Limits {
        idle_timeout: Some(Duration::from_millis(50)),
        ..Limits::default()
    };
    let mut node = node();
    let report = runtime::lockstep::run(
        &mut node,
        &mut firmware_end,
        &MonotonicClock,
        &limits,
        &mut Persistence::new(None),
    )
    .unwrap();
    assert_eq!((report.ended, report.steps), (Ended::Idle, 0));
}

#[test]
fn realtime_steps_on_its_own_timer_without_any_peer_frame() {
    let (mut firmware_end, mut simulator) = memory::pair();
    let limits = Limits {
        max_steps: Some(20),
        ..Limits::default()
    };
    let mut node = node();
    let period = Duration::from_micros(u64::from(PERIOD_US));
    let report = runtime::realtime::run(
        &mut node,
        &mut firmware_end,
        &MonotonicClock,
        period,
        &limits,
        &mut Persistence::new(None),
    )
    .unwrap();
    assert_eq!(report.steps, 20);
    assert_eq!(report.lateness.map(|l| l.count), Some(20));
    // No sensor frame ever: every step without one, and the actuator frames still went out.
    assert_eq!(report.counters.steps_without_sensor, 20);
    let actuators = std::iter::from_fn(|| simulator.receive().ok())
        .filter(|f| f.id() == protocol::id::ACTUATOR_ID)
        .count();
    assert_eq!(actuators, 20);
}

#[test]
fn the_stop_flag_ends_a_realtime_run() {
    let (mut firmware_end, _simulator) = memory::pair();
    let stop = Arc::new(AtomicBool::new(false));
    let limits = Limits {
        stop: Arc::clone(&stop),
        ..Limits::default()
    };
    let stopper = thread::spawn(move || {
        thread::sleep(Duration::from_millis(50));
        stop.store(true, Ordering::Relaxed);
    });
    let mut node = node();
    let period = Duration::from_millis(1);
    let report = runtime::realtime::run(
        &mut node,
        &mut firmware_end,
        &MonotonicClock,
        period,
        &limits,
        &mut Persistence::new(None),
    )
    .unwrap();
    stopper.join().unwrap();
    assert_eq!(report.ended, Ended::Stopped);
    assert!(report.steps > 0);
}

/// `--steps 4294967295`: the statistics do not reserve per step (this aborted with "memory
/// allocation of 34359738360 bytes failed" when they did), in either loop.
#[test]
fn a_run_of_u32_max_steps_keeps_its_statistics_in_fixed_memory() {
    let stop = Arc::new(AtomicBool::new(false));
    let limits = Limits {
        max_steps: Some(u32::MAX),
        idle_timeout: Some(Duration::from_millis(20)),
        stop: Arc::clone(&stop),
    };
    let (mut firmware_end, _simulator) = memory::pair();
    let report = runtime::lockstep::run(
        &mut node(),
        &mut firmware_end,
        &MonotonicClock,
        &limits,
        &mut Persistence::new(None),
    )
    .unwrap();
    assert_eq!(report.ended, Ended::Idle);

    let stopper = thread::spawn(move || {
        thread::sleep(Duration::from_millis(50));
        stop.store(true, Ordering::Relaxed);
    });
    let (mut firmware_end, _simulator) = memory::pair();
    let report = runtime::realtime::run(
        &mut node(),
        &mut firmware_end,
        &MonotonicClock,
        Duration::from_millis(1),
        &limits,
        &mut Persistence::new(None),
    )
    .unwrap();
    stopper.join().unwrap();
    assert_eq!(report.ended, Ended::Stopped);
    assert_eq!(
        report.lateness.map(|l| l.count),
        Some(u64::from(report.steps))
    );
}

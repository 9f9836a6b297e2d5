//! The parameter store on a file: survives a reopen, refuses foreign files, and the
//! lock-step runtime saves a changed table after the step (no vcan needed).

use std::path::PathBuf;
use std::thread;
use std::time::Duration;

use auv_bus::Bus;
use auv_linux::WaitBus;
use auv_linux::clock::MonotonicClock;
use auv_linux::memory;
use auv_linux::params::{FileError, IMAGE_LEN, ParamFile, SaveParams};
use auv_linux::runtime::{self, Limits, Persistence};
use auv_node::{Node, NodeConfig};
use protocol::{Heartbeat, Message, NodeId, NodeState, PROTOCOL_VERSION, ParamSet, Transmitter};

/// A fresh path under the system's temporary directory.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("auv-param-file-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    let _ = std::fs::remove_file(&path);
    path
}

#[test]
fn a_missing_file_is_created_erased_and_a_save_survives_a_reopen() {
    let path = scratch("reopen.bin");
    let mut file = ParamFile::open(&path).unwrap();
    assert_eq!(std::fs::read(&path).unwrap(), vec![0xFF; IMAGE_LEN]);
    let table = file.load().unwrap();
    assert_eq!((table.generation, table.entries.len()), (0, 0));
    file.save(&[(201, 0.3), (209, 0.0)]).unwrap();
    file.save(&[(201, 0.25), (209, 1.0)]).unwrap();
    drop(file);
    let mut file = ParamFile::open(&path).unwrap();
    let table = file.load().unwrap();
    assert_eq!(table.generation, 2);
    assert_eq!(table.entries.as_slice(), &[(201, 0.25), (209, 1.0)]);
    assert_eq!(file.generation(), 2);
}

#[test]
fn a_file_of_another_length_is_refused_and_left_untouched() {
    let path = scratch("foreign.txt");
    std::fs::write(&path, b"not a flash image\n").unwrap();
    let error = ParamFile::open(&path).err().unwrap();
    assert!(
        matches!(error, FileError::Length { len: 18, .. }),
        "{error}"
    );
    assert!(
        error
            .to_string()
            .ends_with("18 bytes, a parameter image has 8192: not overwriting it")
    );
    assert_eq!(std::fs::read(&path).unwrap(), b"not a flash image\n");
    let missing_dir = scratch("no/such/dir.bin");
    assert!(matches!(
        ParamFile::open(&missing_dir),
        Err(FileError::Open { .. })
    ));
}

#[test]
fn a_garbage_image_boots_to_nothing_stored_and_the_next_save_recovers_it() {
    let path = scratch("garbage.bin");
    std::fs::write(&path, vec![0x00; IMAGE_LEN]).unwrap();
    let mut file = ParamFile::open(&path).unwrap();
    assert!(file.load().is_err());
    file.save(&[(201, 0.3)]).unwrap();
    let mut file = ParamFile::open(&path).unwrap();
    assert_eq!(file.load().unwrap().entries.as_slice(), &[(201, 0.3)]);
}

fn sync(tick: u32) -> Message {
    Message::Heartbeat(Heartbeat {
        node: NodeId::SIMULATOR,
        state: NodeState::Operational,
        version: PROTOCOL_VERSION,
        uptime_ms: (tick + 1) * 10,
    })
}

#[test]
fn the_lockstep_runtime_saves_a_changed_table_once_after_the_step() {
    let path = scratch("runtime.bin");
    let (mut firmware_end, mut simulator) = memory::pair();
    let limits = Limits {
        max_steps: Some(3),
        ..Limits::default()
    };
    let runner = {
        let path = path.clone();
        thread::spawn(move || {
            let mut file = ParamFile::open(&path).unwrap();
            let config = NodeConfig::new(10_000).unwrap();
            let mut node = Node::new(auv_core::presets::remus100(), config).unwrap();
            let mut persist = Persistence::new(Some(&mut file));
            runtime::lockstep::run(
                &mut node,
                &mut firmware_end,
                &MonotonicClock,
                &limits,
                &mut persist,
            )
            .unwrap()
        })
    };
    let mut tx = Transmitter::new();
    let mut operator = Transmitter::new();
    let set = operator
        .encode(&Message::ParamSet(ParamSet {
            key: 201,
            value: 0.3,
        }))
        .unwrap();
    simulator.send(&set).unwrap();
    for tick in 0..3 {
        simulator.send(&tx.encode(&sync(tick)).unwrap()).unwrap();
        // Wait for the step's frames before the next sync.
        let mut actuator = false;
        while !actuator {
            assert_eq!(simulator.wait(Some(Duration::from_secs(2))), Ok(true));
            let frame = simulator.receive().unwrap();
            let message = protocol::decode(frame.id(), frame.payload())
                .unwrap()
                .message;
            actuator = matches!(message, Message::Actuator(_));
        }
    }
    let report = runner.join().unwrap();
    assert_eq!((report.param_saves, report.param_save_errors), (1, 0));
    let table = ParamFile::open(&path).unwrap().load().unwrap();
    assert_eq!(table.generation, 1);
    assert!(table.entries.contains(&(201, 0.3)));
    assert_eq!(table.entries.len(), auv_core::params::COUNT);
}

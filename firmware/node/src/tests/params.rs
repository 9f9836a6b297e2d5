//! Parameter requests over the bus: set, get, refusals, the armed rule, the save request.
#![allow(clippy::float_cmp)] // exact values set and read back

use super::*;
use protocol::{ParamAck, ParamGet, ParamStatus};

fn set(node: &mut Node, peers: &mut Peers, key: u16, value: f32) -> (Received, ParamAck) {
    let frame = peers.operator(Message::ParamSet(ParamSet { key, value }));
    answer(node, &frame)
}

fn get(node: &mut Node, peers: &mut Peers, key: u16) -> (Received, ParamAck) {
    let frame = peers.operator(Message::ParamGet(ParamGet { key }));
    answer(node, &frame)
}

fn answer(node: &mut Node, frame: &Frame) -> (Received, ParamAck) {
    let received = feed(node, frame, 0);
    match decode_all(node).as_slice() {
        [Message::ParamAck(ack)] => (received, *ack),
        other => panic!("expected one ParamAck, got {other:?}"),
    }
}

/// Steps with fresh sensor frames until the stream is valid, then arms in Manual.
fn armed_node(peers: &mut Peers) -> Node {
    let mut node = node();
    for tick in 0..5 {
        feed(&mut node, &peers.sensor(tick), tick);
        node.step(tick);
    }
    let arm = peers.operator(Message::ModeRequest(ModeRequest::Manual));
    assert_eq!(feed(&mut node, &arm, 5), Received::Mode(Ok(Mode::Manual)));
    let _ = decode_all(&mut node);
    node
}

#[test]
fn an_accepted_set_takes_effect_is_acknowledged_and_wants_one_save() {
    let mut node = node();
    let mut peers = Peers::new();
    assert!(!node.step(0).save_wanted);
    let _ = decode_all(&mut node);
    let (received, ack) = set(&mut node, &mut peers, 201, 0.3);
    assert_eq!(
        received,
        Received::Param {
            key: 201,
            status: ParamStatus::Accepted,
            changed: true
        }
    );
    assert_eq!(
        (ack.key, ack.status, ack.value),
        (201, ParamStatus::Accepted, 0.3)
    );
    assert_eq!(node.autopilot().config().depth.depth_gain, 0.3);
    assert!(node.param_values().contains(&(201, 0.3)));
    assert!(node.step(1).save_wanted);
    assert!(node.step(2).save_wanted, "wanted until saved");
    // A second change before the save still wants one save.
    let _ = decode_all(&mut node);
    let (_, ack) = set(&mut node, &mut peers, 202, 0.4);
    assert_eq!(ack.status, ParamStatus::Accepted);
    assert!(node.step(3).save_wanted);
    node.params_saved();
    assert!(!node.step(4).save_wanted);
    assert_eq!(node.counters().refused_commands, 0);
}

#[test]
fn setting_the_value_in_effect_is_accepted_and_wants_no_save() {
    let mut node = node();
    let mut peers = Peers::new();
    let gain = node.autopilot().config().depth.depth_gain;
    let (received, ack) = set(&mut node, &mut peers, 201, gain);
    assert!(matches!(received, Received::Param { changed: false, .. }));
    assert_eq!((ack.status, ack.value), (ParamStatus::Accepted, gain));
    assert!(!node.step(0).save_wanted);
}

#[test]
fn a_get_answers_the_value_in_effect() {
    let mut node = node();
    let mut peers = Peers::new();
    let (received, ack) = get(&mut node, &mut peers, 209);
    assert_eq!(
        received,
        Received::Param {
            key: 209,
            status: ParamStatus::Read,
            changed: false
        }
    );
    assert_eq!(
        (ack.key, ack.status, ack.value),
        (209, ParamStatus::Read, 1.0)
    );
    let _ = set(&mut node, &mut peers, 209, 0.0);
    assert_eq!(get(&mut node, &mut peers, 209).1.value, 0.0);
    assert!(!node.autopilot().config().depth.suction_enabled);
}

#[test]
fn unknown_keys_are_answered_with_nan_and_counted() {
    let mut node = node();
    let mut peers = Peers::new();
    let (_, ack) = set(&mut node, &mut peers, 7, 1.0);
    assert_eq!((ack.key, ack.status), (7, ParamStatus::UnknownKey));
    assert!(ack.value.is_nan());
    let (received, ack) = get(&mut node, &mut peers, 7);
    assert!(matches!(
        received,
        Received::Param {
            status: ParamStatus::UnknownKey,
            ..
        }
    ));
    assert!(ack.value.is_nan());
    assert_eq!(node.counters().refused_commands, 1);
}

#[test]
fn refused_values_leave_the_old_one_in_effect() {
    let mut node = node();
    let mut peers = Peers::new();
    let before = *node.autopilot().config();
    let (_, ack) = set(&mut node, &mut peers, 201, f32::NAN);
    assert_eq!((ack.status, ack.value), (ParamStatus::OutOfRange, 0.4));
    let (_, ack) = set(&mut node, &mut peers, 601, 2.5);
    assert_eq!((ack.status, ack.value), (ParamStatus::OutOfRange, 3.0));
    // Within its own bounds, above the 45° pitch envelope.
    let (received, ack) = set(&mut node, &mut peers, 603, 1.0);
    assert!(matches!(received, Received::Param { changed: false, .. }));
    assert_eq!(ack.status, ParamStatus::Inconsistent);
    assert_eq!(*node.autopilot().config(), before);
    assert!(!node.step(0).save_wanted);
    assert_eq!(node.counters().refused_commands, 3);
}

#[test]
fn while_armed_gains_change_limits_do_not_and_the_save_waits_for_disarm() {
    let mut peers = Peers::new();
    let mut node = armed_node(&mut peers);
    let (_, ack) = set(&mut node, &mut peers, 502, 0.5);
    assert_eq!(ack.status, ParamStatus::NotAllowed);
    assert_eq!(node.counters().refused_commands, 1);
    let (_, ack) = set(&mut node, &mut peers, 201, 0.3);
    assert_eq!(ack.status, ParamStatus::Accepted);
    feed(&mut node, &peers.sensor(6), 6);
    assert!(!node.step(6).save_wanted, "no save while armed");
    let idle = peers.operator(Message::ModeRequest(ModeRequest::Idle));
    assert_eq!(feed(&mut node, &idle, 7), Received::Mode(Ok(Mode::Idle)));
    feed(&mut node, &peers.sensor(7), 7);
    assert!(node.step(7).save_wanted);
    let _ = decode_all(&mut node);
    let (_, ack) = set(&mut node, &mut peers, 502, 0.5);
    assert_eq!((ack.status, ack.value), (ParamStatus::Accepted, 0.5));
}

//! A copy of every frame that crosses a bus link, for the logs: the candump capture
//! (`--capture`) and the MCAP log's CAN channel.
//!
//! A [`BusLink`](super::BusLink) given a [`Tap`] pushes each frame it sends and each frame its
//! bus hands it (accepted or not: the raw bus) in the order they crossed; the run's observer
//! takes them after every exchange, so the frames of tick k are known to belong to tick k.
//! The handle is shared (`Arc<Mutex>`): the link and the observer are different owners, and
//! the lock is never contended (both run on the simulation thread).

use std::sync::{Arc, Mutex, PoisonError};

use protocol::Frame;

/// Which way a frame went.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    /// Sent by the simulator (sensor, operator, heartbeat frames).
    Sent,
    /// Received from the bus (the autopilot's actuator and status frames).
    Received,
}

/// One frame seen on the link.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Tapped {
    /// Which way it went.
    pub direction: Direction,
    /// The frame.
    pub frame: Frame,
}

/// The shared list of frames seen since the last [`Tap::take`].
#[derive(Clone, Debug, Default)]
pub struct Tap(Arc<Mutex<Vec<Tapped>>>);

impl Tap {
    /// An empty tap.
    pub fn new() -> Self {
        Self::default()
    }

    /// Appends one frame.
    pub fn push(&self, direction: Direction, frame: &Frame) {
        self.0
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .push(Tapped {
                direction,
                frame: *frame,
            });
    }

    /// Moves the frames seen so far, oldest first, to the end of `into`.
    pub fn take(&self, into: &mut Vec<Tapped>) {
        into.append(&mut self.0.lock().unwrap_or_else(PoisonError::into_inner));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn take_moves_the_frames_in_order_and_leaves_the_tap_empty() {
        let tap = Tap::new();
        let a = Frame::new(0x10, &[1]).unwrap();
        let b = Frame::new(0x20, &[2, 3]).unwrap();
        tap.clone().push(Direction::Sent, &a);
        tap.push(Direction::Received, &b);
        let mut seen = Vec::new();
        tap.take(&mut seen);
        assert_eq!(
            seen,
            [
                Tapped {
                    direction: Direction::Sent,
                    frame: a
                },
                Tapped {
                    direction: Direction::Received,
                    frame: b
                }
            ]
        );
        tap.take(&mut seen);
        assert_eq!(seen.len(), 2);
    }
}

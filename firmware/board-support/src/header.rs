//! The transmit header: every frame goes out as CAN FD with bit-rate switch.
//!
//! A controller left to choose sends a frame of up to 8 bytes as classic CAN (embassy-stm32's
//! `FdFrame::new_standard` does), at the nominal rate and without the FD CRC. The vehicle
//! bus is FD only: the header is FD and switches to the data rate for every frame, whatever
//! its length.

use auv_bus::Frame;

/// What the controller is told about a frame to send.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct TxHeader {
    /// 11-bit CAN ID.
    pub id: u16,
    /// Payload length \[bytes\] (a CAN FD size).
    pub len: u8,
    /// FD format (FDF bit).
    pub fd: bool,
    /// Bit-rate switch (BRS bit): the data phase at the data rate.
    pub brs: bool,
}

impl TxHeader {
    /// The header `frame` is sent with.
    pub fn of(frame: &Frame) -> Self {
        Self {
            id: frame.id(),
            // A CAN FD size (≤ 64) by the frame's invariant.
            len: u8::try_from(frame.len()).unwrap_or(u8::MAX),
            fd: true,
            brs: true,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_and_long_frames_both_go_out_fd_with_bit_rate_switch() {
        for len in [1_usize, 8, 12, 64] {
            let frame = Frame::new(0x123, &[0xAB; 64][..len]).unwrap();
            let header = TxHeader::of(&frame);
            assert_eq!(
                header,
                TxHeader {
                    id: 0x123,
                    len: u8::try_from(len).unwrap(),
                    fd: true,
                    brs: true
                }
            );
        }
    }
}

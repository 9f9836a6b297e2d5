//! End-to-end protection in the style of AUTOSAR E2E Profile 5.
//!
//! Every frame starts with a 3-byte header, exactly Profile 5's layout at offset 0:
//!
//! ```text
//! byte 0  CRC low byte      \ CRC-16/CCITT-FALSE, stored little-endian
//! byte 1  CRC high byte     /
//! byte 2  sequence counter  (8 bit, +1 per frame of the stream, wraps 255 -> 0)
//! byte 3.. postcard body, then zero padding up to the next CAN FD size
//! ```
//!
//! The CRC is computed, as in Profile 5, over the frame after the CRC field (counter, body
//! and padding), then the 16-bit data ID of the stream (low byte, high byte). Because CAN FD
//! rounds the frame up and a wrong DLC may cut or add only zero padding, we also feed the
//! frame length as a 16-bit value (low byte, high byte) into the CRC. The body length itself
//! is not sent: each message kind has one frame length (`crate::layout::frame_len`), which
//! the decoder checks before the CRC.
//!
//! CRC variant: CRC-16/CCITT-FALSE (RevEng catalogue name CRC-16/IBM-3740, also listed as
//! CRC-16/AUTOSAR; AUTOSAR's `Crc_CalculateCRC16`): width 16, poly 0x1021, init 0xFFFF,
//! no input or output reflection, xorout 0x0000, check value ("123456789") 0x29B1. Its
//! Hamming distance is 4 for messages up to 32 751 bits, so every 1-, 2- and 3-bit error in a
//! 64-byte frame is detected; random corruption passes with probability 2^-16.

use auv_bus::dlc;

/// Bytes of E2E header in front of every body: CRC (2) + counter (1).
pub const HEADER_LEN: usize = 3;

/// Largest postcard body one frame can carry (64 - header).
pub const MAX_BODY_LEN: usize = dlc::MAX_FRAME_LEN - HEADER_LEN;

/// Byte offset of the sequence counter.
pub const COUNTER_OFFSET: usize = 2;

const CRC16: crc::Crc<u16> = crc::Crc::<u16>::new(&crc::CRC_16_IBM_3740);

/// Why a frame failed the E2E check.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[non_exhaustive]
pub enum E2eError {
    /// The frame length is not a CAN FD size, or is shorter than the header.
    BadLength,
    /// The CRC over data ID, length, counter, body and padding does not match.
    Crc,
}

impl core::fmt::Display for E2eError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::BadLength => {
                f.write_str("bad length (not a CAN FD size, or shorter than the header)")
            }
            Self::Crc => f.write_str("CRC mismatch"),
        }
    }
}

impl core::error::Error for E2eError {}

/// CRC-16/CCITT-FALSE of `bytes` (the plain algorithm, without data ID or length).
pub fn crc16(bytes: &[u8]) -> u16 {
    CRC16.checksum(bytes)
}

/// The E2E CRC of `frame` (a whole frame, header included; bytes 0-1 are not covered).
///
/// Input order: `frame[2..]`, data ID low byte, data ID high byte, frame length low byte,
/// frame length high byte.
pub fn frame_crc(data_id: u16, frame: &[u8]) -> u16 {
    let mut digest = CRC16.digest();
    digest.update(frame.get(COUNTER_OFFSET..).unwrap_or(&[]));
    digest.update(&data_id.to_le_bytes());
    let len = u16::try_from(frame.len()).unwrap_or(u16::MAX);
    digest.update(&len.to_le_bytes());
    digest.finalize()
}

/// Writes `counter` and the CRC into the header of `frame` (body and padding already there).
///
/// # Errors
/// [`E2eError::BadLength`] when `frame` is not a CAN FD size of at least [`HEADER_LEN`].
pub fn protect(data_id: u16, counter: u8, frame: &mut [u8]) -> Result<(), E2eError> {
    check_length(frame.len())?;
    let slot = frame.get_mut(COUNTER_OFFSET).ok_or(E2eError::BadLength)?;
    *slot = counter;
    let crc = frame_crc(data_id, frame).to_le_bytes();
    let field = frame.get_mut(..2).ok_or(E2eError::BadLength)?;
    field.copy_from_slice(&crc);
    Ok(())
}

/// Checks the length and CRC of `frame` for the stream `data_id`; returns its counter.
///
/// # Errors
/// [`E2eError::BadLength`] for a length that is not a CAN FD size of at least [`HEADER_LEN`];
/// [`E2eError::Crc`] when the stored CRC does not match.
pub fn check(data_id: u16, frame: &[u8]) -> Result<u8, E2eError> {
    check_length(frame.len())?;
    let (&[low, high], _) = frame.split_first_chunk::<2>().ok_or(E2eError::BadLength)?;
    let stored = u16::from_le_bytes([low, high]);
    if stored != frame_crc(data_id, frame) {
        return Err(E2eError::Crc);
    }
    frame
        .get(COUNTER_OFFSET)
        .copied()
        .ok_or(E2eError::BadLength)
}

fn check_length(len: usize) -> Result<(), E2eError> {
    if len >= HEADER_LEN && dlc::is_fd_length(len) {
        Ok(())
    } else {
        Err(E2eError::BadLength)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Bit-by-bit CRC-16/CCITT-FALSE, written from the algorithm's definition, to check the
    /// table-driven one against.
    fn reference_crc16(bytes: &[u8]) -> u16 {
        let mut crc: u16 = 0xFFFF;
        for &byte in bytes {
            crc ^= u16::from(byte) << 8;
            for _ in 0..8 {
                crc = if crc & 0x8000 != 0 {
                    (crc << 1) ^ 0x1021
                } else {
                    crc << 1
                };
            }
        }
        crc
    }

    #[test]
    fn crc_matches_the_standard_check_value() {
        // The catalogue's check value of CRC-16/CCITT-FALSE (IBM-3740).
        assert_eq!(crc16(b"123456789"), 0x29B1);
        assert_eq!(reference_crc16(b"123456789"), 0x29B1);
    }

    #[test]
    fn frame_crc_is_the_crc_of_the_documented_byte_order() {
        let frame = [0xAA, 0xBB, 7, 1, 2, 3, 4, 5];
        // frame[2..] ++ data ID 0xA020 (LE) ++ length 8 (LE).
        let input = [7, 1, 2, 3, 4, 5, 0x20, 0xA0, 8, 0];
        assert_eq!(frame_crc(0xA020, &frame), reference_crc16(&input));
    }

    #[test]
    fn protect_then_check_returns_the_counter() {
        let mut frame = [0u8; 12];
        frame[3] = 42;
        protect(0x1234, 200, &mut frame).unwrap();
        assert_eq!(check(0x1234, &frame), Ok(200));
    }

    #[test]
    fn check_rejects_another_data_id_and_lengths_that_are_not_fd_sizes() {
        let mut frame = [0u8; 12];
        protect(0x1234, 1, &mut frame).unwrap();
        assert_eq!(check(0x1235, &frame), Err(E2eError::Crc));
        assert_eq!(check(0x1234, &frame[..9]), Err(E2eError::BadLength));
        assert_eq!(check(0x1234, &frame[..2]), Err(E2eError::BadLength));
        assert_eq!(protect(0x1234, 1, &mut [0u8; 10]), Err(E2eError::BadLength));
    }

    #[test]
    fn length_is_covered_even_when_the_cut_bytes_are_zero() {
        // A 16-byte frame whose last 4 bytes are padding: re-labelled as 12 bytes it fails.
        let mut frame = [0u8; 16];
        frame[3] = 9;
        protect(0x0042, 3, &mut frame).unwrap();
        assert_eq!(check(0x0042, &frame[..12]), Err(E2eError::Crc));
    }
}

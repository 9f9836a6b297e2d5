//! Every 1-, 2- and 3-bit error in a frame is detected (docs/faults.md, row 7).
//!
//! Frames: every message kind at its largest and with typical values (padded), 17 distinct
//! frames of 4 to 64 bytes. 1- and 2-bit flips go through the full decoder for every frame.
//! 3-bit flips go through the full decoder for one frame of each kind that has a frame of at
//! most 32 bytes (all but the sensor frame). For every frame, the 64-byte ones included (22
//! million patterns each), they are also checked through the CRC's linearity: the CRC
//! mismatch of a multi-bit error is the XOR of the mismatches of its single-bit errors, so a
//! pattern is undetected only if three single-bit "syndromes" XOR to zero.
//! `syndromes_predict_the_crc_of_multi_bit_errors` checks that linearity on the real CRC
//! function; the `#[ignore]`d test runs every 3-bit flip of every frame through the decoder
//! (`cargo test -p protocol --release --test bit_flips -- --ignored`, about 10 s).

mod common;

use common::{SplitMix64, flip, sample_frames};
use protocol::{DecodeError, Frame, decode, e2e};

/// Limits of these tests.
struct Options {
    /// Frames up to this length get their 3-bit flips through the full decoder by default.
    full_decode_triple_max_len: usize,
    /// Random multi-bit patterns per frame for the linearity check.
    linearity_samples: usize,
}

const OPTIONS: Options = Options {
    full_decode_triple_max_len: 32,
    linearity_samples: 20_000,
};

fn flipped(frame: &Frame, bits: &[usize]) -> Vec<u8> {
    let mut bytes = frame.payload().to_vec();
    for &bit in bits {
        flip(&mut bytes, bit);
    }
    bytes
}

#[test]
fn every_single_bit_flip_fails_the_crc() {
    let mut patterns = 0;
    for (frame, _) in sample_frames() {
        for bit in 0..frame.len() * 8 {
            let bytes = flipped(&frame, &[bit]);
            assert_eq!(
                decode(frame.id(), &bytes),
                Err(DecodeError::Crc),
                "bit {bit} of {frame:?}"
            );
            patterns += 1;
        }
    }
    assert!(patterns > 2_000);
}

#[test]
fn every_double_bit_flip_fails_the_crc() {
    for (frame, _) in sample_frames() {
        let bits = frame.len() * 8;
        for first in 0..bits {
            for second in first + 1..bits {
                let bytes = flipped(&frame, &[first, second]);
                assert_eq!(
                    decode(frame.id(), &bytes),
                    Err(DecodeError::Crc),
                    "bits {first},{second} of {frame:?}"
                );
            }
        }
    }
}

fn assert_every_triple_rejected_by_the_decoder(frame: &Frame) -> usize {
    let bits = frame.len() * 8;
    let mut bytes = frame.payload().to_vec();
    let mut patterns = 0;
    for first in 0..bits {
        flip(&mut bytes, first);
        for second in first + 1..bits {
            flip(&mut bytes, second);
            for third in second + 1..bits {
                flip(&mut bytes, third);
                assert_eq!(
                    decode(frame.id(), &bytes),
                    Err(DecodeError::Crc),
                    "bits {first},{second},{third} of {frame:?}"
                );
                flip(&mut bytes, third);
                patterns += 1;
            }
            flip(&mut bytes, second);
        }
        flip(&mut bytes, first);
    }
    patterns
}

#[test]
fn every_triple_bit_flip_of_frames_up_to_32_bytes_fails_in_the_decoder() {
    let mut patterns = 0;
    let mut kinds = Vec::new();
    for (frame, _) in sample_frames() {
        let kind = decode(frame.id(), frame.payload()).unwrap().message.kind();
        if frame.len() <= OPTIONS.full_decode_triple_max_len && !kinds.contains(&kind) {
            kinds.push(kind);
            patterns += assert_every_triple_rejected_by_the_decoder(&frame);
        }
    }
    // Every kind but the sensor frame (64 bytes), the actuator and the status frames (48)
    // has a frame of at most 32 bytes; the release-mode exhaustive test below covers those
    // three.
    assert_eq!(kinds.len(), 7);
    assert!(patterns > 3_000_000, "{patterns}");
}

#[test]
#[ignore = "22 million decodes per 64-byte frame: run with --release -- --ignored"]
fn every_triple_bit_flip_of_every_frame_fails_in_the_decoder() {
    for (frame, _) in sample_frames() {
        assert_every_triple_rejected_by_the_decoder(&frame);
    }
}

/// CRC mismatch caused by flipping each single bit of `frame` (bits 0-15 are the stored
/// CRC itself, little-endian; the others change the computed CRC).
fn syndromes(frame: &Frame, data_id: u16) -> Vec<u16> {
    let base = e2e::frame_crc(data_id, frame.payload());
    (0..frame.len() * 8)
        .map(|bit| {
            if bit < 16 {
                1u16 << bit
            } else {
                e2e::frame_crc(data_id, &flipped(frame, &[bit])) ^ base
            }
        })
        .collect()
}

#[test]
fn every_triple_bit_flip_of_every_frame_fails_the_crc() {
    let mut patterns: u64 = 0;
    for (frame, data_id) in sample_frames() {
        let syndrome = syndromes(&frame, data_id);
        assert!(
            syndrome.iter().all(|&s| s != 0),
            "a single flip undetected in {frame:?}"
        );
        for first in 0..syndrome.len() {
            for second in first + 1..syndrome.len() {
                let pair = syndrome[first] ^ syndrome[second];
                assert_ne!(pair, 0, "bits {first},{second} undetected in {frame:?}");
                let third = syndrome[second + 1..].iter().position(|&s| s == pair);
                assert_eq!(
                    third, None,
                    "bits {first},{second},+ undetected in {frame:?}"
                );
                patterns += (syndrome.len() - second - 1) as u64;
            }
        }
    }
    // Three 64-byte frames alone: 3 * C(512, 3) = 3 * 22 238 720.
    assert!(patterns > 3 * 22_238_720, "{patterns}");
}

#[test]
fn syndromes_predict_the_crc_of_multi_bit_errors() {
    let mut rng = SplitMix64(0x00C0_FFEE);
    for (frame, data_id) in sample_frames() {
        let syndrome = syndromes(&frame, data_id);
        let bits = frame.len() * 8;
        for _ in 0..OPTIONS.linearity_samples {
            let weight = 2 + rng.below(7); // 2..=8 flipped bits
            let pattern: Vec<usize> = (0..weight).map(|_| rng.below(bits)).collect();
            let bytes = flipped(&frame, &pattern);
            let stored = u16::from_le_bytes([bytes[0], bytes[1]]);
            let mismatch = e2e::frame_crc(data_id, &bytes) ^ stored;
            let predicted = pattern.iter().fold(0, |acc, &bit| acc ^ syndrome[bit]);
            assert_eq!(mismatch, predicted, "pattern {pattern:?} of {frame:?}");
        }
    }
}

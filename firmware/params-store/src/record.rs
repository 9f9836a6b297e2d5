//! The stored record: one whole parameter table, as bytes.
//!
//! ```text
//! byte 0        format (1)
//! bytes 1..5    generation, u32 little-endian (1 for the first save, +1 per save)
//! byte 5        n, the number of entries (at most MAX_ENTRIES)
//! then n ×      key u16 little-endian, value f32 little-endian (6 bytes)
//! ```
//!
//! sequential-storage protects the item with its own CRCs; decoding checks the format byte,
//! the count and the exact length, so a record of another layout is refused, not misread.

use heapless::Vec;

/// Format byte of this layout.
pub const FORMAT: u8 = 1;
/// Most entries a record holds.
pub const MAX_ENTRIES: usize = 64;
/// Bytes before the entries.
const HEAD: usize = 6;
/// Bytes per entry.
const ENTRY: usize = 6;
/// Largest record.
pub const MAX_RECORD: usize = HEAD + MAX_ENTRIES * ENTRY;

/// A table as stored: its generation and its (key, value) pairs.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Table {
    /// Saves so far, this one included (0: nothing stored).
    pub generation: u32,
    /// (key, value) pairs in the order they were saved.
    pub entries: Vec<(u16, f32), MAX_ENTRIES>,
}

/// Why bytes are not a record.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum RecordError {
    /// The format byte is not [`FORMAT`].
    Format(u8),
    /// The length does not match the count (or the count exceeds [`MAX_ENTRIES`]).
    Length,
    /// More than [`MAX_ENTRIES`] entries to save.
    TooMany,
}

/// Writes `generation` and `entries` into `out`; the record's length.
///
/// # Errors
/// [`RecordError::TooMany`] above [`MAX_ENTRIES`].
pub fn encode(
    generation: u32,
    entries: &[(u16, f32)],
    out: &mut [u8; MAX_RECORD],
) -> Result<usize, RecordError> {
    let count = u8::try_from(entries.len())
        .ok()
        .filter(|&n| usize::from(n) <= MAX_ENTRIES)
        .ok_or(RecordError::TooMany)?;
    let [g0, g1, g2, g3] = generation.to_le_bytes();
    let (head, body) = out.split_at_mut(HEAD);
    head.copy_from_slice(&[FORMAT, g0, g1, g2, g3, count]);
    for (chunk, (key, value)) in body.chunks_exact_mut(ENTRY).zip(entries) {
        let [k0, k1] = key.to_le_bytes();
        let [v0, v1, v2, v3] = value.to_le_bytes();
        chunk.copy_from_slice(&[k0, k1, v0, v1, v2, v3]);
    }
    Ok(HEAD + entries.len() * ENTRY)
}

/// The table in `bytes`.
///
/// # Errors
/// See [`RecordError`].
pub fn decode(bytes: &[u8]) -> Result<Table, RecordError> {
    let (head, body) = bytes.split_at_checked(HEAD).ok_or(RecordError::Length)?;
    let [format, g0, g1, g2, g3, count] = *head else {
        return Err(RecordError::Length);
    };
    if format != FORMAT {
        return Err(RecordError::Format(format));
    }
    if usize::from(count) > MAX_ENTRIES || body.len() != usize::from(count) * ENTRY {
        return Err(RecordError::Length);
    }
    let mut entries = Vec::new();
    for chunk in body.chunks_exact(ENTRY) {
        let [k0, k1, v0, v1, v2, v3] = *chunk else {
            return Err(RecordError::Length);
        };
        let entry = (
            u16::from_le_bytes([k0, k1]),
            f32::from_le_bytes([v0, v1, v2, v3]),
        );
        entries.push(entry).map_err(|_| RecordError::Length)?;
    }
    Ok(Table {
        generation: u32::from_le_bytes([g0, g1, g2, g3]),
        entries,
    })
}

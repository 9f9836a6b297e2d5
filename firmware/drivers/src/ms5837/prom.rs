//! The MS5837's factory calibration PROM: seven 16-bit words, C0 (CRC and product
//! version) and the coefficients C1..C6, checked with the datasheet's CRC-4.

/// Words of the PROM the driver reads (addresses 0xA0..=0xAC, two bytes apart).
pub const PROM_WORDS: usize = 7;

/// The calibration coefficients C1..C6 of one sensor, after the CRC-4 check passed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Prom {
    words: [u16; PROM_WORDS],
}

/// The CRC-4 of the PROM as the MS5837 datasheet defines it: the 16 bytes of C0..C6 plus a
/// zero eighth word, C0's top four bits (where the CRC is stored) taken as zero, through the
/// polynomial x⁴ + x + 1 (0x3000 in the top nibble of a 16-bit remainder).
pub fn crc4(words: &[u16; PROM_WORDS]) -> u8 {
    let mut remainder: u16 = 0;
    let mut padded = [0u16; PROM_WORDS + 1];
    for (slot, word) in padded.iter_mut().zip(words.iter()) {
        *slot = *word;
    }
    for (index, word) in padded.iter().enumerate() {
        let word = if index == 0 { word & 0x0FFF } else { *word };
        for byte in [word >> 8, word & 0x00FF] {
            remainder ^= byte;
            for _ in 0..8 {
                remainder = if remainder & 0x8000 != 0 {
                    (remainder << 1) ^ 0x3000
                } else {
                    remainder << 1
                };
            }
        }
    }
    ((remainder >> 12) & 0x000F) as u8
}

/// The CRC stored in the PROM (C0's top four bits).
pub const fn stored_crc(words: &[u16; PROM_WORDS]) -> u8 {
    let [c0, ..] = *words;
    (c0 >> 12) as u8
}

impl Prom {
    /// Accepts the words read from the sensor when their CRC-4 matches the stored one;
    /// otherwise returns `(stored, computed)`.
    pub fn from_words(words: [u16; PROM_WORDS]) -> Result<Self, (u8, u8)> {
        let stored = stored_crc(&words);
        let computed = crc4(&words);
        if stored == computed {
            Ok(Self { words })
        } else {
            Err((stored, computed))
        }
    }

    /// Coefficient `Cn` (n = 1..=6) as the datasheet numbers them; 0 for any other n.
    pub fn coefficient(&self, n: usize) -> i64 {
        self.words.get(n).map_or(0, |word| i64::from(*word))
    }

    /// The words as read (C0..C6).
    pub const fn words(&self) -> [u16; PROM_WORDS] {
        self.words
    }
}

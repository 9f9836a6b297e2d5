//! A NOR flash with the STM32G474's geometry (8-byte double-word writes, 2 KiB pages,
//! a double word programmable once per erase: programming a written one is an error, as
//! STM32's PROGERR, even when it still reads as erased) that loses power after a set
//! number of operations. A cut in a write either falls between double words
//! ([`Tear::Between`]) or tears the double word being programmed (the other [`Tear`]s);
//! an erase the cut interrupts leaves its page half erased.
#![allow(dead_code)] // each test file uses part of it

use embedded_storage_async::nor_flash::{
    ErrorType, NorFlash, NorFlashError, NorFlashErrorKind, ReadNorFlash,
};

/// Double-word programming.
pub const WORD: usize = 8;
/// Page erase (dual-bank mode).
pub const PAGE: usize = 2048;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FlashError {
    /// Power was cut during or before this operation.
    PowerCut,
    /// Programming a double word that is not erased (STM32 PROGERR).
    NotErased,
    NotAligned,
    OutOfBounds,
}

impl NorFlashError for FlashError {
    fn kind(&self) -> NorFlashErrorKind {
        match self {
            Self::NotAligned => NorFlashErrorKind::NotAligned,
            Self::OutOfBounds => NorFlashErrorKind::OutOfBounds,
            Self::PowerCut | Self::NotErased => NorFlashErrorKind::Other,
        }
    }
}

/// What a cut in the middle of programming a double word leaves in it (STM32G4: 64 data
/// bits and 8 ECC bits programmed together, in no stated order).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tear {
    /// The cut falls between double words: the one due is not started.
    Between,
    /// No data bit changed but ECC bits did: the word reads erased (a single ECC error on
    /// erased data is corrected, a double one not detected) yet refuses programming.
    LooksErased,
    /// Half the bits due to go to 0 did (every other one): the word reads as neither the
    /// old nor the new value.
    HalfBits,
    /// The first four bytes programmed, the last four still erased.
    FirstHalf,
    /// An uncorrectable ECC error, which the board's flash driver reads as a double word
    /// of zeros (see the crate README: the defined action for an ECCD on these pages).
    Uncorrectable,
}

impl Tear {
    /// Every tear.
    pub const ALL: [Self; 5] = [
        Self::Between,
        Self::LooksErased,
        Self::HalfBits,
        Self::FirstHalf,
        Self::Uncorrectable,
    ];

    /// The torn double word of `target` (its programmed flag is set apart from this).
    fn apply(self, cell: &mut [u8], target: &[u8]) {
        match self {
            Self::Between | Self::LooksErased => {}
            Self::HalfBits => {
                let mut clear = false;
                for (byte, want) in cell.iter_mut().zip(target) {
                    for bit in 0..8 {
                        if want & (1 << bit) == 0 {
                            if clear {
                                *byte &= !(1 << bit);
                            }
                            clear = !clear;
                        }
                    }
                }
            }
            Self::FirstHalf => cell[..WORD / 2].copy_from_slice(&target[..WORD / 2]),
            Self::Uncorrectable => cell.fill(0),
        }
    }
}

/// The flash image and its counters. Operations are word writes and page erases.
#[derive(Clone, Debug)]
pub struct CutFlash {
    pub bytes: Vec<u8>,
    /// Operations allowed before the power goes (`None`: never).
    pub budget: Option<u64>,
    /// Operations done since power-up.
    pub ops: u64,
    /// Erases per page since the flash was made.
    pub erases: Vec<u32>,
    /// Word writes since the flash was made.
    pub word_writes: u64,
    /// This many of the next reads fail (a transient driver error).
    pub failing_reads: u32,
    /// This many of the next word writes fail (a transient driver error).
    pub failing_writes: u32,
    /// What a cut in a write does to the double word being programmed.
    pub tear: Tear,
    /// Double words programmed (or torn) since their page's last erase.
    programmed: Vec<bool>,
    dead: bool,
}

impl CutFlash {
    /// `pages` erased pages.
    pub fn new(pages: usize) -> Self {
        Self::from_image(vec![0xFF; pages * PAGE])
    }

    /// A flash holding `bytes` (a whole number of pages).
    pub fn from_image(bytes: Vec<u8>) -> Self {
        let pages = bytes.len() / PAGE;
        let programmed = bytes
            .chunks_exact(WORD)
            .map(|word| word.iter().any(|&b| b != 0xFF))
            .collect();
        Self {
            programmed,
            tear: Tear::Between,
            bytes,
            budget: None,
            ops: 0,
            erases: vec![0; pages],
            word_writes: 0,
            failing_reads: 0,
            failing_writes: 0,
            dead: false,
        }
    }

    /// Power back on: the same cells, no budget, the operation count restarted.
    pub fn reboot(&self) -> Self {
        Self {
            budget: None,
            ops: 0,
            dead: false,
            ..self.clone()
        }
    }

    /// Spends one operation; false when the power goes now.
    fn spend(&mut self) -> bool {
        if self.dead || self.budget.is_some_and(|budget| self.ops >= budget) {
            self.dead = true;
            return false;
        }
        self.ops += 1;
        true
    }

    fn check(&self, offset: u32, len: usize, align: usize) -> Result<usize, FlashError> {
        let start = offset as usize;
        if !start.is_multiple_of(align) || !len.is_multiple_of(align) {
            return Err(FlashError::NotAligned);
        }
        if start + len > self.bytes.len() {
            return Err(FlashError::OutOfBounds);
        }
        Ok(start)
    }
}

impl ErrorType for CutFlash {
    type Error = FlashError;
}

impl ReadNorFlash for CutFlash {
    const READ_SIZE: usize = 1;

    async fn read(&mut self, offset: u32, bytes: &mut [u8]) -> Result<(), FlashError> {
        if self.dead {
            return Err(FlashError::PowerCut);
        }
        if self.failing_reads > 0 {
            self.failing_reads -= 1;
            return Err(FlashError::NotAligned);
        }
        let start = self.check(offset, bytes.len(), 1)?;
        bytes.copy_from_slice(&self.bytes[start..start + bytes.len()]);
        Ok(())
    }

    fn capacity(&self) -> usize {
        self.bytes.len()
    }
}

impl NorFlash for CutFlash {
    const WRITE_SIZE: usize = WORD;
    const ERASE_SIZE: usize = PAGE;

    async fn erase(&mut self, from: u32, to: u32) -> Result<(), FlashError> {
        let start = self.check(from, (to - from) as usize, PAGE)?;
        if self.dead {
            return Err(FlashError::PowerCut);
        }
        for page in (start..to as usize).step_by(PAGE) {
            if !self.spend() {
                // Cut mid-erase: the first half of the page is erased, the rest is not.
                self.bytes[page..page + PAGE / 2].fill(0xFF);
                self.programmed[page / WORD..(page + PAGE / 2) / WORD].fill(false);
                return Err(FlashError::PowerCut);
            }
            self.bytes[page..page + PAGE].fill(0xFF);
            self.programmed[page / WORD..(page + PAGE) / WORD].fill(false);
            self.erases[page / PAGE] += 1;
        }
        Ok(())
    }

    async fn write(&mut self, offset: u32, bytes: &[u8]) -> Result<(), FlashError> {
        let start = self.check(offset, bytes.len(), WORD)?;
        if self.dead {
            return Err(FlashError::PowerCut);
        }
        for (index, word) in bytes.chunks_exact(WORD).enumerate() {
            let at = start + index * WORD;
            if self.programmed[at / WORD] || self.bytes[at..at + WORD].iter().any(|&b| b != 0xFF) {
                return Err(FlashError::NotErased);
            }
            if self.failing_writes > 0 {
                self.failing_writes -= 1;
                return Err(FlashError::NotErased);
            }
            if !self.spend() {
                // Torn as `tear` says (or, between words, never started); the rest never
                // start.
                if self.tear != Tear::Between {
                    self.tear.apply(&mut self.bytes[at..at + WORD], word);
                    self.programmed[at / WORD] = true;
                }
                return Err(FlashError::PowerCut);
            }
            self.programmed[at / WORD] = true;
            self.bytes[at..at + WORD].copy_from_slice(word);
            self.word_writes += 1;
        }
        Ok(())
    }
}

//! A NOR flash with the STM32G474's geometry (8-byte double-word writes, 2 KiB pages,
//! a double word programmable once per erase: programming a written one is an error, as
//! STM32's PROGERR) that loses power after a set number of operations. The cut falls
//! between double words (the model of the store's power-cut test); an erase the cut
//! interrupts leaves its page half erased.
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
        Self {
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
        for page in (start..to as usize).step_by(PAGE) {
            if !self.spend() {
                // Cut mid-erase: the first half of the page is erased, the rest is not.
                self.bytes[page..page + PAGE / 2].fill(0xFF);
                return Err(FlashError::PowerCut);
            }
            self.bytes[page..page + PAGE].fill(0xFF);
            self.erases[page / PAGE] += 1;
        }
        Ok(())
    }

    async fn write(&mut self, offset: u32, bytes: &[u8]) -> Result<(), FlashError> {
        let start = self.check(offset, bytes.len(), WORD)?;
        for (index, word) in bytes.chunks_exact(WORD).enumerate() {
            let at = start + index * WORD;
            if self.bytes[at..at + WORD].iter().any(|&b| b != 0xFF) {
                return Err(FlashError::NotErased);
            }
            if self.failing_writes > 0 {
                self.failing_writes -= 1;
                return Err(FlashError::NotErased);
            }
            if !self.spend() {
                // The cut falls between double words: this one and the rest never start.
                return Err(FlashError::PowerCut);
            }
            self.bytes[at..at + WORD].copy_from_slice(word);
            self.word_writes += 1;
        }
        Ok(())
    }
}

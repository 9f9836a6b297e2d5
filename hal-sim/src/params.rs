//! The parameter store on a file: the host build keeps its parameters across restarts.
//!
//! [`FileFlash`] is a NOR flash whose image is a file, with the STM32G474's geometry
//! (8-byte double words programmable once per erase, 2 KiB pages): the same
//! [`auv_params_store::ParamStore`] code runs on it as on the board. Every read and write is
//! one positioned call that must move the whole span (a short read or write is an error,
//! never retried into a torn image); a save ends with `fsync`. [`ParamFile`] opens the store
//! on such a file and is what the runtimes save to ([`SaveParams`]).

use std::fs::{File, OpenOptions};
use std::io;
use std::os::unix::fs::FileExt;
use std::path::{Path, PathBuf};

use auv_params_store::{ParamStore, StoreError, Table};
use embedded_storage_async::nor_flash::{
    ErrorType, NorFlash, NorFlashError, NorFlashErrorKind, ReadNorFlash,
};

/// Double-word programming (STM32G474).
pub const WORD: usize = 8;
/// Page erase (STM32G474, dual-bank).
pub const PAGE: usize = 2048;
/// Pages of the store (8 KiB).
pub const PAGES: usize = 4;
/// Bytes of the image file.
pub const IMAGE_LEN: usize = PAGES * PAGE;

/// What the file flash refused.
#[derive(Debug, thiserror::Error)]
pub enum FlashError {
    /// The file could not be read or written (or moved fewer bytes than asked).
    #[error("{0}")]
    Io(io::ErrorKind),
    /// Programming a double word that is not erased (STM32 PROGERR).
    #[error("double word at {0:#x} is not erased")]
    NotErased(u32),
    /// Offset or length not a multiple of the word or page.
    #[error("unaligned access")]
    NotAligned,
    /// Beyond the image.
    #[error("access beyond the image")]
    OutOfBounds,
}

impl NorFlashError for FlashError {
    fn kind(&self) -> NorFlashErrorKind {
        match self {
            Self::NotAligned => NorFlashErrorKind::NotAligned,
            Self::OutOfBounds => NorFlashErrorKind::OutOfBounds,
            Self::Io(_) | Self::NotErased(_) => NorFlashErrorKind::Other,
        }
    }
}

/// A NOR flash image in a file.
#[derive(Debug)]
pub struct FileFlash {
    file: File,
}

/// Why a parameter file cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum FileError {
    /// It could not be opened or created.
    #[error("{path}: {error}")]
    Open {
        /// The file.
        path: PathBuf,
        /// Why.
        error: io::Error,
    },
    /// It exists with another length: not a parameter image (left untouched).
    #[error("{path}: {len} bytes, a parameter image has {IMAGE_LEN}: not overwriting it")]
    Length {
        /// The file.
        path: PathBuf,
        /// Its length.
        len: u64,
    },
}

impl FileFlash {
    /// The image at `path`, created erased (all 0xFF) when missing.
    ///
    /// # Errors
    /// [`FileError`]: not openable, or a file of another length.
    pub fn open(path: &Path) -> Result<Self, FileError> {
        let open = |error| FileError::Open {
            path: path.to_owned(),
            error,
        };
        let file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(path)
            .map_err(open)?;
        let len = file.metadata().map_err(open)?.len();
        if len == 0 {
            write_exact(&file, 0, &[0xFF; IMAGE_LEN]).map_err(open)?;
            file.sync_all().map_err(open)?;
        } else if len != IMAGE_LEN as u64 {
            return Err(FileError::Length {
                path: path.to_owned(),
                len,
            });
        }
        Ok(Self { file })
    }

    /// A second handle on the image file (to `fsync` it while the store owns the flash).
    ///
    /// # Errors
    /// The `dup` error.
    pub fn handle(&self) -> io::Result<File> {
        self.file.try_clone()
    }

    fn span(offset: u32, len: usize, align: usize) -> Result<u64, FlashError> {
        let start = offset as usize;
        if !start.is_multiple_of(align) || !len.is_multiple_of(align) {
            return Err(FlashError::NotAligned);
        }
        if start.checked_add(len).is_none_or(|end| end > IMAGE_LEN) {
            return Err(FlashError::OutOfBounds);
        }
        Ok(u64::from(offset))
    }
}

/// One `pwrite` that must write all of `bytes`.
fn write_exact(file: &File, at: u64, bytes: &[u8]) -> io::Result<()> {
    let written = file.write_at(bytes, at)?;
    if written == bytes.len() {
        Ok(())
    } else {
        Err(io::Error::new(io::ErrorKind::WriteZero, "short write"))
    }
}

/// One `pread` that must fill all of `bytes`.
fn read_exact(file: &File, at: u64, bytes: &mut [u8]) -> io::Result<()> {
    let read = file.read_at(bytes, at)?;
    if read == bytes.len() {
        Ok(())
    } else {
        Err(io::Error::new(io::ErrorKind::UnexpectedEof, "short read"))
    }
}

impl ErrorType for FileFlash {
    type Error = FlashError;
}

impl ReadNorFlash for FileFlash {
    const READ_SIZE: usize = 1;

    async fn read(&mut self, offset: u32, bytes: &mut [u8]) -> Result<(), FlashError> {
        let at = Self::span(offset, bytes.len(), 1)?;
        read_exact(&self.file, at, bytes).map_err(|e| FlashError::Io(e.kind()))
    }

    fn capacity(&self) -> usize {
        IMAGE_LEN
    }
}

impl NorFlash for FileFlash {
    const WRITE_SIZE: usize = WORD;
    const ERASE_SIZE: usize = PAGE;

    async fn erase(&mut self, from: u32, to: u32) -> Result<(), FlashError> {
        let len = to.checked_sub(from).ok_or(FlashError::OutOfBounds)? as usize;
        let at = Self::span(from, len, PAGE)?;
        write_exact(&self.file, at, &vec![0xFF; len]).map_err(|e| FlashError::Io(e.kind()))
    }

    async fn write(&mut self, offset: u32, bytes: &[u8]) -> Result<(), FlashError> {
        let at = Self::span(offset, bytes.len(), WORD)?;
        let mut before = vec![0; bytes.len()];
        read_exact(&self.file, at, &mut before).map_err(|e| FlashError::Io(e.kind()))?;
        if let Some(index) = before
            .chunks_exact(WORD)
            .position(|w| w.iter().any(|&b| b != 0xFF))
        {
            let word = offset as usize + index * WORD;
            return Err(FlashError::NotErased(
                u32::try_from(word).unwrap_or(u32::MAX),
            ));
        }
        write_exact(&self.file, at, bytes).map_err(|e| FlashError::Io(e.kind()))
    }
}

/// Where a runtime saves the parameter table when the node asks.
pub trait SaveParams {
    /// Saves `entries` (all of them: a save replaces the stored table).
    ///
    /// # Errors
    /// Why it could not; the node keeps asking.
    fn save(&mut self, entries: &[(u16, f32)]) -> Result<(), StoreError>;
}

/// The parameter store on a file.
pub struct ParamFile {
    store: ParamStore<FileFlash>,
    /// The image file, synced after each save.
    file: File,
}

impl ParamFile {
    /// The store on the image at `path` (created when missing).
    ///
    /// # Errors
    /// [`FileError`].
    pub fn open(path: &Path) -> Result<Self, FileError> {
        let flash = FileFlash::open(path)?;
        let file = flash.handle().map_err(|error| FileError::Open {
            path: path.to_owned(),
            error,
        })?;
        let range = 0..u32::try_from(IMAGE_LEN).unwrap_or(0);
        let store = ParamStore::open(flash, range).map_err(|_| FileError::Length {
            path: path.to_owned(),
            len: IMAGE_LEN as u64,
        })?;
        Ok(Self { store, file })
    }

    /// The stored table (see [`ParamStore::load`]).
    ///
    /// # Errors
    /// [`StoreError`]: boot on the preset and say so.
    pub fn load(&mut self) -> Result<Table, StoreError> {
        self.store.load_blocking()
    }

    /// The generation of the last table loaded or saved.
    pub const fn generation(&self) -> u32 {
        self.store.generation()
    }
}

impl SaveParams for ParamFile {
    fn save(&mut self, entries: &[(u16, f32)]) -> Result<(), StoreError> {
        self.store.save_blocking(entries)?;
        self.file.sync_data().map_err(|_| StoreError::Flash)
    }
}

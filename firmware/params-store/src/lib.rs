#![doc = include_str!("../README.md")]
#![warn(missing_docs)]
#![cfg_attr(not(test), no_std)]
#![cfg_attr(
    not(test),
    deny(
        clippy::unwrap_used,
        clippy::expect_used,
        clippy::panic,
        clippy::indexing_slicing
    )
)]

pub mod record;

use core::ops::Range;

use embedded_storage_async::nor_flash::NorFlash;
use sequential_storage::cache::{Cache, Uncached};
use sequential_storage::map::{MapConfig, MapStorage};

pub use record::{MAX_ENTRIES, RecordError, Table};

/// The map key the table is stored under (one item: a save is one atomic item write).
pub const TABLE_KEY: u8 = 1;

/// Bytes of the work buffer: key + largest record, rounded up to a flash word (≤ 8 bytes).
pub const BUFFER_LEN: usize = (1 + record::MAX_RECORD).next_multiple_of(8);

type Uncache = Cache<Uncached, Uncached, Uncached, u8>;

/// Why the store could not open, load or save.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum StoreError {
    /// The range does not start and end on page boundaries or spans fewer than 2 pages.
    Range,
    /// The flash driver reported an error (read, write or erase).
    Flash,
    /// The flash holds data sequential-storage cannot make sense of (not a map, or one
    /// damaged beyond repair); the next save erases the range and starts over.
    Corrupted,
    /// The stored item is not a table record of this layout.
    Record(RecordError),
    /// The range is too small for one record.
    Full,
    /// sequential-storage reported a buffer or logic error (a bug, not the flash).
    Internal,
}

impl core::fmt::Display for StoreError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Range => f.write_str("flash range not on page boundaries or under 2 pages"),
            Self::Flash => f.write_str("flash driver error"),
            Self::Corrupted => f.write_str("flash contents are not a parameter store"),
            Self::Record(error) => write!(f, "stored record unreadable: {error:?}"),
            Self::Full => f.write_str("flash range too small for the table"),
            Self::Internal => f.write_str("storage library error"),
        }
    }
}

impl core::error::Error for StoreError {}

fn store_error<E>(error: &sequential_storage::Error<E>) -> StoreError {
    match error {
        sequential_storage::Error::Storage { .. } => StoreError::Flash,
        sequential_storage::Error::Corrupted { .. } => StoreError::Corrupted,
        sequential_storage::Error::FullStorage | sequential_storage::Error::ItemTooBig => {
            StoreError::Full
        }
        _ => StoreError::Internal,
    }
}

/// The parameter table in a reserved range of NOR flash.
pub struct ParamStore<F: NorFlash> {
    map: MapStorage<u8, F, Uncache>,
    buffer: [u8; BUFFER_LEN],
    generation: u32,
    /// The last load found no readable table: a save may erase the range to get going.
    nothing_to_lose: bool,
    /// The last load read the flash to the end without a driver error (a table or none):
    /// the newest table is known, and is what a save replaces.
    known: bool,
}

impl<F: NorFlash> ParamStore<F> {
    /// The store on `range` of `flash` (page-aligned, at least 2 pages; nothing outside it is
    /// read, written or erased). Opening touches no flash.
    ///
    /// # Errors
    /// [`StoreError::Range`].
    pub fn open(flash: F, range: Range<u32>) -> Result<Self, StoreError> {
        let config = MapConfig::<F>::try_new(range).map_err(|_| StoreError::Range)?;
        Ok(Self {
            map: MapStorage::new(flash, config, Cache::new_uncached()),
            buffer: [0; BUFFER_LEN],
            generation: 0,
            nothing_to_lose: false,
            known: false,
        })
    }

    /// The last table saved completely ([`Table::generation`] 0 and no entry when none was).
    ///
    /// # Errors
    /// [`StoreError`]: the caller boots on its defaults and reports it; a later save
    /// recovers the range.
    pub async fn load(&mut self) -> Result<Table, StoreError> {
        self.nothing_to_lose = false;
        let item = self
            .map
            .fetch_item::<&[u8]>(&mut self.buffer, &TABLE_KEY)
            .await
            .map_err(|error| store_error(&error));
        let table = match item {
            Ok(Some(bytes)) => record::decode(bytes).map_err(StoreError::Record),
            Ok(None) => Ok(Table::default()),
            Err(error) => Err(error),
        };
        // A flash error may be transient; anything else means no table can be read here.
        self.nothing_to_lose = match &table {
            Ok(table) => table.generation == 0,
            Err(error) => *error != StoreError::Flash,
        };
        self.known = table.is_ok();
        self.generation = table.as_ref().map_or(0, |table| table.generation);
        table
    }

    /// Saves `entries` as the next generation (one item write; a power cut leaves the last
    /// complete table). Returns the generation written.
    ///
    /// # Errors
    /// [`StoreError`]. When the flash is corrupted, or the last [`Self::load`] found no
    /// readable table and the flash refuses the write, the range is erased and the save
    /// tried once more: there was no table to lose. When the last load read a table and the
    /// flash refuses a write twice, the refusing double word is one an earlier power cut
    /// tore (it reads erased but cannot be programmed before its page is erased, and
    /// sequential-storage would try it on every save): the range is erased and the table
    /// written anew (a cut inside that erase-and-write loses the table; see the README).
    /// Load before the first save.
    pub async fn save(&mut self, entries: &[(u16, f32)]) -> Result<u32, StoreError> {
        let generation = self.generation.wrapping_add(1).max(1);
        let mut bytes = [0_u8; record::MAX_RECORD];
        let len = record::encode(generation, entries, &mut bytes).map_err(StoreError::Record)?;
        let value: &[u8] = bytes.get(..len).ok_or(StoreError::Internal)?;
        let result = self
            .map
            .store_item(&mut self.buffer, &TABLE_KEY, &value)
            .await;
        match result {
            Ok(()) => {}
            Err(sequential_storage::Error::Corrupted { .. }) => self.restart(value).await?,
            // Garbage that looks like a half-written page (a written word where an erased one
            // should be): erased only when the last load found nothing readable.
            Err(sequential_storage::Error::Storage { .. }) if self.nothing_to_lose => {
                self.restart(value).await?;
            }
            Err(sequential_storage::Error::Storage { .. }) if self.known => {
                // Once more (a transient driver error passes), then over a fresh range.
                let again = self
                    .map
                    .store_item(&mut self.buffer, &TABLE_KEY, &value)
                    .await;
                if again.is_err() {
                    self.restart(value).await?;
                }
            }
            Err(error) => return Err(store_error(&error)),
        }
        self.generation = generation;
        self.nothing_to_lose = false;
        Ok(generation)
    }

    /// Erases the range and stores `value` on it.
    async fn restart(&mut self, value: &[u8]) -> Result<(), StoreError> {
        self.map
            .erase_all()
            .await
            .map_err(|error| store_error(&error))?;
        self.map
            .store_item(&mut self.buffer, &TABLE_KEY, &value)
            .await
            .map_err(|error| store_error(&error))
    }

    /// [`Self::load`] driven to completion here (a blocking flash behind the async trait).
    ///
    /// # Errors
    /// As [`Self::load`].
    pub fn load_blocking(&mut self) -> Result<Table, StoreError> {
        embassy_futures::block_on(self.load())
    }

    /// [`Self::save`] driven to completion here.
    ///
    /// # Errors
    /// As [`Self::save`].
    pub fn save_blocking(&mut self, entries: &[(u16, f32)]) -> Result<u32, StoreError> {
        embassy_futures::block_on(self.save(entries))
    }

    /// The generation of the last table loaded or saved.
    pub const fn generation(&self) -> u32 {
        self.generation
    }

    /// The flash back.
    pub fn into_flash(self) -> F {
        self.map.destroy().0
    }
}

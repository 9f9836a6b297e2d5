//! Flash that is not a parameter store boots to a clear error, never a panic, and the next
#![allow(clippy::cast_possible_truncation, clippy::cast_precision_loss)] // small test sizes and values
//! save recovers it.

mod support;

use auv_params_store::{ParamStore, RecordError, StoreError, Table};
use sequential_storage::cache::Cache;
use sequential_storage::map::{MapConfig, MapStorage};
use support::{CutFlash, PAGE};

const RANGE: core::ops::Range<u32> = 0..(4 * PAGE) as u32;

fn entries() -> Vec<(u16, f32)> {
    vec![(201, 0.3), (209, 0.0), (601, 5.0)]
}

/// Loads (any answer but a panic), then saves and reads the save back.
fn boots_then_recovers(image: Vec<u8>) -> Result<Table, StoreError> {
    let mut store = ParamStore::open(CutFlash::from_image(image), RANGE.clone()).unwrap();
    let first = store.load_blocking();
    store.save_blocking(&entries()).unwrap();
    let flash = store.into_flash().reboot();
    let mut store = ParamStore::open(flash, RANGE.clone()).unwrap();
    assert_eq!(
        store.load_blocking().unwrap().entries.as_slice(),
        entries().as_slice()
    );
    first
}

/// xorshift64: reproducible noise without a dependency.
fn noise(seed: u64, len: usize) -> Vec<u8> {
    let mut state = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    (0..len)
        .map(|_| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state as u8
        })
        .collect()
}

#[test]
fn zeroed_flash_is_reported_and_the_next_save_recovers_it() {
    let first = boots_then_recovers(vec![0; 4 * PAGE]);
    assert_eq!(first, Err(StoreError::Corrupted));
}

#[test]
fn random_flash_never_panics_and_the_next_save_recovers_it() {
    // Noise holds no item whose CRCs check: it reads as "nothing stored" (or corrupted),
    // never as a table, and the first save erases it (the erased range is then the store).
    for seed in 0..64 {
        match boots_then_recovers(noise(seed, 4 * PAGE)) {
            Ok(table) => assert_eq!(table, Table::default(), "seed {seed}"),
            Err(error) => assert_ne!(error, StoreError::Flash, "seed {seed}"),
        }
    }
}

#[test]
fn erased_flash_is_an_empty_table_not_an_error() {
    assert_eq!(
        boots_then_recovers(vec![0xFF; 4 * PAGE]),
        Ok(Table::default())
    );
}

/// A map item under the table's key whose bytes are not a record of this layout.
fn foreign_item(bytes: &[u8]) -> Vec<u8> {
    let mut map = MapStorage::<u8, _, _>::new(
        CutFlash::new(4),
        MapConfig::new(RANGE.clone()),
        Cache::new_uncached(),
    );
    let mut buffer = [0; 512];
    embassy_futures::block_on(map.store_item(&mut buffer, &auv_params_store::TABLE_KEY, &bytes))
        .unwrap();
    map.destroy().0.bytes
}

#[test]
fn an_item_of_another_layout_is_refused_with_its_reason() {
    let first = boots_then_recovers(foreign_item(&[9, 1, 0, 0, 0, 0]));
    assert_eq!(first, Err(StoreError::Record(RecordError::Format(9))));
    // Format 1, one entry announced, none present.
    let first = boots_then_recovers(foreign_item(&[1, 1, 0, 0, 0, 1]));
    assert_eq!(first, Err(StoreError::Record(RecordError::Length)));
    let first = boots_then_recovers(foreign_item(&[1, 2]));
    assert_eq!(first, Err(StoreError::Record(RecordError::Length)));
}

#[test]
fn bad_ranges_and_oversized_tables_are_refused() {
    assert!(matches!(
        ParamStore::open(CutFlash::new(4), 0..PAGE as u32),
        Err(StoreError::Range)
    ));
    assert!(matches!(
        ParamStore::open(CutFlash::new(4), 8..(2 * PAGE) as u32 + 8),
        Err(StoreError::Range)
    ));
    let mut store = ParamStore::open(CutFlash::new(4), RANGE.clone()).unwrap();
    let too_many: Vec<(u16, f32)> = (0..65).map(|k| (k, 1.0)).collect();
    assert_eq!(
        store.save_blocking(&too_many),
        Err(StoreError::Record(RecordError::TooMany))
    );
    let most: Vec<(u16, f32)> = (0..64).map(|k| (k, f32::from(k))).collect();
    assert_eq!(store.save_blocking(&most), Ok(1));
    assert_eq!(store.save_blocking(&most), Ok(2));
    assert_eq!(
        store.load_blocking().unwrap().entries.as_slice(),
        most.as_slice()
    );
    assert_eq!(store.generation(), 2);
}

#[test]
fn a_dead_flash_is_a_flash_error() {
    let mut flash = CutFlash::new(4);
    flash.budget = Some(0);
    let mut store = ParamStore::open(flash, RANGE.clone()).unwrap();
    assert_eq!(store.save_blocking(&entries()), Err(StoreError::Flash));
    assert_eq!(store.load_blocking(), Err(StoreError::Flash));
}

#[test]
fn errors_say_what_is_wrong() {
    assert_eq!(
        StoreError::Corrupted.to_string(),
        "flash contents are not a parameter store"
    );
    assert_eq!(
        StoreError::Record(RecordError::Format(9)).to_string(),
        "stored record unreadable: Format(9)"
    );
    assert_eq!(
        StoreError::Range.to_string(),
        "flash range not on page boundaries or under 2 pages"
    );
}

/// A flash whose 256-byte pages cannot hold the largest record.
struct TinyPages(Vec<u8>);

impl embedded_storage_async::nor_flash::ErrorType for TinyPages {
    type Error = core::convert::Infallible;
}

impl embedded_storage_async::nor_flash::ReadNorFlash for TinyPages {
    const READ_SIZE: usize = 1;
    async fn read(&mut self, offset: u32, bytes: &mut [u8]) -> Result<(), Self::Error> {
        let at = offset as usize;
        bytes.copy_from_slice(&self.0[at..at + bytes.len()]);
        Ok(())
    }
    fn capacity(&self) -> usize {
        self.0.len()
    }
}

impl embedded_storage_async::nor_flash::NorFlash for TinyPages {
    const WRITE_SIZE: usize = 8;
    const ERASE_SIZE: usize = 256;
    async fn erase(&mut self, from: u32, to: u32) -> Result<(), Self::Error> {
        self.0[from as usize..to as usize].fill(0xFF);
        Ok(())
    }
    async fn write(&mut self, offset: u32, bytes: &[u8]) -> Result<(), Self::Error> {
        let at = offset as usize;
        self.0[at..at + bytes.len()].copy_from_slice(bytes);
        Ok(())
    }
}

#[test]
fn a_table_larger_than_a_page_is_refused_as_full() {
    let mut store = ParamStore::open(TinyPages(vec![0xFF; 1024]), 0..1024).unwrap();
    let most: Vec<(u16, f32)> = (0..64).map(|k| (k, 0.5)).collect();
    assert_eq!(store.save_blocking(&most), Err(StoreError::Full));
    assert_eq!(store.save_blocking(&most[..4]), Ok(1));
    assert_eq!(
        store.load_blocking().unwrap().entries.as_slice(),
        &most[..4]
    );
}

#[test]
fn a_read_error_at_boot_never_lets_a_save_erase_the_stored_table() {
    let mut store = ParamStore::open(CutFlash::new(4), RANGE.clone()).unwrap();
    store.load_blocking().unwrap();
    assert_eq!(store.save_blocking(&entries()), Ok(1));
    let mut flash = store.into_flash().reboot();
    // The boot's first read fails, then the save's first write does.
    flash.failing_reads = 1;
    flash.failing_writes = 1;
    let mut store = ParamStore::open(flash, RANGE.clone()).unwrap();
    assert_eq!(store.load_blocking(), Err(StoreError::Flash));
    assert_eq!(store.save_blocking(&[(201, 0.1)]), Err(StoreError::Flash));
    let flash = store.into_flash().reboot();
    let mut store = ParamStore::open(flash, RANGE.clone()).unwrap();
    let table = store.load_blocking().unwrap();
    assert_eq!(
        (table.generation, table.entries.as_slice()),
        (1, entries().as_slice())
    );
}

#[test]
fn a_write_that_fails_once_after_a_table_loaded_is_retried_without_erasing() {
    let mut store = ParamStore::open(CutFlash::new(4), RANGE.clone()).unwrap();
    store.load_blocking().unwrap();
    assert_eq!(store.save_blocking(&entries()), Ok(1));
    let mut flash = store.into_flash().reboot();
    let erases: u32 = flash.erases.iter().sum();
    flash.failing_writes = 1;
    let mut store = ParamStore::open(flash, RANGE.clone()).unwrap();
    assert_eq!(store.load_blocking().unwrap().generation, 1);
    assert_eq!(store.save_blocking(&[(201, 0.1)]), Ok(2));
    let flash = store.into_flash();
    // Retried in place: the stored table was never put at risk by an erase.
    assert_eq!(flash.erases.iter().sum::<u32>(), erases);
    let mut store = ParamStore::open(flash.reboot(), RANGE.clone()).unwrap();
    assert_eq!(
        store.load_blocking().unwrap().entries.as_slice(),
        &[(201, 0.1)]
    );
}

#[test]
fn a_write_that_fails_over_a_foreign_record_erases_and_saves() {
    let mut flash = CutFlash::from_image(foreign_item(&[9, 1, 0, 0, 0, 0]));
    flash.failing_writes = 1;
    let mut store = ParamStore::open(flash, RANGE.clone()).unwrap();
    assert_eq!(
        store.load_blocking(),
        Err(StoreError::Record(RecordError::Format(9)))
    );
    // Nothing readable to lose: the range is erased and the table written.
    assert_eq!(store.save_blocking(&entries()), Ok(1));
    let mut store = ParamStore::open(store.into_flash().reboot(), RANGE.clone()).unwrap();
    assert_eq!(
        store.load_blocking().unwrap().entries.as_slice(),
        entries().as_slice()
    );
}

//! The parameter store on the reserved flash pages (`memory.x`: PARAMS, bank 2).
//!
//! `auv-params-store` (sequential-storage) over embassy-stm32's blocking flash driver,
//! wrapped as the async `NorFlash` the store takes. Loaded once at boot, before the control
//! loop starts; saved from thread mode when the node asks (parameters changed, disarmed)
//! and the latest snapshot says disarmed. The CPU fetches code from bank 1 only, so an
//! erase or a write in bank 2 does not stall the control loop, which pre-empts the save.

use core::ops::Range;
use core::ptr;

use auv_params_store::{ParamStore, StoreError, Table};
use embassy_embedded_hal::adapter::BlockingAsync;
use embassy_stm32::Peri;
use embassy_stm32::flash::{Blocking, FLASH_BASE, Flash};
use embassy_stm32::peripherals::FLASH;

/// The store on the board's flash.
pub type Store = ParamStore<BlockingAsync<Flash<'static, Blocking>>>;

#[allow(unsafe_code)] // linker symbols are declared in an `unsafe extern` block.
unsafe extern "C" {
    /// First byte of the parameter pages (memory.x).
    static __params_start: u32;
    /// One past the last byte of the parameter pages (memory.x).
    static __params_end: u32;
}

/// The parameter pages as offsets from the start of flash (what the driver takes).
fn range() -> Range<u32> {
    // Only the addresses of the linker symbols are taken; they are never read.
    let offset =
        |address: usize| u32::try_from(address.saturating_sub(FLASH_BASE)).unwrap_or(u32::MAX);
    offset(ptr::addr_of!(__params_start).addr())..offset(ptr::addr_of!(__params_end).addr())
}

/// Opens the store on the parameter pages and loads the last table saved completely.
///
/// # Errors
/// [`StoreError`] from opening (a bad range) or loading; the caller boots on the preset's
/// defaults and logs it (the store is still returned when only the load failed: the next
/// save recovers the pages).
pub async fn open(flash: Peri<'static, FLASH>) -> (Option<Store>, Result<Table, StoreError>) {
    let flash = BlockingAsync::new(Flash::new_blocking(flash));
    let mut store = match ParamStore::open(flash, range()) {
        Ok(store) => store,
        Err(error) => return (None, Err(error)),
    };
    let table = store.load().await;
    (Some(store), table)
}

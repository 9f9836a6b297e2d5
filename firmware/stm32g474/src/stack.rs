//! Stack high-water mark on the board: cortex-m-rt's `paint-stack` fills the stack with a
//! pattern at reset; the lowest word no longer holding it is how deep the stack has been.
//!
//! This is what a board reports over RTT once it runs (nothing has run here); the CI's
//! figure is the stack budget the linker script reserves (`memory.x`), not this.

use core::ptr;

/// cortex-m-rt's paint pattern.
const PAINT: u32 = 0xCCCC_CCCC;

#[allow(unsafe_code)] // linker symbols are declared in an `unsafe extern` block.
unsafe extern "C" {
    /// Top of the stack (the end of RAM in memory.x).
    static _stack_start: u32;
    /// Bottom of the stack: the end of the statics.
    static _stack_end: u32;
}

/// Bytes of stack used since reset, and the stack's size.
#[allow(unsafe_code)] // raw reads of the painted stack.
pub fn high_water() -> (usize, usize) {
    // Only the addresses of the linker symbols are taken; they are never read.
    let top = ptr::addr_of!(_stack_start).addr();
    let bottom = ptr::addr_of!(_stack_end).addr();
    let mut address = bottom;
    // SAFETY: [bottom, top) is the stack region of RAM; words are read, never written.
    while address < top
        && unsafe { ptr::read_volatile(ptr::with_exposed_provenance::<u32>(address)) } == PAINT
    {
        address += 4;
    }
    (top - address, top - bottom)
}

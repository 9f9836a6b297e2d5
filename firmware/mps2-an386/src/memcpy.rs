//! `memcpy` for the Cortex-M4: word copies whatever the alignment.
//!
//! compiler-builtins' `__aeabi_memcpy` copies words only where source and destination are
//! aligned alike; otherwise it reassembles each word from two aligned loads with shifts,
//! about 330 instructions for one 68-byte CAN FD frame, and frames move through the node's
//! queues by value (`cargo xtask mcu profile`). The Cortex-M4 loads and stores single words
//! at any address (ARMv7-M `LDR`/`STR`; only `LDM`/`LDRD` need alignment, and `UNALIGN_TRP`
//! is clear out of reset), so this copy moves a word per load/store pair at any alignment.
//! It is written in assembly so that the compiler cannot turn the loop back into a call to
//! itself. These definitions override compiler-builtins' weak ones at link time.

/// Copies `n` bytes from `src` to `dst` (non-overlapping): words while four or more bytes
/// are left, then bytes.
///
/// # Safety
/// `memcpy`'s: `src` readable and `dst` writable for `n` bytes, the two not overlapping.
#[allow(unsafe_code)] // the symbol the compiler calls for every copy
#[unsafe(naked)]
#[unsafe(no_mangle)]
pub unsafe extern "aapcs" fn __aeabi_memcpy(dst: *mut u8, src: *const u8, n: usize) {
    core::arch::naked_asm!(
        "subs r2, r2, #4",
        "blo 2f",
        "1:",
        "ldr r3, [r1], #4",
        "str r3, [r0], #4",
        "subs r2, r2, #4",
        "bhs 1b",
        "2:",
        "adds r2, r2, #4",
        "beq 4f",
        "3:",
        "ldrb r3, [r1], #1",
        "strb r3, [r0], #1",
        "subs r2, r2, #1",
        "bne 3b",
        "4:",
        "bx lr",
    )
}

/// [`__aeabi_memcpy`] for word-aligned pointers (the same copy).
///
/// # Safety
/// As [`__aeabi_memcpy`].
#[allow(unsafe_code)] // the symbol the compiler calls for every aligned copy
#[unsafe(naked)]
#[unsafe(no_mangle)]
pub unsafe extern "aapcs" fn __aeabi_memcpy4(dst: *mut u8, src: *const u8, n: usize) {
    core::arch::naked_asm!("b {copy}", copy = sym __aeabi_memcpy)
}

/// [`__aeabi_memcpy`] for doubleword-aligned pointers (the same copy).
///
/// # Safety
/// As [`__aeabi_memcpy`].
#[allow(unsafe_code)] // the symbol the compiler calls for every 8-aligned copy
#[unsafe(naked)]
#[unsafe(no_mangle)]
pub unsafe extern "aapcs" fn __aeabi_memcpy8(dst: *mut u8, src: *const u8, n: usize) {
    core::arch::naked_asm!("b {copy}", copy = sym __aeabi_memcpy)
}

/// Bytes each side of the copied range that must stay untouched.
const GUARD: usize = 8;
/// Longest copy checked: one CAN FD frame with its header.
const MAX_CHECKED: usize = 72;

/// The boot-time check of [`__aeabi_memcpy`]: every source and destination alignment (0-3)
/// with every length up to [`MAX_CHECKED`] copies exactly its bytes and touches nothing
/// beside them. False on the first copy that does not.
pub fn self_test() -> bool {
    let mut source = [0_u8; MAX_CHECKED + 2 * GUARD];
    for (value, byte) in (1_u8..).zip(source.iter_mut()) {
        *byte = value;
    }
    for from in 0..4 {
        for to in 0..4 {
            for len in 0..=MAX_CHECKED {
                if !copies_exactly(&source, from, to, len) {
                    return false;
                }
            }
        }
    }
    true
}

fn copies_exactly(
    source: &[u8; MAX_CHECKED + 2 * GUARD],
    from: usize,
    to: usize,
    len: usize,
) -> bool {
    const UNTOUCHED: u8 = 0xA5;
    let mut target = [UNTOUCHED; MAX_CHECKED + 2 * GUARD];
    let (Some(src), Some(dst)) = (
        source.get(from..from + len),
        target.get_mut(GUARD + to..GUARD + to + len),
    ) else {
        return false;
    };
    #[allow(unsafe_code)] // the routine under test
    // SAFETY: `src` and `dst` are distinct arrays' slices of `len` bytes each.
    unsafe {
        __aeabi_memcpy(dst.as_mut_ptr(), src.as_ptr(), len);
    }
    target.iter().enumerate().all(|(index, &byte)| {
        match index.checked_sub(GUARD + to).filter(|offset| *offset < len) {
            Some(offset) => source.get(from + offset) == Some(&byte),
            None => byte == UNTOUCHED,
        }
    })
}

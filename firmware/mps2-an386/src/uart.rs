//! The CMSDK APB UART (UART0 of `mps2-an386`), polled through its registers.
//!
//! The register block (Arm CMSDK technical reference): `DATA` (+0x00), `STATE` (+0x04: bit 0
//! TX full, bit 1 RX full, bits 2-3 overruns, write 1 to clear), `CTRL` (+0x08: bit 0 TX
//! enable, bit 1 RX enable, bit 3 RX interrupt enable), `INTSTATUS`/`INTCLEAR` (+0x0C), and
//! `BAUDDIV` (+0x10, at least 16). QEMU connects UART0 to the first `-serial` chardev (a
//! socket here); its receive interrupt is IRQ 0. The UART holds one received byte: a byte
//! not read before the next arrives is an overrun on hardware (QEMU holds the next one back
//! instead, one byte per main-loop round trip).

use core::sync::atomic::{AtomicBool, AtomicU8, AtomicU32, AtomicUsize, Ordering};

use cortex_m::peripheral::NVIC;

use crate::link::{ByteLink, LinkClosed};

/// UART0's registers.
const UART0: usize = 0x4000_4000;
/// UART0's receive interrupt (the NVIC line).
pub const UART0_RX_IRQ: u16 = 0;
const DATA: usize = 0x00;
const STATE: usize = 0x04;
const CTRL: usize = 0x08;
const INTCLEAR: usize = 0x0C;
const BAUDDIV: usize = 0x10;
const STATE_TX_FULL: u32 = 1 << 0;
const STATE_RX_FULL: u32 = 1 << 1;
const STATE_OVERRUNS: u32 = 0b1100;
const CTRL_TX_ENABLE: u32 = 1 << 0;
const CTRL_RX_ENABLE: u32 = 1 << 1;
const CTRL_RX_INTERRUPT: u32 = 1 << 3;
const INT_RX: u32 = 1 << 1;
/// 25 MHz / 217 = 115 200 baud (QEMU ignores the rate, a board does not).
const BAUD_115200: u32 = 217;

static TAKEN: AtomicBool = AtomicBool::new(false);

/// Bytes the receive interrupt queues for the loop (a power of two).
const RX_RING: usize = 512;

/// Received bytes, from the interrupt (the only writer) to the loop (the only reader).
struct Ring {
    bytes: [AtomicU8; RX_RING],
    /// Bytes written (wrapping).
    head: AtomicUsize,
    /// Bytes read (wrapping).
    tail: AtomicUsize,
    /// Bytes lost to a full ring.
    dropped: AtomicU32,
}

static RX: Ring = Ring {
    bytes: [const { AtomicU8::new(0) }; RX_RING],
    head: AtomicUsize::new(0),
    tail: AtomicUsize::new(0),
    dropped: AtomicU32::new(0),
};

impl Ring {
    fn push(&self, byte: u8) {
        let head = self.head.load(Ordering::Relaxed);
        if head.wrapping_sub(self.tail.load(Ordering::Acquire)) >= RX_RING {
            self.dropped.fetch_add(1, Ordering::Relaxed);
            return;
        }
        if let Some(slot) = self.bytes.get(head % RX_RING) {
            slot.store(byte, Ordering::Relaxed);
        }
        self.head.store(head.wrapping_add(1), Ordering::Release);
    }

    fn pop(&self) -> Option<u8> {
        let tail = self.tail.load(Ordering::Relaxed);
        if tail == self.head.load(Ordering::Acquire) {
            return None;
        }
        let byte = self.bytes.get(tail % RX_RING)?.load(Ordering::Relaxed);
        self.tail.store(tail.wrapping_add(1), Ordering::Release);
        Some(byte)
    }
}

/// UART0's receive interrupt handler (the board's `DefaultHandler` calls it for
/// [`UART0_RX_IRQ`]): moves the waiting byte into the ring the loop reads.
pub fn on_receive_interrupt() {
    let uart = Uart { base: UART0 };
    while let Some(byte) = uart.try_read() {
        RX.push(byte);
    }
}

/// The UART0 interrupt line.
#[derive(Clone, Copy)]
struct Uart0Rx;

#[allow(unsafe_code)] // the trait is `unsafe`: the number must be the line's.
// SAFETY: IRQ 0 is UART0's receive interrupt on mps2-an386 (QEMU's board and the AN386
// application note).
unsafe impl cortex_m::interrupt::InterruptNumber for Uart0Rx {
    fn number(self) -> u16 {
        UART0_RX_IRQ
    }
}

/// UART0, enabled for transmit and receive at 115 200 baud.
pub struct Uart {
    base: usize,
}

impl Uart {
    /// UART0, once; `None` when already taken.
    pub fn take() -> Option<Self> {
        if TAKEN.swap(true, Ordering::AcqRel) {
            return None;
        }
        let uart = Self { base: UART0 };
        uart.write_register(CTRL, 0);
        uart.write_register(BAUDDIV, BAUD_115200);
        uart.write_register(STATE, STATE_OVERRUNS);
        uart.write_register(CTRL, CTRL_TX_ENABLE | CTRL_RX_ENABLE);
        Some(uart)
    }

    /// The received byte, if one is waiting (clears the receive interrupt).
    fn try_read(&self) -> Option<u8> {
        if self.read_register(STATE) & STATE_RX_FULL == 0 {
            return None;
        }
        // The data register holds one byte.
        let byte = (self.read_register(DATA) & 0xFF) as u8;
        self.write_register(INTCLEAR, INT_RX);
        Some(byte)
    }

    /// Sends one byte, waiting while the transmit buffer is full.
    pub fn write_byte(&mut self, byte: u8) {
        while self.read_register(STATE) & STATE_TX_FULL != 0 {
            core::hint::spin_loop();
        }
        self.write_register(DATA, u32::from(byte));
    }

    #[allow(unsafe_code)] // memory-mapped registers are raw pointers.
    fn read_register(&self, offset: usize) -> u32 {
        // SAFETY: `base + offset` is one of UART0's 32-bit registers (this type is a
        // singleton, see `take`); reads have no side effect but on DATA (consumes the byte).
        unsafe { core::ptr::read_volatile(core::ptr::with_exposed_provenance(self.base + offset)) }
    }

    #[allow(unsafe_code)] // memory-mapped registers are raw pointers.
    fn write_register(&self, offset: usize, value: u32) {
        // SAFETY: as `read_register`; every write here is one the CMSDK UART defines.
        unsafe {
            core::ptr::write_volatile(
                core::ptr::with_exposed_provenance_mut(self.base + offset),
                value,
            );
        }
    }
}

impl ByteLink for Uart {
    /// Waits for one byte, then takes what else is waiting (polled).
    fn read(&mut self, buffer: &mut [u8]) -> Result<usize, LinkClosed> {
        let mut count = 0;
        for slot in buffer.iter_mut() {
            let byte = if count == 0 {
                loop {
                    if let Some(byte) = self.try_read() {
                        break byte;
                    }
                    core::hint::spin_loop();
                }
            } else if let Some(byte) = self.try_read() {
                byte
            } else {
                break;
            };
            *slot = byte;
            count += 1;
        }
        Ok(count)
    }

    fn write(&mut self, bytes: &[u8]) -> Result<(), LinkClosed> {
        for &byte in bytes {
            self.write_byte(byte);
        }
        Ok(())
    }

    const POLLED: bool = true;

    /// Receives through the interrupt from now on: every byte raises IRQ 0, whose handler
    /// ([`on_receive_interrupt`]) queues it, so the loop can sleep (`wfi`) until a byte or
    /// its timer wakes it. (Polled, QEMU hands over one byte per round trip of its main loop
    /// and a busy loop starves that: too slow for a real-time frame rate.)
    fn listen(&mut self) {
        self.write_register(CTRL, CTRL_TX_ENABLE | CTRL_RX_ENABLE | CTRL_RX_INTERRUPT);
        #[allow(unsafe_code)] // unmasking is `unsafe` because it can break critical sections.
        // SAFETY: the handler only touches the ring and UART0's receive registers, which no
        // critical section guards.
        unsafe {
            NVIC::unmask(Uart0Rx);
        }
    }

    fn dropped(&self) -> u32 {
        RX.dropped.load(Ordering::Relaxed)
    }

    fn pending(&self) -> bool {
        RX.tail.load(Ordering::Relaxed) != RX.head.load(Ordering::Acquire)
    }

    /// The bytes the receive interrupt queued, without waiting.
    fn read_available(&mut self, buffer: &mut [u8]) -> Result<usize, LinkClosed> {
        let mut count = 0;
        for slot in buffer.iter_mut() {
            let Some(byte) = RX.pop() else {
                break;
            };
            *slot = byte;
            count += 1;
        }
        Ok(count)
    }
}

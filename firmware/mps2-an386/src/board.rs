//! The board's ends: exit through semihosting, halt, the panic and fault handlers.

use cortex_m_rt::{ExceptionFrame, exception};
use cortex_m_semihosting::debug;
use defmt_semihosting as _;

/// Ends the run: QEMU exits with `success` (0) or failure (1); on a board without a
/// debugger the core halts.
pub fn exit(success: bool) -> ! {
    debug::exit(if success {
        debug::EXIT_SUCCESS
    } else {
        debug::EXIT_FAILURE
    });
    halt()
}

/// Sleeps forever.
pub fn halt() -> ! {
    loop {
        cortex_m::asm::wfi();
    }
}

/// No formatting machinery here (it would be most of the image's flash): the location only.
#[panic_handler]
fn panic(info: &core::panic::PanicInfo) -> ! {
    match info.location() {
        Some(at) => defmt::error!("panic at {=str}:{=u32}", at.file(), at.line()),
        None => defmt::error!("panic"),
    }
    exit(false)
}

#[allow(unsafe_code)] // cortex-m-rt requires the default handler to be an `unsafe fn`.
#[exception]
unsafe fn DefaultHandler(irqn: i16) {
    if irqn == crate::uart::UART0_RX_IRQ as i16 {
        crate::uart::on_receive_interrupt();
    } else {
        defmt::error!("unexpected interrupt {=i16}", irqn);
        exit(false)
    }
}

#[allow(unsafe_code)] // cortex-m-rt requires the HardFault handler to be an `unsafe fn`.
#[exception]
unsafe fn HardFault(frame: &ExceptionFrame) -> ! {
    defmt::error!("hard fault at pc={=u32:#x}", frame.pc());
    exit(false)
}

//! The clock tree: 170 MHz from the NUCLEO's 24 MHz crystal, FDCAN on the PLL's Q output.
//!
//! HSE 24 MHz / 6 = 4 MHz × 85 = VCO 340 MHz; R / 2 = SYSCLK 170 MHz (range 1 boost),
//! Q / 2 = 170 MHz FDCAN kernel clock. AHB, APB1 and APB2 undivided.

use embassy_stm32::rcc::{
    self, Hse, HseMode, Pll, PllMul, PllPreDiv, PllQDiv, PllRDiv, PllSource, Sysclk,
};
use embassy_stm32::time::Hertz;

/// FDCAN kernel clock \[Hz\] (PLL Q), what the bit timing is computed from.
pub const FDCAN_KERNEL_HZ: u32 = 170_000_000;

/// The board's clock configuration.
pub fn config() -> embassy_stm32::Config {
    let mut config = embassy_stm32::Config::default();
    config.rcc.hse = Some(Hse {
        freq: Hertz(24_000_000),
        mode: HseMode::Oscillator,
    });
    config.rcc.pll = Some(Pll {
        source: PllSource::HSE,
        prediv: PllPreDiv::DIV6,
        mul: PllMul::MUL85,
        divp: None,
        divq: Some(PllQDiv::DIV2),
        divr: Some(PllRDiv::DIV2),
    });
    config.rcc.sys = Sysclk::PLL1_R;
    config.rcc.boost = true;
    config.rcc.mux.fdcansel = rcc::mux::Fdcansel::PLL1_Q;
    config
}

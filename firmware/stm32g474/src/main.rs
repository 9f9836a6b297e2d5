//! # The STM32G474RE vehicle board image
//!
//! The autopilot node (`auv_node::Node`) on FDCAN1 ([`can`]), stepped at its configured
//! period by a high-priority task ([`control`]); parameter saves ([`params`], only while
//! disarmed) and logging run in thread mode below it ([`background`]). Wiring, flashing, bit timing and priorities:
//! the board README. Nothing of this has run on hardware yet: it is built and size-checked.
#![no_std]
#![no_main]

mod background;
mod can;
mod clocks;
mod control;
mod onboard;
mod params;
mod shared;
mod stack;

use auv_board_support::config::BoardConfig;
use auv_node::Node;
use defmt_rtt as _;
use embassy_executor::{InterruptExecutor, Spawner};
use embassy_stm32::can::{CanConfigurator, IT0InterruptHandler, IT1InterruptHandler};
use embassy_stm32::interrupt::{self, InterruptExt, Priority};
use embassy_stm32::{bind_interrupts, peripherals};
use panic_probe as _;

bind_interrupts!(struct Irqs {
    FDCAN1_IT0 => IT0InterruptHandler<peripherals::FDCAN1>;
    FDCAN1_IT1 => IT1InterruptHandler<peripherals::FDCAN1>;
});

/// The control loop's executor, run from the UART4 interrupt (UART4 is not used).
static CONTROL: InterruptExecutor = InterruptExecutor::new();

/// Priority of the control executor: below FDCAN1 and the time driver (both P0..P1), above
/// thread mode.
const CONTROL_PRIORITY: Priority = Priority::P2;
/// Priority of the FDCAN1 interrupt: frames move between the controller and the channels
/// even during a step.
const FDCAN_PRIORITY: Priority = Priority::P1;

#[embassy_stm32::interrupt]
#[allow(unsafe_code)] // the executor's entry point is unsafe by contract.
unsafe fn UART4() {
    // SAFETY: called from this interrupt only, after CONTROL.start (the interrupt is
    // unmasked by start).
    unsafe { CONTROL.on_interrupt() }
}

/// The build configuration (`.cargo/config.toml`'s `[env]`, or the environment at build time).
const PRESET: &str = env!("AUV_BOARD_PRESET");
const PERIOD_US: &str = env!("AUV_BOARD_PERIOD_US");

#[embassy_executor::main]
async fn main(spawner: Spawner) {
    let p = embassy_stm32::init(clocks::config());
    defmt::info!(
        "auv board: STM32G474RE, preset {=str}, period {=str} us",
        PRESET,
        PERIOD_US
    );
    let config = match BoardConfig::parse(PRESET, PERIOD_US) {
        Ok(config) => config,
        Err(error) => {
            defmt::error!("build configuration refused: {}; staying disarmed", error);
            return;
        }
    };
    let (store, table) = params::open(p.FLASH).await;
    let vehicle = match table {
        Ok(table) => {
            let (vehicle, restored) =
                auv_core::params::restore(&config.preset.config(), &table.entries);
            defmt::info!(
                "parameters: generation {=u32}, {} applied, {} refused",
                table.generation,
                restored.applied,
                restored.refused
            );
            vehicle
        }
        Err(error) => {
            defmt::error!("parameters not loaded ({}): the preset's defaults", error);
            config.preset.config()
        }
    };
    let node = match Node::new(vehicle, config.node) {
        Ok(node) => node,
        Err(error) => {
            defmt::error!("vehicle configuration refused: {}; staying disarmed", error);
            return;
        }
    };
    let can = CanConfigurator::new(p.FDCAN1, p.PA11, p.PA12, Irqs);
    interrupt::FDCAN1_IT0.set_priority(FDCAN_PRIORITY);
    interrupt::FDCAN1_IT1.set_priority(FDCAN_PRIORITY);
    let bus = match can::start(can, &node) {
        Ok(bus) => bus,
        Err(error) => {
            defmt::error!("fdcan1 not started: {}; staying disarmed", error);
            return;
        }
    };
    let sensors = onboard::sensors(p.I2C1, p.PB8, p.PB9, p.PC0);
    let fins = onboard::Fins::new(onboard::FinPins {
        tim3: p.TIM3,
        tim4: p.TIM4,
        pa6: p.PA6,
        pa7: p.PA7,
        pb0: p.PB0,
        pb1: p.PB1,
        pb6: p.PB6,
    });
    let (sensors, fins) = match (sensors, fins) {
        (Ok(sensors), Ok(fins)) => (sensors, fins),
        (Err(error), _) | (_, Err(error)) => {
            defmt::error!(
                "on-board peripherals not set up: {}; staying disarmed",
                error
            );
            return;
        }
    };
    interrupt::UART4.set_priority(CONTROL_PRIORITY);
    let control = CONTROL.start(interrupt::UART4);
    match control::run(node, bus, sensors, fins) {
        Ok(task) => control.spawn(task),
        Err(_) => defmt::error!("control task already running"),
    }
    match background::run(store) {
        Ok(task) => spawner.spawn(task),
        Err(_) => defmt::error!("background task already running"),
    }
}

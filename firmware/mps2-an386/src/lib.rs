//! # mps2_an386: what the MPS2-AN386 images share
//!
//! QEMU's `mps2-an386` machine is an Arm MPS2 board with a Cortex-M4: 4 MiB of code memory
//! at 0, 4 MiB of data memory at `0x2000_0000`, CMSDK APB UARTs, timers and SysTick at 25 MHz.
//! The images here are the autopilot's firmware on it:
//!
//! - `node-semihosting` and `node-uart`: the autopilot node (`auv_node::Node`: frames in,
//!   E2E check, one control step, frames out) on a byte stream ([`link::StreamBus`], the
//!   `auv-frame-stream` format), configured by the simulator at boot ([`boot`]), stepping once
//!   per simulator sync ([`lockstep`]) or, over the UART, paced by SysTick at the control
//!   period ([`realtime`]). The
//!   transport is chosen at build time by the binary: [`semihosting`] files (the host's
//!   FIFOs; fast, QEMU only) or the [`uart`] (polled MMIO, the path a board's UART or
//!   USB-serial bridge takes).
//! - `trace`: the control core alone over the synthetic trace, for the host/MCU digest.
//!
//! Measurements ([`cost`], [`stack`]) go into the end-of-run report the node sends back.
#![no_std]

pub mod board;
pub mod boot;
pub mod cost;
pub mod link;
pub mod lockstep;
pub mod memcpy;
pub mod node;
pub mod realtime;
pub mod semihosting;
pub mod stack;
pub mod uart;

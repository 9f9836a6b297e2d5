//! embedded-hal-mock transaction lists of the MS5837 as the driver talks to it, and the
//! datasheet's worked example, for the tests of this crate and of the crates that use it
//! (feature `mock`; needs std).

use std::vec;
use std::vec::Vec;

use embedded_hal_mock::eh1::i2c::Transaction;

use crate::ms5837::{ADDRESS, CMD_ADC_READ, CMD_PROM_READ, CMD_RESET, PROM_WORDS};

/// The MS5837-30BA datasheet's worked-example PROM: C1..C6 = 34982, 36352, 20328, 22354,
/// 26646, 26146; C0 = 0x9340 carries the right CRC-4 (0x9).
pub const EXAMPLE_PROM: [u16; PROM_WORDS] = [0x9340, 34982, 36352, 20328, 22354, 26646, 26146];
/// The worked example's D1 (pressure): with [`EXAMPLE_D2`], 3999.8 mbar.
pub const EXAMPLE_D1: u32 = 4_958_179;
/// The worked example's D2 (temperature): 19.81 °C.
pub const EXAMPLE_D2: u32 = 6_815_414;

/// `Ms5837::init`: the reset command, then the seven PROM reads answering `words`.
pub fn init_transactions(words: &[u16; PROM_WORDS]) -> Vec<Transaction> {
    let mut list = vec![Transaction::write(ADDRESS, vec![CMD_RESET])];
    for (command, word) in (CMD_PROM_READ..).step_by(2).zip(words.iter()) {
        list.push(Transaction::write_read(
            ADDRESS,
            vec![command],
            word.to_be_bytes().to_vec(),
        ));
    }
    list
}

/// One conversion: `command`, then the ADC read answering the 24-bit `value`.
pub fn conversion_transactions(command: u8, value: u32) -> [Transaction; 2] {
    let [_, high, middle, low] = value.to_be_bytes();
    [
        Transaction::write(ADDRESS, vec![command]),
        Transaction::write_read(ADDRESS, vec![CMD_ADC_READ], vec![high, middle, low]),
    ]
}

//! CAN FD bit timing: the prescaler and segments that give a bit rate and a sample point
//! from the FDCAN kernel clock.
//!
//! A bit is `1 + seg1 + seg2` time quanta (sync segment, propagation + phase 1, phase 2) of
//! `prescaler` kernel clock periods each; the sample point is at `(1 + seg1) / (1 + seg1 +
//! seg2)`. Both phases use the same prescaler (CiA 601-3: it keeps the transmitter delay
//! compensation and resynchronisation in the same time base), the smallest that gives an
//! exact bit rate in each phase, so the quanta are as fine as the registers allow.

/// Register ranges of one phase (inclusive).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Limits {
    /// Largest prescaler.
    pub prescaler_max: u16,
    /// Largest `seg1`.
    pub seg1_max: u16,
    /// Largest `seg2` (and synchronisation jump width).
    pub seg2_max: u16,
}

/// STM32G4 FDCAN nominal phase (NBTP) as embassy-stm32 0.6 encodes it: prescaler 1..=512,
/// seg1 1..=255, seg2 and SJW 1..=127.
pub const NOMINAL_LIMITS: Limits = Limits {
    prescaler_max: 512,
    seg1_max: 255,
    seg2_max: 127,
};

/// STM32G4 FDCAN data phase (DBTP) as embassy-stm32 0.6 encodes it: prescaler, seg1
/// 1..=31, seg2 and SJW 1..=15.
pub const DATA_LIMITS: Limits = Limits {
    prescaler_max: 31,
    seg1_max: 31,
    seg2_max: 15,
};

/// Largest transmitter delay compensation offset (TDCR.TDCO, 7 bits).
pub const TDC_OFFSET_MAX: u16 = 127;

/// One phase's timing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct BitTiming {
    /// Kernel clock periods per time quantum.
    pub prescaler: u16,
    /// Propagation + phase segment 1 \[tq\].
    pub seg1: u16,
    /// Phase segment 2 \[tq\].
    pub seg2: u16,
    /// Synchronisation jump width \[tq\] (= `seg2`: the widest resynchronisation).
    pub sjw: u16,
}

impl BitTiming {
    /// Time quanta per bit.
    pub const fn quanta(&self) -> u32 {
        1 + self.seg1 as u32 + self.seg2 as u32
    }

    /// The bit rate this timing gives at `kernel_hz` \[bit/s\].
    pub const fn bitrate(&self, kernel_hz: u32) -> u32 {
        kernel_hz / (self.prescaler as u32 * self.quanta())
    }

    /// The sample point \[‰ of the bit\].
    pub const fn sample_point_permille(&self) -> u32 {
        (1 + self.seg1 as u32) * 1000 / self.quanta()
    }
}

/// Both phases of a CAN FD bus with bit-rate switch.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct FdTiming {
    /// Arbitration phase.
    pub nominal: BitTiming,
    /// Data phase (bit-rate switch).
    pub data: BitTiming,
    /// Transmitter delay compensation offset \[kernel clock periods\]: the data sample point,
    /// added to the measured transceiver loop delay to place the secondary sample point.
    pub tdc_offset: u16,
}

/// Why no timing was found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum TimingError {
    /// A clock, a bit rate or a sample point is zero, or a sample point is not below 1000 ‰.
    Invalid,
    /// No common prescaler gives both bit rates exactly within the register ranges.
    NoSolution,
}

impl core::fmt::Display for TimingError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Invalid => f.write_str(
                "a zero clock or bit rate, or a sample point outside (0, 1000) permille",
            ),
            Self::NoSolution => f.write_str("no prescaler gives both bit rates exactly"),
        }
    }
}

impl core::error::Error for TimingError {}

/// A bus: bit rates and sample points of both phases.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FdBus {
    /// Arbitration bit rate \[bit/s\].
    pub nominal_bitrate: u32,
    /// Arbitration sample point \[‰\].
    pub nominal_sample_permille: u32,
    /// Data bit rate \[bit/s\].
    pub data_bitrate: u32,
    /// Data sample point \[‰\].
    pub data_sample_permille: u32,
}

/// The vehicle bus: 1 Mbit/s arbitration, 5 Mbit/s data, both sampled at 80 % (CiA 601-3's
/// recommendation for these rates).
pub const VEHICLE_BUS: FdBus = FdBus {
    nominal_bitrate: 1_000_000,
    nominal_sample_permille: 800,
    data_bitrate: 5_000_000,
    data_sample_permille: 800,
};

impl FdBus {
    /// The timing of both phases at `kernel_hz`: the smallest common prescaler that gives
    /// both bit rates exactly, segments placing each sample point as near its target as
    /// whole quanta allow.
    ///
    /// # Errors
    /// [`TimingError::Invalid`] for zero rates or clocks or a sample point outside (0,
    /// 1000); [`TimingError::NoSolution`] when no prescaler fits.
    pub fn timing(&self, kernel_hz: u32) -> Result<FdTiming, TimingError> {
        let sample_points = [self.nominal_sample_permille, self.data_sample_permille];
        if kernel_hz == 0
            || self.nominal_bitrate == 0
            || self.data_bitrate == 0
            || sample_points.iter().any(|&sp| sp == 0 || sp >= 1000)
        {
            return Err(TimingError::Invalid);
        }
        let max = NOMINAL_LIMITS.prescaler_max.min(DATA_LIMITS.prescaler_max);
        (1..=max)
            .find_map(|prescaler| {
                let nominal = phase(
                    kernel_hz,
                    self.nominal_bitrate,
                    self.nominal_sample_permille,
                    prescaler,
                    NOMINAL_LIMITS,
                )?;
                let data = phase(
                    kernel_hz,
                    self.data_bitrate,
                    self.data_sample_permille,
                    prescaler,
                    DATA_LIMITS,
                )?;
                let tdc_offset = prescaler.checked_mul(1 + data.seg1)?;
                (tdc_offset <= TDC_OFFSET_MAX).then_some(FdTiming {
                    nominal,
                    data,
                    tdc_offset,
                })
            })
            .ok_or(TimingError::NoSolution)
    }
}

/// One phase at `prescaler`, or `None` when the rate is not exact or the segments do not fit.
fn phase(
    kernel_hz: u32,
    bitrate: u32,
    sample_permille: u32,
    prescaler: u16,
    limits: Limits,
) -> Option<BitTiming> {
    let per_bit = u32::from(prescaler).checked_mul(bitrate)?;
    if !kernel_hz.is_multiple_of(per_bit) {
        return None;
    }
    let quanta = kernel_hz / per_bit;
    // Quanta up to the sample point, rounded to the nearest, the sync quantum included.
    let to_sample = (quanta * sample_permille + 500) / 1000;
    let seg2 = quanta.checked_sub(to_sample)?.max(1);
    let seg1 = quanta.checked_sub(1 + seg2)?;
    let seg1 = u16::try_from(seg1).ok()?;
    let seg2 = u16::try_from(seg2).ok()?;
    (seg1 >= 1 && seg1 <= limits.seg1_max && seg2 <= limits.seg2_max).then_some(BitTiming {
        prescaler,
        seg1,
        seg2,
        sjw: seg2,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_vehicle_bus_at_170_mhz_uses_prescaler_1_and_samples_at_80_percent() {
        let timing = VEHICLE_BUS.timing(170_000_000).unwrap();
        let nominal = BitTiming {
            prescaler: 1,
            seg1: 135,
            seg2: 34,
            sjw: 34,
        };
        let data = BitTiming {
            prescaler: 1,
            seg1: 26,
            seg2: 7,
            sjw: 7,
        };
        assert_eq!(
            timing,
            FdTiming {
                nominal,
                data,
                tdc_offset: 27
            }
        );
        assert_eq!(timing.nominal.bitrate(170_000_000), 1_000_000);
        assert_eq!(timing.data.bitrate(170_000_000), 5_000_000);
        assert_eq!(timing.nominal.sample_point_permille(), 800);
        // 27 of 34 quanta: 79.4 %.
        assert_eq!(timing.data.sample_point_permille(), 794);
    }

    #[test]
    fn an_80_mhz_clock_gives_16_quanta_per_data_bit() {
        let timing = VEHICLE_BUS.timing(80_000_000).unwrap();
        assert_eq!(
            timing.nominal,
            BitTiming {
                prescaler: 1,
                seg1: 63,
                seg2: 16,
                sjw: 16
            }
        );
        assert_eq!(
            timing.data,
            BitTiming {
                prescaler: 1,
                seg1: 12,
                seg2: 3,
                sjw: 3
            }
        );
        assert_eq!(timing.tdc_offset, 13);
    }

    #[test]
    fn a_larger_prescaler_is_taken_when_the_segments_would_not_fit() {
        // 400 MHz / 5 Mbit/s = 80 quanta at prescaler 1: phase 2 would be 16 (DTSEG2 tops
        // at 15); prescaler 2 gives 40 quanta, 31 + 8 after the sync quantum.
        let timing = VEHICLE_BUS.timing(400_000_000).unwrap();
        assert_eq!(timing.data.prescaler, 2);
        assert_eq!(timing.nominal.prescaler, 2);
        assert_eq!(timing.data.quanta(), 40);
        assert_eq!((timing.data.seg1, timing.data.seg2), (31, 8));
        assert_eq!(timing.data.bitrate(400_000_000), 5_000_000);
        assert_eq!(timing.nominal.bitrate(400_000_000), 1_000_000);
        assert_eq!(timing.tdc_offset, 2 * (1 + timing.data.seg1));
    }

    #[test]
    fn a_clock_that_divides_into_no_exact_rate_is_refused() {
        // 170 MHz / 3 is not a whole number of Hz per bit for either phase.
        assert_eq!(
            VEHICLE_BUS.timing(170_000_001),
            Err(TimingError::NoSolution)
        );
        // Too slow for 5 Mbit/s: fewer quanta than a bit needs.
        assert_eq!(VEHICLE_BUS.timing(10_000_000), Err(TimingError::NoSolution));
    }

    #[test]
    fn zero_rates_and_sample_points_outside_the_bit_are_invalid() {
        assert_eq!(VEHICLE_BUS.timing(0), Err(TimingError::Invalid));
        for bus in [
            FdBus {
                nominal_bitrate: 0,
                ..VEHICLE_BUS
            },
            FdBus {
                data_bitrate: 0,
                ..VEHICLE_BUS
            },
            FdBus {
                nominal_sample_permille: 0,
                ..VEHICLE_BUS
            },
            FdBus {
                data_sample_permille: 1000,
                ..VEHICLE_BUS
            },
        ] {
            assert_eq!(bus.timing(170_000_000), Err(TimingError::Invalid));
        }
    }

    #[test]
    fn each_timing_error_says_why() {
        assert!(TimingError::Invalid.to_string().contains("sample point"));
        assert_eq!(
            TimingError::NoSolution.to_string(),
            "no prescaler gives both bit rates exactly"
        );
    }

    #[test]
    fn the_sample_point_follows_the_target() {
        let bus = FdBus {
            nominal_sample_permille: 875,
            data_sample_permille: 700,
            ..VEHICLE_BUS
        };
        let timing = bus.timing(80_000_000).unwrap();
        assert_eq!(timing.nominal.sample_point_permille(), 875);
        assert_eq!(timing.data.sample_point_permille(), 687);
        assert_eq!(timing.data.quanta(), 16);
    }
}

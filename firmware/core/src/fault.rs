//! Faults: detection, actions, latching.
//!
//! [`FaultMonitor::observe`] runs first in every step and is the only way a navigation sample
//! reaches the loops: a sample with a non-finite or implausible value is reported and dropped,
//! so it never reaches loop state. Every fault is latched in [`FaultFlags`] until
//! `ModeRequest::ResetFaults` while its condition is gone, and reported in `Outputs::faults`.
//!
//! | fault | detected (thresholds in `FailsafeParams`) | presets at 100 Hz | action |
//! |---|---|---|---|
//! | `SENSOR_STALE` (stream lost) | `stale_ticks` consecutive ticks without a valid sample, after the stream started | 3 T = 30 ms (a gap of 2 T does not trip) | Failsafe |
//! | `SENSOR_STALE` (never started) | no valid sample within `boot_deadline` of start-up (sum of the steps' `dt`) | 1 s = 100 T | Failsafe |
//! | `SENSOR_NON_FINITE` | 1 tick (the sample is dropped) | 1 T | Failsafe |
//! | `SENSOR_OUT_OF_RANGE` | 1 tick, outside `SensorRanges` (the sample is dropped) | 1 T | Failsafe |
//! | `SENSOR_FROZEN` | `frozen_ticks` consecutive samples bit-identical to the previous one, while armed | 5 T = 50 ms | Failsafe |
//! | `DEPTH_ENVELOPE` | `envelope_ticks` consecutive samples deeper than `Envelope::max_depth` | 3 T | Surface |
//! | `PITCH_LIMIT` | `envelope_ticks` consecutive samples with \|θ\| > `Envelope::max_pitch`, while armed | 3 T | Failsafe |
//! | `BAD_TIMESTEP` | 1 tick, `dt` non-finite, ≤ 0 or > `max_dt` | 1 T | Failsafe |
//! | `ACTUATOR_MISMATCH` | a fitted surface more than `actuator.surface_tolerance` from the previous command on consecutive samples for `actuator.surface_time`, or the shaft more than `actuator.rpm_tolerance` off for `actuator.rpm_time`, while armed ([`ActuatorMonitor`]) | 5° for 1 s; 20 % of max rpm for 3 s | Failsafe |
//! | `LOOP_OVERRUN` | by the node: `overrun_ticks` consecutive overruns, latched with `Autopilot::raise_fault` | 3 T | Failsafe |
//! | `OPERATOR_LINK` | by the node: the operator's heartbeat, once heard, not fresh for the node's peer window while armed, latched with `Autopilot::raise_fault` | 3 s | Surface |
//! | `LEAK` | by the node: the hull's leak detector (`auv-drivers`, debounced over its N samples) reads wet, latched with `Autopilot::raise_fault`, armed or not | N T | Surface |
//!
//! Failsafe: neutral fins, propeller ramped to 0 rpm. Surface: pitch up and drive at the
//! surface speed, holding the heading, until surfaced. Failsafe wins over Surface. The action
//! is commanded on the tick the fault is raised (the targets of docs/faults.md: stream invalid
//! within 3 T, safe command within 5 T; frozen, NaN, out-of-range within 5 T; boot deadline
//! ≤ 1 s). The
//! tick counts are in control periods, so they hold at any rate; the boot deadline is a time.
//! An operator never heard is no fault (the simulator or a mission may be the only source of
//! setpoints), as in ArduSub's GCS failsafe; the sensor stream has the boot deadline instead.

use crate::sample::NavSample;
use crate::units::Seconds;

pub use actuator::{ActuatorMonitor, Commanded};
pub use params::{ActuatorCheck, Envelope, FailsafeParams, SensorRanges};

mod actuator;
mod params;

/// Latched fault flags: a bit set, so it fits one status field on the bus. The bit of each
/// flag is its wire value (`Status::faults`); the fault table in `docs/faults.md` lists them.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct FaultFlags(u16);

impl FaultFlags {
    /// No valid navigation sample for too many ticks (stream lost, stale, never started).
    pub const SENSOR_STALE: Self = Self(1);
    /// A sensor value was NaN or ±Inf.
    pub const SENSOR_NON_FINITE: Self = Self(1 << 1);
    /// A sensor value was outside its physical range.
    pub const SENSOR_OUT_OF_RANGE: Self = Self(1 << 2);
    /// Sensor values did not change for too many ticks.
    pub const SENSOR_FROZEN: Self = Self(1 << 3);
    /// Depth beyond the envelope.
    pub const DEPTH_ENVELOPE: Self = Self(1 << 4);
    /// Pitch beyond its limit.
    pub const PITCH_LIMIT: Self = Self(1 << 5);
    /// Operator link lost (setpoints/heartbeat not heard).
    pub const OPERATOR_LINK: Self = Self(1 << 6);
    /// Measured surface or rpm disagrees with the command.
    pub const ACTUATOR_MISMATCH: Self = Self(1 << 7);
    /// The control step overran its period.
    pub const LOOP_OVERRUN: Self = Self(1 << 8);
    /// A non-finite or non-positive `dt` was passed to `step`.
    pub const BAD_TIMESTEP: Self = Self(1 << 9);
    /// Water in the hull (the leak detector reads wet).
    pub const LEAK: Self = Self(1 << 10);

    /// Faults whose action is Surface (the navigation data and the actuators are still
    /// good: drive up, where the operator can be heard again, and where a leaking hull
    /// can be recovered before the water reaches the electronics).
    pub const SURFACE_ACTION: Self = Self::DEPTH_ENVELOPE
        .union(Self::OPERATOR_LINK)
        .union(Self::LEAK);

    /// No fault.
    pub const NONE: Self = Self(0);

    /// Every flag with its name, in bit order.
    pub const ALL: [(Self, &'static str); 11] = [
        (Self::SENSOR_STALE, "SENSOR_STALE"),
        (Self::SENSOR_NON_FINITE, "SENSOR_NON_FINITE"),
        (Self::SENSOR_OUT_OF_RANGE, "SENSOR_OUT_OF_RANGE"),
        (Self::SENSOR_FROZEN, "SENSOR_FROZEN"),
        (Self::DEPTH_ENVELOPE, "DEPTH_ENVELOPE"),
        (Self::PITCH_LIMIT, "PITCH_LIMIT"),
        (Self::OPERATOR_LINK, "OPERATOR_LINK"),
        (Self::ACTUATOR_MISMATCH, "ACTUATOR_MISMATCH"),
        (Self::LOOP_OVERRUN, "LOOP_OVERRUN"),
        (Self::BAD_TIMESTEP, "BAD_TIMESTEP"),
        (Self::LEAK, "LEAK"),
    ];

    /// The flags of a wire value (bits no flag uses are kept, so nothing is lost).
    pub const fn from_bits(bits: u16) -> Self {
        Self(bits)
    }

    /// The wire value.
    pub const fn bits(self) -> u16 {
        self.0
    }

    /// True when no bit is set.
    pub const fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// True when every flag of `flags` is set.
    pub const fn contains(self, flags: Self) -> bool {
        self.0 & flags.0 == flags.0
    }

    /// True when any flag of `flags` is set.
    pub const fn intersects(self, flags: Self) -> bool {
        self.0 & flags.0 != 0
    }

    /// The flags set in either.
    #[must_use]
    pub const fn union(self, other: Self) -> Self {
        Self(self.0 | other.0)
    }

    /// The flags set in both.
    #[must_use]
    pub const fn intersection(self, other: Self) -> Self {
        Self(self.0 & other.0)
    }

    /// Sets every flag of `flags`.
    pub const fn insert(&mut self, flags: Self) {
        self.0 |= flags.0;
    }

    /// What the latched faults demand: any fault other than the Surface ones means Failsafe.
    pub const fn action(self) -> FaultAction {
        if self.0 & !Self::SURFACE_ACTION.0 != 0 {
            FaultAction::Failsafe
        } else if self.0 != 0 {
            FaultAction::Surface
        } else {
            FaultAction::None
        }
    }
}

impl core::ops::BitOr for FaultFlags {
    type Output = Self;

    fn bitor(self, other: Self) -> Self {
        self.union(other)
    }
}

/// The defined action of a set of faults.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum FaultAction {
    /// Carry on.
    None,
    /// Pitch up and drive to the surface.
    Surface,
    /// Neutral fins, zero thrust.
    Failsafe,
}

/// What [`FaultMonitor::observe`] judges a sample by.
#[derive(Clone, Copy, Debug)]
pub struct Thresholds<'a> {
    /// Tick counts and the boot deadline.
    pub failsafe: &'a FailsafeParams,
    /// Plausibility ranges of each field.
    pub ranges: &'a SensorRanges,
    /// Depth and pitch limits.
    pub envelope: &'a Envelope,
}

/// Result of one observation.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Observation {
    /// The sample, when it passed every check; `None` otherwise.
    pub sample: Option<NavSample>,
    /// Faults detected this tick.
    pub raised: FaultFlags,
}

/// Per-stream detection state (counters saturate, nothing wraps).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FaultMonitor {
    /// Time since start-up while no valid sample has been seen, s.
    elapsed: f32,
    ever_valid: bool,
    missing: u16,
    valid_run: u16,
    frozen_run: u16,
    deep_run: u16,
    pitch_run: u16,
    last: Option<NavSample>,
    present: FaultFlags,
}

fn plausible(s: &NavSample, r: &SensorRanges) -> bool {
    let rate = r.max_rate.get();
    let half_pi = core::f32::consts::FRAC_PI_2;
    libm::fabsf(s.roll.get()) <= core::f32::consts::PI
        && libm::fabsf(s.pitch.get()) <= half_pi
        && libm::fabsf(s.heading.get()) <= r.max_heading.get()
        && [s.roll_rate, s.pitch_rate, s.yaw_rate]
            .iter()
            .all(|w| libm::fabsf(w.get()) <= rate)
        && s.depth.get() >= r.min_depth.get()
        && s.depth.get() <= r.max_depth.get()
        && libm::fabsf(s.speed.get()) <= r.max_speed.get()
        && libm::fabsf(s.rpm.get()) <= r.max_rpm.get()
        && s.surfaces.iter().all(|a| libm::fabsf(a.get()) <= half_pi)
}

/// Bit-identical samples (a frozen sensor repeats its last frame exactly).
fn identical(a: &NavSample, b: &NavSample) -> bool {
    a.scalars().map(f32::to_bits) == b.scalars().map(f32::to_bits)
        && a.surfaces
            .iter()
            .zip(b.surfaces.iter())
            .all(|(x, y)| x.get().to_bits() == y.get().to_bits())
}

impl FaultMonitor {
    /// A monitor at start-up (no sample seen yet).
    pub const fn new() -> Self {
        Self {
            elapsed: 0.0,
            ever_valid: false,
            missing: 0,
            valid_run: 0,
            frozen_run: 0,
            deep_run: 0,
            pitch_run: 0,
            last: None,
            present: FaultFlags::NONE,
        }
    }

    /// The last sample that passed every check.
    pub const fn last_sample(&self) -> Option<NavSample> {
        self.last
    }

    /// Fault conditions present right now (what `ResetFaults` cannot clear).
    pub const fn present(&self) -> FaultFlags {
        self.present
    }

    /// True when the last `ticks` samples were all valid (the arming condition).
    pub const fn stream_valid(&self, ticks: u16) -> bool {
        self.valid_run >= ticks && self.valid_run > 0
    }

    /// Checks one tick's input; the tick spans `dt` (validated by the caller). `armed`
    /// enables the checks that only make sense while the vehicle is driven (frozen values,
    /// pitch limit).
    pub fn observe(
        &mut self,
        nav: Option<&NavSample>,
        armed: bool,
        thresholds: Thresholds<'_>,
        dt: Seconds,
    ) -> Observation {
        let f = thresholds.failsafe;
        let deadline = f.boot_deadline.get();
        if !self.ever_valid && dt.is_finite() && dt.get() > 0.0 && self.elapsed < deadline {
            self.elapsed += dt.get();
        }
        let mut raised = FaultFlags::NONE;
        let mut present = FaultFlags::NONE;
        let sample = match nav {
            None => None,
            Some(s) if !s.is_finite() => {
                present.insert(FaultFlags::SENSOR_NON_FINITE);
                None
            }
            Some(s) if !plausible(s, thresholds.ranges) => {
                present.insert(FaultFlags::SENSOR_OUT_OF_RANGE);
                None
            }
            Some(s) => Some(*s),
        };
        match sample {
            None => {
                self.missing = self.missing.saturating_add(1);
                self.valid_run = 0;
                let lost = self.ever_valid && self.missing >= f.stale_ticks;
                // The tick whose end is nearest the deadline trips (robust to the rounding of
                // the sum: at 100 Hz the 100th tick, at 50 Hz the 50th).
                let half_tick = 0.5 * dt.get();
                let never = !self.ever_valid && self.elapsed + half_tick >= deadline;
                if lost || never {
                    present.insert(FaultFlags::SENSOR_STALE);
                }
            }
            Some(s) => {
                self.missing = 0;
                self.ever_valid = true;
                self.valid_run = self.valid_run.saturating_add(1);
                let repeated = self.last.as_ref().is_some_and(|p| identical(p, &s));
                self.frozen_run = if armed && f.frozen_ticks > 0 && repeated {
                    self.frozen_run.saturating_add(1)
                } else {
                    0
                };
                if f.frozen_ticks > 0 && self.frozen_run >= f.frozen_ticks {
                    present.insert(FaultFlags::SENSOR_FROZEN);
                }
                let deep = s.depth.get() > thresholds.envelope.max_depth.get();
                self.deep_run = if deep {
                    self.deep_run.saturating_add(1)
                } else {
                    0
                };
                if self.deep_run >= f.envelope_ticks {
                    present.insert(FaultFlags::DEPTH_ENVELOPE);
                }
                let steep = libm::fabsf(s.pitch.get()) > thresholds.envelope.max_pitch.get();
                self.pitch_run = if armed && steep {
                    self.pitch_run.saturating_add(1)
                } else {
                    0
                };
                if self.pitch_run >= f.envelope_ticks {
                    present.insert(FaultFlags::PITCH_LIMIT);
                }
                self.last = Some(s);
            }
        }
        raised.insert(present);
        self.present = present;
        Observation { sample, raised }
    }
}

#[cfg(test)]
mod tests;

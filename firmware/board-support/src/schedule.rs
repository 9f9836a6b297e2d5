//! The control loop's deadlines, as the host's real-time runtime keeps them.
//!
//! Deadline k is start + k·period (start = the first reading plus one period). A step that
//! ends after the next deadline is an overrun: counted, and the deadlines already passed are
//! skipped (not run late in a burst). Times are microseconds of a monotonic clock.

/// The deadline sequence of one control loop.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Deadlines {
    start_us: u64,
    period_us: u64,
    k: u64,
    missed: u64,
}

impl Deadlines {
    /// Deadlines every `period_us` from `now_us` + one period; `None` for a zero period.
    pub const fn new(now_us: u64, period_us: u32) -> Option<Self> {
        if period_us == 0 {
            return None;
        }
        let period_us = period_us as u64;
        Some(Self {
            start_us: now_us.saturating_add(period_us),
            period_us,
            k: 0,
            missed: 0,
        })
    }

    /// The next deadline \[µs\].
    pub const fn deadline_us(&self) -> u64 {
        self.start_us
            .saturating_add(self.period_us.saturating_mul(self.k))
    }

    /// The node's tick for the next step: the low 32 bits of the deadline index (it wraps
    /// as the node's freshness checks expect).
    pub const fn tick(&self) -> u32 {
        // Truncation on purpose.
        #[allow(clippy::cast_possible_truncation)]
        let tick = self.k as u32;
        tick
    }

    /// Deadlines skipped after overruns so far.
    pub const fn missed(&self) -> u64 {
        self.missed
    }

    /// Ends the step of the current deadline at `done_us`; true when it overran (ended
    /// after the following deadline). Moves to the next deadline still ahead of `done_us`.
    pub fn finish(&mut self, done_us: u64) -> bool {
        let next = self.deadline_us().saturating_add(self.period_us);
        let overran = done_us > next;
        self.k = if overran {
            let index = done_us.saturating_sub(self.start_us) / self.period_us + 1;
            self.missed = self
                .missed
                .saturating_add(index.saturating_sub(self.k).saturating_sub(1));
            index
        } else {
            self.k.saturating_add(1)
        };
        overran
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_on_time_follow_the_period_from_one_period_after_start() {
        let mut deadlines = Deadlines::new(1_000, 10_000).unwrap();
        assert_eq!((deadlines.deadline_us(), deadlines.tick()), (11_000, 0));
        assert!(!deadlines.finish(11_500));
        assert_eq!((deadlines.deadline_us(), deadlines.tick()), (21_000, 1));
        // Ending exactly on the following deadline is still on time.
        assert!(!deadlines.finish(31_000));
        assert_eq!((deadlines.deadline_us(), deadlines.missed()), (31_000, 0));
    }

    #[test]
    fn an_overrun_skips_the_deadlines_already_passed() {
        let mut deadlines = Deadlines::new(0, 1_000).unwrap();
        // Deadline 0 at 1 000; the step ends at 3 500, after deadlines 1 (2 000) and 2 (3 000).
        assert!(deadlines.finish(3_500));
        assert_eq!(deadlines.tick(), 3);
        assert_eq!(deadlines.deadline_us(), 4_000);
        assert_eq!(deadlines.missed(), 2);
        // Just past the next deadline: one more skipped.
        assert!(deadlines.finish(5_001));
        assert_eq!((deadlines.tick(), deadlines.missed()), (5, 3));
    }

    #[test]
    fn a_zero_period_is_refused() {
        assert_eq!(Deadlines::new(0, 0), None);
    }

    #[test]
    fn the_tick_wraps_where_the_index_passes_u32() {
        let mut deadlines = Deadlines::new(0, 1).unwrap();
        deadlines.k = u64::from(u32::MAX);
        assert_eq!(deadlines.tick(), u32::MAX);
        assert!(!deadlines.finish(deadlines.deadline_us()));
        assert_eq!(deadlines.tick(), 0);
    }
}

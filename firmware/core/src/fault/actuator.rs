//! Actuator feedback against the command: `ACTUATOR_MISMATCH`.
//!
//! On every tick with an accepted sample, each fitted surface's measured angle is compared
//! with the angle the previous step commanded, and the measured shaft speed with the rpm it
//! commanded. A channel further off than its tolerance ([`ActuatorCheck`]) on consecutive
//! samples for its time, while armed, is a mismatch: a stuck or disconnected servo, a fouled
//! or failed propeller, a feedback sensor that lies. A tick without a sample neither clears
//! nor adds evidence (a dropout is not a healthy actuator); a disarmed vehicle restarts the
//! timers (an Idle propeller may windmill, a parked fin follows no command).

use super::ActuatorCheck;
use crate::actuation::allocation::MAX_SURFACES;
use crate::sample::NavSample;
use crate::units::{Radians, Rpm, Seconds};

/// What the previous step put on the bus.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Commanded {
    /// Commanded surface angles (the previous step's outputs).
    pub surfaces: [Radians; MAX_SURFACES],
    /// Commanded shaft speed.
    pub rpm: Rpm,
}

/// Time each channel has been out of tolerance on consecutive samples.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ActuatorMonitor {
    /// Surfaces the tail has; the others are not checked.
    fitted: [bool; MAX_SURFACES],
    surfaces: [f32; MAX_SURFACES],
    rpm: f32,
}

/// `run` after one sample that is `out` (or not), capped at `limit` so it cannot grow
/// without bound.
fn advance(run: f32, out: bool, dt: f32, limit: f32) -> f32 {
    if out {
        crate::math::clamp(run + dt, 0.0, limit)
    } else {
        0.0
    }
}

impl ActuatorMonitor {
    /// No evidence yet, checking the `fitted` surfaces (and the shaft).
    pub const fn new(fitted: [bool; MAX_SURFACES]) -> Self {
        Self {
            fitted,
            surfaces: [0.0; MAX_SURFACES],
            rpm: 0.0,
        }
    }

    /// One tick of `dt` with the accepted `sample` (`None`: none this tick) against
    /// `commanded`; true while a channel has been out of tolerance for its time.
    pub fn observe(
        &mut self,
        check: &ActuatorCheck,
        sample: Option<&NavSample>,
        commanded: &Commanded,
        armed: bool,
        dt: Seconds,
    ) -> bool {
        if !armed {
            *self = Self::new(self.fitted);
            return false;
        }
        if let Some(s) = sample {
            let tolerance = check.surface_tolerance.get();
            let time = check.surface_time.get();
            for (((run, measured), command), fitted) in self
                .surfaces
                .iter_mut()
                .zip(s.surfaces.iter())
                .zip(commanded.surfaces.iter())
                .zip(self.fitted.iter())
            {
                let out = *fitted && libm::fabsf(measured.get() - command.get()) > tolerance;
                *run = advance(*run, out, dt.get(), time);
            }
            let out = libm::fabsf(s.rpm.get() - commanded.rpm.get()) > check.rpm_tolerance.get();
            self.rpm = advance(self.rpm, out, dt.get(), check.rpm_time.get());
        }
        self.mismatch(check)
    }

    /// True while a channel has been out of tolerance for its time ([`SUM_MARGIN`] makes a
    /// time of N periods trip on the N-th sample whatever the rounding of the sum).
    fn mismatch(&self, check: &ActuatorCheck) -> bool {
        let surface_time = check.surface_time.get();
        let rpm_time = check.rpm_time.get();
        self.surfaces
            .iter()
            .any(|run| *run >= surface_time * SUM_MARGIN)
            || self.rpm >= rpm_time * SUM_MARGIN
    }
}

/// A run counts as its full time at this fraction of it: f32 sums of `dt` fall short of the
/// exact product by a few ulps, which must not delay the trip by a whole tick.
const SUM_MARGIN: f32 = 0.9999;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::presets::remus100;

    const DT: Seconds = Seconds::new(0.01);

    fn check() -> ActuatorCheck {
        remus100().failsafe.actuator
    }

    /// A cruciform tail: four fins, no sail plane.
    fn monitor() -> ActuatorMonitor {
        ActuatorMonitor::new([true, true, true, true, false])
    }

    fn commanded(rudder: f32, rpm: f32) -> Commanded {
        let mut c = Commanded {
            rpm: Rpm::new(rpm),
            ..Commanded::default()
        };
        c.surfaces[1] = Radians::new(rudder);
        c
    }

    fn sample(rudder: f32, rpm: f32) -> NavSample {
        let mut s = NavSample {
            rpm: Rpm::new(rpm),
            ..NavSample::default()
        };
        s.surfaces[1] = Radians::new(rudder);
        s
    }

    /// Ticks until `observe` first says mismatch, at most `limit`.
    fn ticks_to_trip(
        monitor: &mut ActuatorMonitor,
        measured: &NavSample,
        command: &Commanded,
        limit: usize,
    ) -> Option<usize> {
        (1..=limit).find(|_| monitor.observe(&check(), Some(measured), command, true, DT))
    }

    #[test]
    fn a_stuck_fin_trips_after_the_surface_time_of_consecutive_samples() {
        // REMUS preset: 5° for 1 s = 100 samples at 100 Hz.
        let mut monitor = monitor();
        let stuck = sample(0.0, 1000.0);
        let command = commanded(0.2, 1000.0); // 11.5° commanded, 0° measured
        assert_eq!(
            ticks_to_trip(&mut monitor, &stuck, &command, 200),
            Some(100)
        );
    }

    #[test]
    fn a_fin_within_tolerance_never_trips_and_an_excursion_restarts_the_timer() {
        let mut monitor = monitor();
        let tolerance = check().surface_tolerance.get();
        let command = commanded(0.1, 1000.0);
        // Just inside the tolerance: never.
        let lagging = sample(0.1 - 0.99 * tolerance, 1000.0);
        assert_eq!(ticks_to_trip(&mut monitor, &lagging, &command, 500), None);
        // 99 samples out, one back in: the run starts again.
        let out = sample(0.1 - 1.5 * tolerance, 1000.0);
        assert_eq!(ticks_to_trip(&mut monitor, &out, &command, 99), None);
        assert!(!monitor.observe(&check(), Some(&lagging), &command, true, DT));
        assert_eq!(ticks_to_trip(&mut monitor, &out, &command, 200), Some(100));
    }

    #[test]
    fn a_stalled_shaft_trips_after_the_rpm_time() {
        // 20 % of 1525 rpm = 305 rpm for 3 s = 300 samples.
        let mut monitor = monitor();
        let command = commanded(0.0, 1200.0);
        assert_eq!(
            ticks_to_trip(&mut monitor, &sample(0.0, 1200.0 - 300.0), &command, 1000),
            None
        );
        assert_eq!(
            ticks_to_trip(&mut monitor, &sample(0.0, 0.0), &command, 1000),
            Some(300)
        );
    }

    #[test]
    fn a_fin_or_shaft_off_by_exactly_its_tolerance_is_within_it() {
        // "More than the tolerance" trips; the tolerance itself does not (0 − x is exact).
        let tolerance = check().surface_tolerance.get();
        let mut monitor = monitor();
        let at_the_limit = sample(tolerance, 1000.0);
        let command = commanded(0.0, 1000.0);
        assert_eq!(
            ticks_to_trip(&mut monitor, &at_the_limit, &command, 500),
            None
        );
        let rpm_tolerance = check().rpm_tolerance.get();
        let command = commanded(0.0, rpm_tolerance);
        assert_eq!(
            ticks_to_trip(&mut monitor, &sample(0.0, 0.0), &command, 1000),
            None
        );
    }

    #[test]
    fn surfaces_the_tail_lacks_are_not_checked() {
        let mut monitor = monitor();
        let mut measured = sample(0.0, 1000.0);
        measured.surfaces[4] = Radians::new(0.5);
        let command = commanded(0.0, 1000.0);
        assert_eq!(ticks_to_trip(&mut monitor, &measured, &command, 500), None);
    }

    #[test]
    fn disarmed_resets_and_a_missing_sample_holds_the_timer() {
        let mut monitor = monitor();
        let stuck = sample(0.0, 1000.0);
        let command = commanded(0.2, 1000.0);
        assert_eq!(ticks_to_trip(&mut monitor, &stuck, &command, 99), None);
        // Ticks without a sample: no evidence either way.
        for _ in 0..50 {
            assert!(!monitor.observe(&check(), None, &command, true, DT));
        }
        assert_eq!(ticks_to_trip(&mut monitor, &stuck, &command, 1), Some(1));
        // Disarmed: the evidence is dropped, and nothing trips.
        assert!(!monitor.observe(&check(), Some(&stuck), &command, false, DT));
        assert_eq!(
            ticks_to_trip(&mut monitor, &stuck, &command, 200),
            Some(100)
        );
    }
}

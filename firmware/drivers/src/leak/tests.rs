//! Leak detector debouncing against embedded-hal-mock pin transactions.

use embedded_hal_mock::eh1::MockError;
use embedded_hal_mock::eh1::digital::{Mock as PinMock, State, Transaction as Pin};

use super::*;

fn reads(states: &[State]) -> Vec<Pin> {
    states.iter().map(|s| Pin::get(*s)).collect()
}

#[test]
fn zero_samples_is_refused() {
    let mut pin = PinMock::new(&[]);
    assert_eq!(
        LeakDetector::new(pin.clone(), ActiveLevel::High, 0).err(),
        Some(LeakConfigError::ZeroSamples)
    );
    pin.done();
}

#[test]
fn wet_after_n_consecutive_active_samples_not_before() {
    use State::{High, Low};
    let mut pin = PinMock::new(&reads(&[High, High, Low, High, High, High, Low]));
    let mut leak = LeakDetector::new(pin.clone(), ActiveLevel::High, 3).unwrap();
    let seen: Vec<Leak> = (0..7).map(|_| leak.poll()).collect();
    use Leak::{Dry, Wet};
    // Two highs and a low: still dry; then three highs: wet on the third; one low: still wet.
    assert_eq!(seen, [Dry, Dry, Dry, Dry, Dry, Wet, Wet]);
    assert_eq!(leak.state(), Wet);
    assert_eq!(leak.read_errors(), 0);
    pin.done();
}

#[test]
fn dry_again_after_n_consecutive_inactive_samples() {
    use State::{High, Low};
    let mut pin = PinMock::new(&reads(&[High, High, Low, Low]));
    let mut leak = LeakDetector::new(pin.clone(), ActiveLevel::High, 2).unwrap();
    let seen: Vec<Leak> = (0..4).map(|_| leak.poll()).collect();
    assert_eq!(seen, [Leak::Dry, Leak::Wet, Leak::Wet, Leak::Dry]);
    pin.done();
}

#[test]
fn active_low_probes_are_wet_when_low() {
    use State::{High, Low};
    let mut pin = PinMock::new(&reads(&[High, Low]));
    let mut leak = LeakDetector::new(pin.clone(), ActiveLevel::Low, 1).unwrap();
    assert_eq!(leak.poll(), Leak::Dry);
    assert_eq!(leak.poll(), Leak::Wet);
    pin.done();
}

#[test]
fn one_sample_debounce_follows_the_pin() {
    use State::{High, Low};
    let mut pin = PinMock::new(&reads(&[High, Low, High]));
    let mut leak = LeakDetector::new(pin.clone(), ActiveLevel::High, 1).unwrap();
    let seen: Vec<Leak> = (0..3).map(|_| leak.poll()).collect();
    assert_eq!(seen, [Leak::Wet, Leak::Dry, Leak::Wet]);
    pin.done();
}

#[test]
fn a_pin_that_cannot_be_read_counts_as_wet() {
    let error = || MockError::Io(std::io::ErrorKind::Other);
    let pin = PinMock::new(&[
        Pin::get(State::Low).with_error(error()),
        Pin::get(State::Low).with_error(error()),
    ]);
    let mut leak = LeakDetector::new(pin.clone(), ActiveLevel::High, 2).unwrap();
    assert_eq!(leak.poll(), Leak::Dry);
    assert_eq!(leak.poll(), Leak::Wet);
    assert_eq!(leak.read_errors(), 2);
    leak.release().done();
}

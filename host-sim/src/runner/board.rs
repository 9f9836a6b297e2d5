//! The plant's end of the flight computer's on-board devices: before tick k's exchange the
//! depth sensor is put at the plant's depth at k·T and, from the scenario's leak tick on,
//! the leak probe is wet. Only the devices' registers and pins are set here; the node reads
//! them through its drivers. After the exchange, a board with PWM fin servos gives the
//! plant its surface commands: the angles its servos read from the PWM outputs.

use auv_core::units::Meters;
use auv_linux::devices::SimFins;

use crate::vehicle::MAX_SURFACES;
use auv_linux::devices::SimBoard;

use crate::link::LinkError;
use crate::plant::Plant;
use crate::scenario::Scenario;

/// Sets `board` from the plant at `tick`.
pub(super) fn set(
    board: &SimBoard,
    scenario: &Scenario,
    tick: u32,
    plant: &Plant,
) -> Result<(), LinkError> {
    // The one narrowing of the plant's depth for the on-board sensor (as frame.rs does for
    // the sensor frame).
    #[allow(clippy::cast_possible_truncation)]
    let depth = Meters::new(plant.state().position.z as f32);
    board
        .set_depth(depth)
        .map_err(|e| LinkError::Transport(format!("tick {tick}: on-board depth sensor: {e}")))?;
    let leak = scenario.onboard.and_then(|o| o.leak_tick);
    board.set_leak(leak.is_some_and(|t| tick >= t));
    Ok(())
}

/// The surface commands the PWM outputs of `fins` give the plant's servos, each read
/// through its servo's calibration (quantised to the timer's duty counts); a surface whose
/// output carries no pulse yet holds `held` (0 at start, what a servo without a signal
/// does), and `held` becomes the new commands.
pub(super) fn pwm_surfaces(fins: &SimFins, held: &mut [f64; MAX_SURFACES]) -> [f64; MAX_SURFACES] {
    for (out, angle) in held.iter_mut().zip(fins.angles()) {
        if let Some(angle) = angle {
            *out = f64::from(angle.get());
        }
    }
    *held
}

//! Parameter requests from the bus, answered through the core's parameter table.
//!
//! A `ParamSet` goes through [`auv_core::params::apply`] (key, type, bounds, armed rule, the
//! whole-configuration check) and then [`Autopilot::reconfigure`]; a `ParamGet` reads the
//! value in effect. Either is answered by one `ParamAck` carrying the value in effect after
//! the request (NaN for an unknown key). The node never writes flash: an accepted change
//! that moves a value marks the table unsaved, and the runtime saves it while disarmed
//! ([`crate::StepReport::save_wanted`]).

use auv_core::Autopilot;
use auv_core::params::{self, ParamError};
use protocol::{ParamAck, ParamGet, ParamSet, ParamStatus};

/// The bus status of a refused change.
pub const fn status_of(error: &ParamError) -> ParamStatus {
    match error {
        ParamError::UnknownKey(_) => ParamStatus::UnknownKey,
        ParamError::OutOfRange(_) => ParamStatus::OutOfRange,
        ParamError::Armed(_) => ParamStatus::NotAllowed,
        ParamError::Config(..) => ParamStatus::Inconsistent,
    }
}

/// The value of `key` in effect, NaN for an unknown key.
fn current(autopilot: &Autopilot, key: u16) -> f32 {
    params::get(autopilot.config(), key).unwrap_or(f32::NAN)
}

/// Applies `request` to `autopilot`; the answer, and whether a value changed.
pub fn set(autopilot: &mut Autopilot, request: &ParamSet) -> (ParamAck, bool) {
    let before = current(autopilot, request.key);
    let armed = autopilot.mode().is_armed();
    let status = match params::apply(autopilot.config(), request.key, request.value, armed) {
        Ok(config) => match autopilot.reconfigure(config) {
            Ok(()) => ParamStatus::Accepted,
            Err(_) => ParamStatus::NotAllowed,
        },
        Err(error) => status_of(&error),
    };
    let value = current(autopilot, request.key);
    let ack = ParamAck {
        key: request.key,
        status,
        value,
    };
    (ack, value.to_bits() != before.to_bits())
}

/// The answer to `request`: the value in effect.
pub fn get(autopilot: &Autopilot, request: &ParamGet) -> ParamAck {
    match params::get(autopilot.config(), request.key) {
        Ok(value) => ParamAck {
            key: request.key,
            status: ParamStatus::Read,
            value,
        },
        Err(error) => ParamAck {
            key: request.key,
            status: status_of(&error),
            value: f32::NAN,
        },
    }
}

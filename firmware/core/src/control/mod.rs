//! The loops: heading, depth, speed and roll, and the integrator they share.
//!
//! Each loop is a small state struct with `update(&mut self, ..., dt)`; the gains and limits
//! come in as parameters, the measurements as typed quantities. Nothing here knows about
//! modes, faults or actuators: [`crate::autopilot`] wires the loops to the allocator, the
//! slew limiters and the propeller inverter.
//!
//! | module | law | source |
//! |---|---|---|
//! | [`heading`] | δr = c1·ψe + c2·(l/V)·ψ̇e + ∫ | seed 000 eqs 13, 21, 23, 27-28, 31, 36-38 |
//! | [`depth`] | reference → depth rate → θc → δs cascade | seeds 002/004, Fossen-style |
//! | [`suction`] | near-surface Z/M feed-forward | seed 004 Table 2 |
//! | [`speed`] | thrust = drag feed-forward + PI (holds while the propeller cannot follow) | seed 002 eq 3.7, seed 001 eq 34 |
//! | [`roll`] | δa = −(k_φ·φ + k_p·p) | (leveller; seed 000 assumption 2) |
//! | [`pi`] | anti-windup integrator, PI | — |
//! | [`profile`] | rate- and acceleration-limited reference | — |

pub mod depth;
pub mod heading;
pub mod pi;
pub mod profile;
pub mod roll;
pub mod speed;
pub mod suction;

/// Test inputs for the loops' guards: `good` with each value in turn NaN, +∞ and −∞, then
/// with its last value (the step's dt) set to each of `bad_dts`. Each case has one bad value.
#[cfg(test)]
pub(crate) fn each_input_bad_alone<const N: usize>(
    good: [f32; N],
    bad_dts: &[f32],
) -> std::vec::Vec<[f32; N]> {
    let mut cases = std::vec::Vec::new();
    for index in 0..N {
        for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
            let mut v = good;
            v[index] = bad;
            cases.push(v);
        }
    }
    for &dt in bad_dts {
        let mut v = good;
        v[N - 1] = dt;
        cases.push(v);
    }
    cases
}

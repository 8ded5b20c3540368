//! The models behind the external-model FMUs, which a master wires around the controller and the
//! plant: the attitude command ([`command_generator`], FMU `AttitudeReference`) and the disturbance
//! torque of FMU `WindDisturbance` — its deterministic part ([`wind`]: sinusoids and a gust) plus
//! [`turbulence`] (a seeded Gauss–Markov torque) plus a played CSV table
//! ([`crate::model::time_table`]).

/// The time domain |t| ≤ `TIME_DOMAIN` [s] (about 31.7 years) over which these models promise finite
/// outputs for every parameter set their `validate` accepts. Beyond it they still compute (and an
/// FMU's runtime refuses to hand out any non-finite output), but promise nothing: at t = 1e308 the
/// argument ω·t of any sinusoid overflows.
pub const TIME_DOMAIN: f64 = 1e9;

/// The largest |ω|·[`TIME_DOMAIN`] [rad] accepted for a sinusoid sin(ω·t + phase): at 1e13 rad the
/// spacing of the doubles is 2e-3 rad, so sin still resolves its argument to a small fraction of a
/// turn everywhere in the domain (at 2⁵³ ≈ 9e15 rad the spacing is 1 rad and sin is noise). Over
/// the domain it is |ω| ≤ 1e4 rad/s.
pub const MAX_SINE_ARGUMENT: f64 = 1e13;

/// Refuses a sinusoid sin(ω·t + phase) of the parameters `<prefix>_omega` [rad/s] and
/// `<prefix>_phase` [rad] whose argument is not resolved over the time domain: |ω|·[`TIME_DOMAIN`]
/// or |phase| above [`MAX_SINE_ARGUMENT`] (so |ω| ≤ 1e4 rad/s).
pub fn check_sinusoid(prefix: &str, omega: f64, phase: f64) -> Result<(), crate::model::params::ParamError> {
    use crate::model::params::{number, rejected};
    let reach = omega.abs() * TIME_DOMAIN;
    if reach.is_nan() || reach > MAX_SINE_ARGUMENT {
        return Err(rejected(
            &format!("{prefix}_omega"),
            omega,
            format!(
                "omega*t reaches {} rad over |t| <= {} s, more than the {} rad at which sin still resolves its argument (|omega| <= {} rad/s)",
                number(reach),
                number(TIME_DOMAIN),
                number(MAX_SINE_ARGUMENT),
                number(MAX_SINE_ARGUMENT / TIME_DOMAIN)
            ),
        ));
    }
    if phase.is_nan() || phase.abs() > MAX_SINE_ARGUMENT {
        return Err(rejected(
            &format!("{prefix}_phase"),
            phase,
            format!(
                "more than the {} rad at which sin still resolves its argument",
                number(MAX_SINE_ARGUMENT)
            ),
        ));
    }
    Ok(())
}

pub mod command_generator;
pub mod turbulence;
pub mod wind;

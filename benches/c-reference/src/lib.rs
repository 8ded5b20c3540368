//! A plain-C implementation of the library closed loop of Section IV-A (`closed_loop.c`, built by
//! `build.rs` with the `cc` crate), the reference point of issue #16: the same algorithm as
//! `quadrotor_fmu::model::closed_loop::run`, so that the Rust math can be timed and counted against
//! it. Only the root crate's benches and tests depend on this crate (as a dev-dependency); the FMU
//! cdylibs never see it.

use std::fmt;

/// Attitude command x₁ᵈ with its first two derivatives (`qr_command`).
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Command {
    pub x_d: [f64; 3],
    pub x_d_dot: [f64; 3],
    pub x_d_ddot: [f64; 3],
}

/// What the control law computes at one sample (`qr_control`, as `smc::ControlOutput`).
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Control {
    pub m: [f64; 3],
    pub tau: [f64; 3],
    pub s: [f64; 3],
    pub e: [f64; 3],
    pub g_hat: [f64; 3],
    pub x2: [f64; 3],
}

/// One sample of the loop (`qr_sample`): t, the plant state at t, the command, the control and D(t).
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Sample {
    pub t: f64,
    pub attitude: [f64; 3],
    pub omega: [f64; 3],
    pub command: Command,
    pub control: Control,
    pub d: [f64; 3],
}

/// The unit in which the gains act on the errors (as `smc::GainUnits`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Units {
    Rad,
    Deg,
}

/// Why the C loop stopped (its non-zero return codes).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Error {
    Plant,
    Control,
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Plant => write!(f, "the C plant refused a step"),
            Error::Control => write!(f, "the C controller refused a sample"),
        }
    }
}

impl std::error::Error for Error {}

extern "C" {
    fn qr_closed_loop(deg_units: i32, n_steps: usize, trace: *mut Sample, sum_m_x: *mut f64) -> i32;
}

fn check(code: i32) -> Result<(), Error> {
    match code {
        0 => Ok(()),
        1 => Err(Error::Plant),
        _ => Err(Error::Control),
    }
}

fn deg(units: Units) -> i32 {
    i32::from(units == Units::Deg)
}

/// Runs `n_steps` samples of 1 ms and returns every sample.
pub fn trace(units: Units, n_steps: usize) -> Result<Vec<Sample>, Error> {
    let mut samples = vec![Sample::default(); n_steps];
    // SAFETY: `samples` holds `n_steps` writable `#[repr(C)]` samples laid out as `qr_sample`; the
    // C function writes exactly `n_steps` of them and keeps no pointer.
    check(unsafe { qr_closed_loop(deg(units), n_steps, samples.as_mut_ptr(), std::ptr::null_mut()) })?;
    Ok(samples)
}

/// Runs `n_steps` samples of 1 ms without recording (the bare loop) and returns Σ M_x.
pub fn bare(units: Units, n_steps: usize) -> Result<f64, Error> {
    let mut sum = 0.0;
    // SAFETY: a NULL trace is allowed (nothing is recorded); `sum` is a valid f64 for the one write.
    check(unsafe { qr_closed_loop(deg(units), n_steps, std::ptr::null_mut(), &mut sum) })?;
    Ok(sum)
}

//! Parameter validation shared by the plant and the controller.
//!
//! Hard requirements (errors) are the ones without which the equations are meaningless: a positive
//! filter constant k (eq. 5), a positive definite inertia, μ_i > 0 (eq. 18), non-negative gains.
//! Theorem 3's sufficient conditions k3_i > 0.5 and 0 < k < 1 are only warnings: the paper's own
//! Table 1 satisfies them, but violating them does not by itself make the loop unstable.

use nalgebra::{Matrix3, Vector3};
use thiserror::Error;

/// A parameter outside its valid set. Every variant names the parameter as the FMU does; a value
/// refused on its own reads `'<name>' = <value> rejected: <reason>`, the style of the FMU runtime's
/// messages for values outside their declared bounds (values as [`number`] writes them).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ParamError {
    #[error("'{name}' = {} rejected: not a finite number", number(*.value))]
    NotFinite { name: String, value: f64 },
    #[error("'{name}' = {} rejected: must be > 0", number(*.value))]
    NotPositive { name: String, value: f64 },
    #[error("'{name}' = {} rejected: must be >= 0", number(*.value))]
    Negative { name: String, value: f64 },
    /// A value whose consequences the model cannot represent (e.g. an output that would overflow).
    #[error("'{name}' = {} rejected: {reason}", number(*.value))]
    Rejected { name: String, value: f64, reason: String },
    #[error("inertia {name} is not symmetric positive definite")]
    InertiaNotPositiveDefinite { name: String },
    #[error("sample time Ts = {ts} s must be > 0 and finite")]
    InvalidSampleTime { ts: f64 },
}

/// Advice from the paper that a parameter set does not follow (forwarded as warnings).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ParamWarning {
    #[error("k3_{axis} = {value} violates Theorem 3's sufficient condition k3_i > 0.5")]
    K3NotAboveHalf { axis: usize, value: f64 },
    #[error("k = {value} violates Theorem 3's sufficient condition 0 < k < 1")]
    FilterConstantNotBelowOne { value: f64 },
}

pub use crate::text::number;

/// The error that `value` of parameter `name` is refused for `reason`.
pub fn rejected(name: &str, value: f64, reason: impl Into<String>) -> ParamError {
    ParamError::Rejected {
        name: name.into(),
        value,
        reason: reason.into(),
    }
}

/// Refuses a bound made of `parts` — per part the parameter a message names, its value and what it
/// contributes — whose sum is not a finite number: the error names the parameter of the largest part
/// (the first of equal ones) and says `why(sum)`.
pub fn finite_sum(parts: &[(&str, f64, f64)], why: impl FnOnce(f64) -> String) -> Result<(), ParamError> {
    let sum: f64 = parts.iter().map(|p| p.2).sum();
    match parts.iter().reduce(|m, p| if p.2 > m.2 { p } else { m }) {
        Some((name, value, _)) if !sum.is_finite() => Err(rejected(name, *value, why(sum))),
        _ => Ok(()),
    }
}

/// `value` if `ok`, else the error `err` names.
fn require(ok: bool, name: &str, value: f64, err: fn(String, f64) -> ParamError) -> Result<f64, ParamError> {
    if ok {
        Ok(value)
    } else {
        Err(err(name.into(), value))
    }
}

/// Requires `value` finite.
pub fn finite(name: &str, value: f64) -> Result<f64, ParamError> {
    require(value.is_finite(), name, value, |name, value| ParamError::NotFinite {
        name,
        value,
    })
}

/// Requires `value` finite and > 0.
pub fn positive(name: &str, value: f64) -> Result<f64, ParamError> {
    finite(name, value)?;
    require(value > 0.0, name, value, |name, value| ParamError::NotPositive {
        name,
        value,
    })
}

/// Requires `value` finite and >= 0.
pub fn non_negative(name: &str, value: f64) -> Result<f64, ParamError> {
    finite(name, value)?;
    require(value >= 0.0, name, value, |name, value| ParamError::Negative {
        name,
        value,
    })
}

/// A baseline's parameters: every component of every named gain vector finite and >= 0, one named
/// scalar > 0, and the nominal inertia I* (named `I_nom`) valid.
pub fn gains_scalar_inertia(
    gains: &[(&str, &Vector3<f64>)],
    (name, value): (&str, f64),
    inertia_nominal: &Matrix3<f64>,
) -> Result<(), ParamError> {
    for (name, v) in gains {
        for x in v.iter() {
            non_negative(name, *x)?;
        }
    }
    positive(name, value)?;
    inertia("I_nom", inertia_nominal)
}

/// Requires a finite, symmetric, positive definite inertia matrix (Cholesky must succeed).
pub fn inertia(name: &str, i: &Matrix3<f64>) -> Result<(), ParamError> {
    let bad = || ParamError::InertiaNotPositiveDefinite { name: name.into() };
    if i.iter().any(|x| !x.is_finite()) {
        return Err(bad());
    }
    if (i - i.transpose()).abs().max() > 1e-12 * i.abs().max() {
        return Err(bad());
    }
    i.cholesky().map(|_| ()).ok_or_else(bad)
}

/// Checks of a model value restored from outside (a decoded FMU state): what its own construction
/// guarantees must hold before it is used. Each `Err` names the field.
pub mod restored {
    /// Every value finite.
    pub fn finite<'a>(name: &str, values: impl IntoIterator<Item = &'a f64>) -> Result<(), String> {
        match values.into_iter().find(|x| !x.is_finite()) {
            Some(x) => Err(format!("{name} holds the non-finite value {x}")),
            None => Ok(()),
        }
    }

    /// `restored` equal to `expected`, what the parameters imply.
    pub fn same<T: PartialEq>(name: &str, restored: &T, expected: &T) -> Result<(), String> {
        if restored == expected {
            Ok(())
        } else {
            Err(format!("{name} do not match what the FMU's parameters imply"))
        }
    }

    /// An optional previous sample (body rates, step length): finite rates, step > 0.
    pub fn previous(name: &str, previous: &Option<(nalgebra::Vector3<f64>, f64)>) -> Result<(), String> {
        match previous {
            Some((rates, h)) => {
                finite(name, rates.iter())?;
                if h.is_finite() && *h > 0.0 {
                    Ok(())
                } else {
                    Err(format!("{name}: step length {h} must be finite and > 0"))
                }
            }
            None => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scalar_checks_name_the_parameter() {
        assert_eq!(positive("k", 0.05), Ok(0.05));
        assert_eq!(
            positive("k", 0.0),
            Err(ParamError::NotPositive {
                name: "k".into(),
                value: 0.0
            })
        );
        assert!(matches!(positive("mu_1", f64::NAN), Err(ParamError::NotFinite { .. })));
        assert_eq!(non_negative("k1_2", 0.0), Ok(0.0));
        assert!(matches!(non_negative("k1_2", -1.0), Err(ParamError::Negative { .. })));
        let msg = non_negative("k2_3", -2.0).unwrap_err().to_string();
        assert_eq!(msg, "'k2_3' = -2 rejected: must be >= 0");
        assert_eq!(
            positive("mu_1", 0.0).unwrap_err().to_string(),
            "'mu_1' = 0 rejected: must be > 0"
        );
        assert_eq!(
            finite("a", f64::INFINITY).unwrap_err().to_string(),
            "'a' = inf rejected: not a finite number"
        );
        assert_eq!(
            rejected("D_x_omega", 1e308, "too fast").to_string(),
            "'D_x_omega' = 1e308 rejected: too fast"
        );
    }

    #[test]
    fn inertia_must_be_positive_definite() {
        assert!(inertia("I", &Matrix3::from_diagonal(&nalgebra::Vector3::new(0.26, 0.18, 0.49))).is_ok());
        let neg = Matrix3::from_diagonal(&nalgebra::Vector3::new(0.26, -0.18, 0.49));
        assert!(matches!(
            inertia("I", &neg),
            Err(ParamError::InertiaNotPositiveDefinite { .. })
        ));
        let mut asym = Matrix3::identity();
        asym[(0, 1)] = 0.5;
        assert!(inertia("I", &asym).is_err());
        // Symmetric with positive diagonal but indefinite.
        let indefinite = Matrix3::new(1.0, 2.0, 0.0, 2.0, 1.0, 0.0, 0.0, 0.0, 1.0);
        assert!(inertia("I", &indefinite).is_err());
    }
}

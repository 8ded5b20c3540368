//! The USDE-based sliding mode attitude controller of Section III-C.
//!
//! Per axis i, with e = x₁ − x₁ᵈ and x₂ = Θ̇ = W(φ, θ)·Ω from the measured rates:
//! - sliding surface (18): s_i = ė_i + μ_i·e_i
//! - control law (20): τ_i = ẍ₁ᵢᵈ − μ_i·ė_i − Ĝ_i + ṡ*_i(s_i) − k3_i·s_i, where ṡ*_i is the reaching law
//!   (the DHRL (13) in odd form, −k1_i·tanh(a·s_i) − k2_i·s_i·cosh(b·s_i), by default)
//! - torque: M = I*·W⁻¹·τ, the inverse of τ = W·(I*)⁻¹·M in eq. (2)
//! - Ĝ from the USDE (9), then both USDE filters (5) advance with x₂ and τ.
//!
//! The paper does not say whether its gains act on errors in rad or in deg; [`GainUnits`] selects it.
//! The interface stays SI: in `Deg` mode e, ė, s and Ĝ are scaled by 180/π before the law and τ is
//! scaled back. Only the nonlinear terms (tanh, cosh) and the constant-like k1 term feel the difference.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};
use thiserror::Error;

use super::defaults;
use super::kinematics;
use super::params::{self, ParamError, ParamWarning};
use super::plant::AttitudeState;
use super::reaching_law::ReachingLaw;
use super::usde::Usde;
use crate::model::DEG_PER_RAD;

/// The unit in which the controller gains act on the errors.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum GainUnits {
    /// e in rad, s in rad/s (SI).
    #[default]
    Rad,
    /// e in deg, s in deg/s.
    Deg,
}

impl GainUnits {
    /// Scale from SI to the gain units.
    pub fn scale(self) -> f64 {
        match self {
            GainUnits::Rad => 1.0,
            GainUnits::Deg => DEG_PER_RAD,
        }
    }

    /// Both conventions, rad first.
    pub const ALL: [GainUnits; 2] = [GainUnits::Rad, GainUnits::Deg];

    /// "rad" or "deg".
    pub fn label(self) -> &'static str {
        match self {
            GainUnits::Rad => "rad",
            GainUnits::Deg => "deg",
        }
    }

    /// "rad" or "deg" → the convention.
    pub fn parse(s: &str) -> Result<Self, String> {
        Self::ALL
            .into_iter()
            .find(|u| u.label() == s)
            .ok_or_else(|| format!("{s:?}: expected rad or deg"))
    }

    /// The value of the controller FMU's Integer parameter `gain_units`: 0 = rad, 1 = deg.
    pub const fn code(self) -> i32 {
        match self {
            GainUnits::Rad => 0,
            GainUnits::Deg => 1,
        }
    }
}

/// Controller parameters: Table 1 of the paper and the nominal inertia I*.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SmcParams {
    /// Reaching law per axis (DHRL with a, b, k1_i, k2_i by default).
    pub reaching: [ReachingLaw; 3],
    /// Linear gains k3_i of eq. (20).
    pub k3: [f64; 3],
    /// Surface slopes μ_i of eq. (18) [1/s].
    pub mu: [f64; 3],
    /// USDE filter time constant k of eq. (5) [s].
    pub k: f64,
    /// Nominal inertia I* [kg·m²].
    pub inertia_nominal: Matrix3<f64>,
    /// Units in which the gains act on the errors.
    pub units: GainUnits,
}

impl SmcParams {
    /// Table 1 with I* = diag(0.23, 0.21, 0.39) kg·m² (Section IV-A).
    pub fn table1(units: GainUnits) -> Self {
        Self {
            reaching: [0, 1, 2].map(ReachingLaw::table1),
            k3: defaults::K3,
            mu: defaults::MU,
            k: defaults::K,
            inertia_nominal: Matrix3::from_diagonal(&Vector3::from(defaults::INERTIA_NOMINAL)),
            units,
        }
    }

    /// Checks every parameter; returns Theorem 3's warnings when its sufficient conditions fail.
    pub fn validate(&self) -> Result<Vec<ParamWarning>, ParamError> {
        params::positive("k", self.k)?;
        params::inertia("I_nom", &self.inertia_nominal)?;
        let mut warnings = Vec::new();
        for i in 0..3 {
            let axis = i + 1;
            params::positive(&format!("mu_{axis}"), self.mu[i])?;
            params::non_negative(&format!("k3_{axis}"), self.k3[i])?;
            validate_law(&self.reaching[i], axis)?;
            if self.k3[i] <= 0.5 {
                warnings.push(ParamWarning::K3NotAboveHalf {
                    axis,
                    value: self.k3[i],
                });
            }
        }
        if self.k >= 1.0 {
            warnings.push(ParamWarning::FilterConstantNotBelowOne { value: self.k });
        }
        Ok(warnings)
    }
}

impl SmcParams {
    /// These parameters with the gains (reaching law, k3, mu, k) of `other`; I* and the gain units
    /// stay (they are structural: the plant model and the meaning of the gains).
    pub fn with_gains_of(&self, other: &SmcParams) -> SmcParams {
        SmcParams {
            reaching: other.reaching,
            k3: other.k3,
            mu: other.mu,
            k: other.k,
            inertia_nominal: self.inertia_nominal,
            units: self.units,
        }
    }

    /// The surface (18) and the control law (20) for the estimate `g_hat`: returns (s, τ), SI.
    pub fn law(&self, cmd: &Command, tr: &Tracking, g_hat: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
        let c = self.units.scale();
        let mut s = Vector3::zeros();
        let mut tau = Vector3::zeros();
        for i in 0..3 {
            let mu = self.mu[i];
            s[i] = tr.e_dot[i] + mu * tr.e[i];
            let s_c = c * s[i];
            let tau_c =
                c * (cmd.x_d_ddot[i] - mu * tr.e_dot[i] - g_hat[i]) + self.reaching[i].s_dot(s_c) - self.k3[i] * s_c;
            tau[i] = tau_c / c;
        }
        (s, tau)
    }

    /// M = I*·W⁻¹(φ, θ)·τ.
    pub fn torque(&self, attitude: &Vector3<f64>, tau: &Vector3<f64>) -> Vector3<f64> {
        self.inertia_nominal * kinematics::w_inv(attitude.x, attitude.y) * tau
    }

    /// [`SmcParams::torque`] from the sines and cosines of [`tracking_trig`].
    pub fn torque_trig(&self, trig: Trig, tau: &Vector3<f64>) -> Vector3<f64> {
        self.inertia_nominal * kinematics::w_inv_from(trig.0, trig.1) * tau
    }
}

fn validate_law(law: &ReachingLaw, axis: usize) -> Result<(), ParamError> {
    match *law {
        ReachingLaw::Dhrl { a, b, k1, k2 } => {
            params::positive("a", a)?;
            params::non_negative("b", b)?;
            params::non_negative(&format!("k1_{axis}"), k1)?;
            params::non_negative(&format!("k2_{axis}"), k2)?;
        }
        ReachingLaw::Erl {
            kappa,
            delta0,
            alpha,
            p,
        } => {
            params::non_negative("kappa", kappa)?;
            params::positive("delta0", delta0)?;
            params::non_negative("alpha", alpha)?;
            params::positive("p", p)?;
        }
        ReachingLaw::Prl { kappa, gamma } => {
            params::non_negative("kappa", kappa)?;
            params::positive("gamma", gamma)?;
        }
        ReachingLaw::Linear { kappa } => {
            params::non_negative("kappa", kappa)?;
        }
    }
    Ok(())
}

/// Attitude command x₁ᵈ with its first two derivatives (SI).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Command {
    pub x_d: Vector3<f64>,
    pub x_d_dot: Vector3<f64>,
    pub x_d_ddot: Vector3<f64>,
}

/// Everything the control law computes in one sample (SI units).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ControlOutput {
    /// Control torque M = I*·W⁻¹·τ [N·m].
    pub m: Vector3<f64>,
    /// Virtual control τ of eq. (20) [rad/s²].
    pub tau: Vector3<f64>,
    /// Sliding variables s of eq. (18) [rad/s].
    pub s: Vector3<f64>,
    /// Tracking error e = x₁ − x₁ᵈ [rad].
    pub e: Vector3<f64>,
    /// USDE estimate Ĝ of eq. (9) [rad/s²].
    pub g_hat: Vector3<f64>,
    /// Euler rates x₂ = W·Ω [rad/s].
    pub x2: Vector3<f64>,
}

/// Why the control law could not be evaluated.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ControlError {
    #[error("measured pitch angle theta = {theta_deg:.3} deg is at or beyond the gimbal limit |theta| < {limit_deg:.0} deg, where the Euler kinematics W(phi, theta) become singular (Assumption 1): the controller cannot compute a torque")]
    Singular { theta_deg: f64, limit_deg: f64 },
    #[error("controller input {name} is not finite")]
    NotFinite { name: &'static str },
}

/// The USDE-based SMC with its USDE states.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct UsdeSmc {
    params: SmcParams,
    usde: Usde,
}

impl UsdeSmc {
    /// Validates `params` and initialises the USDE at the first measurement (x₂ᶠ(0) = x₂(0)).
    pub fn new(params: SmcParams, initial: &AttitudeState) -> Result<(Self, Vec<ParamWarning>), ParamError> {
        let warnings = params.validate()?;
        let usde = Usde::new(params.k, kinematics::initial_euler_rates(initial))?;
        Ok((Self { params, usde }, warnings))
    }

    pub fn params(&self) -> &SmcParams {
        &self.params
    }

    pub fn usde(&self) -> &Usde {
        &self.usde
    }

    /// Evaluates eqs. (18), (9), (20) and M = I*·W⁻¹·τ for the measurement and command at this sample.
    /// Pure: the USDE states are not touched (call [`UsdeSmc::advance`] after the sample).
    pub fn output(&self, meas: &AttitudeState, cmd: &Command) -> Result<ControlOutput, ControlError> {
        let (Tracking { x2, e, e_dot }, trig) = tracking_trig(meas, cmd)?;
        let g_hat = self.usde.estimate(&x2);
        let (s, tau) = self.params.law(cmd, &Tracking { x2, e, e_dot }, &g_hat);
        let m = self.params.torque_trig(trig, &tau);
        Ok(ControlOutput {
            m,
            tau,
            s,
            e,
            g_hat,
            x2,
        })
    }

    /// Advances the USDE filters (5) over one sample of length `ts` with this sample's x₂ and τ.
    pub fn advance(&mut self, out: &ControlOutput, ts: f64) -> Result<(), ParamError> {
        self.usde.update(&out.x2, &out.tau, ts)
    }

    /// Checks a controller restored from outside against `expected`, the one its parameters build.
    pub fn check_restored(&self, expected: &Self) -> Result<(), String> {
        params::restored::same(
            "controller parameters (gains, k, I*, gain units)",
            &self.params,
            &expected.params,
        )?;
        self.usde.check_restored(&expected.usde)
    }

    /// Switches to the gains of `smc` (reaching law, k3, mu, k), keeping I*, the gain units and the
    /// USDE's filter states ([`crate::model::controller::Controller::retune`]).
    pub fn retune(&mut self, smc: &SmcParams) -> Result<Vec<ParamWarning>, ParamError> {
        let params = self.params.with_gains_of(smc);
        let warnings = params.validate()?;
        self.usde.set_k(params.k)?;
        self.params = params;
        Ok(warnings)
    }

    /// Re-initialises the USDE at a measurement (e.g. after an FMI reset).
    pub fn reset(&mut self, meas: &AttitudeState) {
        self.usde.reset(kinematics::initial_euler_rates(meas));
    }
}

/// Euler rates and tracking errors of one sample, shared by every controller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tracking {
    /// x₂ = Θ̇ = W(φ, θ)·Ω [rad/s].
    pub x2: Vector3<f64>,
    /// e = x₁ − x₁ᵈ [rad].
    pub e: Vector3<f64>,
    /// ė = x₂ − ẋ₁ᵈ [rad/s].
    pub e_dot: Vector3<f64>,
}

/// Checks the measurement and command (finite, |θ| below the gimbal limit: Assumption 1) and
/// computes x₂, e and ė.
pub fn tracking(meas: &AttitudeState, cmd: &Command) -> Result<Tracking, ControlError> {
    tracking_trig(meas, cmd).map(|(tr, _)| tr)
}

/// (sin φ, cos φ) and (sin θ, cos θ) of a measurement, shared by W (for x₂) and W⁻¹ (for M).
pub type Trig = ((f64, f64), (f64, f64));

/// [`tracking`] that also returns the sines and cosines it used, so that [`SmcParams::torque_trig`]
/// need not recompute them (bit-identical to `tracking` + `torque`, two `sin_cos` fewer per sample).
pub fn tracking_trig(meas: &AttitudeState, cmd: &Command) -> Result<(Tracking, Trig), ControlError> {
    check_finite("attitude", &meas.attitude)?;
    check_finite("body rates", &meas.omega)?;
    check_finite("command", &cmd.x_d)?;
    check_finite("command rate", &cmd.x_d_dot)?;
    check_finite("command acceleration", &cmd.x_d_ddot)?;
    if !kinematics::cos_theta_ok(meas.attitude.y) {
        return Err(ControlError::Singular {
            theta_deg: meas.attitude.y.to_degrees(),
            limit_deg: kinematics::THETA_LIMIT.to_degrees(),
        });
    }
    let trig = (meas.attitude.x.sin_cos(), meas.attitude.y.sin_cos());
    let x2 = kinematics::w_from(trig.0, trig.1) * meas.omega;
    Ok((
        Tracking {
            x2,
            e: meas.attitude - cmd.x_d,
            e_dot: x2 - cmd.x_d_dot,
        },
        trig,
    ))
}

fn check_finite(name: &'static str, v: &Vector3<f64>) -> Result<(), ControlError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(ControlError::NotFinite { name })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn meas() -> AttitudeState {
        AttitudeState {
            attitude: Vector3::new(0.1, -0.05, 0.6),
            omega: Vector3::new(0.2, 0.1, -0.3),
        }
    }

    fn cmd() -> Command {
        Command {
            x_d: Vector3::new(0.05, 0.1, 0.7),
            x_d_dot: Vector3::new(0.01, -0.02, 0.0),
            x_d_ddot: Vector3::new(-0.003, 0.001, 0.0),
        }
    }

    /// Recomputes eqs. (18) and (20) by hand for axis 1 and checks τ, s, e and M = I*·W⁻¹·τ.
    #[test]
    fn control_law_matches_equations_18_and_20() {
        for units in [GainUnits::Rad, GainUnits::Deg] {
            let (ctrl, warnings) = UsdeSmc::new(SmcParams::table1(units), &meas()).unwrap();
            assert!(warnings.is_empty());
            let out = ctrl.output(&meas(), &cmd()).unwrap();
            let (m, c) = (meas(), cmd());
            let (sphi, cphi) = m.attitude.x.sin_cos();
            let (sth, cth) = m.attitude.y.sin_cos();
            let (p, q, r) = (m.omega.x, m.omega.y, m.omega.z);
            let x2 = Vector3::new(
                p + sphi * sth / cth * q + cphi * sth / cth * r,
                cphi * q - sphi * r,
                (sphi * q + cphi * r) / cth,
            );
            // Ĝ = 0 at the first sample (x₂ᶠ(0) = x₂(0)).
            assert_eq!(out.g_hat, Vector3::zeros());
            let k1 = [2.5, 2.5, 4.0];
            let k2 = [2.0, 2.0, 3.0];
            let k3 = [1.0, 1.0, 1.5];
            let sc = units.scale();
            for i in 0..3 {
                let e = m.attitude[i] - c.x_d[i];
                let ed = x2[i] - c.x_d_dot[i];
                let s = ed + 2.0 * e;
                let s_c = sc * s;
                let tau = c.x_d_ddot[i]
                    - 2.0 * ed
                    - (k1[i] * (3.0 * s_c).tanh() + k2[i] * s_c * (0.1 * s_c).cosh() + k3[i] * s_c) / sc;
                assert!((out.e[i] - e).abs() < 1e-15);
                assert!((out.s[i] - s).abs() < 1e-14);
                assert!(
                    (out.tau[i] - tau).abs() < 1e-12,
                    "{units:?} axis {i}: {} vs {tau}",
                    out.tau[i]
                );
            }
            // M = I*·W⁻¹·τ, and W·(I*)⁻¹·M recovers τ.
            let w = kinematics::w(m.attitude.x, m.attitude.y);
            let back = w * SmcParams::table1(units).inertia_nominal.try_inverse().unwrap() * out.m;
            assert!((back - out.tau).norm() < 1e-12);
        }
    }

    #[test]
    fn gain_units_change_only_the_nonlinear_terms() {
        // With a linear reaching law the two unit conventions give the same τ.
        let mut p = SmcParams::table1(GainUnits::Rad);
        p.reaching = [ReachingLaw::Linear { kappa: 2.0 }; 3];
        let mut pd = p.clone();
        pd.units = GainUnits::Deg;
        let a = UsdeSmc::new(p, &meas()).unwrap().0.output(&meas(), &cmd()).unwrap();
        let b = UsdeSmc::new(pd, &meas()).unwrap().0.output(&meas(), &cmd()).unwrap();
        assert!((a.tau - b.tau).norm() < 1e-12);
        // With the DHRL they differ.
        let a = UsdeSmc::new(SmcParams::table1(GainUnits::Rad), &meas())
            .unwrap()
            .0
            .output(&meas(), &cmd())
            .unwrap();
        let b = UsdeSmc::new(SmcParams::table1(GainUnits::Deg), &meas())
            .unwrap()
            .0
            .output(&meas(), &cmd())
            .unwrap();
        assert!((a.tau - b.tau).norm() > 1e-3);
    }

    #[test]
    fn invalid_parameters_are_rejected_with_the_right_variant() {
        let base = SmcParams::table1(GainUnits::Rad);
        let check = |p: SmcParams, name: &str| {
            let err = UsdeSmc::new(p, &meas()).unwrap_err();
            assert!(err.to_string().contains(name), "{err} should name {name}");
            err
        };
        let mut p = base.clone();
        p.k = 0.0;
        assert!(matches!(check(p, "k"), ParamError::NotPositive { .. }));
        let mut p = base.clone();
        p.mu[1] = -2.0;
        assert!(matches!(check(p, "mu_2"), ParamError::NotPositive { .. }));
        let mut p = base.clone();
        p.k3[2] = -1.0;
        assert!(matches!(check(p, "k3_3"), ParamError::Negative { .. }));
        let mut p = base.clone();
        p.reaching[0] = ReachingLaw::Dhrl {
            a: 3.0,
            b: 0.1,
            k1: -2.5,
            k2: 2.0,
        };
        assert!(matches!(check(p, "k1_1"), ParamError::Negative { .. }));
        let mut p = base.clone();
        p.reaching[2] = ReachingLaw::Dhrl {
            a: 3.0,
            b: 0.1,
            k1: 2.5,
            k2: f64::NAN,
        };
        assert!(matches!(check(p, "k2_3"), ParamError::NotFinite { .. }));
        let mut p = base.clone();
        p.inertia_nominal[(1, 1)] = -0.21;
        assert!(matches!(
            check(p, "I_nom"),
            ParamError::InertiaNotPositiveDefinite { .. }
        ));
    }

    #[test]
    fn theorem3_violations_are_warnings() {
        let mut p = SmcParams::table1(GainUnits::Rad);
        p.k3[0] = 0.4;
        p.k = 1.5;
        let (_, warnings) = UsdeSmc::new(p, &meas()).unwrap();
        assert_eq!(
            warnings,
            vec![
                ParamWarning::K3NotAboveHalf { axis: 1, value: 0.4 },
                ParamWarning::FilterConstantNotBelowOne { value: 1.5 }
            ]
        );
    }

    #[test]
    fn singular_or_non_finite_measurements_are_errors() {
        let (ctrl, _) = UsdeSmc::new(SmcParams::table1(GainUnits::Rad), &meas()).unwrap();
        let mut m = meas();
        m.attitude.y = 89.5_f64.to_radians();
        assert!(matches!(ctrl.output(&m, &cmd()), Err(ControlError::Singular { .. })));
        let mut m = meas();
        m.omega.z = f64::NAN;
        assert!(matches!(
            ctrl.output(&m, &cmd()),
            Err(ControlError::NotFinite { name: "body rates" })
        ));
    }
}

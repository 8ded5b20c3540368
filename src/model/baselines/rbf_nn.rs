//! Baseline of Section IV-B, Table 3: the paper's sliding mode controller with a radial basis function
//! (RBF) neural network [35] in place of the USDE.
//!
//! Per axis i the lumped disturbance is approximated as Ĝ_i = W_iᵀ·φ(ξ_i), ξ_i = [e_i, ė_i], with
//! Gaussian nodes φ_j(ξ) = exp(−(e − c_e,j)²/(2·b_e²) − (ė − c_ė,j)²/(2·b_ė²)) on a grid, and the
//! σ-modification adaptive law Ẇ_i = Γ·(φ(ξ_i)·s_i − σ·W_i) (from V = ½s² + ½Γ⁻¹·W̃ᵀW̃ with the law (20)
//! and ṡ = G − Ĝ − …). The surface (18) and the DHRL law (20) are the paper's, unchanged.

use serde::{Deserialize, Serialize};

use crate::model::params::{self, ParamError, ParamWarning};
use crate::model::plant::AttitudeState;
use crate::model::smc::{tracking, Command, ControlError, ControlOutput, SmcParams};

/// The network: node grid, widths and adaptation gains (same for every axis).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RbfParams {
    /// Node centres along e [rad].
    pub centres_e: Vec<f64>,
    /// Node centres along ė [rad/s].
    pub centres_e_dot: Vec<f64>,
    /// Gaussian widths b_e [rad], b_ė [rad/s].
    pub width_e: f64,
    pub width_e_dot: f64,
    /// Adaptation gain Γ.
    pub gamma: f64,
    /// σ-modification leakage σ [1/s].
    pub sigma: f64,
}

impl RbfParams {
    /// 5 × 5 nodes, e ∈ [−0.1, 0.1] rad, ė ∈ [−0.5, 0.5] rad/s, widths equal to the spacing,
    /// Γ = 200, σ = 0.01.
    pub fn paper_like() -> Self {
        Self::grid(200.0)
    }

    /// The same network with adaptation gain Γ = `gamma`.
    pub fn grid(gamma: f64) -> Self {
        let lin = |lo: f64, hi: f64, n: usize| (0..n).map(|j| lo + (hi - lo) * j as f64 / (n - 1) as f64).collect();
        Self {
            centres_e: lin(-0.1, 0.1, 5),
            centres_e_dot: lin(-0.5, 0.5, 5),
            width_e: 0.05,
            width_e_dot: 0.25,
            gamma,
            sigma: 0.01,
        }
    }

    pub fn nodes(&self) -> usize {
        self.centres_e.len() * self.centres_e_dot.len()
    }

    pub fn validate(&self) -> Result<(), ParamError> {
        params::positive("width_e", self.width_e)?;
        params::positive("width_e_dot", self.width_e_dot)?;
        params::non_negative("Gamma", self.gamma)?;
        params::non_negative("sigma", self.sigma)?;
        if self.nodes() == 0 {
            return Err(ParamError::NotPositive {
                name: "number of RBF nodes".into(),
                value: 0.0,
            });
        }
        for c in self.centres_e.iter().chain(&self.centres_e_dot) {
            params::finite("RBF centre", *c)?;
        }
        Ok(())
    }

    /// Node activations φ(e, ė).
    pub fn activations(&self, e: f64, e_dot: f64, out: &mut Vec<f64>) {
        out.clear();
        let (ke, kd) = (
            0.5 / (self.width_e * self.width_e),
            0.5 / (self.width_e_dot * self.width_e_dot),
        );
        for ce in &self.centres_e {
            let de = e - ce;
            for cd in &self.centres_e_dot {
                let dd = e_dot - cd;
                out.push((-ke * de * de - kd * dd * dd).exp());
            }
        }
    }
}

/// The SMC of eq. (20) with an RBF-NN estimator.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NnSmc {
    smc: SmcParams,
    nn: RbfParams,
    /// Weights W_i per axis.
    weights: [Vec<f64>; 3],
}

impl NnSmc {
    /// Validates both parameter sets; returns Theorem 3's warnings for the SMC part like [`crate::model::smc::UsdeSmc::new`].
    pub fn new(smc: SmcParams, nn: RbfParams) -> Result<(Self, Vec<ParamWarning>), ParamError> {
        let warnings = smc.validate()?;
        nn.validate()?;
        let n = nn.nodes();
        let weights = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
        Ok((Self { smc, nn, weights }, warnings))
    }

    /// Checks a controller restored from outside against `expected`, the one its parameters build:
    /// the node grid exactly as constructed (so its size cannot be inflated) and one finite weight
    /// per node and axis.
    pub fn check_restored(&self, expected: &Self) -> Result<(), String> {
        let grid = |nn: &RbfParams| (nn.centres_e.len(), nn.centres_e_dot.len());
        if grid(&self.nn) != grid(&expected.nn) {
            let ((e, d), (ee, ed)) = (grid(&self.nn), grid(&expected.nn));
            return Err(format!("RBF node grid is {e}x{d}, the parameters imply {ee}x{ed}"));
        }
        params::restored::same("RBF network parameters", &self.nn, &expected.nn)?;
        params::restored::same(
            "controller parameters (gains, k, I*, gain units)",
            &self.smc,
            &expected.smc,
        )?;
        for (i, w) in self.weights.iter().enumerate() {
            if w.len() != expected.nn.nodes() {
                return Err(format!(
                    "RBF weights of axis {} number {}, the grid has {} nodes",
                    i + 1,
                    w.len(),
                    expected.nn.nodes()
                ));
            }
            params::restored::finite("RBF weights", w.iter())?;
        }
        Ok(())
    }

    /// Switches to the SMC gains of `smc` (reaching law, k3, mu), keeping I*, the units and the weights.
    pub fn retune(&mut self, smc: &SmcParams) -> Result<Vec<ParamWarning>, ParamError> {
        let params = self.smc.with_gains_of(smc);
        let warnings = params.validate()?;
        self.smc = params;
        Ok(warnings)
    }

    pub fn reset(&mut self) {
        for w in &mut self.weights {
            w.iter_mut().for_each(|x| *x = 0.0);
        }
    }

    pub fn weights(&self) -> &[Vec<f64>; 3] {
        &self.weights
    }

    pub fn output(&self, meas: &AttitudeState, cmd: &Command) -> Result<ControlOutput, ControlError> {
        let tr = tracking(meas, cmd)?;
        let mut phi = Vec::with_capacity(self.nn.nodes());
        let mut g_hat = nalgebra::Vector3::zeros();
        for i in 0..3 {
            self.nn.activations(tr.e[i], tr.e_dot[i], &mut phi);
            g_hat[i] = self.weights[i].iter().zip(&phi).map(|(w, p)| w * p).sum();
        }
        let (s, tau) = self.smc.law(cmd, &tr, &g_hat);
        let m = self.smc.torque(&meas.attitude, &tau);
        Ok(ControlOutput {
            m,
            tau,
            s,
            e: tr.e,
            g_hat,
            x2: tr.x2,
        })
    }

    /// One explicit-Euler step of Ẇ_i = Γ·(φ(ξ_i)·s_i − σ·W_i).
    pub fn advance(&mut self, out: &ControlOutput, h: f64) -> Result<(), ParamError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(ParamError::InvalidSampleTime { ts: h });
        }
        let mut phi = Vec::with_capacity(self.nn.nodes());
        // ė is recovered from s = ė + μ·e.
        for i in 0..3 {
            let e_dot = out.s[i] - self.smc.mu[i] * out.e[i];
            self.nn.activations(out.e[i], e_dot, &mut phi);
            let (gamma, sigma, s) = (self.nn.gamma, self.nn.sigma, out.s[i]);
            for (w, p) in self.weights[i].iter_mut().zip(&phi) {
                *w += h * gamma * (p * s - sigma * *w);
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::smc::GainUnits;
    use nalgebra::Vector3;

    #[test]
    fn activation_is_one_at_a_centre_and_gaussian_around_it() {
        let nn = RbfParams::paper_like();
        let mut phi = Vec::new();
        nn.activations(0.0, 0.0, &mut phi);
        assert_eq!(phi.len(), 25);
        assert!((phi[12] - 1.0).abs() < 1e-15, "centre node");
        // One width away along e: e^(−1/2).
        nn.activations(0.05, 0.0, &mut phi);
        assert!((phi[12] - (-0.5f64).exp()).abs() < 1e-15);
    }

    /// The adaptive law integrates Γ·φ·s: with s > 0 held, the weight of the active node grows at Γ·s.
    #[test]
    fn adaptation_follows_the_gradient_law() {
        let (mut c, _) = NnSmc::new(SmcParams::table1(GainUnits::Rad), RbfParams::grid(10.0)).unwrap();
        let out = ControlOutput {
            s: Vector3::new(0.5, 0.0, -0.5),
            e: Vector3::zeros(),
            ..Default::default()
        };
        for _ in 0..100 {
            c.advance(&out, 1e-3).unwrap();
        }
        // e = 0, ė = s − μ·e = 0.5: node 14 (c_e = 0, c_ė = 0.5) has φ = 1, leakage is small, so
        // W_14 ≈ Γ·s·t; node 12 (c_ė = 0) sees φ = e^(−2).
        let expected = 10.0 * 0.5 * 0.1;
        assert!(
            (c.weights()[0][14] - expected).abs() < 0.01 * expected,
            "{}",
            c.weights()[0][14]
        );
        assert!((c.weights()[0][12] - expected * (-2f64).exp()).abs() < 0.01 * expected);
        assert!(
            (c.weights()[2][10] + expected).abs() < 0.01 * expected,
            "axis 3: e = 0, ė = −0.5 → node 10"
        );
        assert!(c.weights()[1].iter().all(|w| *w == 0.0));
    }
}

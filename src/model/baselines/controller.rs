//! Attitude controllers behind one interface, so the closed loop, the FMU and the reports can swap the
//! paper's scheme for its baselines.
//!
//! Every controller follows the sampled-data pattern of the paper's scheme: `output` evaluates the law at
//! a sample from the measurement and the command (pure), `advance` then updates the internal states
//! (observers, filters, integrators, weights) over the sample of length h with what `output` computed.

use serde::{Deserialize, Serialize};

use crate::model::cascade_pid::{CascadePid, CascadePidParams};
use crate::model::cntsmc::{Cntsmc, CntsmcParams, Observer};
use crate::model::indi::{Indi, IndiParams};
use crate::model::params::{ParamError, ParamWarning};
use crate::model::plant::AttitudeState;
use crate::model::rbf_nn::{NnSmc, RbfParams};
use crate::model::smc::{Command, ControlError, ControlOutput, SmcParams, UsdeSmc};

/// Which controller runs (the `controller` structural parameter of the `UsdeSmcController` FMU).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum ControllerKind {
    /// The paper's USDE-based SMC with the DHRL (default).
    #[default]
    UsdeSmc,
    /// Continuous nonsingular terminal SMC with a first-order sliding-mode observer whose switching
    /// injection feeds the control.
    CntsmcSmo,
    /// Continuous nonsingular terminal SMC with a super-twisting observer.
    CntsmcSto,
    /// The paper's SMC with an RBF neural network in place of the USDE (Section IV-B, Table 3).
    NnSmc,
    /// PX4-style cascade: quaternion attitude P → body-rate PID, scaled by I*.
    CascadePid,
    /// Incremental nonlinear dynamic inversion with filtered angular-acceleration feedback.
    Indi,
}

impl ControllerKind {
    pub const ALL: [ControllerKind; 6] = [
        ControllerKind::UsdeSmc,
        ControllerKind::CntsmcSmo,
        ControllerKind::CntsmcSto,
        ControllerKind::NnSmc,
        ControllerKind::CascadePid,
        ControllerKind::Indi,
    ];

    /// The integer code of the FMU's `controller` parameter.
    pub fn code(self) -> i32 {
        Self::ALL.iter().position(|k| *k == self).expect("listed") as i32
    }

    pub fn from_code(code: i32) -> Option<Self> {
        usize::try_from(code).ok().and_then(|i| Self::ALL.get(i).copied())
    }

    /// The controller whose code is `v`, given as a number (scenario and campaign values are
    /// numbers): a whole number that is a code, else `None`.
    pub fn from_number(v: f64) -> Option<Self> {
        if v.fract() == 0.0 && v.abs() <= i32::MAX as f64 {
            Self::from_code(v as i32)
        } else {
            None
        }
    }

    /// The tunable gains of [`SmcParams`] this controller reads, by FMU parameter group (`k1` stands
    /// for `k1_1..3`). I* and the gain units are read by every controller; the baselines' own gains
    /// are fixed at their tuned values.
    pub fn gains_read(self) -> &'static [&'static str] {
        match self {
            ControllerKind::UsdeSmc => &["a", "b", "k1", "k2", "k3", "mu", "k"],
            ControllerKind::NnSmc => &["a", "b", "k1", "k2", "k3", "mu"],
            ControllerKind::Indi => &["k"],
            ControllerKind::CntsmcSmo | ControllerKind::CntsmcSto | ControllerKind::CascadePid => &[],
        }
    }

    /// Short name used in reports and results.json.
    pub fn name(self) -> &'static str {
        match self {
            ControllerKind::UsdeSmc => "usde-smc",
            ControllerKind::CntsmcSmo => "cntsmc-smo",
            ControllerKind::CntsmcSto => "cntsmc-sto",
            ControllerKind::NnSmc => "nn-smc",
            ControllerKind::CascadePid => "cascade-pid",
            ControllerKind::Indi => "indi",
        }
    }
}

/// One of the controllers, with its states.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Controller {
    UsdeSmc(UsdeSmc),
    Cntsmc(Cntsmc),
    NnSmc(NnSmc),
    CascadePid(CascadePid),
    Indi(Indi),
}

impl Controller {
    /// Builds controller `kind` with its default (tuned) gains; `smc` supplies I*, the unit convention
    /// and, for the paper's scheme and the NN variant, Table 1's gains. `initial` is the first measurement.
    pub fn new(
        kind: ControllerKind,
        smc: SmcParams,
        initial: &AttitudeState,
    ) -> Result<(Self, Vec<ParamWarning>), ParamError> {
        let nominal = smc.inertia_nominal;
        Ok(match kind {
            ControllerKind::UsdeSmc => {
                let (c, w) = UsdeSmc::new(smc, initial)?;
                (Controller::UsdeSmc(c), w)
            }
            ControllerKind::CntsmcSmo | ControllerKind::CntsmcSto => {
                let observer = if kind == ControllerKind::CntsmcSmo {
                    Observer::sliding_mode()
                } else {
                    Observer::super_twisting()
                };
                let c = Cntsmc::new(CntsmcParams::tuned(nominal, observer), initial)?;
                (Controller::Cntsmc(c), vec![])
            }
            ControllerKind::NnSmc => {
                let (c, w) = NnSmc::new(smc, RbfParams::paper_like())?;
                (Controller::NnSmc(c), w)
            }
            ControllerKind::CascadePid => (
                Controller::CascadePid(CascadePid::new(CascadePidParams::tuned(nominal))?),
                vec![],
            ),
            ControllerKind::Indi => (
                Controller::Indi(Indi::new(IndiParams::tuned(nominal, smc.k), initial)?),
                vec![],
            ),
        })
    }

    /// Evaluates the control law at this sample (pure).
    pub fn output(&self, meas: &AttitudeState, cmd: &Command) -> Result<ControlOutput, ControlError> {
        match self {
            Controller::UsdeSmc(c) => c.output(meas, cmd),
            Controller::Cntsmc(c) => c.output(meas, cmd),
            Controller::NnSmc(c) => c.output(meas, cmd),
            Controller::CascadePid(c) => c.output(meas, cmd),
            Controller::Indi(c) => c.output(meas, cmd),
        }
    }

    /// Advances the internal states over one sample of length `h` with what `output` returned.
    pub fn advance(&mut self, meas: &AttitudeState, out: &ControlOutput, h: f64) -> Result<(), ParamError> {
        match self {
            Controller::UsdeSmc(c) => c.advance(out, h),
            Controller::Cntsmc(c) => c.advance(out, h),
            Controller::NnSmc(c) => c.advance(out, h),
            Controller::CascadePid(c) => c.advance(meas, out, h),
            Controller::Indi(c) => c.advance(meas, out, h),
        }
    }

    /// Checks a controller restored from outside (a decoded FMU state) against `expected`, the one
    /// [`Controller::new`] builds from the FMU's parameters: same kind, same parameters and derived
    /// structure, finite internal states of the implied sizes. `Err` names the field.
    pub fn check_restored(&self, expected: &Controller) -> Result<(), String> {
        match (self, expected) {
            (Controller::UsdeSmc(c), Controller::UsdeSmc(e)) => c.check_restored(e),
            (Controller::Cntsmc(c), Controller::Cntsmc(e)) => c.check_restored(e),
            (Controller::NnSmc(c), Controller::NnSmc(e)) => c.check_restored(e),
            (Controller::CascadePid(c), Controller::CascadePid(e)) => c.check_restored(e),
            (Controller::Indi(c), Controller::Indi(e)) => c.check_restored(e),
            _ => Err("the controller kind does not match the 'controller' parameter".into()),
        }
    }

    /// Switches to the gains of `smc` mid-run (a tuning between two samples), keeping every internal
    /// state: the reaching law, k3, mu and k act from the next `output`/`advance` on, a changed k from
    /// the next filter update (the USDE's memoised e^(−h/k) is recomputed). I* and the gain units
    /// are structural and stay as the controller was built; controllers that read none of these
    /// gains ([`ControllerKind::gains_read`]) are left unchanged. On `Err` nothing is changed.
    pub fn retune(&mut self, smc: &SmcParams) -> Result<Vec<ParamWarning>, ParamError> {
        match self {
            Controller::UsdeSmc(c) => c.retune(smc),
            Controller::NnSmc(c) => c.retune(smc),
            Controller::Indi(c) => c.retune(smc.k).map(|()| Vec::new()),
            Controller::Cntsmc(_) | Controller::CascadePid(_) => Ok(Vec::new()),
        }
    }

    /// Re-initialises the internal states at a measurement (first communication point).
    pub fn reset(&mut self, meas: &AttitudeState) {
        match self {
            Controller::UsdeSmc(c) => c.reset(meas),
            Controller::Cntsmc(c) => c.reset(meas),
            Controller::NnSmc(c) => c.reset(),
            Controller::CascadePid(c) => c.reset(),
            Controller::Indi(c) => c.reset(meas),
        }
    }
}

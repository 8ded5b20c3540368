//! The hot path of `fmi2GetReal` / `fmi2SetReal`: one dense slot per Real value reference with the
//! accessors and the precomputed checks, so that a master exchanging signals every step pays a few
//! instructions per value.
//!
//! It is an accelerator, not a second set of rules: the slots are derived from the variable table by
//! the same functions the checked path in [`super::values`] uses ([`settable_phases`], the declared
//! bounds), and whenever a call is not plainly valid — an unknown value reference, one beyond
//! [`DENSE_LIMIT`], a value refused — the caller falls back to that checked path, which decides and
//! words the error. Accepting exactly the same calls is tested against it (`mod tests`).

use super::model::{Access, Causality, Variable};
use super::state::Phase;
use super::values::{settable_phases, DENSE_LIMIT};

/// What the hot path needs of one Real variable.
struct RealSlot<M: 'static> {
    get: fn(&M) -> f64,
    /// `None` for variables a master may never set (`settable == 0`).
    set: Option<fn(&mut M, f64)>,
    /// Accepted values: `lo <= x <= hi`, with the declared min/max or the finite doubles (so NaN and
    /// ±infinity fail the same comparison).
    lo: f64,
    hi: f64,
    /// [`Phase::bit`]s of the states in which a master may set it.
    settable: u16,
    parameter: bool,
}

/// The Real slots, found by value reference through a dense index (2 bytes per value reference, so
/// that sparse value references cost little memory per instance).
pub struct RealSlots<M: 'static> {
    /// `index[vr]` = position in `slots` + 1 (0: no Real variable there).
    index: Vec<u16>,
    slots: Vec<RealSlot<M>>,
}

impl<M: 'static> RealSlots<M> {
    /// Slots for the Real variables of a (validated) table with value references below [`DENSE_LIMIT`].
    pub fn build(vars: &'static [Variable<M>]) -> Self {
        let mut index: Vec<u16> = Vec::new();
        let mut slots = Vec::new();
        for var in vars {
            let (Access::Real { get, set }, true) = (&var.access, var.value_reference < DENSE_LIMIT) else {
                continue;
            };
            let vr = var.value_reference as usize;
            if index.len() <= vr {
                index.resize(vr + 1, 0);
            }
            slots.push(RealSlot {
                get: *get,
                set: *set,
                lo: var.min.unwrap_or(f64::MIN),
                hi: var.max.unwrap_or(f64::MAX),
                settable: settable_phases(var),
                parameter: var.causality == Causality::Parameter,
            });
            index[vr] = u16::try_from(slots.len()).expect("fewer than 65535 Real variables");
        }
        RealSlots { index, slots }
    }

    #[inline]
    fn slot(&self, vr: u32) -> Option<&RealSlot<M>> {
        match self.index.get(vr as usize) {
            Some(&k) if k > 0 => self.slots.get(usize::from(k) - 1),
            _ => None,
        }
    }

    /// Whether every value reference has a slot (else: ask the checked path).
    #[inline]
    pub fn known(&self, vrs: &[u32]) -> bool {
        vrs.iter().all(|&vr| self.slot(vr).is_some())
    }

    /// Reads the values of `vrs` into `out`; `false` (nothing written) if a value reference has no slot.
    #[inline]
    pub fn read(&self, model: &M, vrs: &[u32], out: &mut [f64]) -> bool {
        if !self.known(vrs) {
            return false;
        }
        for (x, &vr) in out.iter_mut().zip(vrs) {
            if let Some(slot) = self.slot(vr) {
                *x = (slot.get)(model);
            }
        }
        true
    }

    /// Writes `values` if every one is plainly valid in `phase` (known, settable now, finite and within
    /// its bounds); returns whether a parameter was among them. `None`: nothing was written, and the
    /// checked path must decide (and explain).
    #[inline]
    pub fn write(&self, model: &mut M, phase: Phase, vrs: &[u32], values: &[f64]) -> Option<bool> {
        let bit = phase.bit();
        let accepted = |vr: u32, x: f64| {
            self.slot(vr)
                .is_some_and(|s| s.settable & bit != 0 && x >= s.lo && x <= s.hi)
        };
        if vrs.len() != values.len() || !vrs.iter().zip(values).all(|(&vr, &x)| accepted(vr, x)) {
            return None;
        }
        let mut parameter = false;
        for (&vr, &x) in vrs.iter().zip(values) {
            if let Some(RealSlot {
                set: Some(set),
                parameter: p,
                ..
            }) = self.slot(vr)
            {
                set(model, x);
                parameter |= *p;
            }
        }
        Some(parameter)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmi2::model::{Initial, Start, Variability};
    use crate::fmi2::values::{check_real, check_settable};

    type Pair = [f64; 3];

    const fn real(name: &'static str, vr: u32, causality: Causality, variability: Variability) -> Variable<Pair> {
        Variable {
            name,
            value_reference: vr,
            description: "",
            causality,
            variability,
            initial: None,
            start: None::<Start>,
            unit: None,
            min: None,
            max: None,
            access: Access::Real {
                get: |m| m[0],
                set: None,
            },
        }
    }

    static VARS: [Variable<Pair>; 4] = [
        Variable {
            access: Access::Real {
                get: |m| m[0],
                set: Some(|m, x| m[0] = x),
            },
            ..real("u", 0, Causality::Input, Variability::Continuous)
        },
        Variable {
            min: Some(0.0),
            max: Some(2.0),
            access: Access::Real {
                get: |m| m[1],
                set: Some(|m, x| m[1] = x),
            },
            ..real("fixed", 1, Causality::Parameter, Variability::Fixed)
        },
        Variable {
            access: Access::Real {
                get: |m| m[2],
                set: Some(|m, x| m[2] = x),
            },
            ..real("tunable", 7, Causality::Parameter, Variability::Tunable)
        },
        Variable {
            initial: Some(Initial::Calculated),
            ..real("y", 3, Causality::Output, Variability::Continuous)
        },
    ];

    /// What the checked path of `values.rs` says of one (vr, x) pair in `phase`.
    fn checked_accepts(vr: u32, x: f64, phase: Phase) -> bool {
        VARS.iter()
            .find(|v| v.value_reference == vr)
            .is_some_and(|v| check_settable(v, phase).is_ok() && check_real(v, x).is_ok())
    }

    #[test]
    fn accepts_exactly_what_the_checked_path_accepts() {
        let slots = RealSlots::build(&VARS);
        let xs = [
            0.0,
            1.5,
            2.0,
            2.5,
            -1e-300,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MAX,
        ];
        for phase in Phase::ALL {
            for vr in 0..9 {
                for x in xs {
                    let mut m = [9.0; 3];
                    let fast = slots.write(&mut m, phase, &[vr], &[x]).is_some();
                    assert_eq!(fast, checked_accepts(vr, x, phase), "vr {vr}, x {x}, {phase:?}");
                    if !fast {
                        assert_eq!(m, [9.0; 3], "a refused write changed the model");
                    }
                }
            }
        }
    }

    #[test]
    fn writes_all_or_nothing_and_reports_parameters() {
        let slots = RealSlots::build(&VARS);
        let mut m = [0.0; 3];
        assert_eq!(
            slots.write(&mut m, Phase::StepComplete, &[0, 7], &[4.0, 5.0]),
            Some(true)
        );
        assert_eq!(m, [4.0, 0.0, 5.0]);
        assert_eq!(slots.write(&mut m, Phase::StepComplete, &[0], &[6.0]), Some(false));
        assert_eq!(
            slots.write(&mut m, Phase::StepComplete, &[0, 1], &[1.0, 1.0]),
            None,
            "fixed after init"
        );
        assert_eq!(m, [6.0, 0.0, 5.0]);
        let mut out = [0.0; 2];
        assert!(slots.read(&m, &[7, 0], &mut out));
        assert_eq!(out, [5.0, 6.0]);
        assert!(!slots.read(&m, &[0, 2], &mut out), "vr 2 is not a Real variable");
        assert_eq!(out, [5.0, 6.0]);
    }
}

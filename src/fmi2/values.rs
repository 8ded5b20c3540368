//! Value references → table rows, and the rules for reading and writing values.
//!
//! Writes are all-or-nothing: every (value reference, value) pair of one `fmi2Set*` call is
//! validated first — known value reference of the right type, settable in the current state, value
//! finite and within `[min, max]` — and only then applied.

use super::model::{Access, Causality, CoSimModel, Variability, Variable};
use super::rules::{causality_name, type_name, variability_name};
use super::state::Phase;

/// The four FMI scalar types as they appear in the `fmi2Get*`/`fmi2Set*` names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    String,
}

impl VarType {
    /// The type name used in messages.
    pub const fn name(self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
            VarType::String => "String",
        }
    }

    fn of<M>(access: &Access<M>) -> VarType {
        match access {
            Access::Real { .. } => VarType::Real,
            Access::Integer { .. } => VarType::Integer,
            Access::Boolean { .. } => VarType::Boolean,
        }
    }
}

/// (type, value reference) → row index lookup, built once per instance.
///
/// Value references below [`DENSE_LIMIT`] are found by direct indexing (the hot path: every
/// `fmi2Get*`/`fmi2Set*` resolves each of its value references); larger ones by binary search.
pub struct VarIndex {
    entries: Vec<(VarType, u32, usize)>,
    /// `dense[type][vr]` = row + 1 (0: no such variable).
    dense: [Vec<u32>; 4],
}

/// Value references up to this bound get a direct-indexed slot.
pub const DENSE_LIMIT: u32 = 4096;

fn type_order(t: VarType) -> u8 {
    t as u8
}

impl VarIndex {
    /// Indexes a (validated) variable table.
    pub fn build<M>(vars: &[Variable<M>]) -> VarIndex {
        let mut entries: Vec<_> = vars
            .iter()
            .enumerate()
            .map(|(i, v)| (VarType::of(&v.access), v.value_reference, i))
            .collect();
        entries.sort_by_key(|(t, vr, _)| (type_order(*t), *vr));
        let mut dense: [Vec<u32>; 4] = Default::default();
        for &(t, vr, i) in &entries {
            if vr < DENSE_LIMIT {
                let slots = &mut dense[type_order(t) as usize];
                if slots.len() <= vr as usize {
                    slots.resize(vr as usize + 1, 0);
                }
                slots[vr as usize] = i as u32 + 1;
            }
        }
        VarIndex { entries, dense }
    }

    /// The row of the `ty` variable with value reference `vr`.
    pub fn find(&self, ty: VarType, vr: u32) -> Option<usize> {
        if vr < DENSE_LIMIT {
            return match self.dense[type_order(ty) as usize].get(vr as usize) {
                Some(&slot) if slot > 0 => Some(slot as usize - 1),
                _ => None,
            };
        }
        self.entries
            .binary_search_by_key(&(type_order(ty), vr), |(t, v, _)| (type_order(*t), *v))
            .ok()
            .map(|i| self.entries[i].2)
    }

    /// The rows of other types using `vr` (to explain a type mismatch).
    fn others(&self, ty: VarType, vr: u32) -> impl Iterator<Item = usize> + '_ {
        self.entries
            .iter()
            .filter(move |(t, v, _)| *t != ty && *v == vr)
            .map(|(_, _, i)| *i)
    }
}

/// Resolves `vr` as a `ty` variable, or explains why it is not one.
pub fn resolve<M: CoSimModel>(index: &VarIndex, ty: VarType, vr: u32) -> Result<&'static Variable<M>, String> {
    let vars = M::variables();
    if let Some(i) = index.find(ty, vr) {
        return Ok(&vars[i]);
    }
    let others: Vec<String> = index
        .others(ty, vr)
        .map(|i| format!("{} variable '{}'", type_name(&vars[i].access), vars[i].name))
        .collect();
    let none = if ty == VarType::String {
        " (this FMU has no String variables)"
    } else {
        ""
    };
    Err(if others.is_empty() {
        format!("unknown {} value reference {vr}{none}", ty.name())
    } else {
        format!(
            "value reference {vr} is not {} {} variable: it is the {}{none}",
            if ty == VarType::Integer { "an" } else { "a" },
            ty.name(),
            others.join(" and the ")
        )
    })
}

/// Whether `var` may be set in `phase` (spec 4.2.4 and the causality/variability of `var`):
/// fixed parameters before `fmi2ExitInitializationMode` only; tunable parameters and inputs also
/// in `StepComplete`.
pub fn check_settable<M>(var: &Variable<M>, phase: Phase) -> Result<(), String> {
    let what = || {
        format!(
            "variable '{}' (causality {}, variability {})",
            var.name,
            causality_name(var.causality),
            variability_name(var.variability)
        )
    };
    let settable_kind = matches!(var.causality, Causality::Parameter | Causality::Input);
    if !settable_kind || !super::rules::has_setter(&var.access) {
        return Err(format!("{} cannot be set by a master", what()));
    }
    let ok = match phase {
        Phase::Instantiated | Phase::InitializationMode => true,
        Phase::StepComplete => var.causality == Causality::Input || var.variability == Variability::Tunable,
        _ => false,
    };
    if ok {
        Ok(())
    } else {
        Err(format!(
            "{} cannot be set in state {phase:?} (fixed parameters only before fmi2ExitInitializationMode)",
            what()
        ))
    }
}

/// Checks a Real value against finiteness and the variable's bounds.
pub fn check_real<M>(var: &Variable<M>, x: f64) -> Result<(), String> {
    if !x.is_finite() {
        return Err(format!("'{}' = {x} rejected: value is not finite", var.name));
    }
    if let Some(min) = var.min.filter(|m| x < *m) {
        return Err(format!("'{}' = {x} rejected: below min {min}", var.name));
    }
    if let Some(max) = var.max.filter(|m| x > *m) {
        return Err(format!("'{}' = {x} rejected: above max {max}", var.name));
    }
    Ok(())
}

/// Writes `values` into `model` atomically: every pair is checked with `setter` (which returns the
/// table's setter and the converted value) before any is applied. Errors name every offending pair.
#[allow(clippy::too_many_arguments)]
pub fn set_all<M: CoSimModel, T: Copy + std::fmt::Debug, S>(
    model: &mut M,
    index: &VarIndex,
    phase: Phase,
    ty: VarType,
    vrs: &[u32],
    values: &[T],
    setter: impl Fn(&'static Variable<M>, T) -> Result<(fn(&mut M, S), S), String>,
) -> Result<(), String> {
    let mut plan = Vec::with_capacity(vrs.len());
    let mut errors = Vec::new();
    for (k, (&vr, &value)) in vrs.iter().zip(values).enumerate() {
        let checked = resolve::<M>(index, ty, vr).and_then(|var| {
            check_settable(var, phase)?;
            setter(var, value)
        });
        match checked {
            Ok(step) => plan.push(step),
            Err(e) => errors.push(format!("vr[{k}] = {vr}, value {value:?}: {e}")),
        }
    }
    if !errors.is_empty() {
        return Err(format!(
            "{} of {} values rejected, none applied: {}",
            errors.len(),
            vrs.len(),
            errors.join("; ")
        ));
    }
    for (set, value) in plan {
        set(model, value);
    }
    Ok(())
}

/// Reads the `ty` values of `vrs` into `out` (all resolved before any is written).
pub fn get_all<M: CoSimModel, T>(
    model: &M,
    index: &VarIndex,
    ty: VarType,
    vrs: &[u32],
    out: &mut [T],
    getter: impl Fn(&'static Variable<M>, &M) -> Option<T>,
) -> Result<(), String> {
    let mut read = Vec::with_capacity(vrs.len());
    let mut errors = Vec::new();
    for (k, &vr) in vrs.iter().enumerate() {
        match resolve::<M>(index, ty, vr) {
            Ok(var) => match getter(var, model) {
                Some(v) => read.push(v),
                None => errors.push(format!("vr[{k}] = {vr}: internal type mismatch")),
            },
            Err(e) => errors.push(format!("vr[{k}] = {vr}: {e}")),
        }
    }
    if !errors.is_empty() {
        return Err(errors.join("; "));
    }
    for (slot, v) in out.iter_mut().zip(read) {
        *slot = v;
    }
    Ok(())
}

/// The Real outputs of `model` that are not finite, as "name = value" strings.
pub fn non_finite_outputs<M: CoSimModel>(model: &M) -> Vec<String> {
    M::variables()
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .filter_map(|v| match v.access {
            Access::Real { get, .. } => {
                let x = get(model);
                (!x.is_finite()).then(|| format!("'{}' = {x}", v.name))
            }
            _ => None,
        })
        .collect()
}

#[cfg(test)]
mod index_tests {
    use super::*;
    use crate::fmi2::model::{Initial, Start};

    fn real(name: &'static str, vr: u32) -> Variable<f64> {
        Variable {
            name,
            value_reference: vr,
            description: "",
            causality: Causality::Output,
            variability: Variability::Continuous,
            initial: Some(Initial::Calculated),
            start: None::<Start>,
            unit: None,
            min: None,
            max: None,
            access: Access::Real { get: |m| *m, set: None },
        }
    }

    #[test]
    fn dense_and_sparse_value_references_resolve_to_their_rows() {
        let mut int = real("n", 3);
        int.access = Access::Integer { get: |_| 0, set: None };
        let vars = [real("a", 0), real("b", 7), real("far", DENSE_LIMIT + 5), int];
        let index = VarIndex::build(&vars);
        assert_eq!(index.find(VarType::Real, 0), Some(0));
        assert_eq!(index.find(VarType::Real, 7), Some(1));
        assert_eq!(index.find(VarType::Real, DENSE_LIMIT + 5), Some(2));
        assert_eq!(index.find(VarType::Integer, 3), Some(3));
        assert_eq!(index.find(VarType::Real, 3), None, "same vr, other type");
        assert_eq!(index.find(VarType::Real, 1), None);
        assert_eq!(index.find(VarType::Real, 9999), None);
        assert_eq!(index.find(VarType::Boolean, 0), None);
    }
}

//! Value references → table rows, and the rules for reading and writing values.
//!
//! Writes are all-or-nothing: every (value reference, value) pair of one `fmi2Set*` call is
//! validated first — known value reference of the right type, settable in the current state, value
//! finite and within `[min, max]` — and only then applied.

use super::model::{Access, Causality, CoSimModel, Variability, Variable, MAX_STRING_LEN};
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
            Access::String { .. } => VarType::String,
        }
    }
}

/// (type, value reference) → row index lookup, built once per instance from the (validated) table.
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
    #[inline]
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

    /// Whether every value reference in `vrs` names a `ty` variable.
    #[inline]
    pub fn all_known(&self, ty: VarType, vrs: &[u32]) -> bool {
        vrs.iter().all(|&vr| self.find(ty, vr).is_some())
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
#[inline]
pub fn resolve<M: CoSimModel>(index: &VarIndex, ty: VarType, vr: u32) -> Result<&'static Variable<M>, String> {
    match index.find(ty, vr) {
        Some(i) => Ok(&M::variables()[i]),
        None => Err(unresolved::<M>(index, ty, vr)),
    }
}

/// Why `vr` is not a `ty` variable: unknown, or a variable of another type.
#[cold]
fn unresolved<M: CoSimModel>(index: &VarIndex, ty: VarType, vr: u32) -> String {
    let vars = M::variables();
    let others: Vec<String> = index
        .others(ty, vr)
        .map(|i| format!("{} variable '{}'", type_name(&vars[i].access), vars[i].name))
        .collect();
    let none = if ty == VarType::String && !vars.iter().any(|v| matches!(v.access, Access::String { .. })) {
        " (this FMU has no String variables)"
    } else {
        ""
    };
    if others.is_empty() {
        format!("unknown {} value reference {vr}{none}", ty.name())
    } else {
        format!(
            "value reference {vr} is not {} {} variable: it is the {}{none}",
            if ty == VarType::Integer { "an" } else { "a" },
            ty.name(),
            others.join(" and the ")
        )
    }
}

/// The states in which a master may set `var`, as a mask of [`Phase::bit`]s (spec 4.2.4 and the
/// causality/variability of `var`): inputs and parameters with a setter before
/// `fmi2ExitInitializationMode`; inputs and tunable parameters also in `StepComplete`.
pub fn settable_phases<M>(var: &Variable<M>) -> u16 {
    let settable_kind = matches!(var.causality, Causality::Parameter | Causality::Input);
    if !settable_kind || !super::rules::has_setter(&var.access) {
        return 0;
    }
    let before_init = Phase::Instantiated.bit() | Phase::InitializationMode.bit();
    if var.causality == Causality::Input || var.variability == Variability::Tunable {
        before_init | Phase::StepComplete.bit()
    } else {
        before_init
    }
}

/// Whether `var` may be set in `phase` ([`settable_phases`]), with the reason when it may not.
pub fn check_settable<M>(var: &Variable<M>, phase: Phase) -> Result<(), String> {
    if settable_phases(var) & phase.bit() != 0 {
        return Ok(());
    }
    let what = format!(
        "variable '{}' (causality {}, variability {})",
        var.name,
        causality_name(var.causality),
        variability_name(var.variability)
    );
    if settable_phases(var) == 0 {
        Err(format!("{what} cannot be set by a master"))
    } else {
        Err(format!(
            "{what} cannot be set in state {phase:?} (fixed parameters only before fmi2ExitInitializationMode)"
        ))
    }
}

/// Why a setter refused a value; turned into a message (naming the variable and the value) only
/// when a call fails, so that accepting values allocates nothing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Rejection {
    NotFinite,
    BelowMin(f64),
    AboveMax(f64),
    /// The accessor's type differs from the index (a runtime bug, never a master's).
    WrongType,
}

impl Rejection {
    /// The message for `var` set to `x`.
    #[cold]
    pub fn message<M>(self, var: &Variable<M>, x: impl std::fmt::Display) -> String {
        let name = var.name;
        match self {
            Rejection::NotFinite => format!("'{name}' = {x} rejected: value is not finite"),
            Rejection::BelowMin(min) => format!("'{name}' = {x} rejected: below min {min}"),
            Rejection::AboveMax(max) => format!("'{name}' = {x} rejected: above max {max}"),
            Rejection::WrongType => "internal error: accessor type differs from the index".to_owned(),
        }
    }
}

/// Checks a Real value against finiteness and the variable's bounds.
#[inline]
pub fn check_real<M>(var: &Variable<M>, x: f64) -> Result<(), Rejection> {
    if !x.is_finite() {
        return Err(Rejection::NotFinite);
    }
    match (var.min, var.max) {
        (Some(min), _) if x < min => Err(Rejection::BelowMin(min)),
        (_, Some(max)) if x > max => Err(Rejection::AboveMax(max)),
        _ => Ok(()),
    }
}

/// A table setter with the value converted for it, or why the value is refused.
pub type Checked<M, S> = Result<(fn(&mut M, S), S), Rejection>;

/// Writes `values` into `model` atomically: every pair is checked — known value reference, settable
/// in `phase`, and `setter` (which returns the table's setter and the converted value) — before any
/// is applied. Errors name every offending pair. Returns whether a parameter was among the values.
/// Allocates nothing unless a value is rejected.
#[allow(clippy::too_many_arguments)]
pub fn set_all<M: CoSimModel, T: Copy + std::fmt::Debug + std::fmt::Display, S>(
    model: &mut M,
    index: &VarIndex,
    phase: Phase,
    ty: VarType,
    vrs: &[u32],
    values: &[T],
    setter: impl Fn(&'static Variable<M>, T) -> Checked<M, S>,
) -> Result<bool, String> {
    let vars = M::variables();
    let accepted = |vr: u32, value: T| {
        let row = index.find(ty, vr)?;
        let var = &vars[row];
        let ok = settable_phases(var) & phase.bit() != 0 && setter(var, value).is_ok();
        ok.then_some(row)
    };
    if !vrs
        .iter()
        .zip(values)
        .all(|(&vr, &value)| accepted(vr, value).is_some())
    {
        return Err(rejected(index, phase, ty, vrs, values, &setter));
    }
    let mut parameter = false;
    for (&vr, &value) in vrs.iter().zip(values) {
        let var = &vars[index.find(ty, vr).expect("checked above")];
        let (set, converted) = setter(var, value).expect("checked above");
        set(model, converted);
        parameter |= var.causality == Causality::Parameter;
    }
    Ok(parameter)
}

/// At most this many problems are spelled out in one message; the rest are counted, so that a call
/// with millions of bad value references still builds a message of bounded size.
pub const MAX_LISTED: usize = 8;

/// How many `items` there are, and the first [`MAX_LISTED`] joined with "; " (plus "; … and N more").
#[cold]
pub fn list_bounded(items: impl Iterator<Item = String>) -> (usize, String) {
    let mut shown = Vec::new();
    let mut count = 0;
    for item in items {
        if count < MAX_LISTED {
            shown.push(item);
        }
        count += 1;
    }
    let mut text = shown.join("; ");
    if count > MAX_LISTED {
        text.push_str(&format!("; ... and {} more", count - MAX_LISTED));
    }
    (count, text)
}

/// `Err` naming the variables of `model` that no accepted `fmi2Set*` and no successful update can
/// leave behind — Reals not finite or outside their declared bounds, Strings longer than
/// [`MAX_STRING_LEN`] — checked on a model value decoded from outside (`fmi2DeSerializeFMUstate`).
/// Outputs are checked only if `outputs` (they are current and would be handed out as they are).
pub fn check_values<M: CoSimModel>(model: &M, outputs: bool) -> Result<(), String> {
    let checked = |var: &&Variable<M>| outputs || var.causality != Causality::Output;
    let (count, text) = list_bounded(
        M::variables()
            .iter()
            .filter(checked)
            .filter_map(|var| match var.access {
                Access::Real { get, .. } => {
                    let x = get(model);
                    check_real(var, x).err().map(|r| r.message(var, x))
                }
                Access::String { get, .. } => {
                    let n = get(model).len();
                    (n > MAX_STRING_LEN).then(|| format!("'{}' has {n} bytes, more than {MAX_STRING_LEN}", var.name))
                }
                _ => None,
            }),
    );
    if count == 0 {
        Ok(())
    } else {
        Err(text)
    }
}

/// The message of a rejected `fmi2Set*`: the offending (value reference, value) pairs and why.
#[cold]
fn rejected<M: CoSimModel, T: Copy + std::fmt::Debug + std::fmt::Display, S>(
    index: &VarIndex,
    phase: Phase,
    ty: VarType,
    vrs: &[u32],
    values: &[T],
    setter: &impl Fn(&'static Variable<M>, T) -> Checked<M, S>,
) -> String {
    let (count, text) = list_bounded(vrs.iter().zip(values).enumerate().filter_map(|(k, (&vr, &value))| {
        let checked = resolve::<M>(index, ty, vr).and_then(|var| {
            check_settable(var, phase)?;
            setter(var, value).map(|_| ()).map_err(|r| r.message(var, value))
        });
        checked.err().map(|e| format!("vr[{k}] = {vr}, value {value:?}: {e}"))
    }));
    format!("{count} of {} values rejected, none applied: {text}", vrs.len())
}

/// `Err` naming every value reference of `vrs` that is not a `ty` variable, and why.
#[inline]
pub fn check_known<M: CoSimModel>(index: &VarIndex, ty: VarType, vrs: &[u32]) -> Result<(), String> {
    if index.all_known(ty, vrs) {
        return Ok(());
    }
    let (_, text) = list_bounded(vrs.iter().enumerate().filter_map(|(k, &vr)| {
        resolve::<M>(index, ty, vr)
            .err()
            .map(|e| format!("vr[{k}] = {vr}: {e}"))
    }));
    Err(text)
}

/// Reads the `ty` values of `vrs` into `out`. Call [`check_known`] first (before computing anything):
/// then this cannot fail, and `out` is written only when every value reference is known.
pub fn get_all<M: CoSimModel, T>(
    model: &M,
    index: &VarIndex,
    ty: VarType,
    vrs: &[u32],
    out: &mut [T],
    getter: impl Fn(&'static Variable<M>, &M) -> Option<T>,
) -> Result<(), String> {
    let vars = M::variables();
    for (slot, &vr) in out.iter_mut().zip(vrs) {
        let var = &vars[index
            .find(ty, vr)
            .ok_or_else(|| format!("unknown {} value reference {vr}", ty.name()))?];
        // The index is built from the accessors' types, so the getter always matches.
        *slot = getter(var, model).ok_or_else(|| format!("'{}': internal type mismatch", var.name))?;
    }
    Ok(())
}

/// The Real outputs of `model` that are not finite, as "name = value" strings (for the message).
#[cold]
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

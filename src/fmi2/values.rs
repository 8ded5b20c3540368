//! The one place a value is checked and applied: the value table of a model type, built once from its
//! (validated) variable table and shared by every instance ([`table`]).
//!
//! Every `fmi2Get*`/`fmi2Set*` resolves its value references through [`Table::find`] (a direct index
//! for value references below [`DENSE_LIMIT`], a binary search above) and checks each value against
//! the precomputed [`Slot`] of its variable: settable in the current state (one mask test), and for
//! Reals finite and within `[min, max]` (two compares). Only when a call is rejected are the reasons
//! worded, by the `#[cold]` functions at the end of this file.
//!
//! Writes are all-or-nothing: every (value reference, value) pair of one call is validated first and
//! only then applied.

use std::any::{Any, TypeId};
use std::fmt::{Debug, Display};
use std::sync::Mutex;

use super::contract::{Access, Causality, CoSimModel, Variability, Variable, MAX_STRING_LEN};
use super::rules::{causality_name, has_setter, type_name, variability_name};
use super::state::Phase;
use super::validate::validate_model;

/// The four FMI scalar types as they appear in the `fmi2Get*`/`fmi2Set*` names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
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

    /// The type of a table row.
    pub const fn of<M>(access: &Access<M>) -> VarType {
        match access {
            Access::Real { .. } => VarType::Real,
            Access::Integer { .. } => VarType::Integer,
            Access::Boolean { .. } => VarType::Boolean,
            Access::String { .. } => VarType::String,
        }
    }
}

/// Value references below this bound are found by direct indexing; larger ones by binary search.
pub const DENSE_LIMIT: u32 = 4096;

/// Everything a get or set of one variable needs, precomputed from its row: one dense-index entry.
pub struct Slot<M: 'static> {
    /// The accessors (copied from the row, so that a value costs no further indirection).
    pub access: Access<M>,
    /// Accepted Real values: `lo <= x <= hi`, the declared bounds or the finite doubles, so that NaN
    /// and ±infinity fail the same two compares.
    lo: f64,
    hi: f64,
    /// [`Phase::bit`]s of the states in which a master may set it (0: never).
    settable: u16,
    /// A parameter (setting it makes the outputs stale and, while running, is tuning).
    parameter: bool,
    /// Its row in the variable table (for messages).
    row: u16,
}

/// The value table of one model type: a slot per variable, found by (type, value reference).
pub struct Table<M: 'static> {
    vars: &'static [Variable<M>],
    /// `dense[type][vr]`: the slot of value reference `vr < DENSE_LIMIT` (`None`: no such variable).
    dense: [Vec<Option<Slot<M>>>; 4],
    /// (type, vr, slot) of the value references from [`DENSE_LIMIT`] on, sorted.
    sparse: Vec<(VarType, u32, Slot<M>)>,
    /// The getters of the Real outputs (checked for finiteness after every update).
    real_outputs: Vec<fn(&M) -> f64>,
}

/// The states in which a master may set `var`, as a mask of [`Phase::bit`]s (spec 4.2.4 and the
/// causality/variability of `var`): inputs and parameters with a setter before
/// `fmi2ExitInitializationMode`; inputs and tunable parameters also in `StepComplete`.
pub fn settable_phases<M>(var: &Variable<M>) -> u16 {
    let settable_kind = matches!(var.causality, Causality::Parameter | Causality::Input);
    if !settable_kind || !has_setter(&var.access) {
        return 0;
    }
    let before_init = Phase::Instantiated.bit() | Phase::InitializationMode.bit();
    if var.causality == Causality::Input || var.variability == Variability::Tunable {
        before_init | Phase::StepComplete.bit()
    } else {
        before_init
    }
}

impl<M: 'static> Table<M> {
    /// Indexes a (validated) variable table.
    pub fn build(vars: &'static [Variable<M>]) -> Table<M> {
        let mut dense: [Vec<Option<Slot<M>>>; 4] = Default::default();
        let mut sparse = Vec::new();
        for (row, v) in vars.iter().enumerate() {
            let (ty, vr) = (VarType::of(&v.access), v.value_reference);
            let slot = Slot {
                access: v.access,
                lo: v.min.unwrap_or(f64::MIN),
                hi: v.max.unwrap_or(f64::MAX),
                settable: settable_phases(v),
                parameter: v.causality == Causality::Parameter,
                row: u16::try_from(row).expect("fewer than 65536 variables"),
            };
            if vr < DENSE_LIMIT {
                let index = &mut dense[ty as usize];
                if index.len() <= vr as usize {
                    index.resize_with(vr as usize + 1, || None);
                }
                index[vr as usize] = Some(slot);
            } else {
                sparse.push((ty, vr, slot));
            }
        }
        sparse.sort_unstable_by_key(|&(ty, vr, _)| (ty, vr));
        let real_outputs = vars
            .iter()
            .filter(|v| v.causality == Causality::Output)
            .filter_map(|v| match v.access {
                Access::Real { get, .. } => Some(get),
                _ => None,
            })
            .collect();
        Table {
            vars,
            dense,
            sparse,
            real_outputs,
        }
    }

    /// The slot of the `ty` variable with value reference `vr`: one bounds check and one load for
    /// value references below [`DENSE_LIMIT`].
    #[inline]
    pub fn find(&self, ty: VarType, vr: u32) -> Option<&Slot<M>> {
        match self.dense[ty as usize].get(vr as usize) {
            Some(slot) => slot.as_ref(),
            None => self.find_sparse(ty, vr),
        }
    }

    /// [`Table::find`] beyond the dense index: a binary search.
    #[inline(never)]
    fn find_sparse(&self, ty: VarType, vr: u32) -> Option<&Slot<M>> {
        let k = self.sparse.binary_search_by_key(&(ty, vr), |&(t, v, _)| (t, v)).ok()?;
        Some(&self.sparse[k].2)
    }

    /// The variable table row of `slot`.
    pub fn var(&self, slot: &Slot<M>) -> &'static Variable<M> {
        &self.vars[usize::from(slot.row)]
    }

    /// Whether every Real output of `model` is finite.
    #[inline]
    pub fn outputs_finite(&self, model: &M) -> bool {
        self.real_outputs.iter().all(|get| get(model).is_finite())
    }

    /// `Err` naming every value reference of `vrs` that is not a `ty` variable, and why. Nothing is
    /// computed or written by it, so gets report bad value references before anything happens.
    #[inline]
    pub fn check_known(&self, ty: VarType, vrs: &[u32]) -> Result<(), String> {
        if vrs.iter().all(|&vr| self.find(ty, vr).is_some()) {
            return Ok(());
        }
        Err(self.unknown(ty, vrs))
    }

    /// Reads the values of `vrs` into `out`. Call [`Table::check_known`] first: unknown value
    /// references are skipped here.
    #[inline]
    pub fn get<K: Kind>(&self, model: &M, vrs: &[u32], out: &mut [K::C]) {
        for (slot, &vr) in out.iter_mut().zip(vrs) {
            if let Some(var) = self.find(K::TYPE, vr) {
                *slot = K::get(&var.access, model);
            }
        }
    }

    /// Checks a set of `values` in `phase`: every value reference known, its variable settable now,
    /// and the value accepted ([`Kind::check`]) — a few compares per value, nothing allocated.
    /// `Ok` says whether a parameter is among them; `Err` names every offending pair. Sets are
    /// all-or-nothing: a master's call applies ([`Table::apply`]) only what passed this check.
    #[inline]
    pub fn check<K: Kind>(&self, phase: Phase, vrs: &[u32], values: &[K::C]) -> Result<bool, String> {
        let bit = phase.bit();
        let mut parameter = false;
        let accepted = vrs.iter().zip(values).all(|(&vr, &x)| match self.find(K::TYPE, vr) {
            Some(slot) if slot.settable & bit != 0 && K::accepts(slot, x) => {
                parameter |= slot.parameter;
                true
            }
            _ => false,
        });
        if !accepted {
            return Err(self.rejected::<K>(phase, vrs, values));
        }
        Ok(parameter)
    }

    /// Writes `values`, which passed [`Table::check`], into `model`.
    #[inline]
    pub fn apply<K: Kind>(&self, model: &mut M, vrs: &[u32], values: &[K::C]) {
        for (&vr, &x) in vrs.iter().zip(values) {
            if let Some(slot) = self.find(K::TYPE, vr) {
                K::set(&slot.access, model, x);
            }
        }
    }

    /// Resolves `vr` as a `ty` variable settable in `phase`, or explains why it is not one
    /// (the String setter's first check, per value).
    pub fn settable(&self, ty: VarType, vr: u32, phase: Phase) -> Result<&'static Variable<M>, String> {
        let slot = self.find(ty, vr).ok_or_else(|| self.unresolved(ty, vr))?;
        if slot.settable & phase.bit() != 0 {
            return Ok(self.var(slot));
        }
        Err(self.not_settable(slot, phase))
    }

    /// Why `vr` is not a `ty` variable: unknown, or a variable of another type.
    #[cold]
    fn unresolved(&self, ty: VarType, vr: u32) -> String {
        let mut others: Vec<&Variable<M>> = self
            .vars
            .iter()
            .filter(|v| VarType::of(&v.access) != ty && v.value_reference == vr)
            .collect();
        others.sort_by_key(|v| VarType::of(&v.access));
        let others: Vec<String> = others
            .iter()
            .map(|var| format!("{} variable '{}'", type_name(&var.access), var.name))
            .collect();
        let has_strings = self.vars.iter().any(|v| VarType::of(&v.access) == VarType::String);
        let none = if ty == VarType::String && !has_strings {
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

    /// Why the variable of `row` cannot be set in `phase`.
    #[cold]
    fn not_settable(&self, slot: &Slot<M>, phase: Phase) -> String {
        let var = self.var(slot);
        let what = format!(
            "variable '{}' (causality {}, variability {})",
            var.name,
            causality_name(var.causality),
            variability_name(var.variability)
        );
        if slot.settable == 0 {
            format!("{what} cannot be set by a master")
        } else {
            format!("{what} cannot be set in state {phase:?} (fixed parameters only before fmi2ExitInitializationMode)")
        }
    }

    /// The message of a get with unknown value references.
    #[cold]
    fn unknown(&self, ty: VarType, vrs: &[u32]) -> String {
        let problems = vrs.iter().enumerate().filter(|&(_, &vr)| self.find(ty, vr).is_none());
        let (_, text) = list_bounded(problems.map(|(k, &vr)| format!("vr[{k}] = {vr}: {}", self.unresolved(ty, vr))));
        text
    }

    /// The message of a rejected set: the offending (value reference, value) pairs and why.
    #[cold]
    fn rejected<K: Kind>(&self, phase: Phase, vrs: &[u32], values: &[K::C]) -> String {
        let (count, text) = list_bounded(vrs.iter().zip(values).enumerate().filter_map(|(k, (&vr, &x))| {
            let why = match self.settable(K::TYPE, vr, phase) {
                Err(e) => e,
                Ok(var) => {
                    let slot = self.find(K::TYPE, vr)?;
                    K::check(slot, x).err()?.message(var, x)
                }
            };
            Some(format!("vr[{k}] = {vr}, value {x:?}: {why}"))
        }));
        format!("{count} of {} values rejected, none applied: {text}", vrs.len())
    }
}

/// The value table of `M`, built and validated once per process (per shared library) and shared by
/// all instances; `Err` lists the problems of an invalid table ([`validate_model`]).
pub fn table<M: CoSimModel>() -> Result<&'static Table<M>, &'static [String]> {
    type Built = &'static (dyn Any + Send + Sync);
    static TABLES: Mutex<Vec<(TypeId, Built)>> = Mutex::new(Vec::new());
    // A panic while holding the lock cannot leave the list inconsistent (one push).
    let mut tables = TABLES.lock().unwrap_or_else(|e| e.into_inner());
    let id = TypeId::of::<M>();
    let built = match tables.iter().find(|(t, _)| *t == id) {
        Some(&(_, built)) => built,
        None => {
            let built: Result<Table<M>, Vec<String>> = validate_model::<M>().map(|()| Table::build(M::variables()));
            let built: Built = Box::leak(Box::new(built));
            tables.push((id, built));
            built
        }
    };
    match built.downcast_ref::<Result<Table<M>, Vec<String>>>() {
        Some(Ok(table)) => Ok(table),
        Some(Err(errors)) => Err(errors),
        None => unreachable!("the entry of a TypeId holds that type's table"),
    }
}

/// One FMI value type as the value path sees it: the C type of its arrays, and how a value of it is
/// read, checked and written through a row's accessor (whose type the index guarantees).
pub trait Kind {
    /// The element type of the C arrays (`fmi2Real`, `fmi2Integer`, `fmi2Boolean`).
    type C: Copy + Debug + Display;
    const TYPE: VarType;
    fn get<M>(access: &Access<M>, model: &M) -> Self::C;
    fn check<M>(_slot: &Slot<M>, _x: Self::C) -> Result<(), Rejection> {
        Ok(())
    }
    /// [`Kind::check`] without the reason: the per-value test of the common, valid case.
    fn accepts<M>(slot: &Slot<M>, x: Self::C) -> bool {
        Self::check(slot, x).is_ok()
    }
    fn set<M>(access: &Access<M>, model: &mut M, x: Self::C);
}

/// `fmi2Real`: finite and within the declared bounds.
pub struct Real;
/// `fmi2Integer`.
pub struct Integer;
/// `fmi2Boolean`: any non-zero value is true; gets write `fmi2True`/`fmi2False`.
pub struct Boolean;

impl Kind for Real {
    type C = f64;
    const TYPE: VarType = VarType::Real;
    #[inline]
    fn get<M>(access: &Access<M>, model: &M) -> f64 {
        match access {
            Access::Real { get, .. } => get(model),
            _ => 0.0,
        }
    }
    #[inline]
    fn check<M>(slot: &Slot<M>, x: f64) -> Result<(), Rejection> {
        if Self::accepts(slot, x) {
            Ok(())
        } else {
            Err(Rejection::of_real(slot, x))
        }
    }
    #[inline]
    fn accepts<M>(slot: &Slot<M>, x: f64) -> bool {
        x >= slot.lo && x <= slot.hi
    }
    #[inline]
    fn set<M>(access: &Access<M>, model: &mut M, x: f64) {
        if let Access::Real { set: Some(set), .. } = access {
            set(model, x);
        }
    }
}

impl Kind for Integer {
    type C = i32;
    const TYPE: VarType = VarType::Integer;
    fn get<M>(access: &Access<M>, model: &M) -> i32 {
        match access {
            Access::Integer { get, .. } => get(model),
            _ => 0,
        }
    }
    fn set<M>(access: &Access<M>, model: &mut M, x: i32) {
        if let Access::Integer { set: Some(set), .. } = access {
            set(model, x);
        }
    }
}

impl Kind for Boolean {
    type C = i32;
    const TYPE: VarType = VarType::Boolean;
    fn get<M>(access: &Access<M>, model: &M) -> i32 {
        match access {
            Access::Boolean { get, .. } => i32::from(get(model)),
            _ => 0,
        }
    }
    fn set<M>(access: &Access<M>, model: &mut M, x: i32) {
        if let Access::Boolean { set: Some(set), .. } = access {
            set(model, x != 0);
        }
    }
}

/// Why a value was refused; turned into a message (naming the variable and the value) only when a
/// call fails, so that accepting values allocates nothing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Rejection {
    NotFinite,
    BelowMin(f64),
    AboveMax(f64),
}

impl Rejection {
    /// Why `x` fails the bounds of `slot`.
    #[cold]
    fn of_real<M>(slot: &Slot<M>, x: f64) -> Rejection {
        if !x.is_finite() {
            Rejection::NotFinite
        } else if x < slot.lo {
            Rejection::BelowMin(slot.lo)
        } else {
            Rejection::AboveMax(slot.hi)
        }
    }

    /// The message for `var` set to `x`.
    #[cold]
    pub fn message<M>(self, var: &Variable<M>, x: impl Display) -> String {
        let name = var.name;
        match self {
            Rejection::NotFinite => format!("'{name}' = {x} rejected: value is not finite"),
            Rejection::BelowMin(min) => format!("'{name}' = {x} rejected: below min {min}"),
            Rejection::AboveMax(max) => format!("'{name}' = {x} rejected: above max {max}"),
        }
    }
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
                    let (lo, hi) = (var.min.unwrap_or(f64::MIN), var.max.unwrap_or(f64::MAX));
                    let rejection = if !x.is_finite() {
                        Some(Rejection::NotFinite)
                    } else if x < lo {
                        Some(Rejection::BelowMin(lo))
                    } else if x > hi {
                        Some(Rejection::AboveMax(hi))
                    } else {
                        None
                    };
                    rejection.map(|r| r.message(var, x))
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
mod tests {
    use super::*;
    use crate::fmi2::contract::{Initial, Start};

    type Three = [f64; 3];

    const fn real(name: &'static str, vr: u32, causality: Causality, variability: Variability) -> Variable<Three> {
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

    static VARS: [Variable<Three>; 5] = [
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
        Variable {
            initial: Some(Initial::Calculated),
            access: Access::Integer { get: |_| 0, set: None },
            ..real("far", DENSE_LIMIT + 5, Causality::Output, Variability::Discrete)
        },
    ];

    #[test]
    fn dense_and_sparse_value_references_resolve_to_their_rows() {
        let t = Table::build(&VARS);
        let row = |ty, vr| t.find(ty, vr).map(|s| t.var(s).name);
        assert_eq!(row(VarType::Real, 0), Some("u"));
        assert_eq!(row(VarType::Real, 7), Some("tunable"));
        assert_eq!(row(VarType::Integer, DENSE_LIMIT + 5), Some("far"));
        assert_eq!(row(VarType::Real, DENSE_LIMIT + 5), None, "same vr, other type");
        assert_eq!(row(VarType::Real, 2), None);
        assert_eq!(row(VarType::Real, 9999), None);
        assert_eq!(row(VarType::Boolean, 0), None);
    }

    #[test]
    fn sets_are_checked_all_or_nothing_and_report_parameters() {
        let t = Table::build(&VARS);
        let mut m = [0.0; 3];
        let mut set = |phase, vrs: &[u32], values: &[f64]| {
            let parameter = t.check::<Real>(phase, vrs, values)?;
            t.apply::<Real>(&mut m, vrs, values);
            Ok::<bool, String>(parameter)
        };
        assert_eq!(set(Phase::StepComplete, &[0, 7], &[4.0, 5.0]), Ok(true));
        assert_eq!(set(Phase::StepComplete, &[0], &[6.0]), Ok(false));
        let err = set(Phase::StepComplete, &[0, 1], &[1.0, 1.0]).unwrap_err();
        assert!(err.contains("cannot be set in state StepComplete"), "{err}");
        for (x, why) in [(2.5, "above max 2"), (-1.0, "below min 0"), (f64::NAN, "not finite")] {
            let err = set(Phase::Instantiated, &[0, 1], &[1.0, x]).unwrap_err();
            assert!(err.starts_with("1 of 2 values rejected") && err.contains(why), "{err}");
        }
        let err = set(Phase::Instantiated, &[3, 2], &[1.0, 1.0]).unwrap_err();
        assert!(
            err.contains("'y'") && err.contains("cannot be set by a master"),
            "{err}"
        );
        assert!(err.contains("unknown Real value reference 2"), "{err}");
        assert_eq!(m, [6.0, 0.0, 5.0], "refused sets changed nothing");
        let mut out = [0.0; 2];
        assert!(t.check_known(VarType::Real, &[7, 0]).is_ok());
        t.get::<Real>(&m, &[7, 0], &mut out);
        assert_eq!(out, [5.0, 6.0]);
        let err = t.check_known(VarType::Real, &[0, DENSE_LIMIT + 5]).unwrap_err();
        assert!(
            err.contains("is not a Real variable: it is the Integer variable 'far'"),
            "{err}"
        );
    }
}

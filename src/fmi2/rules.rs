//! The FMI 2.0 rules about causality, variability and `initial` (spec section 2.2.7), as plain
//! functions over the enums of [`super::contract`]. Used by table validation, the XML generator and the
//! value table.

use super::contract::{Causality, Initial, Start, Variability, Variable};

/// The XML spelling of a causality.
pub const fn causality_name(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
    }
}

/// The XML spelling of a variability.
pub const fn variability_name(v: Variability) -> &'static str {
    match v {
        Variability::Constant => "constant",
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

/// The XML spelling of an `initial` value.
pub const fn initial_name(i: Initial) -> &'static str {
    match i {
        Initial::Exact => "exact",
        Initial::Approx => "approx",
        Initial::Calculated => "calculated",
    }
}

/// The `initial` values the spec allows for a (causality, variability) pair, default first.
///
/// `None`: the combination itself is illegal. `Some(&[])`: legal, but `initial` must be omitted
/// (inputs). Cases (A)–(E) of the spec table.
pub const fn allowed_initials(c: Causality, v: Variability) -> Option<&'static [Initial]> {
    use Causality as C;
    use Variability as V;
    match (c, v) {
        // (A) constants
        (C::Output | C::Local, V::Constant) => Some(&[Initial::Exact]),
        // (B) parameters
        (C::Parameter, V::Fixed | V::Tunable) => Some(&[Initial::Exact]),
        // (C) calculated parameters and parameter-like locals
        (C::CalculatedParameter | C::Local, V::Fixed | V::Tunable) => Some(&[Initial::Calculated, Initial::Approx]),
        // (D) inputs: no initial attribute
        (C::Input, V::Discrete | V::Continuous) => Some(&[]),
        // (E) outputs and locals that change over time
        (C::Output | C::Local, V::Discrete | V::Continuous) => {
            Some(&[Initial::Calculated, Initial::Exact, Initial::Approx])
        }
        _ => None,
    }
}

/// The `initial` that applies to `var` (its own, or the spec default); `None` for inputs.
pub fn effective_initial<M>(var: &Variable<M>) -> Option<Initial> {
    var.initial
        .or_else(|| allowed_initials(var.causality, var.variability).and_then(|a| a.first().copied()))
}

/// Whether the spec requires a start value for `var` (inputs, and `initial` exact or approx).
pub fn requires_start<M>(var: &Variable<M>) -> bool {
    var.causality == Causality::Input || matches!(effective_initial(var), Some(Initial::Exact | Initial::Approx))
}

/// Whether a master may ever set `var` (and so whether a String row must have a setter):
/// parameters and inputs.
pub fn is_settable<M>(var: &Variable<M>) -> bool {
    matches!(var.causality, Causality::Parameter | Causality::Input) && var.variability != Variability::Constant
}

/// The FMI type name of a start value.
pub const fn start_type_name(start: &Start) -> &'static str {
    match start {
        Start::Real(_) => "Real",
        Start::Integer(_) => "Integer",
        Start::Boolean(_) => "Boolean",
        Start::String(_) => "String",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spec_table_cases() {
        use Causality as C;
        use Variability as V;
        assert_eq!(allowed_initials(C::Parameter, V::Fixed), Some(&[Initial::Exact][..]));
        assert_eq!(allowed_initials(C::Input, V::Continuous), Some(&[][..]));
        assert_eq!(allowed_initials(C::Input, V::Fixed), None);
        assert_eq!(allowed_initials(C::Parameter, V::Constant), None);
        assert_eq!(allowed_initials(C::Output, V::Tunable), None);
        assert_eq!(
            allowed_initials(C::Output, V::Continuous).map(|a| a[0]),
            Some(Initial::Calculated)
        );
        assert_eq!(
            allowed_initials(C::CalculatedParameter, V::Fixed).map(|a| a[0]),
            Some(Initial::Calculated)
        );
    }
}

//! Short constructors for the rows of an adapter's variable table (the FMI 2.0 causality /
//! variability / initial triples used by our FMUs, spec table in section 2.2.7).

use crate::fmi2::model::{Access, Causality, Initial, Start, Unit, Variability, Variable};

/// The one place a row is assembled; the public constructors fix its FMI triple.
#[allow(clippy::too_many_arguments)]
const fn row<M>(
    name: &'static str,
    value_reference: u32,
    description: &'static str,
    (causality, variability, initial): (Causality, Variability, Option<Initial>),
    start: Option<Start>,
    unit: Option<Unit>,
    access: Access<M>,
) -> Variable<M> {
    Variable {
        name,
        value_reference,
        description,
        causality,
        variability,
        initial,
        start,
        unit,
        min: None,
        max: None,
        access,
    }
}

const PARAMETER: (Causality, Variability, Option<Initial>) =
    (Causality::Parameter, Variability::Fixed, Some(Initial::Exact));

/// A fixed Real parameter (`causality="parameter" variability="fixed" initial="exact"`).
pub const fn parameter<M>(
    name: &'static str,
    value_reference: u32,
    start: f64,
    unit: Option<Unit>,
    description: &'static str,
    get: fn(&M) -> f64,
    set: fn(&mut M, f64),
) -> Variable<M> {
    let access = Access::Real { get, set: Some(set) };
    row(
        name,
        value_reference,
        description,
        PARAMETER,
        Some(Start::Real(start)),
        unit,
        access,
    )
}

/// A fixed Integer parameter (`causality="parameter" variability="fixed" initial="exact"`).
pub const fn integer_parameter<M>(
    name: &'static str,
    value_reference: u32,
    start: i32,
    description: &'static str,
    get: fn(&M) -> i32,
    set: fn(&mut M, i32),
) -> Variable<M> {
    let access = Access::Integer { get, set: Some(set) };
    row(
        name,
        value_reference,
        description,
        PARAMETER,
        Some(Start::Integer(start)),
        None,
        access,
    )
}

/// A continuous Real input (`causality="input" variability="continuous"`, start required).
pub const fn input<M>(
    name: &'static str,
    value_reference: u32,
    start: f64,
    unit: Option<Unit>,
    description: &'static str,
    get: fn(&M) -> f64,
    set: fn(&mut M, f64),
) -> Variable<M> {
    let triple = (Causality::Input, Variability::Continuous, None);
    row(
        name,
        value_reference,
        description,
        triple,
        Some(Start::Real(start)),
        unit,
        Access::Real { get, set: Some(set) },
    )
}

/// A continuous Real output computed by the model (`causality="output" initial="calculated"`).
pub const fn output<M>(
    name: &'static str,
    value_reference: u32,
    unit: Option<Unit>,
    description: &'static str,
    get: fn(&M) -> f64,
) -> Variable<M> {
    let triple = (Causality::Output, Variability::Continuous, Some(Initial::Calculated));
    row(
        name,
        value_reference,
        description,
        triple,
        None,
        unit,
        Access::Real { get, set: None },
    )
}

/// Adds a declared (and enforced) range to a row.
pub const fn bounded<M>(mut v: Variable<M>, min: Option<f64>, max: Option<f64>) -> Variable<M> {
    v.min = min;
    v.max = max;
    v
}

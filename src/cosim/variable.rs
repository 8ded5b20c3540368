//! What the master knows of one variable of an FMU, in words FMI 2.0 and FMI 3.0 share: each
//! version's loader ([`super::fmi2`], [`super::fmi3`]) reads its model description into these.

/// The type of a scalar variable: FMI 2.0's Real / Integer / Boolean / String, FMI 3.0's Float64 /
/// Int32 / Boolean / String. Anything else (FMI 3.0's other types, arrays, enumerations) is `Other`:
/// the master neither reads nor sets it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Real,
    Integer,
    Boolean,
    String,
    Other,
}

/// A variable's causality (FMI 3.0's `structuralParameter` has no FMI 2.0 counterpart).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    StructuralParameter,
    Input,
    Output,
    Local,
    Independent,
}

/// What the master needs to know of one variable.
#[derive(Debug, Clone)]
pub struct VarInfo {
    pub value_reference: u32,
    pub kind: Kind,
    pub causality: Causality,
    /// Declared start value of a Real variable.
    pub start: Option<f64>,
    /// Position in `<ModelVariables>`, 1-based (FMI 2.0's `<ModelStructure>` names variables by it).
    pub index: usize,
}

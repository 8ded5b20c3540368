//! The contract between the generic FMI 2.0 Co-Simulation runtime and one FMU adapter.
//!
//! An adapter implements [`CoSimModel`]: a plain Rust value holding parameters, inputs, states and
//! outputs, plus one static [`Variable`] table. The table is the single source of truth: the runtime
//! drives `fmi2Get*`/`fmi2Set*` through its accessors, applies its start values on instantiation and
//! reset, and generates `modelDescription.xml` from it. Nothing here knows what the model computes.

use serde::{de::DeserializeOwned, Serialize};

/// FMI 2.0 causality of a variable (spec 2.2.7).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
}

/// FMI 2.0 variability of a variable (spec 2.2.7).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

/// FMI 2.0 `initial` attribute (spec 2.2.7). `None` in the table means "omit the attribute".
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

/// Typed accessors into the model value. `set` is `None` for variables a master may not set
/// (outputs, calculated parameters, locals).
pub enum Access<M> {
    Real {
        get: fn(&M) -> f64,
        set: Option<fn(&mut M, f64)>,
    },
    Integer {
        get: fn(&M) -> i32,
        set: Option<fn(&mut M, i32)>,
    },
    Boolean {
        get: fn(&M) -> bool,
        set: Option<fn(&mut M, bool)>,
    },
}

/// A start value, typed like the variable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Start {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

/// Units a Real variable may declare; each maps to a `<UnitDefinitions>` entry with SI base units.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Unit {
    /// time [s]
    S,
    /// angle [rad], display unit `deg`
    Rad,
    /// angular rate [rad/s], display unit `deg/s`
    RadPerS,
    /// angular acceleration [rad/s2], display unit `deg/s2`
    RadPerS2,
    /// torque [N.m]
    NewtonMetre,
    /// moment of inertia [kg.m2]
    KgM2,
    /// 1/s (e.g. the surface slope mu)
    PerS,
}

/// One row of an FMU's variable table.
pub struct Variable<M> {
    pub name: &'static str,
    pub value_reference: u32,
    pub description: &'static str,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Option<Initial>,
    /// Start value; required for inputs, parameters and `initial = exact|approx`.
    pub start: Option<Start>,
    /// Unit of a Real variable (`None` = dimensionless or not Real).
    pub unit: Option<Unit>,
    /// Minimum / maximum declared in the XML (Real only) and enforced on set.
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub access: Access<M>,
}

/// Why a model refused an operation. `Discard` and `Error` map to `fmi2Discard` / `fmi2Error`.
#[derive(Debug, Clone, PartialEq)]
pub enum ModelError {
    /// The step could not be completed, but the instance is intact (e.g. gimbal lock reached):
    /// the master may retry with a smaller step or restore an earlier state.
    Discard(String),
    /// The request is invalid (e.g. a parameter outside its valid set).
    Error(String),
}

impl std::fmt::Display for ModelError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ModelError::Discard(m) | ModelError::Error(m) => f.write_str(m),
        }
    }
}

/// What a model reports back besides success: warnings the runtime forwards to the master's logger
/// with status `fmi2Warning` (e.g. "k3_1 = 0.4 violates Theorem 3's k3_i > 0.5").
pub type Warnings = Vec<String>;

/// One FMU's model, seen by the generic runtime.
///
/// Lifecycle as driven by the runtime:
/// 1. `Default::default()` then every table start value is applied through its setter (instantiate, reset).
/// 2. Masters set parameters/inputs; `exit_initialization` validates parameters and initialises states.
/// 3. Whenever the outputs are stale — after initialisation, after a step, after setting a parameter,
///    or an input if the model has direct feedthrough — the runtime calls `update_outputs` before the
///    next `fmi2Get*` or `fmi2DoStep`, and checks that every Real output is finite.
/// 4. `check_step(t, h)` may refuse a step up front; `do_step(t, h)` advances the model over `[t, t+h)`,
///    with the outputs current when it is called.
///
/// The whole value is the FMU state: `fmi2GetFMUstate` clones it, `fmi2SerializeFMUstate` serialises it,
/// and `fmi2DeSerializeFMUstate` accepts a decoded one only after `validate_state`.
pub trait CoSimModel: Default + Clone + Serialize + DeserializeOwned + Send + 'static {
    /// `modelIdentifier`: the shared library's name and the FMU's name.
    const MODEL_IDENTIFIER: &'static str;
    /// `guid` checked by `fmi2Instantiate`; change it whenever the variable table changes.
    const GUID: &'static str;
    /// One-line `description` attribute of the FMU.
    const DESCRIPTION: &'static str;
    /// Whether outputs depend directly on inputs (ModelStructure `dependencies`).
    const DIRECT_FEEDTHROUGH: bool;
    /// DefaultExperiment.
    const DEFAULT_START_TIME: f64 = 0.0;
    const DEFAULT_STOP_TIME: f64 = 60.0;
    const DEFAULT_STEP_SIZE: f64 = 1e-3;

    /// The variable table (single source of truth for XML and get/set).
    fn variables() -> &'static [Variable<Self>];

    /// Validate parameters and initialise internal states from parameters and current inputs.
    fn exit_initialization(&mut self) -> Result<Warnings, ModelError>;

    /// What [`CoSimModel::update_outputs`] writes: the outputs (and anything cached with them).
    type Outputs: Copy;

    /// A copy of the [`CoSimModel::Outputs`], which the runtime takes before every update so that it
    /// can undo a failed one (an error, or a non-finite output) without copying the whole model.
    fn save_outputs(&self) -> Self::Outputs;

    /// Puts back what [`CoSimModel::save_outputs`] returned.
    fn restore_outputs(&mut self, saved: Self::Outputs);

    /// Recompute outputs from the current inputs and states (direct feedthrough, if any).
    /// An error (e.g. a measurement outside the model's domain) is reported on the `fmi2Get*` call that
    /// triggered the update (and on the next `fmi2DoStep`), so no stale or garbage output is returned.
    ///
    /// Contract: write nothing but the [`CoSimModel::Outputs`]; the runtime restores them after a
    /// failure, which then has no side effect at all (tests/conformance_fuzz.rs compares the whole
    /// serialized instance before and after every failed call).
    fn update_outputs(&mut self) -> Result<(), ModelError>;

    /// Advance over `[t, t + h)`, `h > 0`, with the inputs as currently set. The runtime calls it only
    /// with current outputs (a successful `update_outputs` since the inputs last changed), so a
    /// direct-feedthrough model may use them (e.g. the torque it applies over the step) as they are.
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), ModelError>;

    /// Checks the step `[t, t + h)` before anything is computed. `Err` rejects it as a usage error
    /// (`fmi2Error`, instance unchanged): e.g. a step that would need more internal work than the
    /// model's documented cap, so that no `fmi2DoStep` runs unboundedly long. `Ok` may carry advice
    /// (e.g. a step size the model handles only with reduced accuracy): each warning is logged and
    /// the step, if it succeeds, returns `fmi2Warning`. Keep warnings rare (say, once per run):
    /// masters log every one. Default: every step accepted, no advice.
    fn check_step(&self, _t: f64, _h: f64) -> Result<Warnings, String> {
        Ok(Vec::new())
    }

    /// Checks a model value that did not come from this process — decoded by
    /// `fmi2DeSerializeFMUstate` — before it may replace anything: every invariant the model's own
    /// construction guarantees (internal states finite and in range, every size and derived
    /// quantity exactly what the parameters imply). `initialized` says whether the saved runtime
    /// state is past initialisation (so the model's internal states must exist). The runtime has
    /// already checked that every Real variable of the table is finite and within its bounds.
    /// `Err` names the offending field; the blob is then rejected and nothing changes.
    fn validate_state(&self, initialized: bool) -> Result<(), String>;
}

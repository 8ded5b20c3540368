//! One FMI 2.0 Co-Simulation instance loaded from a `.fmu` file, with name → value-reference lookup.

use std::collections::HashMap;
use std::path::Path;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::fmi2::Fmi2Error;
use fmi::schema::fmi2::{Causality, ScalarVariableElement};
use fmi::traits::FmiImport;

use super::structure::output_dependencies;
use super::CosimError;

/// The type of a scalar variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Real,
    Integer,
    Boolean,
    Other,
}

/// What the master needs to know of one variable.
#[derive(Debug, Clone)]
pub struct VarInfo {
    pub value_reference: u32,
    pub kind: Kind,
    pub causality: Causality,
    /// Declared start value of a Real variable.
    pub start: Option<f64>,
    /// Position in `<ModelVariables>`, 1-based (the `index` of `<ModelStructure>`).
    pub index: usize,
}

/// A loaded FMU instance.
pub struct Slave {
    // Field order matters: the instance (and its library) must go before the import's unpacked files.
    instance: InstanceCS,
    _import: Fmi2Import,
    name: String,
    vars: HashMap<String, VarInfo>,
    /// Output value reference → the value references of the inputs it depends on (`None`: every
    /// input), from `<ModelStructure><Outputs>` ([`super::structure`]).
    output_dependencies: HashMap<u32, Option<Vec<u32>>>,
}

impl Slave {
    /// Unpacks `path`, parses its modelDescription.xml and instantiates it for Co-Simulation.
    pub fn load(path: &Path, instance_name: &str) -> Result<Self, CosimError> {
        let load_err = |source| CosimError::Load {
            path: path.display().to_string(),
            source,
        };
        let import: Fmi2Import = fmi::import::from_path(path).map_err(load_err)?;
        let vars = import
            .model_description()
            .model_variables
            .variables
            .iter()
            .enumerate()
            .map(|(i, v)| {
                let (kind, start) = match &v.elem {
                    ScalarVariableElement::Real(r) => (Kind::Real, r.start),
                    ScalarVariableElement::Integer(_) => (Kind::Integer, None),
                    ScalarVariableElement::Boolean(_) => (Kind::Boolean, None),
                    _ => (Kind::Other, None),
                };
                let causality = v.causality.clone();
                (
                    v.name.clone(),
                    VarInfo {
                        value_reference: v.value_reference,
                        kind,
                        causality,
                        start,
                        index: i + 1,
                    },
                )
            })
            .collect();
        let output_dependencies = dependencies_by_vr(&import).map_err(|message| CosimError::Description {
            path: path.display().to_string(),
            message,
        })?;
        let instance = import.instantiate_cs(instance_name, false, false).map_err(load_err)?;
        Ok(Self {
            instance,
            _import: import,
            name: instance_name.to_owned(),
            vars,
            output_dependencies,
        })
    }

    /// Whether reading `read` (a value reference) may see the value of input `input`: `false` only
    /// when `read` is an output whose `ModelStructure` entry lists its dependencies without `input`.
    /// Anything else (an output without a `dependencies` attribute, a variable that is not an output,
    /// such as an input read back) counts as depending on it.
    pub fn depends_on(&self, read: u32, input: u32) -> bool {
        match self.output_dependencies.get(&read) {
            Some(Some(inputs)) => inputs.contains(&input),
            Some(None) | None => true,
        }
    }

    /// The names of the variables of causality output, in the order of `<ModelVariables>`.
    pub fn outputs(&self) -> Vec<String> {
        let mut outs: Vec<(&String, &VarInfo)> = self
            .vars
            .iter()
            .filter(|(_, v)| v.causality == Causality::Output)
            .collect();
        outs.sort_by_key(|(_, v)| v.index);
        outs.into_iter().map(|(n, _)| n.clone()).collect()
    }

    pub fn name(&self) -> &str {
        &self.name
    }

    /// The variable called `name`.
    pub fn var(&self, name: &str) -> Result<&VarInfo, CosimError> {
        self.vars.get(name).ok_or_else(|| CosimError::UnknownVariable {
            fmu: self.name.clone(),
            name: name.into(),
        })
    }

    /// The value reference of the Real variable `name`.
    pub fn real_vr(&self, name: &str) -> Result<u32, CosimError> {
        let v = self.var(name)?;
        if v.kind != Kind::Real {
            return Err(CosimError::WrongVariable {
                fmu: self.name.clone(),
                name: name.into(),
                actual: format!("{:?}", v.kind),
                expected: "Real",
            });
        }
        Ok(v.value_reference)
    }

    fn fmi(&self, call: &'static str, t: f64) -> impl FnOnce(Fmi2Error) -> CosimError + '_ {
        move |source| CosimError::Fmi {
            fmu: self.name.clone(),
            call,
            t,
            source,
        }
    }

    /// Sets a parameter (or input start value) by name; `value` is converted to the variable's type
    /// (an Integer must be given as a whole number, a Boolean as 0 or 1).
    pub fn set_by_name(&mut self, name: &str, value: f64) -> Result<(), CosimError> {
        let v = self.var(name)?.clone();
        let bad = |expected| CosimError::WrongVariable {
            fmu: self.name.clone(),
            name: name.into(),
            actual: format!("{:?} given {value}", v.kind),
            expected,
        };
        match v.kind {
            Kind::Real => self.set_real(&[v.value_reference], &[value], 0.0),
            Kind::Integer if value.fract() == 0.0 && value.abs() <= i32::MAX as f64 => {
                let r = self.instance.set_integer(&[v.value_reference], &[value as i32]);
                r.map(|_| ()).map_err(self.fmi("fmi2SetInteger", 0.0))
            }
            Kind::Integer => Err(bad("a whole number")),
            Kind::Boolean if value == 0.0 || value == 1.0 => {
                let r = self.instance.set_boolean(&[v.value_reference], &[value as i32]);
                r.map(|_| ()).map_err(self.fmi("fmi2SetBoolean", 0.0))
            }
            Kind::Boolean => Err(bad("0 or 1")),
            Kind::Other => Err(bad("Real, Integer or Boolean")),
        }
    }

    /// `fmi2SetupExperiment` (start time `t0`, stop time `t_end`) and `fmi2EnterInitializationMode`.
    pub fn enter_initialization(&mut self, t0: f64, t_end: f64) -> Result<(), CosimError> {
        self.instance
            .setup_experiment(None, t0, Some(t_end))
            .map_err(self.fmi("fmi2SetupExperiment", t0))?;
        self.instance
            .enter_initialization_mode()
            .map_err(self.fmi("fmi2EnterInitializationMode", t0))?;
        Ok(())
    }

    /// `fmi2ExitInitializationMode`.
    pub fn exit_initialization(&mut self, t0: f64) -> Result<(), CosimError> {
        self.instance
            .exit_initialization_mode()
            .map_err(self.fmi("fmi2ExitInitializationMode", t0))?;
        Ok(())
    }

    pub fn set_real(&mut self, vrs: &[u32], values: &[f64], t: f64) -> Result<(), CosimError> {
        self.instance
            .set_real(vrs, values)
            .map(|_| ())
            .map_err(self.fmi("fmi2SetReal", t))
    }

    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64], t: f64) -> Result<(), CosimError> {
        let r = self.instance.get_real(vrs, values);
        r.map(|_| ()).map_err(self.fmi("fmi2GetReal", t))
    }

    /// `fmi2DoStep(t, h)`.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), CosimError> {
        self.instance
            .do_step(t, h, true)
            .map(|_| ())
            .map_err(self.fmi("fmi2DoStep", t))
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Result<(), CosimError> {
        self.instance
            .terminate()
            .map(|_| ())
            .map_err(self.fmi("fmi2Terminate", f64::NAN))
    }
}

/// [`output_dependencies`] of the unpacked modelDescription.xml, by value reference.
fn dependencies_by_vr(import: &Fmi2Import) -> Result<HashMap<u32, Option<Vec<u32>>>, String> {
    let file = import.archive_path().join("modelDescription.xml");
    let xml = std::fs::read_to_string(&file).map_err(|e| format!("{}: {e}", file.display()))?;
    let vars = &import.model_description().model_variables.variables;
    let vr = |index: usize| {
        vars.get(index - 1)
            .map(|v| v.value_reference)
            .ok_or_else(|| format!("ModelStructure names variable {index}, but there are {}", vars.len()))
    };
    output_dependencies(&xml)?
        .into_iter()
        .map(|(output, deps)| {
            let deps = deps
                .map(|d| d.into_iter().map(vr).collect::<Result<Vec<_>, _>>())
                .transpose()?;
            Ok((vr(output)?, deps))
        })
        .collect()
}

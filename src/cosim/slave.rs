//! One FMI 2.0 Co-Simulation instance of a loaded `.fmu` archive, with name → value-reference lookup.
//!
//! The archive is unpacked and its library loaded once per process ([`super::library`]); each
//! [`Slave`] is a fresh `fmi2Instantiate` of it, called through the library's function pointers: the
//! three calls of every step (`fmi2SetReal`, `fmi2GetReal`, `fmi2DoStep`) cost a length check, an
//! indirect call and a status compare, with no symbol re-check or status conversion on the way
//! (issue 16). A status other than `fmi2OK` goes through the `fmi` crate's conversion
//! ([`Fmi2Status`]), so a warning passes and anything worse is a [`CosimError::Fmi`] (with the FMU's
//! logged messages when run under [`super::fmu_log::capture`]), as before.

use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

use fmi::fmi2::binding::{self, fmi2Component, fmi2Status};
use fmi::fmi2::{CallbackFunctions, Fmi2Status};
use fmi::schema::fmi2::Causality;
use fmi::traits::FmiStatus;

use super::library::{self as library, DoStep, GetReal, Loaded, SetReal};
pub use super::library::{Kind, VarInfo};
use super::CosimError;

/// A parameter value as a scenario or campaign gives it, set by [`Slave::set_value`].
#[derive(Debug, Clone, PartialEq)]
pub enum ParamValue {
    Number(f64),
    Boolean(bool),
    String(String),
}

impl ParamValue {
    /// Whether a variable of `kind` takes this value ([`Slave::set_value`]): any number for a Real, a
    /// whole number within i32 for an Integer, `true`/`false` or 0/1 for a Boolean (a campaign's values
    /// are numbers), text for a String.
    pub fn fits(&self, kind: Kind) -> bool {
        match (kind, self) {
            (Kind::Real, ParamValue::Number(_)) => true,
            (Kind::Integer, ParamValue::Number(x)) => x.fract() == 0.0 && x.abs() <= i32::MAX as f64,
            (Kind::Boolean, ParamValue::Number(x)) => *x == 0.0 || *x == 1.0,
            (Kind::Boolean, ParamValue::Boolean(_)) | (Kind::String, ParamValue::String(_)) => true,
            _ => false,
        }
    }
}

impl std::fmt::Display for ParamValue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ParamValue::Number(x) => write!(f, "{}", crate::text::number(*x)),
            ParamValue::Boolean(b) => write!(f, "{b}"),
            ParamValue::String(s) => write!(f, "{s:?}"),
        }
    }
}

/// A loaded FMU instance. Dropping it frees the instance (`fmi2FreeInstance`); the library stays
/// loaded for the next instance until [`library::unload_all`].
pub struct Slave {
    /// The instance, valid from `fmi2Instantiate` until [`Slave`]'s drop frees it.
    component: fmi2Component,
    /// The per-step calls, copied from `loaded` (whose library outlives them: `loaded` is held here).
    set_real: SetReal,
    get_real: GetReal,
    do_step: DoStep,
    loaded: Arc<Loaded>,
    /// What `fmi2Instantiate` was given; the FMU may keep the pointer, so it lives as long as the instance.
    _callbacks: Box<CallbackFunctions>,
    name: String,
}

impl Slave {
    /// A new Co-Simulation instance of the archive `path` (unpacked and loaded on its first use in
    /// this process).
    pub fn load(path: &Path, instance_name: &str) -> Result<Self, CosimError> {
        let loaded = library::load(path)?;
        let (component, callbacks) = instantiate(&loaded, instance_name).map_err(|source| CosimError::Load {
            path: path.display().to_string(),
            source,
        })?;
        Ok(Self {
            component,
            set_real: loaded.set_real,
            get_real: loaded.get_real,
            do_step: loaded.do_step,
            loaded,
            _callbacks: callbacks,
            name: instance_name.to_owned(),
        })
    }

    fn vars(&self) -> &HashMap<String, VarInfo> {
        &self.loaded.vars
    }

    /// Whether reading `read` (a value reference) may see the value of input `input`: `false` only
    /// when `read` is an output whose `ModelStructure` entry lists its dependencies without `input`.
    /// Anything else (an output without a `dependencies` attribute, a variable that is not an output,
    /// such as an input read back) counts as depending on it.
    pub fn depends_on(&self, read: u32, input: u32) -> bool {
        match self.loaded.output_dependencies.get(&read) {
            Some(Some(inputs)) => inputs.contains(&input),
            Some(None) | None => true,
        }
    }

    /// The names of the variables of causality output, in the order of `<ModelVariables>`.
    pub fn outputs(&self) -> Vec<String> {
        let mut outs: Vec<(&String, &VarInfo)> = self
            .vars()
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
        self.vars().get(name).ok_or_else(|| CosimError::UnknownVariable {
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

    /// `Ok` for `fmi2OK`; any other status of `call` at `t` goes to [`Slave::status_error`].
    #[inline(always)]
    fn check(&self, status: fmi2Status, call: &'static str, t: f64) -> Result<(), CosimError> {
        if status == binding::fmi2Status_fmi2OK {
            Ok(())
        } else {
            self.status_error(status, call, t)
        }
    }

    /// A status other than `fmi2OK`, converted by the `fmi` crate: `fmi2Warning` passes, anything
    /// worse is a [`CosimError::Fmi`].
    #[cold]
    #[inline(never)]
    fn status_error(&self, status: fmi2Status, call: &'static str, t: f64) -> Result<(), CosimError> {
        Fmi2Status::from(status).ok().map(|_| ()).map_err(|e| CosimError::Fmi {
            fmu: self.name.clone(),
            call,
            t,
            status: e.into(),
        })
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
        let vr = [v.value_reference];
        match v.kind {
            Kind::Real => self.set_real(&vr, &[value], 0.0),
            Kind::Integer if value.fract() == 0.0 && value.abs() <= i32::MAX as f64 => {
                // SAFETY: a live instance of this library; one value reference, one value.
                let status = unsafe {
                    self.loaded
                        .binding
                        .fmi2SetInteger(self.component, vr.as_ptr(), 1, &(value as i32))
                };
                self.check(status, "fmi2SetInteger", 0.0)
            }
            Kind::Integer => Err(bad("a whole number")),
            Kind::Boolean if value == 0.0 || value == 1.0 => {
                // SAFETY: as for fmi2SetInteger.
                let status = unsafe {
                    self.loaded
                        .binding
                        .fmi2SetBoolean(self.component, vr.as_ptr(), 1, &(value as i32))
                };
                self.check(status, "fmi2SetBoolean", 0.0)
            }
            Kind::Boolean => Err(bad("0 or 1")),
            Kind::String => Err(bad("a string")),
            Kind::Other => Err(bad("Real, Integer or Boolean")),
        }
    }

    /// Sets a parameter by name to `value`, which must fit the variable's declared type
    /// ([`ParamValue::fits`]).
    pub fn set_value(&mut self, name: &str, value: &ParamValue) -> Result<(), CosimError> {
        let v = self.var(name)?.clone();
        let wrong = |expected| CosimError::WrongVariable {
            fmu: self.name.clone(),
            name: name.into(),
            actual: format!("{:?}, given {value}", v.kind),
            expected,
        };
        if !value.fits(v.kind) {
            return Err(wrong(match v.kind {
                Kind::Real => "a number",
                Kind::Integer => "a whole number",
                Kind::Boolean => "true or false (or 0 or 1)",
                Kind::String => "a string",
                Kind::Other => "Real, Integer, Boolean or String",
            }));
        }
        match value {
            ParamValue::Number(x) => self.set_by_name(name, *x),
            ParamValue::Boolean(b) => self.set_by_name(name, f64::from(u8::from(*b))),
            ParamValue::String(text) => {
                let text = std::ffi::CString::new(text.as_str()).map_err(|_| wrong("text without NUL"))?;
                let vr = [v.value_reference];
                // SAFETY: a live instance of this library; one value reference, one NUL-terminated string.
                let status = unsafe {
                    self.loaded
                        .binding
                        .fmi2SetString(self.component, vr.as_ptr(), 1, &text.as_ptr())
                };
                self.check(status, "fmi2SetString", 0.0)
            }
        }
    }

    /// `fmi2SetupExperiment` (start time `t0`, stop time `t_end`, no tolerance) and
    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization(&mut self, t0: f64, t_end: f64) -> Result<(), CosimError> {
        // SAFETY: a live instance of this library.
        let status = unsafe {
            self.loaded
                .binding
                .fmi2SetupExperiment(self.component, 0, 0.0, t0, 1, t_end)
        };
        self.check(status, "fmi2SetupExperiment", t0)?;
        // SAFETY: as above.
        let status = unsafe { self.loaded.binding.fmi2EnterInitializationMode(self.component) };
        self.check(status, "fmi2EnterInitializationMode", t0)
    }

    /// `fmi2ExitInitializationMode`.
    pub fn exit_initialization(&mut self, t0: f64) -> Result<(), CosimError> {
        // SAFETY: a live instance of this library.
        let status = unsafe { self.loaded.binding.fmi2ExitInitializationMode(self.component) };
        self.check(status, "fmi2ExitInitializationMode", t0)
    }

    /// `fmi2SetReal` of `values` to `vrs` (`t`: the time the error names).
    ///
    /// # Panics
    /// If `vrs` and `values` differ in length.
    #[inline]
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64], t: f64) -> Result<(), CosimError> {
        assert_eq!(
            vrs.len(),
            values.len(),
            "fmi2SetReal: value references and values differ in length"
        );
        // SAFETY: a live instance of the library `set_real` comes from; both arrays hold `vrs.len()` elements.
        let status = unsafe { (self.set_real)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr()) };
        self.check(status, "fmi2SetReal", t)
    }

    /// `fmi2GetReal` of `vrs` into `values` (`t`: the time the error names).
    ///
    /// # Panics
    /// If `vrs` and `values` differ in length.
    #[inline]
    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64], t: f64) -> Result<(), CosimError> {
        assert_eq!(
            vrs.len(),
            values.len(),
            "fmi2GetReal: value references and values differ in length"
        );
        // SAFETY: as for set_real; `values` is writable for `vrs.len()` elements.
        let status = unsafe { (self.get_real)(self.component, vrs.as_ptr(), vrs.len(), values.as_mut_ptr()) };
        self.check(status, "fmi2GetReal", t)
    }

    /// `fmi2DoStep(t, h)`, with `noSetFMUStatePriorToCurrentPoint` true.
    #[inline]
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), CosimError> {
        // SAFETY: a live instance of the library `do_step` comes from.
        let status = unsafe { (self.do_step)(self.component, t, h, 1) };
        self.check(status, "fmi2DoStep", t)
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Result<(), CosimError> {
        // SAFETY: a live instance of this library.
        let status = unsafe { self.loaded.binding.fmi2Terminate(self.component) };
        self.check(status, "fmi2Terminate", f64::NAN)
    }
}

impl Drop for Slave {
    fn drop(&mut self) {
        // SAFETY: `component` came from this library's fmi2Instantiate and is freed only here; the
        // library itself is unloaded after this, when `binding` drops.
        unsafe { self.loaded.binding.fmi2FreeInstance(self.component) };
    }
}

/// `fmi2Instantiate` for Co-Simulation, as the `fmi` crate's `instantiate_cs(name, false, false)`:
/// invisible, logging off, the `fmi` crate's callbacks (its logger hands the FMU's messages to the
/// `log` crate, [`super::fmu_log`]).
fn instantiate(loaded: &Loaded, instance_name: &str) -> Result<(fmi2Component, Box<CallbackFunctions>), fmi::Error> {
    let callbacks = Box::<CallbackFunctions>::default();
    let name = std::ffi::CString::new(instance_name).map_err(|_| fmi::Error::Instantiation)?;
    // SAFETY: every string is NUL-terminated and outlives the call; `callbacks` is a
    // `fmi2CallbackFunctions` (`#[repr(C)]`) kept alive by the caller as long as the instance.
    let component = unsafe {
        loaded.binding.fmi2Instantiate(
            name.as_ptr(),
            binding::fmi2Type_fmi2CoSimulation,
            loaded.guid.as_ptr(),
            loaded.resources.as_ptr(),
            &*callbacks as *const CallbackFunctions as *const binding::fmi2CallbackFunctions,
            0,
            0,
        )
    };
    if component.is_null() {
        return Err(fmi::Error::Instantiation);
    }
    Ok((component, callbacks))
}

//! Validates a packaged FMU by importing it the way a master would: the `fmi` crate's strict
//! schema parser of its version reads modelDescription.xml, the shared library is loaded and one
//! Co-Simulation instance is created and freed. FMI 2.0 archives only: the `fmi` crate's FMI 3.0
//! schema (0.8) rejects the `unit` and `displayUnit` of a `<Float64>`, which FMI 3.0 defines; the
//! FMI 3.0 archives are validated by fmpy (tests/python/test_fmi3.py) and FMI Library 3.0.

use std::path::Path;

use fmi::fmi2::import::Fmi2Import;
use fmi::traits::FmiImport;
use quadrotor_fmu::fmi::contract::CoSimModel;

pub fn validate<M: CoSimModel>(fmu: &Path) -> Result<(), String> {
    let what = |e: fmi::Error| format!("{}: {e}", fmu.display());
    let import: Fmi2Import = fmi::import::from_path(fmu).map_err(what)?;
    let md = import.model_description();
    if md.model_name != M::MODEL_IDENTIFIER || md.guid != M::GUID {
        return Err(format!(
            "{}: model name or GUID do not match the adapter",
            fmu.display()
        ));
    }
    let n_vars = md.model_variables.variables.len();
    if n_vars != M::variables().len() {
        return Err(format!(
            "{}: {n_vars} variables parsed, {} in the table",
            fmu.display(),
            M::variables().len()
        ));
    }
    let instance = import
        .instantiate_cs("build-fmu-validate", false, false)
        .map_err(what)?;
    drop(instance);
    Ok(())
}

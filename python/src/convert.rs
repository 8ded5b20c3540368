//! Python values → TOML: a scenario or campaign given as a dict becomes the same text a file holds,
//! so it goes through the one parser (and its error messages) of `quadrotor_fmu::cosim`.

use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

/// The TOML value of `v`: dict → table (string keys), list/tuple → array, bool, int, float, str, and
/// anything with `__fspath__` (a path) → its string.
fn to_value(v: &Bound<'_, PyAny>, at: &str) -> PyResult<toml::Value> {
    if v.is_instance_of::<PyBool>() {
        Ok(toml::Value::Boolean(v.extract()?))
    } else if v.is_instance_of::<PyInt>() {
        Ok(toml::Value::Integer(v.extract()?))
    } else if v.is_instance_of::<PyFloat>() {
        Ok(toml::Value::Float(v.extract()?))
    } else if v.is_instance_of::<PyString>() {
        Ok(toml::Value::String(v.extract()?))
    } else if let Ok(d) = v.cast::<PyDict>() {
        let mut table = toml::Table::new();
        for (k, item) in d.iter() {
            let key: String = k
                .extract()
                .map_err(|_| PyTypeError::new_err(format!("{at}: keys must be strings, not {k:?}")))?;
            let value = to_value(&item, &format!("{at}.{key}"))?;
            table.insert(key, value);
        }
        Ok(toml::Value::Table(table))
    } else if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let items = v
            .try_iter()?
            .enumerate()
            .map(|(i, item)| to_value(&item?, &format!("{at}[{i}]")))
            .collect::<PyResult<Vec<_>>>()?;
        Ok(toml::Value::Array(items))
    } else if v.hasattr("__fspath__")? {
        Ok(toml::Value::String(v.call_method0("__fspath__")?.extract()?))
    } else {
        Err(PyTypeError::new_err(format!(
            "{at}: {} has no TOML form (use dict, list, str, int, float, bool)",
            v.get_type().name()?
        )))
    }
}

/// `value` (a dict) as TOML text.
pub fn to_toml_text(value: &Bound<'_, PyAny>) -> PyResult<String> {
    match to_value(value, "scenario")? {
        toml::Value::Table(t) => Ok(t.to_string()),
        _ => Err(PyTypeError::new_err("a scenario given as a value must be a dict")),
    }
}

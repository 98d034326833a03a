//! Conversions between engine values and Python objects: matrices and
//! vectors to numpy arrays (a `Vec` handed over without copying), any
//! `Serialize` engine result to plain Python dicts and lists, and a Python
//! dict to TOML text for the engine's own parsers.

use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use serde::Serialize;
use serde_json::Value as Json;
use trackride::linalg::Matrix;

/// `v` as a 1-D numpy array that owns the vector's memory (no copy).
pub fn vector<'py>(py: Python<'py>, v: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_vec(py, v)
}

/// `rows × cols` row-major values as a 2-D numpy array (no copy).
pub fn rows_array<'py>(
    py: Python<'py>,
    data: Vec<f64>,
    rows: usize,
    cols: usize,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    PyArray1::from_vec(py, data).reshape([rows, cols])
}

/// Matrix `m` as a 2-D numpy array.
pub fn matrix<'py>(py: Python<'py>, m: &Matrix) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let mut data = Vec::with_capacity(m.rows() * m.cols());
    for i in 0..m.rows() {
        data.extend_from_slice(m.row(i));
    }
    rows_array(py, data, m.rows(), m.cols())
}

/// A JSON value as plain Python objects (dict, list, float, int, str,
/// bool, None).
pub fn json_to_py<'py>(py: Python<'py>, v: &Json) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        Json::Null => py.None().into_bound(py),
        Json::Bool(b) => PyBool::new(py, *b).to_owned().into_any(),
        Json::Number(n) => match (n.as_u64(), n.as_i64()) {
            (Some(u), _) => u.into_pyobject(py)?.into_any(),
            (None, Some(i)) => i.into_pyobject(py)?.into_any(),
            _ => PyFloat::new(py, n.as_f64().unwrap_or(f64::NAN)).into_any(),
        },
        Json::String(s) => PyString::new(py, s).into_any(),
        Json::Array(a) => {
            let items = a
                .iter()
                .map(|x| json_to_py(py, x))
                .collect::<PyResult<Vec<_>>>()?;
            PyList::new(py, items)?.into_any()
        }
        Json::Object(m) => {
            let d = PyDict::new(py);
            for (k, x) in m {
                d.set_item(k, json_to_py(py, x)?)?;
            }
            d.into_any()
        }
    })
}

/// An engine result as plain Python objects, through its `Serialize` form
/// (a non-finite float, which JSON has no form for, becomes NaN).
pub fn to_py<'py, T: Serialize>(py: Python<'py>, value: &T) -> PyResult<Bound<'py, PyAny>> {
    let v = serde_json::to_value(value)
        .map_err(|e| crate::errors::SimulationError::new_err(e.to_string()))?;
    json_to_py(py, &v)
}

/// A Python value as a TOML value: dicts become tables, lists and tuples
/// arrays, and bool, int, float and str themselves. `at` is the key path
/// for messages.
fn toml_value(v: &Bound<'_, PyAny>, at: &str) -> PyResult<toml::Value> {
    if v.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(v.extract()?));
    }
    if v.is_instance_of::<PyInt>() {
        return Ok(toml::Value::Integer(v.extract()?));
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(v.extract()?));
    }
    if v.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(v.extract()?));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        return Ok(toml::Value::Table(toml_table(d, at)?));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let mut out = Vec::new();
        for (i, x) in v.try_iter()?.enumerate() {
            out.push(toml_value(&x?, &format!("{at}[{i}]"))?);
        }
        return Ok(toml::Value::Array(out));
    }
    // numpy scalars and anything else that is a real number.
    if let Ok(x) = v.extract::<f64>() {
        return Ok(toml::Value::Float(x));
    }
    Err(PyTypeError::new_err(format!(
        "{at}: a {} has no TOML form (use dict, list, str, int, float or bool)",
        v.get_type().name()?
    )))
}

/// A Python dict as a TOML table.
fn toml_table(d: &Bound<'_, PyDict>, at: &str) -> PyResult<toml::Table> {
    let mut t = toml::Table::new();
    for (k, v) in d.iter() {
        let key: String = k
            .extract()
            .map_err(|_| PyTypeError::new_err(format!("{at}: keys must be strings")))?;
        let path = if at.is_empty() {
            key.clone()
        } else {
            format!("{at}.{key}")
        };
        // None leaves the key out, as an absent key in a file.
        if v.is_none() {
            continue;
        }
        t.insert(key, toml_value(&v, &path)?);
    }
    Ok(t)
}

/// A Python dict with the schema of a TOML file, as that file's text.
///
/// # Errors
/// `TypeError` for a value with no TOML form.
pub fn dict_to_toml(d: &Bound<'_, PyDict>) -> PyResult<String> {
    let t = toml_table(d, "")?;
    Ok(toml::to_string(&t).expect("a TOML table serializes"))
}

//! The `trackride` Python package's extension module, `trackride._trackride`:
//! a thin layer over the engine. Python's `trackride/__init__.py` builds the
//! public API (`simulate`, `study`, `Run`, …) on these classes and functions.
//!
//! Every call that can take long releases the interpreter, and no panic
//! crosses into Python: engine errors become `trackride.InputError` (a
//! `ValueError`, with the message the command-line tool prints) or
//! `trackride.SimulationError`.

mod analysis;
mod buffer;
mod columns;
mod convert;
mod course;
mod errors;
mod run;
mod study;
mod vehicle;

use pyo3::prelude::*;

/// The engine's classes and functions.
#[pymodule]
fn _trackride(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("InputError", py.get_type::<errors::InputError>())?;
    m.add("SimulationError", py.get_type::<errors::SimulationError>())?;
    m.add_class::<vehicle::Vehicle>()?;
    m.add_class::<vehicle::Modes>()?;
    m.add_class::<vehicle::DampedModes>()?;
    m.add_class::<course::Course>()?;
    m.add_class::<buffer::Samples>()?;
    m.add_class::<study::Study>()?;
    m.add_class::<study::Generations>()?;
    m.add_function(wrap_pyfunction!(run::_simulate, m)?)?;
    analysis::register(m)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}

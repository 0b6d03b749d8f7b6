//! `jam._jam`, the extension module of the `jam` Python package: the crate's predictor, WOMD
//! reader and preprocessing, SUMO networks and floating-car data, metrics, challenge
//! submissions, and pictures and animations, for Python. The public modules (`jam`,
//! `jam.womd`, `jam.sumo`, `jam.metrics`) and the result classes that
//! display themselves in Jupyter (`jam.Prediction`, `jam.SessionPrediction`) are in
//! `python/jam/`; `python/README.md` documents them.

mod arrays;
mod display;
mod errors;
mod metrics;
mod predictor;
mod render;
mod session;
mod submit;
mod sumo;
mod womd;

use pyo3::prelude::*;
use std::sync::{Mutex, MutexGuard};

/// Locks `m`. A panic elsewhere while it was held leaves nothing half-done here (the guarded
/// iterators and accumulators change state only in whole steps), so poisoning is ignored.
pub(crate) fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

#[pymodule]
fn _jam(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<predictor::PyPredictor>()?;
    m.add_class::<session::PySession>()?;
    m.add_class::<display::PredictionDisplay>()?;
    m.add_class::<display::SessionDisplay>()?;
    m.add_class::<womd::PyScenario>()?;
    m.add_class::<womd::PyTrack>()?;
    m.add_class::<womd::ScenarioIterator>()?;
    m.add_class::<womd::PairIterator>()?;
    m.add_function(wrap_pyfunction!(womd::scenarios, m)?)?;
    m.add_function(wrap_pyfunction!(womd::pair_stream, m)?)?;
    m.add_class::<sumo::PyNetwork>()?;
    m.add_class::<sumo::PyTracks>()?;
    m.add_function(wrap_pyfunction!(sumo::read_network, m)?)?;
    m.add_function(wrap_pyfunction!(sumo::read_fcd, m)?)?;
    m.add_class::<metrics::PyAccumulator>()?;
    m.add_function(wrap_pyfunction!(metrics::breakdown_names, m)?)?;
    m.add_function(wrap_pyfunction!(metrics::challenge_config_json, m)?)?;
    m.add_function(wrap_pyfunction!(metrics::checked_config_json, m)?)?;
    m.add_function(wrap_pyfunction!(submit::submit, m)?)?;
    m.add_function(wrap_pyfunction!(submit::submit_check, m)?)?;
    m.add_function(wrap_pyfunction!(render::render, m)?)?;
    Ok(())
}

//! `jam.render`: a scenario's pair or a scene file drawn (with a predictor's modes when one is
//! given), through the pictures of [`crate::pictures`].

use crate::errors::{IntoPy, invalid};
use crate::pictures::{Format, Source, animation_options, deliver, draw};
use crate::predictor::PyPredictor;
use crate::womd::PyScenario;
use jam::scene::PairMode;
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use std::path::PathBuf;

/// Draws a scenario's agent pair or a scene file, as a still (`"png"`, `"svg"`) or an
/// animation over the pair's time at 10 Hz (`"gif"`; `"html"`: the self-contained interactive
/// viewer, nothing fetched when viewed).
///
/// `source` is a `jam.womd.Scenario` (its pair number `pair` of the test-style pairs, or of
/// the training-style ones with `test_mode=False`, drawn on the scenario's whole map) or the
/// path of a scene `.json` or reference `.npz` (drawn on the scene's own map). With a
/// `predictor` the pair's joint modes are drawn too. Returns the file's bytes, or writes them
/// to `path` and returns None. `width`, `height` (px) and `pixels_per_metre` frame the
/// picture, `legend` adds the legend and scale bar; for animations `fps` sets the speed (10 =
/// real time) and `modes` the mode ranks shown (0 = most probable; None: all).
#[pyfunction]
#[pyo3(signature = (source, format = "png", path = None, *, predictor = None, pair = 0,
    test_mode = true, width = 800, height = 800, pixels_per_metre = 5.0, fps = 10.0,
    modes = None, legend = true))]
#[allow(clippy::too_many_arguments)]
pub fn render(
    py: Python<'_>,
    source: &Bound<'_, PyAny>,
    format: &str,
    path: Option<PathBuf>,
    predictor: Option<PyRef<'_, PyPredictor>>,
    pair: usize,
    test_mode: bool,
    width: u32,
    height: u32,
    pixels_per_metre: f32,
    fps: f32,
    modes: Option<Vec<usize>>,
    legend: bool,
) -> PyResult<Option<Py<PyBytes>>> {
    let format = Format::read(py, format)?;
    let mode = if test_mode {
        PairMode::Test
    } else {
        PairMode::Training
    };
    let source = if let Ok(scenario) = source.cast::<PyScenario>() {
        Source::Scenario {
            input: scenario.get().input(),
            pair,
            mode,
        }
    } else if let Ok(file) = source.extract::<PathBuf>() {
        Source::File(file)
    } else {
        return Err(invalid(
            py,
            format!(
                "render takes a jam.womd.Scenario or the path of a scene .json / .npz, not {}",
                source.get_type().name()?
            ),
        ));
    };
    let options = animation_options(width, height, pixels_per_metre, fps, modes, legend);
    let predictor = predictor.as_ref().map(|p| p.inner());
    let bytes = py
        .detach(|| draw(&source, format, predictor, &options))
        .py(py)?;
    deliver(py, &bytes, path)
}

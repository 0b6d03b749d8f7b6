//! What `jam.Prediction` (`Predictor.predict`'s result) and `jam.SessionPrediction`
//! (`Session.predict`'s) hold to draw themselves: the scenes and modes, or the session frame
//! and its pairs' outcomes. Nothing is drawn until a picture is asked for (a notebook's
//! display, `render`).

use crate::convert::lock;
use crate::errors::{IntoPy, invalid};
use crate::pictures::{self, Format, animation_options};
use jam::modes::RawOutputs;
use jam::scene::HdMap;
use jam::session::{Frame, PairResult};
use jam::sinks::render::RenderOptions;
use jam::sinks::render::motion::{ReplayBuilder, ReplayPrediction, Timeline};
use jam::{JointModes, Scene};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyBytes, PyDict, PyType};
use std::path::PathBuf;
use std::sync::{Arc, Mutex};

/// Moves the raw tensors out of `m` (for the result's arrays, without a copy) and drops its
/// marginal proposals: what is left, the ranked joint modes, is what a picture draws.
pub(crate) fn take_raw(m: &mut JointModes) -> RawOutputs {
    m.marginals = Default::default();
    let r = &mut m.raw;
    RawOutputs {
        marginal_interactions: std::mem::take(&mut r.marginal_interactions),
        marginal_scores: std::mem::take(&mut r.marginal_scores),
        joint_interactions: std::mem::take(&mut r.joint_interactions),
        joint_scores: std::mem::take(&mut r.joint_scores),
        marginal_modes: r.marginal_modes,
        joint_modes: r.joint_modes,
        future_len: r.future_len,
    }
}

/// A new, empty instance of the dict subclass `jam._results.<class>` holding `display`.
fn result_dict<'py>(
    py: Python<'py>,
    cell: &'static PyOnceLock<Py<PyType>>,
    class: &str,
    display: Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyDict>> {
    let out = cell.import(py, "jam._results", class)?.call0()?;
    out.setattr("_display", display)?;
    Ok(out.cast_into::<PyDict>()?)
}

static PREDICTION: PyOnceLock<Py<PyType>> = PyOnceLock::new();
static SESSION_PREDICTION: PyOnceLock<Py<PyType>> = PyOnceLock::new();

/// An empty `jam.Prediction` that draws `rows` (each scene with its modes, raw tensors taken
/// out).
pub(crate) fn prediction<'py>(
    py: Python<'py>,
    rows: Vec<(Scene, JointModes)>,
) -> PyResult<Bound<'py, PyDict>> {
    let display = Bound::new(py, PredictionDisplay { rows })?.into_any();
    result_dict(py, &PREDICTION, "Prediction", display)
}

/// An empty `jam.SessionPrediction` that draws `frame` on `map` with `pairs` (raw tensors
/// taken out).
pub(crate) fn session_prediction<'py>(
    py: Python<'py>,
    map: Arc<HdMap>,
    frame: Arc<Frame>,
    step: i64,
    pairs: Vec<PairResult>,
) -> PyResult<Bound<'py, PyDict>> {
    let display = SessionDisplay {
        map,
        frame,
        step,
        pairs,
        timeline: Mutex::new(None),
    };
    let display = Bound::new(py, display)?.into_any();
    result_dict(py, &SESSION_PREDICTION, "SessionPrediction", display)
}

/// The display of a `jam.Prediction`: each batch row's scene and its ranked joint modes, drawn
/// on the scene's own map as `jam.render` draws a scene file.
#[pyclass(module = "jam._jam", name = "PredictionDisplay", frozen)]
pub struct PredictionDisplay {
    rows: Vec<(Scene, JointModes)>,
}

impl PredictionDisplay {
    /// Row `row` (negative: from the end), or an `InvalidInputError`.
    fn row(&self, py: Python<'_>, row: isize) -> PyResult<(usize, &(Scene, JointModes))> {
        let n = self.rows.len();
        let index = if row < 0 {
            n.checked_sub(row.unsigned_abs())
        } else {
            Some(row.unsigned_abs()).filter(|&r| r < n)
        };
        index.map(|i| (i, &self.rows[i])).ok_or_else(|| {
            invalid(
                py,
                format!(
                    "row {row}: the batch has {n} row(s) (0..={})",
                    n.saturating_sub(1)
                ),
            )
        })
    }

    /// The picture's title: the scene's name, and which row of the batch when it has several.
    fn title(&self, row: usize) -> Option<String> {
        let n = self.rows.len();
        let name = self.rows[row].0.meta.name.clone();
        if n == 1 {
            return name;
        }
        let which = format!("batch row {row} of {n}");
        Some(match name {
            Some(name) => format!("{name} ({which})"),
            None => which,
        })
    }

    fn draw(
        &self,
        py: Python<'_>,
        row: isize,
        format: Format,
        options: &jam::sinks::render::motion::AnimationOptions,
    ) -> PyResult<Vec<u8>> {
        let (row, (scene, modes)) = self.row(py, row)?;
        let title = self.title(row);
        py.detach(|| pictures::scene_picture(scene, Some(modes), title, format, options))
            .py(py)
    }
}

#[pymethods]
impl PredictionDisplay {
    /// Batch row `row` (negative: from the end) with its joint modes in `format` (`"png"`,
    /// `"svg"`: the still; `"gif"`, `"html"`: the history, then the modes unrolling), as
    /// `jam.render` draws a scene file; the bytes, or None after writing them to `path`.
    #[pyo3(signature = (format = "png", path = None, *, row = 0, width = 800, height = 800,
        pixels_per_metre = 5.0, fps = 10.0, modes = None, legend = true))]
    #[allow(clippy::too_many_arguments)]
    fn render(
        &self,
        py: Python<'_>,
        format: &str,
        path: Option<PathBuf>,
        row: isize,
        width: u32,
        height: u32,
        pixels_per_metre: f32,
        fps: f32,
        modes: Option<Vec<usize>>,
        legend: bool,
    ) -> PyResult<Option<Py<PyBytes>>> {
        let format = Format::read(py, format)?;
        let options = animation_options(width, height, pixels_per_metre, fps, modes, legend);
        let bytes = self.draw(py, row, format, &options)?;
        pictures::deliver(py, &bytes, path)
    }

    /// Jupyter's HTML: the interactive viewer of row 0 in an iframe, with a caption naming
    /// the row when the batch has several.
    fn html(&self, py: Python<'_>) -> PyResult<String> {
        let options = jam::sinks::render::motion::AnimationOptions::default();
        let html = self.draw(py, 0, Format::Html, &options)?;
        let n = self.rows.len();
        let caption = (n > 1).then(|| {
            format!(
                "jam.Prediction: batch row 0 of {n} (rows 0 to {}); .render(format, row=i) \
                 draws row i",
                n - 1
            )
        });
        let picture = RenderOptions::default();
        Ok(pictures::captioned_iframe(
            caption.as_deref(),
            &String::from_utf8_lossy(&html),
            picture.width,
            picture.height,
        ))
    }

    /// Jupyter's PNG: the still of row 0 with its modes.
    fn png<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        let options = jam::sinks::render::motion::AnimationOptions::default();
        let png = self.draw(py, 0, Format::Png, &options)?;
        Ok(PyBytes::new(py, &png))
    }

    /// The batch size B.
    fn __len__(&self) -> usize {
        self.rows.len()
    }
}

/// The display of a `jam.SessionPrediction`: the frame predicted from, on the session's map,
/// with each pair's modes (fallbacks dashed grey, with their reasons) as seen from that frame
/// (the one-frame timeline of `jam replay --html`).
#[pyclass(module = "jam._jam", name = "SessionDisplay", frozen)]
pub struct SessionDisplay {
    map: Arc<HdMap>,
    frame: Arc<Frame>,
    step: i64,
    pairs: Vec<PairResult>,
    /// The timeline, built on the first picture.
    timeline: Mutex<Option<Arc<Timeline>>>,
}

impl SessionDisplay {
    /// The pairs drawn (both agents are objects of the frame) and, for the others, why not.
    fn shown(&self) -> jam::Result<(Vec<ReplayPrediction>, Vec<String>)> {
        let (shown, left_out) = ReplayPrediction::of_frame(&self.frame, &self.pairs)?;
        let left_out = left_out
            .into_iter()
            .map(|(p, missing)| {
                let [a, b] = p.track_ids;
                let outcome = match p.fallback() {
                    Some(reason) => format!("fallback: {reason}"),
                    None => "predicted".into(),
                };
                format!("pair ({a}, {b}) ({outcome}): track {missing} is not in this frame")
            })
            .collect();
        Ok((shown, left_out))
    }

    /// The one-frame timeline (built once).
    fn timeline(&self) -> jam::Result<Arc<Timeline>> {
        let mut cached = lock(&self.timeline);
        if let Some(t) = cached.as_ref() {
            return Ok(Arc::clone(t));
        }
        let (shown, _) = self.shown()?;
        let title = format!("session step {}", self.step);
        let mut builder = ReplayBuilder::new((*self.map).clone(), Some(title));
        builder.push(&self.frame, shown)?;
        let timeline = Arc::new(builder.finish()?);
        *cached = Some(Arc::clone(&timeline));
        Ok(timeline)
    }

    fn draw(
        &self,
        py: Python<'_>,
        format: Format,
        options: &jam::sinks::render::motion::AnimationOptions,
    ) -> PyResult<Vec<u8>> {
        py.detach(|| pictures::timeline_picture(&*self.timeline()?, format, options))
            .py(py)
    }
}

#[pymethods]
impl SessionDisplay {
    /// The frame with its pairs' predictions in `format` (`"png"`, `"svg"`: the still;
    /// `"gif"`, `"html"`: the one-frame animation, the viewer); the bytes, or None after
    /// writing them to `path`.
    #[pyo3(signature = (format = "png", path = None, *, width = 800, height = 800,
        pixels_per_metre = 5.0, fps = 10.0, modes = None, legend = true))]
    #[allow(clippy::too_many_arguments)]
    fn render(
        &self,
        py: Python<'_>,
        format: &str,
        path: Option<PathBuf>,
        width: u32,
        height: u32,
        pixels_per_metre: f32,
        fps: f32,
        modes: Option<Vec<usize>>,
        legend: bool,
    ) -> PyResult<Option<Py<PyBytes>>> {
        let format = Format::read(py, format)?;
        let options = animation_options(width, height, pixels_per_metre, fps, modes, legend);
        let bytes = self.draw(py, format, &options)?;
        pictures::deliver(py, &bytes, path)
    }

    /// Jupyter's HTML: the viewer of the frame in an iframe, with a caption naming the pairs
    /// that could not be drawn (an agent not in the frame) when there are any.
    fn html(&self, py: Python<'_>) -> PyResult<String> {
        let options = jam::sinks::render::motion::AnimationOptions::default();
        let html = self.draw(py, Format::Html, &options)?;
        let (_, left_out) = self.shown().py(py)?;
        let caption = (!left_out.is_empty())
            .then(|| format!("jam.SessionPrediction: not drawn: {}", left_out.join("; ")));
        let picture = RenderOptions::default();
        Ok(pictures::captioned_iframe(
            caption.as_deref(),
            &String::from_utf8_lossy(&html),
            picture.width,
            picture.height,
        ))
    }

    /// Jupyter's PNG: the frame as a still.
    fn png<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        let options = jam::sinks::render::motion::AnimationOptions::default();
        let png = self.draw(py, Format::Png, &options)?;
        Ok(PyBytes::new(py, &png))
    }

    /// The pairs that cannot be drawn (an agent not in the frame), each with the reason.
    fn left_out(&self, py: Python<'_>) -> PyResult<Vec<String>> {
        Ok(self.shown().py(py)?.1)
    }
}

//! `jam.Session`: the crate's 10 Hz loop (`jam::session`) for Python — tracker frames in,
//! predictions within a deadline out, on an HD map indexed once.

use crate::arrays::output;
use crate::convert::{lock, read_frame, type_label, value};
use crate::display::take_raw;
use crate::errors::{IntoPy, invalid};
use crate::predictor::PyPredictor;
use crate::sumo::PyNetwork;
use crate::womd::PyScenario;
use jam::scene::HdMap;
use jam::session::{
    AroundPolicy, FallbackReason, Frame, FramePrediction, PairOutcome, PairResult, Session,
    SessionOptions,
};
use jam::sources::lanelet2::GeoOrigin;
use jam::sources::map::{MapFile, MapOptions};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::path::PathBuf;
use std::sync::{Arc, Mutex};
use std::time::Duration;

/// A tracker session on an HD map: `jam.Session(predictor, map, *, origin=None,
/// deadline_ms=None, max_batch=8, min_history_steps=2)`. The map is a `jam.womd.Scenario`
/// (its map part), a `jam.sumo.Network` (its converted map) or the path of a map file, in
/// the format its name says: `.json` (`ScenarioInput` or `HdMap` JSON), `.tfrecord` (WOMD:
/// its first scenario's map), `.osm` (Lanelet2; `origin=(lat, lon)` projects nodes without
/// local coordinates) or `.net.xml` (SUMO). It is checked and indexed once here; what the
/// map file's reader warned about is `map_warnings`. A session is meant to be driven by one
/// thread (calls from several are serialised); any number of sessions may share one
/// predictor. `predict` and `predict_around` release the GIL; their results
/// (`jam.SessionPrediction`) draw the frame they were predicted from on this map.
#[pyclass(module = "jam", name = "Session", frozen)]
pub struct PySession {
    inner: Mutex<State>,
    /// The map as given (the session holds only its index), for the results' pictures.
    map: Arc<HdMap>,
    /// What the map file's reader warned about (none for a map given as an object).
    map_warnings: Vec<String>,
}

/// The session and the latest frame it took.
struct State {
    session: Session,
    frame: Option<Arc<Frame>>,
}

/// A deadline in milliseconds: None is none; negative, NaN, infinite or too large is an
/// error.
fn deadline(py: Python<'_>, ms: Option<f64>) -> PyResult<Option<Duration>> {
    let Some(ms) = ms else {
        return Ok(None);
    };
    if !ms.is_finite() || ms < 0.0 {
        return Err(invalid(
            py,
            format!("deadline_ms {ms} is not a finite number >= 0 (None: no deadline)"),
        ));
    }
    Duration::try_from_secs_f64(ms / 1000.0)
        .map(Some)
        .map_err(|_| invalid(py, format!("deadline_ms {ms} is too large")))
}

/// `origin=(lat, lon)` (degrees).
fn geo_origin(origin: &Bound<'_, PyAny>) -> PyResult<GeoOrigin> {
    let degrees: Vec<f64> = value(origin, "origin")?;
    match degrees[..] {
        [lat, lon] => Ok(GeoOrigin { lat, lon }),
        _ => Err(invalid(
            origin.py(),
            format!(
                "origin: expected (lat, lon) in degrees, got {} values",
                degrees.len()
            ),
        )),
    }
}

/// The path of a map file, or an `InvalidInputError` listing what `map` takes.
fn map_path(map: &Bound<'_, PyAny>) -> PyResult<PathBuf> {
    map.extract::<PathBuf>().map_err(|_| {
        invalid(
            map.py(),
            format!(
                "map: expected a jam.womd.Scenario, a jam.sumo.Network or the path of a map file \
                 (.json: ScenarioInput or HdMap JSON; .tfrecord: WOMD, its first scenario's map; \
                 .osm: Lanelet2; .net.xml: SUMO), got {}",
                type_label(map)
            ),
        )
    })
}

/// One pair's result as a dict (see `PySession::predict`). The raw tensors move into the
/// dict's arrays; what is left of `p` is what its picture draws.
fn pair_dict<'py>(py: Python<'py>, p: &mut PairResult) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("track_ids", (p.track_ids[0], p.track_ids[1]))?;
    match &mut p.outcome {
        PairOutcome::Predicted(m) => {
            let (k, t) = (m.modes.len(), m.raw.future_len);
            let pose = m.pose;
            let mut trajectories = Vec::with_capacity(k * 2 * t * 6);
            for mode in &m.modes {
                for agent in &mode.agents {
                    for q in &agent.scene {
                        let (x, y, heading) = match &pose {
                            Some(pose) => q.global(pose),
                            None => (f64::from(q.x), f64::from(q.y), q.heading),
                        };
                        trajectories.extend([
                            x,
                            y,
                            f64::from(heading),
                            f64::from(q.speed),
                            f64::from(q.std_x),
                            f64::from(q.std_y),
                        ]);
                    }
                }
            }
            let probabilities: Vec<f32> = m.modes.iter().map(|m| m.probability).collect();
            let index: Vec<i64> = m.modes.iter().map(|m| m.index as i64).collect();
            let joint_probs = m.probabilities_in_network_order();
            let r = take_raw(m);
            let (mm, km) = (r.marginal_modes, r.joint_modes);
            let raw = PyDict::new(py);
            raw.set_item(
                "marginal_interactions",
                output(py, r.marginal_interactions, &[2, mm, t, 4])?,
            )?;
            raw.set_item("marginal_scores", output(py, r.marginal_scores, &[2, mm])?)?;
            raw.set_item(
                "joint_interactions",
                output(py, r.joint_interactions, &[2, km, t, 4])?,
            )?;
            raw.set_item("joint_scores", output(py, r.joint_scores, &[2, km])?)?;
            d.set_item("predicted", true)?;
            d.set_item("fallback", py.None())?;
            d.set_item("reason", py.None())?;
            d.set_item("probabilities", output(py, probabilities, &[k])?)?;
            d.set_item("mode_index", output(py, index, &[k])?)?;
            d.set_item("trajectories", output(py, trajectories, &[k, 2, t, 6])?)?;
            d.set_item("joint_probs", output(py, joint_probs, &[k])?)?;
            d.set_item("raw", raw)?;
            d.set_item("pose", pose.map(|p| (p.x, p.y, p.heading)))?;
        }
        PairOutcome::Fallback { reason, agents } => {
            let t = agents[0].len();
            let trajectories: Vec<f64> = agents
                .iter()
                .flatten()
                .flat_map(|q| {
                    [
                        f64::from(q.x),
                        f64::from(q.y),
                        f64::from(q.heading),
                        f64::from(q.speed),
                        f64::from(q.std_x),
                        f64::from(q.std_y),
                    ]
                })
                .collect();
            let code = match reason {
                FallbackReason::Deadline => "deadline",
                FallbackReason::ShortHistory { .. } => "short_history",
                FallbackReason::NoCurrentState { .. } => "no_current_state",
                FallbackReason::Scene { .. } => "scene",
                FallbackReason::Inference { .. } => "inference",
            };
            d.set_item("predicted", false)?;
            d.set_item("fallback", code)?;
            d.set_item("reason", reason.to_string())?;
            d.set_item("probabilities", output(py, vec![1f32], &[1])?)?;
            d.set_item("mode_index", output(py, vec![0i64], &[1])?)?;
            d.set_item("trajectories", output(py, trajectories, &[1, 2, t, 6])?)?;
            d.set_item("joint_probs", py.None())?;
            d.set_item("raw", py.None())?;
            d.set_item("pose", py.None())?;
        }
    }
    Ok(d)
}

/// `p` as a `jam.SessionPrediction`, drawn on `map` at `frame`.
fn prediction_dict<'py>(
    py: Python<'py>,
    mut p: FramePrediction,
    map: &Arc<HdMap>,
    frame: Option<Arc<Frame>>,
) -> PyResult<Bound<'py, PyDict>> {
    let ms = |d: Duration| d.as_secs_f64() * 1000.0;
    let pairs = PyList::empty(py);
    for pair in &mut p.pairs {
        pairs.append(pair_dict(py, pair)?)?;
    }
    // A prediction needs a frame, so `frame` is there; an empty one draws nothing otherwise.
    let frame = frame.unwrap_or_default();
    let d = crate::display::session_prediction(py, Arc::clone(map), frame, p.step, p.pairs)?;
    d.set_item("time", p.time)?;
    d.set_item("step", p.step)?;
    let timing = PyDict::new(py);
    timing.set_item("scenes_ms", ms(p.timing.scenes))?;
    timing.set_item("network_ms", ms(p.timing.network))?;
    timing.set_item("total_ms", ms(p.timing.total))?;
    d.set_item("timing", timing)?;
    d.set_item("pairs", pairs)?;
    Ok(d)
}

#[pymethods]
impl PySession {
    #[new]
    #[pyo3(signature = (predictor, map, *, origin = None, deadline_ms = None, max_batch = 8,
                        min_history_steps = 2))]
    fn new(
        py: Python<'_>,
        predictor: &Bound<'_, PyPredictor>,
        map: &Bound<'_, PyAny>,
        origin: Option<&Bound<'_, PyAny>>,
        deadline_ms: Option<f64>,
        max_batch: usize,
        min_history_steps: usize,
    ) -> PyResult<Self> {
        let options = SessionOptions {
            deadline: deadline(py, deadline_ms)?,
            max_batch,
            min_history_steps,
            ..SessionOptions::default()
        };
        let predictor = predictor.get().shared();
        let origin = origin.map(geo_origin).transpose()?;
        let given = if let Ok(s) = map.cast::<PyScenario>() {
            Some(HdMap::from_scenario(&s.get().input()))
        } else if let Ok(n) = map.cast::<PyNetwork>() {
            Some(n.get().map())
        } else {
            None
        };
        let source = match given {
            Some(_) if origin.is_some() => {
                return Err(invalid(
                    py,
                    "origin: applies to a Lanelet2 map file (.osm) only, not a map object",
                ));
            }
            Some(map) => Ok(map),
            None => Err(map_path(map)?),
        };
        let (session, map, map_warnings) = py
            .detach(move || {
                let (map, warnings) = match source {
                    Ok(map) => (map, Vec::new()),
                    Err(path) => {
                        let file = MapFile::read(path, &MapOptions { origin })?;
                        let warnings = file.warnings().to_vec();
                        (file.into_hd_map(), warnings)
                    }
                };
                Ok((Session::new(predictor, &map, options)?, map, warnings))
            })
            .py(py)?;
        Ok(PySession {
            inner: Mutex::new(State {
                session,
                frame: None,
            }),
            map: Arc::new(map),
            map_warnings,
        })
    }

    /// What the reader of the map file warned about (items it left out, ...), one line per
    /// warning naming the item; empty for a map given as an object.
    #[getter]
    fn map_warnings(&self) -> Vec<String> {
        self.map_warnings.clone()
    }

    /// Takes one tracker frame: `time` (s), `objects` (a list of dicts with `id`,
    /// `object_type`, `x`, `y`, optional `z`, `heading`, `vx`, `vy`, `length`, `width`,
    /// `height`), `signals` (None, or a list of dicts with `lane`, `state`, `stop_point`
    /// (x, y[, z]))). Returns `{step, missed_steps, agents, dropped}`. A refused frame raises
    /// `jam.InvalidInputError` and leaves the session unchanged.
    #[pyo3(signature = (time, objects, signals = None))]
    fn observe<'py>(
        &self,
        py: Python<'py>,
        time: &Bound<'py, PyAny>,
        objects: &Bound<'py, PyAny>,
        signals: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let frame = read_frame(time, objects, signals)?;
        let report = py
            .detach(|| {
                let mut state = lock(&self.inner);
                let report = state.session.observe(&frame)?;
                state.frame = Some(Arc::new(frame));
                Ok(report)
            })
            .py(py)?;
        let d = PyDict::new(py);
        d.set_item("step", report.step)?;
        d.set_item("missed_steps", report.missed_steps)?;
        d.set_item("agents", report.agents)?;
        d.set_item("dropped", report.dropped)?;
        Ok(d)
    }

    /// Predicts `pairs` (a list of (track id, track id), priority order) from the latest
    /// frame, releasing the GIL. Returns a `jam.SessionPrediction` (a dict: `{time, step,
    /// timing, pairs}`; see the stubs for a pair's keys) that draws that frame.
    fn predict<'py>(
        &self,
        py: Python<'py>,
        pairs: Vec<(i64, i64)>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let (out, frame) = py
            .detach(|| {
                let mut state = lock(&self.inner);
                let out = state.session.predict(&pairs)?;
                Ok((out, state.frame.clone()))
            })
            .py(py)?;
        prediction_dict(py, out, &self.map, frame)
    }

    /// Predicts the ego with its `k` most relevant partners within `max_distance` m (ranked by
    /// closest approach over `horizon` s), ego as agent 0, releasing the GIL.
    #[pyo3(signature = (ego, k = 4, max_distance = 60.0, horizon = 8.0))]
    fn predict_around<'py>(
        &self,
        py: Python<'py>,
        ego: i64,
        k: usize,
        max_distance: f64,
        horizon: f64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let policy = AroundPolicy {
            k,
            max_distance,
            horizon,
        };
        let (out, frame) = py
            .detach(|| {
                let mut state = lock(&self.inner);
                let out = state.session.predict_around(ego, &policy)?;
                Ok((out, state.frame.clone()))
            })
            .py(py)?;
        prediction_dict(py, out, &self.map, frame)
    }

    /// The pairs `predict_around` would predict, most relevant first.
    #[pyo3(signature = (ego, k = 4, max_distance = 60.0, horizon = 8.0))]
    fn pairs_around(
        &self,
        py: Python<'_>,
        ego: i64,
        k: usize,
        max_distance: f64,
        horizon: f64,
    ) -> PyResult<Vec<(i64, i64)>> {
        let policy = AroundPolicy {
            k,
            max_distance,
            horizon,
        };
        py.detach(|| lock(&self.inner).session.pairs_around(ego, &policy))
            .py(py)
    }

    /// Measures the cost per pair (one synthetic pair through the network) before the first
    /// frame; returns the milliseconds it took. Releases the GIL.
    fn warm_up(&self, py: Python<'_>) -> PyResult<f64> {
        let took = py.detach(|| lock(&self.inner).session.warm_up()).py(py)?;
        Ok(took.as_secs_f64() * 1000.0)
    }

    /// The time budget of each predict call in milliseconds, or None (no deadline).
    #[getter]
    fn get_deadline_ms(&self) -> Option<f64> {
        lock(&self.inner)
            .session
            .options()
            .deadline
            .map(|d| d.as_secs_f64() * 1000.0)
    }

    #[setter]
    fn set_deadline_ms(&self, py: Python<'_>, value: Option<f64>) -> PyResult<()> {
        let d = deadline(py, value)?;
        lock(&self.inner).session.set_deadline(d);
        Ok(())
    }

    /// (time, step) of the latest frame, or None before the first.
    #[getter]
    fn now(&self) -> Option<(f64, i64)> {
        lock(&self.inner).session.now()
    }

    fn __repr__(&self) -> String {
        let state = lock(&self.inner);
        let s = &state.session;
        let now = s
            .now()
            .map_or_else(|| "None".to_string(), |(t, k)| format!("{t} s (step {k})"));
        let deadline = s.options().deadline.map_or_else(
            || "None".to_string(),
            |d| format!("{} ms", d.as_secs_f64() * 1000.0),
        );
        format!(
            "jam.Session({} agents, now {now}, deadline {deadline})",
            s.agents().len()
        )
    }
}

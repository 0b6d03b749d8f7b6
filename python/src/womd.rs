//! `jam.womd`: Scenario TFRecords (streamed, CRC-checked) and the reference preprocessing.

use crate::arrays::output;
use crate::convert::{lock, type_label};
use crate::errors::{IntoPy, invalid, to_py};
use jam::scene::{NpzData, PairArrays, PairMode, SceneBuilder};
use jam::{Result, ScenarioInput};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use std::collections::VecDeque;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};

/// A stream of decoded scenarios.
type Scenarios = Box<dyn Iterator<Item = Result<ScenarioInput>> + Send>;

/// One decoded `waymo.open_dataset.Scenario`: `scenario_id`, `current_time_index`, `tracks`,
/// `tracks_to_predict` (track indices), `objects_of_interest` (track ids), and
/// `ground_truth()` (the tracks as the metrics op's ground-truth arrays).
#[pyclass(module = "jam.womd", name = "Scenario", frozen)]
pub struct PyScenario {
    input: Arc<ScenarioInput>,
}

/// One track of a `Scenario`: `index` (its position in `Scenario.tracks`), `id`,
/// `object_type` (0 unset, 1 vehicle, 2 pedestrian, 3 cyclist, 4 other), `states` (float64
/// [T, 9]: x, y, z, heading, vx, vy, length, width, height) and `valid` (bool [T]).
#[pyclass(module = "jam.womd", name = "Track", frozen)]
pub struct PyTrack {
    input: Arc<ScenarioInput>,
    index: usize,
}

impl PyScenario {
    /// The decoded scenario.
    pub(crate) fn input(&self) -> Arc<ScenarioInput> {
        Arc::clone(&self.input)
    }
}

#[pymethods]
impl PyScenario {
    #[getter]
    fn scenario_id(&self) -> String {
        self.input.scenario_id.clone()
    }

    #[getter]
    fn current_time_index(&self) -> usize {
        self.input.current_time_index
    }

    #[getter]
    fn tracks(&self) -> Vec<PyTrack> {
        (0..self.input.tracks.len())
            .map(|index| PyTrack {
                input: Arc::clone(&self.input),
                index,
            })
            .collect()
    }

    #[getter]
    fn tracks_to_predict(&self) -> Vec<usize> {
        self.input.tracks_to_predict.clone()
    }

    #[getter]
    fn objects_of_interest(&self) -> Vec<i64> {
        self.input.objects_of_interest.clone()
    }

    /// Every track as the ground-truth inputs of `jam.metrics.motion_metrics`, for a batch
    /// axis to be added: `ground_truth_trajectory` float32 [A, T, 7] (x, y, length, width,
    /// heading, vx, vy), `ground_truth_is_valid` bool [A, T], `object_type` and `object_id`
    /// int64 [A]; agent a is `tracks[a]`.
    fn ground_truth<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let tracks = &self.input.tracks;
        let (a, t) = (
            tracks.len(),
            tracks.iter().map(|t| t.states.len()).max().unwrap_or(0),
        );
        let mut trajectory = vec![0f32; a * t * 7];
        let mut valid = vec![false; a * t];
        for (i, track) in tracks.iter().enumerate() {
            for (j, s) in track.states.iter().enumerate() {
                let row = &mut trajectory[(i * t + j) * 7..][..7];
                row.copy_from_slice(&[
                    s.x as f32, s.y as f32, s.length, s.width, s.heading, s.vx, s.vy,
                ]);
                valid[i * t + j] = s.valid;
            }
        }
        let d = PyDict::new(py);
        d.set_item(
            "ground_truth_trajectory",
            output(py, trajectory, &[a, t, 7])?,
        )?;
        d.set_item("ground_truth_is_valid", output(py, valid, &[a, t])?)?;
        let types = tracks.iter().map(|t| i64::from(t.object_type)).collect();
        d.set_item("object_type", output(py, types, &[a])?)?;
        let ids = tracks.iter().map(|t| t.id).collect();
        d.set_item("object_id", output(py, ids, &[a])?)?;
        Ok(d)
    }

    /// The scenario as the frames a tracker would have reported (`jam.Session.observe`'s
    /// arguments): one dict per step, `time` = 0.1·step s, `objects` (the tracks valid at that
    /// step, in track order) and `signals` (the step's traffic-signal states).
    fn frames<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        jam::session::scenario_frames(&self.input)
            .iter()
            .map(|f| crate::convert::frame_dict(py, f))
            .collect()
    }

    fn __len__(&self) -> usize {
        self.input.tracks.len()
    }

    /// Jupyter's rich display: the interactive viewer of the first test-style pair (no
    /// prediction; `jam.render(scenario, "html", predictor=...)` adds one), in an iframe.
    fn _repr_html_(&self, py: Python<'_>) -> PyResult<String> {
        let html = crate::pictures::scenario_display(py, Arc::clone(&self.input), "html")?;
        let options = jam::sinks::render::RenderOptions::default();
        Ok(crate::pictures::iframe(
            &String::from_utf8_lossy(&html),
            options.width,
            options.height,
        ))
    }

    /// Jupyter's PNG display: the still of the first test-style pair (no prediction).
    fn _repr_png_<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyBytes>> {
        let png = crate::pictures::scenario_display(py, Arc::clone(&self.input), "png")?;
        Ok(pyo3::types::PyBytes::new(py, &png))
    }

    fn __repr__(&self) -> String {
        format!(
            "jam.womd.Scenario({:?}: {} tracks, tracks_to_predict {:?}, objects_of_interest {:?})",
            self.input.scenario_id,
            self.input.tracks.len(),
            self.input.tracks_to_predict,
            self.input.objects_of_interest
        )
    }
}

impl PyTrack {
    fn track(&self) -> &jam::scene::input::Track {
        &self.input.tracks[self.index]
    }
}

#[pymethods]
impl PyTrack {
    #[getter]
    fn index(&self) -> usize {
        self.index
    }

    #[getter]
    fn id(&self) -> i64 {
        self.track().id
    }

    #[getter]
    fn object_type(&self) -> i32 {
        self.track().object_type
    }

    #[getter]
    fn states<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let states = &self.track().states;
        let data = states
            .iter()
            .flat_map(|s| {
                [
                    s.x,
                    s.y,
                    s.z,
                    s.heading as f64,
                    s.vx as f64,
                    s.vy as f64,
                    s.length as f64,
                    s.width as f64,
                    s.height as f64,
                ]
            })
            .collect();
        output(py, data, &[states.len(), 9])
    }

    #[getter]
    fn valid<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let states = &self.track().states;
        output(
            py,
            states.iter().map(|s| s.valid).collect(),
            &[states.len()],
        )
    }

    fn __repr__(&self) -> String {
        let t = self.track();
        format!(
            "jam.womd.Track(index {}, id {}, object_type {}, {} states)",
            self.index,
            t.id,
            t.object_type,
            t.states.len()
        )
    }
}

/// The iterator `jam.womd.scenarios` returns.
#[pyclass(module = "jam.womd", name = "ScenarioIterator", frozen)]
pub struct ScenarioIterator {
    scenarios: Mutex<Scenarios>,
}

#[pymethods]
impl ScenarioIterator {
    fn __iter__(slf: PyRef<'_, Self>) -> PyRef<'_, Self> {
        slf
    }

    fn __next__(&self, py: Python<'_>) -> PyResult<Option<PyScenario>> {
        let next = py.detach(|| lock(&self.scenarios).next());
        match next {
            None => Ok(None),
            Some(scenario) => Ok(Some(PyScenario {
                input: Arc::new(scenario.py(py)?),
            })),
        }
    }
}

fn open(py: Python<'_>, path: PathBuf) -> PyResult<Scenarios> {
    let scenarios = py
        .detach(move || jam::sources::womd::read_scenarios(path))
        .py(py)?;
    Ok(Box::new(scenarios))
}

/// Streams the scenarios of a TFRecord file, one record at a time, CRC-checked.
#[pyfunction]
pub fn scenarios(py: Python<'_>, path: PathBuf) -> PyResult<ScenarioIterator> {
    Ok(ScenarioIterator {
        scenarios: Mutex::new(open(py, path)?),
    })
}

/// Where a pair stream is.
struct PairState {
    scenarios: Scenarios,
    mode: PairMode,
    out_dir: Option<PathBuf>,
    /// Pairs of the current scenario not yet handed out.
    pending: VecDeque<(String, Result<PairArrays>)>,
}

impl PairState {
    /// The next pair (its name, and its arrays or its error), written to `out_dir` if set.
    fn next(&mut self) -> Option<(String, Result<PairArrays>)> {
        loop {
            if let Some((name, built)) = self.pending.pop_front() {
                let built = match (&self.out_dir, built) {
                    (Some(dir), Ok(arrays)) => arrays
                        .write_npz(dir.join(format!("{name}.npz")))
                        .map(|()| arrays),
                    (_, built) => built,
                };
                return Some((name, built));
            }
            let scenario = match self.scenarios.next()? {
                Ok(s) => s,
                Err(e) => return Some((String::new(), Err(e))),
            };
            let built = SceneBuilder::new(&scenario).and_then(|b| b.build_all(self.mode));
            match built {
                Ok(pairs) => self.pending.extend(
                    pairs
                        .into_iter()
                        .map(|(pair, r)| (pair.file_stem(&scenario.scenario_id), r)),
                ),
                Err(e) => return Some((scenario.scenario_id.clone(), Err(e))),
            }
        }
    }
}

/// The arrays of one pair, as the reference's `.npz` holds them.
fn pair_dict<'py>(py: Python<'py>, arrays: &PairArrays) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for a in arrays.npz_arrays() {
        let value = match a.data {
            NpzData::F32(v) => output(py, v.to_vec(), &a.shape)?,
            NpzData::F64(v) => output(py, v.to_vec(), &a.shape)?,
            NpzData::I64(v) => output(py, v.to_vec(), &a.shape)?,
        };
        d.set_item(a.name, value)?;
    }
    Ok(d)
}

/// The iterator behind `jam.womd.pairs`: `(name, arrays, None)` per built pair and
/// `(name, None, error)` per pair or scenario that could not be built.
#[pyclass(module = "jam.womd", name = "PairIterator", frozen)]
pub struct PairIterator {
    state: Mutex<PairState>,
}

#[pymethods]
impl PairIterator {
    fn __iter__(slf: PyRef<'_, Self>) -> PyRef<'_, Self> {
        slf
    }

    fn __next__<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyTuple>>> {
        let Some((name, built)) = py.detach(|| lock(&self.state).next()) else {
            return Ok(None);
        };
        let name = name.into_pyobject(py)?.into_any();
        let none = || py.None().into_bound(py);
        let (arrays, error) = match built {
            Ok(arrays) => (pair_dict(py, &arrays)?.into_any(), none()),
            Err(e) => (
                none(),
                to_py(py, e).into_value(py).into_bound(py).into_any(),
            ),
        };
        Ok(Some(PyTuple::new(py, [name, arrays, error])?))
    }
}

/// The pairs of a TFRecord file or of one decoded scenario.
#[pyfunction]
#[pyo3(signature = (source, test_mode = false, out_dir = None))]
pub fn pair_stream(
    py: Python<'_>,
    source: &Bound<'_, PyAny>,
    test_mode: bool,
    out_dir: Option<PathBuf>,
) -> PyResult<PairIterator> {
    let scenarios: Scenarios = match source.cast::<PyScenario>() {
        Ok(s) => {
            let input = ScenarioInput::clone(&s.get().input);
            Box::new(std::iter::once(Ok(input)))
        }
        Err(_) => {
            let path = source.extract::<PathBuf>().map_err(|_| {
                invalid(
                    py,
                    format!(
                        "source: expected a jam.womd.Scenario or the path of a WOMD .tfrecord \
                         file, got {}",
                        type_label(source)
                    ),
                )
            })?;
            open(py, path)?
        }
    };
    if let Some(dir) = &out_dir {
        std::fs::create_dir_all(dir)
            .map_err(|e| jam::Error::io(dir, e))
            .py(py)?;
    }
    let mode = if test_mode {
        PairMode::Test
    } else {
        PairMode::Training
    };
    Ok(PairIterator {
        state: Mutex::new(PairState {
            scenarios,
            mode,
            out_dir,
            pending: VecDeque::new(),
        }),
    })
}

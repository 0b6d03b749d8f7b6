//! `jam.Predictor`: weights in, the reference's output arrays out.

use crate::arrays::{Input, output};
use crate::display::take_raw;
use crate::errors::{IntoPy, invalid};
use jam::scene::{
    CROSSWALK_DIM, CROSSWALK_POINTS, CROSSWALKS, HISTORY, LANE_DIM, LANE_POINTS, LANES, NEIGHBORS,
    PREDICTED, STATE_DIM,
};
use jam::{JointModes, PredictorOptions, Scene, SceneArrays, SceneMeta};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyMapping};
use std::path::PathBuf;
use std::sync::Arc;

/// The four model inputs, each with its per-scene shape.
const INPUTS: [(&str, &[usize]); 4] = [
    ("ego_state", &[HISTORY, STATE_DIM]),
    ("neighbors_state", &[NEIGHBORS, HISTORY, STATE_DIM]),
    ("map_lanes", &[PREDICTED, LANES, LANE_POINTS, LANE_DIM]),
    (
        "map_crosswalks",
        &[PREDICTED, CROSSWALKS, CROSSWALK_POINTS, CROSSWALK_DIM],
    ),
];

/// A loaded JAM model: a `.safetensors` file with the reference's key names (f32, f16 or
/// bf16) or a reference training checkpoint (told apart by the file's first bytes); the
/// configuration is inferred from the weight shapes. It computes in float32 on the CPU,
/// reproducing the reference model, and releases the GIL while predicting.
#[pyclass(module = "jam", name = "Predictor", frozen)]
pub struct PyPredictor {
    inner: Arc<jam::Predictor>,
    weights_path: PathBuf,
}

/// What `predict` reads: scenes' arrays, or reference `.npz` files.
enum Source {
    Arrays(Vec<SceneArrays>),
    Files(Vec<PathBuf>),
}

/// Copies the batched arrays of `inputs` into one [`SceneArrays`] per batch row.
fn read_arrays(inputs: &Bound<'_, PyMapping>) -> PyResult<Vec<SceneArrays>> {
    let py = inputs.py();
    let mut batch: Option<usize> = None;
    let mut columns: Vec<Vec<Vec<f32>>> = Vec::with_capacity(INPUTS.len());
    for (name, scene_shape) in INPUTS {
        let value = inputs.get_item(name).map_err(|_| {
            let hint = if inputs.contains("ego").unwrap_or(false) {
                "; for the arrays of a pair file, pass jam.womd.model_inputs(pair)"
            } else {
                ""
            };
            invalid(
                py,
                format!(
                    "inputs has no array `{name}` (expected the four reference inputs \
                     ego_state, neighbors_state, map_lanes, map_crosswalks{hint})"
                ),
            )
        })?;
        let array = Input::<f32>::read(&value, name)?;
        let shape = array.shape();
        let b = shape.first().copied().unwrap_or(0);
        if shape.len() != scene_shape.len() + 1 || shape[1..] != *scene_shape {
            let mut message = format!(
                "{name}: expected shape [B, {}], found {shape:?}",
                scene_shape
                    .iter()
                    .map(usize::to_string)
                    .collect::<Vec<_>>()
                    .join(", ")
            );
            if matches!(name, "map_lanes" | "map_crosswalks") && shape.len() == 5 {
                message.push_str(
                    " (a reference .npz stores 300 lane / 100 crosswalk points; pass the \
                     file's path, or take [:, :, :, :200:2] / [:, :, :, :100:2] as the \
                     reference loader does)",
                );
            }
            return Err(invalid(py, message));
        }
        match batch {
            None => batch = Some(b),
            Some(first) if first != b => {
                return Err(invalid(
                    py,
                    format!(
                        "{name} has {b} batch rows, ego_state has {first}: every input needs \
                         the same batch size"
                    ),
                ));
            }
            Some(_) => {}
        }
        let data = array.data();
        let per_scene: usize = scene_shape.iter().product();
        columns.push(data.chunks_exact(per_scene).map(<[f32]>::to_vec).collect());
    }
    if batch == Some(0) {
        return Err(invalid(py, "an empty batch (B = 0)"));
    }
    let mut columns = columns.into_iter();
    let mut next = || columns.next().unwrap_or_default().into_iter();
    let (ego, neighbors, lanes, crosswalks) = (next(), next(), next(), next());
    Ok(ego
        .zip(neighbors)
        .zip(lanes)
        .zip(crosswalks)
        .map(
            |(((ego_state, neighbors_state), map_lanes), map_crosswalks)| SceneArrays {
                ego_state,
                neighbors_state,
                map_lanes,
                map_crosswalks,
            },
        )
        .collect())
}

/// `e` as an error about batch row `row`, of the same kind and variant: an input error keeps
/// its fields, its `what` (or message) prefixed with the row; other errors are returned as
/// they are.
fn in_row(row: usize, e: jam::Error) -> jam::Error {
    use jam::Error as E;
    let named = |what: String| format!("batch row {row}: {what}");
    match e {
        E::Shape {
            what,
            expected,
            found,
        } => E::Shape {
            what: named(what),
            expected,
            found,
        },
        E::NonFinite { what, index, value } => E::NonFinite {
            what: named(what),
            index,
            value,
        },
        E::Category {
            what,
            index,
            value,
            limit,
        } => E::Category {
            what: named(what),
            index,
            value,
            limit,
        },
        E::Invalid(message) => E::Invalid(named(message)),
        other => other,
    }
}

impl Source {
    fn read(inputs: &Bound<'_, PyAny>) -> PyResult<Source> {
        if let Ok(mapping) = inputs.cast::<PyMapping>() {
            return Ok(Source::Arrays(read_arrays(mapping)?));
        }
        if let Ok(path) = inputs.extract::<PathBuf>() {
            return Ok(Source::Files(vec![path]));
        }
        if let Ok(paths) = inputs.extract::<Vec<PathBuf>>() {
            if paths.is_empty() {
                return Err(invalid(inputs.py(), "an empty list of .npz files"));
            }
            return Ok(Source::Files(paths));
        }
        Err(invalid(
            inputs.py(),
            format!(
                "predict takes a dict of the four input arrays or the path(s) of reference \
                 .npz files, not {}",
                inputs.get_type().name()?
            ),
        ))
    }

    /// The validated scenes (the crate's checks: shapes, finite values, categories, both
    /// target agents present).
    fn scenes(self) -> jam::Result<Vec<Scene>> {
        match self {
            Source::Arrays(rows) => rows
                .into_iter()
                .enumerate()
                .map(|(i, arrays)| {
                    Scene::new(arrays, SceneMeta::default()).map_err(|e| in_row(i, e))
                })
                .collect(),
            Source::Files(paths) => paths.iter().map(Scene::from_npz).collect(),
        }
    }
}

impl PyPredictor {
    /// The loaded predictor.
    pub(crate) fn inner(&self) -> &jam::Predictor {
        &self.inner
    }

    /// The loaded predictor, shared (sessions hold it).
    pub(crate) fn shared(&self) -> Arc<jam::Predictor> {
        Arc::clone(&self.inner)
    }
}

#[pymethods]
impl PyPredictor {
    #[new]
    #[pyo3(signature = (weights_path, precision = "f32"))]
    fn new(py: Python<'_>, weights_path: PathBuf, precision: &str) -> PyResult<Self> {
        let path = weights_path.clone();
        let precision: jam::Precision = precision.parse::<jam::Precision>().py(py)?;
        let options = PredictorOptions {
            precision,
            ..PredictorOptions::default()
        };
        let inner = py
            .detach(move || jam::Predictor::load(&path, options))
            .py(py)?;
        Ok(PyPredictor {
            inner: Arc::new(inner),
            weights_path,
        })
    }

    /// The precision asked for at load: `"f32"`, `"int8"` or `"bf16"`.
    #[getter]
    fn precision(&self) -> &'static str {
        self.inner.precision().name()
    }

    /// Which dense layers took the precision: a list of dicts (`layer`, `shape`,
    /// `precision`, `kept_f32`: why it stayed f32, or None).
    fn layer_precisions<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.inner
            .layer_precisions()
            .iter()
            .map(|l| {
                let d = PyDict::new(py);
                d.set_item("layer", &l.layer)?;
                d.set_item("shape", l.shape.to_vec())?;
                d.set_item("precision", l.precision.name())?;
                d.set_item("kept_f32", l.kept_f32)?;
                Ok(d)
            })
            .collect()
    }

    /// The configuration inferred from the weights, as a dict.
    #[getter]
    fn config<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let c = self.inner.config();
        let d = PyDict::new(py);
        d.set_item("encoder_layers", c.encoder_layers)?;
        d.set_item("marginal_modes", c.marginal_modes)?;
        d.set_item("joint_modes", c.joint_modes)?;
        d.set_item("future_len", c.future_len)?;
        d.set_item("predicted_agents", c.predicted_agents)?;
        Ok(d)
    }

    /// The weight file it was loaded from.
    #[getter]
    fn weights_path(&self) -> PathBuf {
        self.weights_path.clone()
    }

    /// Predicts a batch: a dict of the reference's input arrays `ego_state` [B, 11, 9],
    /// `neighbors_state` [B, 33, 11, 9], `map_lanes` [B, 2, 6, 100, 17], `map_crosswalks`
    /// [B, 2, 4, 50, 3], or the path of a reference `.npz` pair file, or a list of them.
    /// Returns a `jam.Prediction` (a dict) of float32 arrays under the reference's names
    /// (`marginal_interactions`, `marginal_scores`, `joint_interactions`, `joint_scores`) plus
    /// `joint_probs` [B, K]; it keeps the scenes and their ranked modes to draw itself.
    /// Invalid scenes raise `jam.InvalidInputError` naming the row and value.
    fn predict<'py>(
        &self,
        py: Python<'py>,
        inputs: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let source = Source::read(inputs)?;
        let (scenes, mut modes) = py
            .detach(|| -> jam::Result<(Vec<Scene>, Vec<JointModes>)> {
                let scenes = source.scenes()?;
                let modes = self.inner.predict_batch(&scenes)?;
                Ok((scenes, modes))
            })
            .py(py)?;
        let c = self.inner.config();
        let (b, a, m, k, t) = (
            modes.len(),
            c.predicted_agents,
            c.marginal_modes,
            c.joint_modes,
            c.future_len,
        );
        let (mut mi, mut ms, mut ji, mut js, mut probs) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for scene in &mut modes {
            probs.extend(scene.probabilities_in_network_order());
            // The picture draws the scene-frame points only.
            for agent in scene.modes.iter_mut().flat_map(|m| m.agents.iter_mut()) {
                agent.global = None;
            }
            let raw = take_raw(scene);
            mi.extend(raw.marginal_interactions);
            ms.extend(raw.marginal_scores);
            ji.extend(raw.joint_interactions);
            js.extend(raw.joint_scores);
        }
        let out = crate::display::prediction(py, scenes.into_iter().zip(modes).collect())?;
        let arrays = [
            ("marginal_interactions", mi, vec![b, a, m, t, 4]),
            ("marginal_scores", ms, vec![b, a, m]),
            ("joint_interactions", ji, vec![b, a, k, t, 4]),
            ("joint_scores", js, vec![b, a, k]),
            ("joint_probs", probs, vec![b, k]),
        ];
        for (name, data, shape) in arrays {
            out.set_item(name, output(py, data, &shape)?)?;
        }
        Ok(out)
    }

    fn __repr__(&self) -> String {
        let c = self.inner.config();
        format!(
            "jam.Predictor({:?}: {} encoder layers, {} marginal and {} joint modes, {} steps)",
            self.weights_path.display().to_string(),
            c.encoder_layers,
            c.marginal_modes,
            c.joint_modes,
            c.future_len
        )
    }
}

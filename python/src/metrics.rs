//! `jam.metrics`: Waymo's interaction metrics from the arrays of its metrics op.

use crate::arrays::{Input, output};
use crate::convert::lock;
use crate::errors::{IntoPy, invalid};
use jam::metrics::{
    ArrayRef, MetricsAccumulator, MotionMetricsConfig, MotionMetricsInputs, op_breakdown_names,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::Mutex;

/// The statistics of scored batches (wrapped by `jam.metrics.Accumulator`).
#[pyclass(module = "jam._jam", name = "Accumulator", frozen)]
pub struct PyAccumulator {
    inner: Mutex<MetricsAccumulator>,
}

/// Parses a configuration given as JSON with Waymo's field names.
fn config_from_json(py: Python<'_>, json: &str) -> PyResult<MotionMetricsConfig> {
    serde_json::from_str(json).map_err(|e| invalid(py, format!("metrics config: {e}")))
}

#[pymethods]
impl PyAccumulator {
    #[new]
    fn new(py: Python<'_>, config_json: &str) -> PyResult<Self> {
        let config = config_from_json(py, config_json)?;
        Ok(PyAccumulator {
            inner: Mutex::new(MetricsAccumulator::new(config).py(py)?),
        })
    }

    /// Scores one batch of the op's arrays; returns the number of joint predictions scored.
    /// Nothing is added if any of them is invalid.
    #[pyo3(signature = (
        prediction_trajectory,
        prediction_score,
        ground_truth_trajectory,
        ground_truth_is_valid,
        prediction_ground_truth_indices,
        prediction_ground_truth_indices_mask,
        object_type,
        object_id = None,
        scenario_id = None,
    ))]
    #[allow(clippy::too_many_arguments)]
    fn add(
        &self,
        py: Python<'_>,
        prediction_trajectory: &Bound<'_, PyAny>,
        prediction_score: &Bound<'_, PyAny>,
        ground_truth_trajectory: &Bound<'_, PyAny>,
        ground_truth_is_valid: &Bound<'_, PyAny>,
        prediction_ground_truth_indices: &Bound<'_, PyAny>,
        prediction_ground_truth_indices_mask: &Bound<'_, PyAny>,
        object_type: &Bound<'_, PyAny>,
        object_id: Option<&Bound<'_, PyAny>>,
        scenario_id: Option<Vec<String>>,
    ) -> PyResult<usize> {
        let pt = Input::<f32>::read(prediction_trajectory, "prediction_trajectory")?;
        let ps = Input::<f32>::read(prediction_score, "prediction_score")?;
        let gt = Input::<f32>::read(ground_truth_trajectory, "ground_truth_trajectory")?;
        let gv = Input::<bool>::read(ground_truth_is_valid, "ground_truth_is_valid")?;
        let gi = Input::<i64>::read(
            prediction_ground_truth_indices,
            "prediction_ground_truth_indices",
        )?;
        let gm = Input::<bool>::read(
            prediction_ground_truth_indices_mask,
            "prediction_ground_truth_indices_mask",
        )?;
        let ot = Input::<i64>::read(object_type, "object_type")?;
        let oi = object_id
            .map(|o| Input::<i64>::read(o, "object_id"))
            .transpose()?;
        let shapes = [
            pt.shape(),
            ps.shape(),
            gt.shape(),
            gv.shape(),
            gi.shape(),
            gm.shape(),
            ot.shape(),
            oi.as_ref().map(Input::shape).unwrap_or_default(),
        ];
        let data = (
            pt.data(),
            ps.data(),
            gt.data(),
            gv.data(),
            gi.data(),
            gm.data(),
            ot.data(),
            oi.as_ref().map(Input::data),
        );
        let inputs = MotionMetricsInputs {
            prediction_trajectory: ArrayRef::new(&data.0, &shapes[0]),
            prediction_score: ArrayRef::new(&data.1, &shapes[1]),
            ground_truth_trajectory: ArrayRef::new(&data.2, &shapes[2]),
            ground_truth_is_valid: ArrayRef::new(&data.3, &shapes[3]),
            prediction_ground_truth_indices: ArrayRef::new(&data.4, &shapes[4]),
            prediction_ground_truth_indices_mask: ArrayRef::new(&data.5, &shapes[5]),
            object_type: ArrayRef::new(&data.6, &shapes[6]),
            object_id: data.7.as_deref().map(|d| ArrayRef::new(d, &shapes[7])),
            scenario_id: scenario_id.as_deref(),
        };
        let config = lock(&self.inner).config().clone();
        let scenarios = inputs.scenarios(&config).py(py)?;
        py.detach(|| -> jam::Result<usize> {
            // Score the batch apart and pool it only if every scenario is valid.
            let mut batch = MetricsAccumulator::new(config)?;
            for s in &scenarios {
                batch.add(s)?;
            }
            lock(&self.inner).merge(batch)?;
            Ok(scenarios.len())
        })
        .py(py)
    }

    /// Pools `other`'s statistics into these (`other` is unchanged).
    fn merge(&self, py: Python<'_>, other: &PyAccumulator) -> PyResult<()> {
        let theirs = lock(&other.inner).clone();
        lock(&self.inner).merge(theirs).py(py)
    }

    /// The state as JSON (exact).
    fn to_json(&self, py: Python<'_>) -> PyResult<String> {
        lock(&self.inner).to_json().py(py)
    }

    /// Restores a state written by `to_json`.
    #[staticmethod]
    fn from_json(py: Python<'_>, state: &str) -> PyResult<Self> {
        Ok(PyAccumulator {
            inner: Mutex::new(MetricsAccumulator::from_json(state).py(py)?),
        })
    }

    /// The configuration as JSON.
    fn config_json(&self, py: Python<'_>) -> PyResult<String> {
        serde_json::to_string(lock(&self.inner).config())
            .map_err(jam::Error::from)
            .py(py)
    }

    /// Joint predictions scored so far.
    #[getter]
    fn scenarios(&self) -> u64 {
        lock(&self.inner).scenarios()
    }

    /// The metrics so far: per breakdown in the op's order (−1 where nothing was scored),
    /// the breakdown names, the averages and the count.
    fn result<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let acc = lock(&self.inner);
        let config = acc.config();
        let report = acc.finish();
        let rows = report.op_breakdowns(config);
        let column = |get: fn(&jam::metrics::BucketMetrics) -> f64| -> Vec<f32> {
            // The op's outputs are float32, as the server rounds them.
            rows.iter()
                .map(|(_, m)| m.as_ref().map_or(-1.0, |m| get(m) as f32))
                .collect()
        };
        let n = rows.len();
        let d = PyDict::new(py);
        d.set_item("breakdown_names", op_breakdown_names(config))?;
        d.set_item("min_ade", output(py, column(|m| m.min_ade), &[n])?)?;
        d.set_item("min_fde", output(py, column(|m| m.min_fde), &[n])?)?;
        d.set_item("miss_rate", output(py, column(|m| m.miss_rate), &[n])?)?;
        d.set_item(
            "overlap_rate",
            output(py, column(|m| m.overlap_rate), &[n])?,
        )?;
        d.set_item(
            "mean_average_precision",
            output(py, column(|m| m.map), &[n])?,
        )?;
        d.set_item(
            "soft_mean_average_precision",
            output(py, column(|m| m.soft_map), &[n])?,
        )?;
        let averages =
            |m: &Option<jam::metrics::BucketMetrics>| -> PyResult<Option<Bound<'py, PyDict>>> {
                let Some(m) = m else { return Ok(None) };
                let a = PyDict::new(py);
                a.set_item("min_ade", m.min_ade)?;
                a.set_item("min_fde", m.min_fde)?;
                a.set_item("miss_rate", m.miss_rate)?;
                a.set_item("overlap_rate", m.overlap_rate)?;
                a.set_item("mean_average_precision", m.map)?;
                a.set_item("soft_mean_average_precision", m.soft_map)?;
                Ok(Some(a))
            };
        d.set_item("avg", averages(&report.avg)?)?;
        d.set_item("vehicle_avg", averages(&report.vehicle_avg)?)?;
        d.set_item("scenarios", report.scenarios)?;
        Ok(d)
    }
}

/// Waymo's breakdown names for a configuration (JSON), in the op's output order.
#[pyfunction]
pub fn breakdown_names(py: Python<'_>, config_json: &str) -> PyResult<Vec<String>> {
    let config = config_from_json(py, config_json)?;
    config.validate().py(py)?;
    Ok(op_breakdown_names(&config))
}

/// A configuration (JSON, missing fields taking the challenge values) parsed, checked and
/// written back in full.
#[pyfunction]
pub fn checked_config_json(py: Python<'_>, config_json: &str) -> PyResult<String> {
    let config = config_from_json(py, config_json)?;
    config.validate().py(py)?;
    serde_json::to_string(&config)
        .map_err(jam::Error::from)
        .py(py)
}

/// The challenge configuration as JSON.
#[pyfunction]
pub fn challenge_config_json(py: Python<'_>) -> PyResult<String> {
    serde_json::to_string(&MotionMetricsConfig::default())
        .map_err(jam::Error::from)
        .py(py)
}

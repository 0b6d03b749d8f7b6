//! Reading a reference-preprocessed `.npz` pair file into a [`Scene`].

use super::{
    CROSSWALK_DIM, CROSSWALK_POINTS, CROSSWALKS, FUTURE, GT_DIM, GroundTruth, HISTORY, LANE_DIM,
    LANE_POINTS, LANES, NEIGHBORS, PREDICTED, Pose, STATE_DIM, Scene, SceneArrays, SceneMeta,
};
use crate::error::{Error, Result};
use candle_core::{DType, Tensor, npy::NpzTensors};
use std::path::Path;

/// Points stored per lane by the reference preprocessing (the loader keeps `[:200:2]`).
pub const NPZ_LANE_POINTS: usize = 300;
/// Points stored per crosswalk by the reference preprocessing (the loader keeps `[:100:2]`).
pub const NPZ_CROSSWALK_POINTS: usize = 100;

fn read(npz: &NpzTensors, path: &Path, name: &str, shape: &[usize]) -> Result<Tensor> {
    let t = npz
        .get(name)
        .map_err(|e| Error::format(path, format!("array `{name}`: {e}")))?
        .ok_or_else(|| Error::format(path, format!("array `{name}` is missing")))?;
    if t.dims() != shape {
        return Err(Error::format(
            path,
            format!(
                "array `{name}`: expected shape {shape:?}, found {:?}",
                t.dims()
            ),
        ));
    }
    Ok(t)
}

fn f32s(t: &Tensor) -> Result<Vec<f32>> {
    Ok(t.to_dtype(DType::F32)?.flatten_all()?.to_vec1::<f32>()?)
}

impl Scene {
    /// Reads a pair file written by the reference preprocessing (`data_process.py`) and applies
    /// the reference loader's slicing: agent 0 from `ego[0]`, `neighbors_state` = `ego[1]`
    /// followed by `neighbors`, lanes `[:, :, :200:2]`, crosswalks `[:, :, :100:2]`.
    ///
    /// The metadata takes the file stem as name, the scenario id from the stem, the pose from
    /// `current_state` (x, y, heading), track ids from `object_index`, object types from
    /// `object_type`, and the ground truth from `gt_future_states` when present (a step is valid
    /// unless its row is all zero, the reference's own convention for these files).
    pub fn from_npz(path: impl AsRef<Path>) -> Result<Scene> {
        let path = path.as_ref();
        let npz = NpzTensors::new(path).map_err(|e| Error::format(path, e))?;
        let ego = read(&npz, path, "ego", &[PREDICTED, HISTORY, STATE_DIM])?;
        let neighbors = read(
            &npz,
            path,
            "neighbors",
            &[NEIGHBORS - 1, HISTORY, STATE_DIM],
        )?;
        let lanes = read(
            &npz,
            path,
            "map_lanes",
            &[PREDICTED, LANES, NPZ_LANE_POINTS, LANE_DIM],
        )?;
        let crosswalks = read(
            &npz,
            path,
            "map_crosswalks",
            &[PREDICTED, CROSSWALKS, NPZ_CROSSWALK_POINTS, CROSSWALK_DIM],
        )?;
        let ego_state = f32s(&ego.get(0)?)?;
        let neighbors_state = f32s(&Tensor::cat(&[ego.narrow(0, 1, 1)?, neighbors], 0)?)?;
        let lane_idx: Vec<u32> = (0..LANE_POINTS as u32).map(|i| 2 * i).collect();
        let lane_idx = Tensor::new(lane_idx.as_slice(), lanes.device())?;
        let map_lanes = f32s(&lanes.index_select(&lane_idx, 2)?)?;
        let cw_idx: Vec<u32> = (0..CROSSWALK_POINTS as u32).map(|i| 2 * i).collect();
        let cw_idx = Tensor::new(cw_idx.as_slice(), crosswalks.device())?;
        let map_crosswalks = f32s(&crosswalks.index_select(&cw_idx, 2)?)?;

        let mut meta = SceneMeta {
            name: path.file_stem().map(|s| s.to_string_lossy().into_owned()),
            ..SceneMeta::default()
        };
        meta.scenario_id = meta
            .name
            .as_deref()
            .and_then(|n| n.split('_').next())
            .map(str::to_string);
        if let Some(cs) = npz.get("current_state").ok().flatten() {
            let v = cs.to_dtype(DType::F64)?.flatten_all()?.to_vec1::<f64>()?;
            if v.len() == 4 {
                meta.pose = Some(Pose {
                    x: v[0],
                    y: v[1],
                    heading: v[3],
                });
            }
        }
        let ints = |name: &str| -> Option<[i64; 2]> {
            let t = npz.get(name).ok().flatten()?;
            let v = t.to_dtype(DType::I64).ok()?.flatten_all().ok()?;
            let v = v.to_vec1::<i64>().ok()?;
            (v.len() == 2).then(|| [v[0], v[1]])
        };
        meta.track_ids = ints("object_index");
        meta.object_types = ints("object_type").map(|t| [t[0] as i32, t[1] as i32]);
        if npz.names().iter().any(|n| n.as_str() == "gt_future_states") {
            let gt = read(&npz, path, "gt_future_states", &[PREDICTED, FUTURE, GT_DIM])?;
            let states = f32s(&gt)?;
            let valid = states
                .chunks_exact(GT_DIM)
                .map(|row| row.iter().any(|&v| v != 0.0))
                .collect();
            meta.ground_truth = Some(GroundTruth { states, valid });
        }
        Scene::new(
            SceneArrays {
                ego_state,
                neighbors_state,
                map_lanes,
                map_crosswalks,
            },
            meta,
        )
        .map_err(|e| Error::format(path, e))
    }
}

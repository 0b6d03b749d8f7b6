//! Reading a reference-preprocessed `.npz` pair file into a [`Scene`].

use crate::error::{Error, Result};
use crate::formats::npy::{Array, Npz};
use crate::formats::{in_file, read_file};
use crate::limits;
use crate::scene::{
    CROSSWALK_DIM, CROSSWALK_POINTS, CROSSWALKS, FUTURE, GT_DIM, GroundTruth, HISTORY, LANE_DIM,
    LANE_POINTS, LANES, NEIGHBORS, PREDICTED, Pose, STATE_DIM, Scene, SceneArrays, SceneMeta,
};
use std::path::Path;

/// Points stored per lane by the reference preprocessing (the loader keeps `[:200:2]`).
pub const NPZ_LANE_POINTS: usize = 300;
/// Points stored per crosswalk by the reference preprocessing (the loader keeps `[:100:2]`).
pub const NPZ_CROSSWALK_POINTS: usize = 100;

fn format_err(npz: &Npz<'_>, msg: String) -> Error {
    Error::format(npz.source(), msg)
}

/// Array `name`, which must be present and have `shape`.
fn array<'a>(npz: &Npz<'a>, name: &str, shape: &[usize]) -> Result<Array<'a>> {
    let a = npz
        .array(name)?
        .ok_or_else(|| format_err(npz, format!("array `{name}` is missing")))?;
    if a.shape != shape {
        return Err(format_err(
            npz,
            format!(
                "array `{name}`: expected shape {shape:?}, found {:?}",
                a.shape
            ),
        ));
    }
    Ok(a)
}

fn wrong_dtype(npz: &Npz<'_>, name: &str, a: &Array<'_>, expected: &str) -> Error {
    format_err(
        npz,
        format!(
            "array `{name}`: dtype {}, expected {expected}",
            a.dtype.name()
        ),
    )
}

/// The float32 array `name` of `shape`.
fn f32s(npz: &Npz<'_>, name: &str, shape: &[usize]) -> Result<Vec<f32>> {
    let a = array(npz, name, shape)?;
    a.f32s()
        .ok_or_else(|| wrong_dtype(npz, name, &a, "float32 (<f4)"))
}

/// Every other point of `[.., points, width]` items: points `0, 2, …, 2·(keep − 1)`.
fn every_other_point(data: &[f32], points: usize, width: usize, keep: usize) -> Vec<f32> {
    data.chunks_exact(points * width)
        .flat_map(|item| item.chunks_exact(2 * width).take(keep))
        .flat_map(|pair| &pair[..width])
        .copied()
        .collect()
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
    ///
    /// Stored (`np.savez`) and deflated (`np.savez_compressed`) files are read. Types are not
    /// converted: `ego`, `neighbors`, `map_lanes`, `map_crosswalks` and `gt_future_states`
    /// must be float32, `current_state` float32 or float64, `object_index` and `object_type`
    /// integers; anything else is an error naming the array, its dtype and the expected one.
    /// The metadata arrays may be absent, but when present they must be well formed; a
    /// negative box size and an object type outside 0..=4 are errors (see [`super`]). Sizes
    /// are bounded by [`limits::NPZ_MAX_FILE_BYTES`] and [`limits::NPZ_MAX_ARRAY_BYTES`].
    pub fn from_npz(path: impl AsRef<Path>) -> Result<Scene> {
        let path = path.as_ref();
        let bytes = read_file(path, "NPZ_MAX_FILE_BYTES", limits::NPZ_MAX_FILE_BYTES)?;
        let name = path.file_stem().map(|s| s.to_string_lossy().into_owned());
        let npz = Npz::parse(&bytes, path.display())?;
        Scene::from_npz_archive(&npz, name).map_err(|e| in_file(path, e))
    }

    /// [`Scene::from_npz`] on the bytes of a pair file; the scene has no name and no scenario
    /// id (they come from the file name).
    pub fn from_npz_bytes(bytes: &[u8]) -> Result<Scene> {
        limits::check(
            "NPZ_MAX_FILE_BYTES",
            limits::NPZ_MAX_FILE_BYTES,
            "the npz size",
            "npz data",
            bytes.len() as u64,
        )?;
        let npz = Npz::parse(bytes, "npz data")?;
        Scene::from_npz_archive(&npz, None).map_err(|e| in_file(Path::new("npz data"), e))
    }

    fn from_npz_archive(npz: &Npz<'_>, name: Option<String>) -> Result<Scene> {
        let agent = HISTORY * STATE_DIM;
        let ego = f32s(npz, "ego", &[PREDICTED, HISTORY, STATE_DIM])?;
        let neighbors = f32s(npz, "neighbors", &[NEIGHBORS - 1, HISTORY, STATE_DIM])?;
        let lanes = f32s(
            npz,
            "map_lanes",
            &[PREDICTED, LANES, NPZ_LANE_POINTS, LANE_DIM],
        )?;
        let crosswalks = f32s(
            npz,
            "map_crosswalks",
            &[PREDICTED, CROSSWALKS, NPZ_CROSSWALK_POINTS, CROSSWALK_DIM],
        )?;
        let ego_state = ego[..agent].to_vec();
        let mut neighbors_state = ego[agent..].to_vec();
        neighbors_state.extend_from_slice(&neighbors);
        let map_lanes = every_other_point(&lanes, NPZ_LANE_POINTS, LANE_DIM, LANE_POINTS);
        let map_crosswalks = every_other_point(
            &crosswalks,
            NPZ_CROSSWALK_POINTS,
            CROSSWALK_DIM,
            CROSSWALK_POINTS,
        );

        let mut meta = SceneMeta {
            scenario_id: name
                .as_deref()
                .and_then(|n| n.split('_').next())
                .map(str::to_string),
            name,
            ..SceneMeta::default()
        };
        if npz.contains("current_state") {
            let a = array(npz, "current_state", &[4])?;
            let v = a
                .f64s()
                .ok_or_else(|| wrong_dtype(npz, "current_state", &a, "float32 or float64"))?;
            meta.pose = Some(Pose {
                x: v[0],
                y: v[1],
                heading: v[3],
            });
        }
        let pair = |name: &str| -> Result<Option<[i64; 2]>> {
            if !npz.contains(name) {
                return Ok(None);
            }
            let a = array(npz, name, &[PREDICTED])?;
            let v = a
                .i64s()
                .ok_or_else(|| wrong_dtype(npz, name, &a, "an integer type"))?;
            Ok(Some([v[0], v[1]]))
        };
        meta.track_ids = pair("object_index")?;
        if let Some(t) = pair("object_type")? {
            let types = t.map(i32::try_from);
            match types {
                [Ok(a), Ok(b)] => meta.object_types = Some([a, b]),
                _ => {
                    return Err(format_err(
                        npz,
                        format!("array `object_type`: {t:?} are not WOMD object types"),
                    ));
                }
            }
        }
        if npz.contains("gt_future_states") {
            let states = f32s(npz, "gt_future_states", &[PREDICTED, FUTURE, GT_DIM])?;
            let valid = states
                .chunks_exact(GT_DIM)
                .map(|row| row.iter().any(|&v| v != 0.0))
                .collect();
            meta.ground_truth = Some(GroundTruth { states, valid });
        }
        let arrays = SceneArrays {
            ego_state,
            neighbors_state,
            map_lanes,
            map_crosswalks,
        };
        super::check_boxes_and_types(&arrays, &meta)?;
        Scene::new(arrays, meta)
    }
}

//! Predicting: pairs of tracks of a scenario, raw model tensors, or a scene file.

use crate::ffi::{Out, OutArray, arg, into_handle, path, slice};
use crate::predictor::JamPredictor;
use crate::result::{JamPose, JamResult};
use crate::scenario::JamScenario;
use crate::status::{Failure, JamStatus, Result, boundary};
use jam_core::scene::{
    AgentPair, CROSSWALK_DIM, CROSSWALK_POINTS, CROSSWALKS, HISTORY, LANE_DIM, LANE_POINTS, LANES,
    NEIGHBORS, PREDICTED, PairMode, Pose, STATE_DIM, Scene, SceneArrays, SceneBuilder, SceneMeta,
};
use std::ffi::c_char;

/// An ordered pair of tracks to predict jointly, by track id. Agent 0 defines the scene frame
/// (the model's inputs are centred on it); results list agent 0 first.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct JamTrackPair {
    /// Track id of agent 0.
    pub agent0: i64,
    /// Track id of agent 1.
    pub agent1: i64,
}

/// A batch of model inputs as the reference model reads them: float32, row-major, in each
/// row's scene frame (agent 0 at the origin facing +x at the current step), as
/// `jam::Scene` documents them (the lane columns in the `jam::scene` module docs).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct JamTensorInputs {
    /// B: rows in the batch (at least 1).
    pub batch: usize,
    /// `[B, 11, 9]`: agent 0's history (x, y, heading, vx, vy, length, width, height, type).
    pub ego_state: *const f32,
    /// Elements in `ego_state` (exactly B·11·9).
    pub ego_state_len: usize,
    /// `[B, 33, 11, 9]`: agent 1, then 32 neighbours (all-zero rows are padding).
    pub neighbors_state: *const f32,
    /// Elements in `neighbors_state` (exactly B·33·11·9).
    pub neighbors_state_len: usize,
    /// `[B, 2, 6, 100, 17]`: per target agent 6 lanes of 100 points (x = 0 is padding).
    pub map_lanes: *const f32,
    /// Elements in `map_lanes` (exactly B·2·6·100·17).
    pub map_lanes_len: usize,
    /// `[B, 2, 4, 50, 3]`: per target agent 4 crosswalks of 50 points: x, y, heading.
    pub map_crosswalks: *const f32,
    /// Elements in `map_crosswalks` (exactly B·2·4·50·3).
    pub map_crosswalks_len: usize,
    /// NULL, or B poses: each row's scene frame in the global frame (agent 0's global position
    /// and heading at the current step). With poses the results are in the global frame, else
    /// in the scene frame.
    pub poses: *const JamPose,
}

/// Builds the scenes of `pairs` with one scene builder (one map index) and predicts them as
/// one batch.
fn predict_pairs(
    predictor: &JamPredictor,
    scenario: &JamScenario,
    pairs: &[JamTrackPair],
) -> Result<Vec<JamResult>> {
    if pairs.is_empty() {
        return Err(Failure::invalid("no track pairs to predict"));
    }
    let builder = SceneBuilder::new(&scenario.input).map_err(Failure::predict)?;
    let mut scenes = Vec::with_capacity(pairs.len());
    for (i, pair) in pairs.iter().enumerate() {
        let context = format!("pair {i} (track ids {}, {})", pair.agent0, pair.agent1);
        let index = |id: i64| {
            scenario.track(id).ok_or_else(|| {
                Failure::invalid(format!("{context}: no track with id {id} in the scenario"))
            })
        };
        let agents = [index(pair.agent0)?, index(pair.agent1)?];
        if agents[0] == agents[1] {
            return Err(Failure::invalid(format!(
                "{context}: a pair needs two different tracks"
            )));
        }
        let pair = AgentPair {
            agents,
            interest: true,
        };
        let scene = builder
            .scene(pair, PairMode::Test)
            .map_err(|e| Failure::predict(e).context(&context))?;
        scenes.push(scene);
    }
    predict_scenes(predictor, &scenes)
}

fn predict_scenes(predictor: &JamPredictor, scenes: &[Scene]) -> Result<Vec<JamResult>> {
    let modes = predictor
        .inner
        .predict_batch(scenes)
        .map_err(Failure::predict)?;
    if modes.len() != scenes.len() {
        return Err(Failure::internal(format!(
            "{} predictions for {} scenes",
            modes.len(),
            scenes.len()
        )));
    }
    Ok(modes.into_iter().map(JamResult::new).collect())
}

/// Predicts the pair of tracks `agent0`, `agent1` of `scenario` (track ids): the scene
/// builder reproduces the reference preprocessing (32 nearest other agents, the lanes and
/// crosswalks around each target, normalisation into agent 0's frame), then the model runs.
///
/// On success `*out` receives a new result, owned by the caller (free it with
/// `jam_result_free`), in the scenario's global frame. Errors: `JAM_ERROR_NULL_ARGUMENT`;
/// `JAM_ERROR_INVALID_INPUT`: an id that is not a track of the scenario, the same track twice,
/// a target without a valid current state (or at x = 0 exactly); `JAM_ERROR_LIMIT`: a lane
/// graph the search cannot finish within its budget; `JAM_ERROR_INFERENCE`.
///
/// Thread-safe: any number of threads may call it at once with the same predictor and
/// scenario, as long as nobody adds to the scenario meanwhile.
///
/// # Safety
/// `predictor` and `scenario` are NULL or live handles; `out` is NULL or points to writable
/// memory for a pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_predict(
    predictor: *const JamPredictor,
    scenario: *const JamScenario,
    agent0: i64,
    agent1: i64,
    out: *mut *mut JamResult,
) -> JamStatus {
    boundary(|| {
        // SAFETY: the caller's contract for `predictor` and `scenario`.
        let predictor = unsafe { arg(predictor, "predictor") }?;
        // SAFETY: the caller's contract for `scenario`.
        let scenario = unsafe { arg(scenario, "scenario") }?;
        let out = Out::new(out, "out")?;
        let mut results = predict_pairs(predictor, scenario, &[JamTrackPair { agent0, agent1 }])?;
        let result = results
            .pop()
            .ok_or_else(|| Failure::internal("no prediction for one pair"))?;
        // SAFETY: `out` points to writable memory for a pointer (the caller's contract).
        unsafe { out.write(into_handle(result)) };
        Ok(())
    })
}

/// Predicts several pairs of one scenario as one batch (the map is indexed once). On success
/// `out[i]` receives the result of `pairs[i]` for every i, each owned by the caller; on
/// failure nothing is written and the message names the failing pair. A batch may differ
/// from single predictions in the last bits (the matrix kernels block by batch size).
///
/// Errors: `JAM_ERROR_NULL_ARGUMENT`; `JAM_ERROR_INVALID_INPUT` (no pairs, or as
/// `jam_predict` for any pair); `JAM_ERROR_INFERENCE`. Thread-safe as `jam_predict`.
///
/// # Safety
/// `predictor` and `scenario` are NULL or live handles; `pairs` is NULL or points to
/// `pairs_len` readable pairs; `out` is NULL or points to writable memory for `pairs_len`
/// pointers.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_predict_batch(
    predictor: *const JamPredictor,
    scenario: *const JamScenario,
    pairs: *const JamTrackPair,
    pairs_len: usize,
    out: *mut *mut JamResult,
) -> JamStatus {
    boundary(|| {
        // SAFETY: the caller's contract for `predictor`, `scenario` and `pairs`.
        let predictor = unsafe { arg(predictor, "predictor") }?;
        // SAFETY: the caller's contract for `scenario`.
        let scenario = unsafe { arg(scenario, "scenario") }?;
        // SAFETY: the caller's contract for `pairs`.
        let pairs = unsafe { slice(pairs, pairs_len, "pairs") }?;
        let out = OutArray::new(out, pairs_len, "out")?;
        let results = predict_pairs(predictor, scenario, pairs)?;
        // SAFETY: `out` has room for `pairs_len` pointers (the caller's contract).
        unsafe { out.write(results.into_iter().map(into_handle).collect()) }
    })
}

/// The scenes of a tensor batch, validated (shapes, finite values, categories in range, both
/// target agents present).
fn tensor_scenes(inputs: &JamTensorInputs) -> Result<Vec<Scene>> {
    let b = inputs.batch;
    if b == 0 {
        return Err(Failure::invalid("the tensor batch is empty (batch = 0)"));
    }
    let ego = HISTORY * STATE_DIM;
    let nb = NEIGHBORS * HISTORY * STATE_DIM;
    let lanes = PREDICTED * LANES * LANE_POINTS * LANE_DIM;
    let cws = PREDICTED * CROSSWALKS * CROSSWALK_POINTS * CROSSWALK_DIM;
    let array = |ptr: *const f32, len: usize, row: usize, name: &str| -> Result<&[f32]> {
        let expected = b
            .checked_mul(row)
            .ok_or_else(|| Failure::invalid(format!("batch {b} is too large for `{name}`")))?;
        if len != expected {
            return Err(Failure::invalid(format!(
                "`{name}` holds {len} floats; a batch of {b} needs {b} x {row} = {expected}"
            )));
        }
        // SAFETY: the caller's contract: each array of `inputs` is NULL or holds its length.
        unsafe { slice(ptr, len, name) }
    };
    let ego_state = array(inputs.ego_state, inputs.ego_state_len, ego, "ego_state")?;
    let neighbors_state = array(
        inputs.neighbors_state,
        inputs.neighbors_state_len,
        nb,
        "neighbors_state",
    )?;
    let map_lanes = array(inputs.map_lanes, inputs.map_lanes_len, lanes, "map_lanes")?;
    let map_crosswalks = array(
        inputs.map_crosswalks,
        inputs.map_crosswalks_len,
        cws,
        "map_crosswalks",
    )?;
    let poses = if inputs.poses.is_null() {
        None
    } else {
        // SAFETY: the caller's contract: `poses` is NULL or holds `batch` poses.
        Some(unsafe { slice(inputs.poses, b, "poses") }?)
    };
    (0..b)
        .map(|i| {
            let pose = poses.map(|p| Pose {
                x: p[i].x,
                y: p[i].y,
                heading: p[i].heading,
            });
            let arrays = SceneArrays {
                ego_state: ego_state[i * ego..(i + 1) * ego].to_vec(),
                neighbors_state: neighbors_state[i * nb..(i + 1) * nb].to_vec(),
                map_lanes: map_lanes[i * lanes..(i + 1) * lanes].to_vec(),
                map_crosswalks: map_crosswalks[i * cws..(i + 1) * cws].to_vec(),
            };
            let meta = SceneMeta {
                pose,
                ..SceneMeta::default()
            };
            Scene::new(arrays, meta).map_err(|e| Failure::predict(e).context(format!("row {i}")))
        })
        .collect()
}

/// Predicts a batch of raw model inputs (for callers that build the reference tensors
/// themselves). On success `out[i]` receives the result of row i for every i < B, each owned by
/// the caller; results have no track ids, and are in the global frame when poses are given,
/// else in the scene frame.
///
/// Errors: `JAM_ERROR_NULL_ARGUMENT`; `JAM_ERROR_INVALID_INPUT`: B = 0, an array whose length
/// is not exactly B times its row size, a non-finite value, a categorical value outside its
/// table, a target agent that is padding (the message names the array and index);
/// `JAM_ERROR_INFERENCE`. Thread-safe as `jam_predict`.
///
/// # Safety
/// `predictor` is NULL or a live predictor; `inputs` is NULL or points to a `JamTensorInputs`
/// whose arrays are NULL or hold their stated lengths (and `poses` NULL or B poses); `out` is
/// NULL or points to writable memory for B pointers.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_predict_tensors(
    predictor: *const JamPredictor,
    inputs: *const JamTensorInputs,
    out: *mut *mut JamResult,
) -> JamStatus {
    boundary(|| {
        // SAFETY: the caller's contract for `predictor` and `inputs`.
        let predictor = unsafe { arg(predictor, "predictor") }?;
        // SAFETY: the caller's contract for `inputs`.
        let inputs = unsafe { arg(inputs, "inputs") }?;
        let out = OutArray::new(out, inputs.batch, "out")?;
        let scenes = tensor_scenes(inputs)?;
        let results = predict_scenes(predictor, &scenes)?;
        // SAFETY: `out` has room for `batch` pointers (the caller's contract).
        unsafe { out.write(results.into_iter().map(into_handle).collect()) }
    })
}

/// Predicts a scene file: a scene JSON (the schema of `jam::sources::scene_file`, for example the
/// shipped `examples/intersection.json`) or, for a `.npz` path, a reference preprocessing pair
/// file. On success `*out` receives a new result, owned by the caller; it is in the global
/// frame when the file has a pose, else in the scene frame.
///
/// Errors: `JAM_ERROR_NULL_ARGUMENT`; `JAM_ERROR_IO` (an unreadable file); `JAM_ERROR_FORMAT`
/// (a file that does not parse); `JAM_ERROR_LIMIT`; `JAM_ERROR_INVALID_INPUT` (invalid
/// contents); `JAM_ERROR_INFERENCE`. Thread-safe as `jam_predict`.
///
/// # Safety
/// `predictor` is NULL or a live predictor; `path` is NULL or a NUL-terminated string; `out`
/// is NULL or points to writable memory for a pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn jam_predict_scene_file(
    predictor: *const JamPredictor,
    path: *const c_char,
    out: *mut *mut JamResult,
) -> JamStatus {
    boundary(|| {
        // SAFETY: the caller's contract for `predictor` and `path`.
        let predictor = unsafe { arg(predictor, "predictor") }?;
        // SAFETY: the caller's contract for `path`.
        let path = unsafe { self::path(path, "path") }?;
        let out = Out::new(out, "out")?;
        let scene = match path.extension().and_then(|e| e.to_str()) {
            Some("npz") => Scene::from_npz(&path),
            _ => Scene::from_json(&path),
        }
        .map_err(Failure::predict)?;
        let result = predict_scenes(predictor, std::slice::from_ref(&scene))?
            .pop()
            .ok_or_else(|| Failure::internal("no prediction for one scene"))?;
        // SAFETY: `out` points to writable memory for a pointer (the caller's contract).
        unsafe { out.write(into_handle(result)) };
        Ok(())
    })
}

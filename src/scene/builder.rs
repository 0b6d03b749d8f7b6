//! The scene builder: a port of the JAM reference preprocessing (`data_process.py`), from a
//! [`ScenarioInput`] to the reference's per-pair arrays ([`PairArrays`]) and to [`Scene`]s.
//!
//! ```no_run
//! use jam::scene::{PairMode, SceneBuilder};
//! for scenario in jam::sources::womd::read_scenarios("scenario.tfrecord")? {
//!     let scenario = scenario?;
//!     let builder = SceneBuilder::new(&scenario)?;
//!     for (pair, built) in builder.build_all(PairMode::Training)? {
//!         match built.and_then(|arrays| arrays.to_scene()) {
//!             Ok(scene) => println!("{:?}: ready", scene.meta.name),
//!             Err(e) => eprintln!("{}: {e}", pair.file_stem(&scenario.scenario_id)),
//!         }
//!     }
//! }
//! # Ok::<(), jam::Error>(())
//! ```
//!
//! Per pair, as the reference does it: both target agents' histories (raw), the 32 nearest
//! other agents, each target agent's lanes and crosswalks (searched around that agent), the
//! futures; then everything is normalized into agent 0's frame at the current step, with the
//! reference's imputation of invalid history steps and its zero-value masks
//! (the doc of each step names its rule). The per-scenario [`MapIndex`] is built once
//! in [`SceneBuilder::new`] and shared by all pairs.
//!
//! # Where we differ from the reference
//!
//! Valid WOMD input gives the reference's arrays (the golden tests check every shared reference
//! file). Where the reference crashes or would write meaningless arrays we return an error for
//! what is affected and build everything else:
//! - scenario errors ([`SceneBuilder::new`], [`select_pairs`]): a current step other than 10,
//!   two tracks with the same id, more of anything than [`crate::limits`] allows (tracks,
//!   states, tracks to predict, map features, points, lane links, signal steps; more than
//!   [`crate::limits::MAX_SCENARIO_PAIRS`] pairs; more nearest-boundary-point work than
//!   [`crate::limits::MAX_BOUNDARY_MATCH_WORK`]), no tracks_to_predict, a tracks_to_predict
//!   index outside the tracks, an object of interest missing from tracks_to_predict (KeyError
//!   in the reference), a test-mode tracks_to_predict list that is neither 2 entries nor a
//!   vehicle first with ≥ 2 entries (IndexError in the reference);
//! - pair errors ([`SceneBuilder::build`]): a target agent with no valid state at the current
//!   step, or x exactly 0 there (IndexError in the reference's imputer), a lane graph search
//!   deeper than [`crate::limits::MAX_LANE_SEARCH_DEPTH`] (RecursionError in the reference) or
//!   over its work budget [`crate::limits::MAX_LANE_SEARCH_WORK`], and whatever [`Scene::new`]
//!   rejects in [`PairArrays::to_scene`] (an overflow to infinity, an object type outside
//!   0..4, ...).
//!
//! Non-finite numbers in the input follow the rules of [`crate::scene::input`]: a track state
//! with one is treated as invalid, a map feature with one is left out;
//! [`ScenarioInput::warnings`] lists where they applied.
//!
//! Where the reference would raise on a dangling reference we treat the referenced feature as
//! absent: exit lanes, neighbour lanes and boundaries that are not in the map are skipped, and
//! a signal on a lane that is not in the map still marks that lane id (it has no entry lanes to
//! copy onto). Crosswalk polygons of fewer than 3 vertices (the reference raises) and
//! degenerate ones (non-finite, or a densified ring of over 100 000 points) are skipped. A
//! scenario without signal states at the current step has no signals.
//!
//! Arithmetic: the imputer runs in float32 (numpy ≥ 2; numpy 1.x rounds a float64 result,
//! identical on the shared files); the crosswalk detection trapezoid is placed in float64.
use super::agents::{NEIGHBOR_SLOTS, future, history, impute, nearest_neighbors, neighbor_type};
use super::geometry::Frame;
use super::input::ScenarioInput;
use super::lanes::{
    AgentPose, CROSSWALK_SLOTS, LANE_SEQUENCE_POINTS, LANE_SEQUENCES, agent_crosswalks, agent_lanes,
};
use super::map_index::{CROSSWALK_RING_POINTS, LANE_COLUMNS, MapIndex, SignalStates};
use super::pairs::{AgentPair, PairMode, select_pairs, state_at};
use super::validate::check_scenario;
use super::{
    CROSSWALK_POINTS, FUTURE, GT_DIM, GroundTruth, HISTORY, LANE_POINTS, PREDICTED, Pose,
    STATE_DIM, Scene, SceneArrays, SceneMeta,
};
use crate::error::{Error, Result};
use candle_core::{Device, Tensor};
use std::collections::HashMap;
use std::path::Path;

/// One pair's arrays exactly as the reference writes them to its `.npz` file (full resolution,
/// before the loader's subsampling), plus the ground-truth validity the file does not carry.
#[derive(Clone, Debug, PartialEq)]
pub struct PairArrays {
    /// File stem `<scenario>_<a>_<b>_<interest|r>`.
    pub name: String,
    /// Scenario id.
    pub scenario_id: String,
    /// The pair.
    pub pair: AgentPair,
    /// `ego` `[2, 11, 9]`: agents 0 and 1.
    pub ego: Vec<f32>,
    /// `neighbors` `[32, 11, 9]`.
    pub neighbors: Vec<f32>,
    /// `map_lanes` `[2, 6, 300, 17]`.
    pub map_lanes: Vec<f32>,
    /// `map_crosswalks` `[2, 4, 100, 3]`.
    pub map_crosswalks: Vec<f32>,
    /// `object_type`: raw WOMD types of agents 0 and 1.
    pub object_type: [i64; 2],
    /// `object_index`: track ids of agents 0 and 1.
    pub object_index: [i64; 2],
    /// `current_state`: agent 0's raw global x, y, z, heading at the current step.
    pub current_state: [f64; 4],
    /// `gt_future_states` `[2, 80, 5]` (training mode only).
    pub gt_future_states: Option<Vec<f32>>,
    /// `[2, 80]`: whether each future state is valid in the scenario (training mode only).
    pub gt_valid: Option<Vec<bool>>,
}

/// Builds the reference's arrays and [`Scene`]s for the pairs of one scenario.
pub struct SceneBuilder<'a> {
    input: &'a ScenarioInput,
    map: MapRef<'a>,
    signals: SignalStates,
}

/// The builder's map: its own (indexed from the scenario) or one indexed once and shared.
enum MapRef<'a> {
    Owned(Box<MapIndex>),
    Shared(&'a MapIndex),
}

impl std::ops::Deref for MapRef<'_> {
    type Target = MapIndex;
    fn deref(&self) -> &MapIndex {
        match self {
            MapRef::Owned(map) => map,
            MapRef::Shared(map) => map,
        }
    }
}

/// The raw (global-frame) lane and crosswalk arrays of the target agents built so far, by
/// track index: they depend only on the agent's own state at the current step, so pairs that
/// share an agent share them. Hold one per builder (track indices are the builder's).
#[derive(Debug, Default)]
pub struct AgentMapCache {
    by_track: HashMap<usize, (Vec<f32>, Vec<f32>)>,
    /// Agents whose arrays were reused.
    pub hits: usize,
    /// Agents whose arrays were searched.
    pub misses: usize,
}

impl<'a> SceneBuilder<'a> {
    /// Checks the scenario as a whole (current step 10, the limits of [`crate::limits`],
    /// unique track ids) and indexes its map (once; shared by every pair).
    pub fn new(input: &'a ScenarioInput) -> Result<Self> {
        check_scenario(input)?;
        let map = MapIndex::new(input)?;
        let signals = current_signals(input, &map);
        Ok(SceneBuilder {
            input,
            map: MapRef::Owned(Box::new(map)),
            signals,
        })
    }

    /// A builder for the tracks and signals of `input` on a map indexed before (the map
    /// fields of `input` are not read): what a [`crate::session::Session`] does every frame.
    /// The same checks as [`SceneBuilder::new`] apply to `input`.
    pub fn with_map(input: &'a ScenarioInput, map: &'a MapIndex) -> Result<Self> {
        check_scenario(input)?;
        Ok(SceneBuilder {
            input,
            map: MapRef::Shared(map),
            signals: current_signals(input, map),
        })
    }

    /// The scenario.
    pub fn input(&self) -> &ScenarioInput {
        self.input
    }

    /// The pairs of the scenario in `mode`, in the reference's order (see [`select_pairs`]).
    pub fn pairs(&self, mode: PairMode) -> Result<Vec<AgentPair>> {
        select_pairs(self.input, mode)
    }

    /// Every pair of the scenario in `mode`, each built or with its own error. The outer error
    /// is for the scenario as a whole (no pair can be chosen).
    pub fn build_all(&self, mode: PairMode) -> Result<Vec<(AgentPair, Result<PairArrays>)>> {
        let mut cache = AgentMapCache::default();
        Ok(self
            .pairs(mode)?
            .into_iter()
            .map(|pair| (pair, self.build_cached(pair, mode, &mut cache)))
            .collect())
    }

    /// Builds one pair and turns it into the model input (see [`PairArrays::to_scene`]).
    pub fn scene(&self, pair: AgentPair, mode: PairMode) -> Result<Scene> {
        self.build(pair, mode)?.to_scene()
    }

    /// Builds one pair; with ground truth in [`PairMode::Training`].
    ///
    /// Errors: a track index outside the scenario; a target agent with no valid state at the
    /// current step, or with x exactly 0 there (the reference's imputer then indexes past the
    /// history and crashes); a lane graph search over its depth or work limit.
    pub fn build(&self, pair: AgentPair, mode: PairMode) -> Result<PairArrays> {
        self.build_cached(pair, mode, &mut AgentMapCache::default())
    }

    /// [`SceneBuilder::build`], reusing (and adding to) the target agents' map arrays in
    /// `cache`: the same arrays, bit for bit, without searching an agent's lanes twice.
    pub fn build_cached(
        &self,
        pair: AgentPair,
        mode: PairMode,
        cache: &mut AgentMapCache,
    ) -> Result<PairArrays> {
        let input = self.input;
        let name = pair.file_stem(&input.scenario_id);
        let current = input.current_time_index;
        for (role, &track) in pair.agents.iter().enumerate() {
            let Some(t) = input.tracks.get(track) else {
                return Err(Error::Invalid(format!(
                    "{name}: agent {role} is track index {track}, outside the {} tracks",
                    input.tracks.len()
                )));
            };
            let s = state_at(input, track, current);
            if !s.valid || s.x as f32 == 0.0 {
                return Err(Error::Invalid(format!(
                    "{name}: agent {role} (track index {track}, id {}) has no valid state at \
                     the current step (t = {current}), so there is no frame to build the \
                     scene in",
                    t.id
                )));
            }
        }
        let [a, b] = pair.agents;
        let (track_a, track_b) = (&input.tracks[a], &input.tracks[b]);

        // Raw arrays, global frame.
        let mut ego = history(input, a, track_a.object_type as f32);
        ego.extend(history(input, b, track_b.object_type as f32));
        let neighbor_tracks = nearest_neighbors(input, pair.agents);
        let mut neighbors = vec![0f32; NEIGHBOR_SLOTS * HISTORY * STATE_DIM];
        for (slot, &track) in neighbors
            .chunks_exact_mut(HISTORY * STATE_DIM)
            .zip(&neighbor_tracks)
        {
            slot.copy_from_slice(&history(
                input,
                track,
                neighbor_type(input.tracks[track].object_type),
            ));
        }
        let mut map_lanes =
            Vec::with_capacity(PREDICTED * LANE_SEQUENCES * LANE_SEQUENCE_POINTS * LANE_COLUMNS);
        let mut map_crosswalks =
            Vec::with_capacity(PREDICTED * CROSSWALK_SLOTS * CROSSWALK_RING_POINTS * 3);
        for (agent, &track) in ego.chunks_exact(HISTORY * STATE_DIM).zip(&pair.agents) {
            let now = &agent[(HISTORY - 1) * STATE_DIM..];
            let pose = AgentPose {
                x: now[0],
                y: now[1],
                heading: now[2],
                object_type: now[8] as i32,
            };
            if let Some((lanes, crosswalks)) = cache.by_track.get(&track) {
                cache.hits += 1;
                map_lanes.extend_from_slice(lanes);
                map_crosswalks.extend_from_slice(crosswalks);
            } else {
                cache.misses += 1;
                let lanes = agent_lanes(&self.map, &self.signals, &pose)?;
                let crosswalks = agent_crosswalks(&self.map, &pose);
                map_lanes.extend_from_slice(&lanes);
                map_crosswalks.extend_from_slice(&crosswalks);
                cache.by_track.insert(track, (lanes, crosswalks));
            }
        }
        let (mut gt, gt_valid) = match mode {
            PairMode::Training => {
                let (mut states, mut valid) = future(input, a);
                let (states_b, valid_b) = future(input, b);
                states.extend(states_b);
                valid.extend(valid_b);
                (Some(states), Some(valid))
            }
            PairMode::Test => (None, None),
        };

        // Normalization into agent 0's frame at the current step.
        let now = &ego[(HISTORY - 1) * STATE_DIM..HISTORY * STATE_DIM];
        let frame = Frame::new(now[0], now[1], now[2]);
        for agent in ego.chunks_exact_mut(HISTORY * STATE_DIM) {
            impute(agent);
            frame.agent_rows(agent, STATE_DIM);
        }
        if let Some(gt) = gt.as_mut() {
            frame.agent_rows(gt, GT_DIM);
        }
        for agent in neighbors.chunks_exact_mut(HISTORY * STATE_DIM) {
            if agent[(HISTORY - 1) * STATE_DIM] != 0.0 {
                impute(agent);
                frame.agent_rows(agent, STATE_DIM);
            }
        }
        for lane in map_lanes.chunks_exact_mut(LANE_SEQUENCE_POINTS * LANE_COLUMNS) {
            if lane[0] != 0.0 {
                normalize_lane(&frame, lane);
            }
        }
        for crosswalk in map_crosswalks.chunks_exact_mut(CROSSWALK_RING_POINTS * 3) {
            if crosswalk[0] != 0.0 {
                for p in crosswalk.chunks_exact_mut(3) {
                    let (x, y) = frame.position(p[0], p[1]);
                    p[0] = x;
                    p[1] = y;
                    p[2] = frame.heading(p[2]);
                }
            }
        }

        let s = state_at(input, a, current);
        Ok(PairArrays {
            name,
            scenario_id: input.scenario_id.clone(),
            pair,
            ego,
            neighbors,
            map_lanes,
            map_crosswalks,
            object_type: [track_a.object_type.into(), track_b.object_type.into()],
            object_index: [track_a.id, track_b.id],
            current_state: [s.x, s.y, s.z, s.heading as f64],
            gt_future_states: gt,
            gt_valid,
        })
    }
}

/// The signal states of `input` at its current step (none when it has no such step).
fn current_signals(input: &ScenarioInput, map: &MapIndex) -> SignalStates {
    let signals = input
        .traffic_signals
        .get(input.current_time_index)
        .map(Vec::as_slice)
        .unwrap_or(&[]);
    SignalStates::new(map, signals)
}

/// The reference's `map_norm` on one lane (columns 0..9): centre-line positions and headings,
/// left and right boundary positions and headings; boundary headings (not centre-line
/// headings) keep 0 where their raw value is 0.
fn normalize_lane(frame: &Frame, lane: &mut [f32]) {
    for p in lane.chunks_exact_mut(LANE_COLUMNS) {
        let (x, y) = frame.position(p[0], p[1]);
        p[0] = x;
        p[1] = y;
        p[2] = frame.heading(p[2]);
        for c in [3, 6] {
            let (x, y) = frame.position(p[c], p[c + 1]);
            p[c] = x;
            p[c + 1] = y;
            p[c + 2] = frame.heading_masked(p[c + 2]);
        }
    }
}

impl PairArrays {
    /// The model input, with the reference loader's slicing (as [`Scene::from_npz`]): agent 0
    /// from `ego[0]`, `neighbors_state` = `ego[1]` then `neighbors`, lanes `[:, :, :200:2]`,
    /// crosswalks `[:, :, :100:2]`. The metadata carries the pair name, scenario id, pose
    /// (from `current_state`), track ids, object types and, in training mode, the ground truth
    /// with its real validity flags.
    pub fn to_scene(&self) -> Result<Scene> {
        let agent = HISTORY * STATE_DIM;
        let ego_state = self.ego[..agent].to_vec();
        let mut neighbors_state = self.ego[agent..].to_vec();
        neighbors_state.extend_from_slice(&self.neighbors);
        let map_lanes = self
            .map_lanes
            .chunks_exact(LANE_SEQUENCE_POINTS * LANE_COLUMNS)
            .flat_map(|lane| {
                lane.chunks_exact(LANE_COLUMNS)
                    .step_by(2)
                    .take(LANE_POINTS)
                    .flatten()
                    .copied()
            })
            .collect();
        let map_crosswalks = self
            .map_crosswalks
            .chunks_exact(CROSSWALK_RING_POINTS * 3)
            .flat_map(|cw| {
                cw.chunks_exact(3)
                    .step_by(2)
                    .take(CROSSWALK_POINTS)
                    .flatten()
                    .copied()
            })
            .collect();
        let ground_truth = match (&self.gt_future_states, &self.gt_valid) {
            (Some(states), Some(valid)) => Some(GroundTruth {
                states: states.clone(),
                valid: valid.clone(),
            }),
            _ => None,
        };
        let meta = SceneMeta {
            name: Some(self.name.clone()),
            scenario_id: Some(self.scenario_id.clone()),
            pose: Some(Pose {
                x: self.current_state[0],
                y: self.current_state[1],
                heading: self.current_state[3],
            }),
            track_ids: Some(self.object_index),
            object_types: Some([self.object_type[0] as i32, self.object_type[1] as i32]),
            ground_truth,
        };
        Scene::new(
            SceneArrays {
                ego_state,
                neighbors_state,
                map_lanes,
                map_crosswalks,
            },
            meta,
        )
        .map_err(|e| Error::Invalid(format!("{}: {e}", self.name)))
    }

    /// The arrays of the reference's `.npz` file, in its order, each with its name, shape and
    /// data in the file's dtype: float32 arrays, int64 `object_type`/`object_index`, float64
    /// `current_state` and the all-zero `region_6` `[6, 2]`; `gt_future_states` only in
    /// training mode. [`PairArrays::write_npz`] writes exactly these.
    pub fn npz_arrays(&self) -> Vec<NpzArray<'_>> {
        /// `region_6`: the reference's unused K-means anchor input, always zero.
        const REGION_6: [f64; 12] = [0.0; 12];
        let mut arrays = vec![
            NpzArray {
                name: "ego",
                shape: vec![PREDICTED, HISTORY, STATE_DIM],
                data: NpzData::F32(&self.ego),
            },
            NpzArray {
                name: "neighbors",
                shape: vec![NEIGHBOR_SLOTS, HISTORY, STATE_DIM],
                data: NpzData::F32(&self.neighbors),
            },
            NpzArray {
                name: "map_lanes",
                shape: vec![
                    PREDICTED,
                    LANE_SEQUENCES,
                    LANE_SEQUENCE_POINTS,
                    LANE_COLUMNS,
                ],
                data: NpzData::F32(&self.map_lanes),
            },
            NpzArray {
                name: "map_crosswalks",
                shape: vec![PREDICTED, CROSSWALK_SLOTS, CROSSWALK_RING_POINTS, 3],
                data: NpzData::F32(&self.map_crosswalks),
            },
            NpzArray {
                name: "object_type",
                shape: vec![PREDICTED],
                data: NpzData::I64(&self.object_type),
            },
            NpzArray {
                name: "region_6",
                shape: vec![6, 2],
                data: NpzData::F64(&REGION_6),
            },
            NpzArray {
                name: "object_index",
                shape: vec![PREDICTED],
                data: NpzData::I64(&self.object_index),
            },
            NpzArray {
                name: "current_state",
                shape: vec![4],
                data: NpzData::F64(&self.current_state),
            },
        ];
        if let Some(gt) = &self.gt_future_states {
            arrays.push(NpzArray {
                name: "gt_future_states",
                shape: vec![PREDICTED, FUTURE, GT_DIM],
                data: NpzData::F32(gt),
            });
        }
        arrays
    }

    /// Writes the reference's `.npz` (uncompressed; the arrays of [`PairArrays::npz_arrays`],
    /// with the keys, shapes and dtypes `np.savez` gives them in the reference).
    pub fn write_npz(&self, path: impl AsRef<Path>) -> Result<()> {
        let path = path.as_ref();
        let dev = &Device::Cpu;
        let arrays = self
            .npz_arrays()
            .into_iter()
            .map(|a| {
                let tensor = match a.data {
                    NpzData::F32(v) => Tensor::from_slice(v, a.shape, dev),
                    NpzData::F64(v) => Tensor::from_slice(v, a.shape, dev),
                    NpzData::I64(v) => Tensor::from_slice(v, a.shape, dev),
                }?;
                Ok((a.name, tensor))
            })
            .collect::<Result<Vec<_>>>()?;
        Tensor::write_npz(&arrays, path).map_err(|e| Error::format(path, Error::from(e)))
    }
}

/// One array of a reference `.npz` pair file ([`PairArrays::npz_arrays`]).
#[derive(Clone, Debug, PartialEq)]
pub struct NpzArray<'a> {
    /// The key (`ego`, `neighbors`, ...).
    pub name: &'static str,
    /// The shape.
    pub shape: Vec<usize>,
    /// The elements, row-major, in the file's dtype.
    pub data: NpzData<'a>,
}

/// The elements of an [`NpzArray`] in the dtype the reference stores.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum NpzData<'a> {
    /// float32
    F32(&'a [f32]),
    /// float64
    F64(&'a [f64]),
    /// int64
    I64(&'a [i64]),
}

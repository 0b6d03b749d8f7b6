//! The model's input: one agent pair's ego-centric tensors, validated on construction.
//!
//! A [`Scene`] holds the four arrays the reference model reads, all in the
//! frame of target agent 0 at the current step (t = 10): agent 0 at the origin facing +x.
//!
//! | array | shape | content |
//! |---|---|---|
//! | `ego_state` | `[11, 9]` | target agent 0: x, y, heading, vx, vy, length, width, height, type |
//! | `neighbors_state` | `[33, 11, 9]` | row 0 target agent 1, rows 1..32 the nearest other agents |
//! | `map_lanes` | `[2, 6, 100, 17]` | per target agent, 6 lanes × 100 points (columns below) |
//! | `map_crosswalks` | `[2, 4, 50, 3]` | per target agent, 4 crosswalks × 50 points: x, y, heading |
//!
//! The 17 columns of a lane point:
//!
//! | column | content |
//! |---|---|
//! | 0–2 | centre line x, y, heading |
//! | 3–5 | the nearest point of the left boundary: x, y, heading (0 where there is none) |
//! | 6–8 | the same for the right boundary |
//! | 9 | speed limit (m/s) |
//! | 10 | lane type (`0..4`) |
//! | 11, 12 | left and right boundary type (`0..11`: 1–8 road-line types, 9 and 10 road edges) |
//! | 13 | traffic-light state at the current step (`0..9`) |
//! | 14 | 1 within 3 m of that signal's stop point (`0..2`) |
//! | 15 | 1 on an interpolated lane (`0..2`) |
//! | 16 | 1 on a lane a stop sign controls (written by the preprocessing, not read by the model) |
//!
//! Agent types: 0 padding, 1 vehicle, 2 pedestrian, 3 cyclist. An agent whose last-step row
//! sums to 0 is padding; a map point whose x is exactly 0 is padding.

mod agents;
pub mod builder;
mod frame;
mod geometry;
pub mod input;
pub mod lanes;
mod map;
pub mod map_index;
mod nearest;
pub mod pairs;
pub mod spatial;
pub(crate) mod validate;

pub use builder::{AgentMapCache, NpzArray, NpzData, PairArrays, SceneBuilder};
pub use frame::{Frame, GRID_TOLERANCE, Object, grid_step};
pub use geometry::{wrap_to_pi_f32, wrap_to_pi_f64};
pub use input::ScenarioInput;
pub use map::HdMap;
pub use pairs::{
    AgentPair, PairMode, ScenarioPair, closest_approach, nearest_pairs, predictable,
    scenario_pairs, select_pairs,
};

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// History steps per agent (index 10 is the current step).
pub const HISTORY: usize = 11;
/// Features per agent state row.
pub const STATE_DIM: usize = 9;
/// Rows of `neighbors_state`: target agent 1 and 32 neighbours.
pub const NEIGHBORS: usize = 33;
/// Agents seen by the encoder (ego + neighbours).
pub const AGENTS: usize = NEIGHBORS + 1;
/// Target agents predicted jointly.
pub const PREDICTED: usize = 2;
/// Lanes per target agent.
pub const LANES: usize = 6;
/// Points per lane.
pub const LANE_POINTS: usize = 100;
/// Features per lane point.
pub const LANE_DIM: usize = 17;
/// Crosswalks per target agent.
pub const CROSSWALKS: usize = 4;
/// Points per crosswalk.
pub const CROSSWALK_POINTS: usize = 50;
/// Features per crosswalk point.
pub const CROSSWALK_DIM: usize = 3;
/// Future steps of the ground truth (10 Hz, 8 s).
pub const FUTURE: usize = 80;
/// Time between two steps (s): WOMD's 10 Hz, for the history, the ground truth and the
/// predictions alike.
pub const STEP_SECONDS: f64 = 0.1;
/// Features per ground-truth row: x, y, heading, vx, vy.
pub const GT_DIM: usize = 5;

/// Categorical lane columns: (column, table size, name).
pub const LANE_CATEGORIES: [(usize, usize, &str); 6] = [
    (10, 4, "self type"),
    (11, 11, "left boundary type"),
    (12, 11, "right boundary type"),
    (13, 9, "traffic light"),
    (14, 2, "column 14 (`interpolating` table)"),
    (15, 2, "column 15 (`stop_sign` table)"),
];

/// Global pose of the scene frame: agent 0's position and heading at the current step.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// Global x (m).
    pub x: f64,
    /// Global y (m).
    pub y: f64,
    /// Global heading (rad).
    pub heading: f64,
}

impl Pose {
    /// Scene-frame point → global frame.
    pub fn to_global(&self, x: f64, y: f64) -> (f64, f64) {
        let (s, c) = self.heading.sin_cos();
        (self.x + c * x - s * y, self.y + s * x + c * y)
    }

    /// Global point → scene frame.
    pub fn to_scene(&self, x: f64, y: f64) -> (f64, f64) {
        let (s, c) = self.heading.sin_cos();
        let (dx, dy) = (x - self.x, y - self.y);
        (c * dx + s * dy, -s * dx + c * dy)
    }
}

/// Ground-truth futures of the two target agents, in the scene frame.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GroundTruth {
    /// `[2, 80, 5]` flat: x, y, heading, vx, vy per future step (t = 11..=90).
    pub states: Vec<f32>,
    /// `[2, 80]` flat: whether each state is valid.
    pub valid: Vec<bool>,
}

/// What is known about a scene besides its tensors. Every field is optional.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SceneMeta {
    /// A name for the pair, e.g. the reference file stem `ee519cf571686d19_18_234_interest`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// The WOMD scenario id.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scenario_id: Option<String>,
    /// Agent 0's global pose at the current step; enables global-frame outputs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pose: Option<Pose>,
    /// Track ids of target agents 0 and 1.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub track_ids: Option<[i64; 2]>,
    /// WOMD object types of target agents 0 and 1 (1 vehicle, 2 pedestrian, 3 cyclist).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub object_types: Option<[i32; 2]>,
    /// Ground-truth futures, when known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ground_truth: Option<GroundTruth>,
}

/// The four model input arrays, flat, row-major, before validation.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneArrays {
    /// `[11, 9]`
    pub ego_state: Vec<f32>,
    /// `[33, 11, 9]`
    pub neighbors_state: Vec<f32>,
    /// `[2, 6, 100, 17]`
    pub map_lanes: Vec<f32>,
    /// `[2, 4, 50, 3]`
    pub map_crosswalks: Vec<f32>,
}

/// One agent pair's model input, validated: right shapes, finite values, categorical values in
/// range, both target agents present. Build it with [`Scene::new`], [`Scene::from_npz`] or
/// [`Scene::from_json`].
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    arrays: SceneArrays,
    /// Pose, ids, types and ground truth.
    pub meta: SceneMeta,
}

fn unravel(mut flat: usize, shape: &[usize]) -> Vec<usize> {
    let mut index = vec![0; shape.len()];
    for (slot, &dim) in index.iter_mut().zip(shape).rev() {
        *slot = flat % dim;
        flat /= dim;
    }
    index
}

fn check_array(what: &str, data: &[f32], shape: &[usize]) -> Result<()> {
    let expected: usize = shape.iter().product();
    if data.len() != expected {
        return Err(Error::Shape {
            what: what.to_string(),
            expected: shape.to_vec(),
            found: format!("{} elements", data.len()),
        });
    }
    if let Some((i, &v)) = data.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(Error::NonFinite {
            what: what.to_string(),
            index: unravel(i, shape),
            value: v,
        });
    }
    Ok(())
}

/// Checks that column `col` of rows of width `width` truncates (as the reference's `.int()`)
/// into `0..limit`.
fn check_category(
    what: &str,
    data: &[f32],
    shape: &[usize],
    col: usize,
    limit: usize,
) -> Result<()> {
    let width = shape[shape.len() - 1];
    for (row, chunk) in data.chunks_exact(width).enumerate() {
        let v = chunk[col];
        let t = v.trunc();
        if !(0.0..limit as f32).contains(&t) {
            return Err(Error::Category {
                what: what.to_string(),
                index: unravel(row * width + col, shape),
                value: v,
                limit,
            });
        }
    }
    Ok(())
}

impl Scene {
    /// Validates `arrays` and wraps them with `meta`.
    pub fn new(arrays: SceneArrays, meta: SceneMeta) -> Result<Self> {
        let ego_shape = [HISTORY, STATE_DIM];
        let nb_shape = [NEIGHBORS, HISTORY, STATE_DIM];
        let lane_shape = [PREDICTED, LANES, LANE_POINTS, LANE_DIM];
        let cw_shape = [PREDICTED, CROSSWALKS, CROSSWALK_POINTS, CROSSWALK_DIM];
        check_array("ego_state", &arrays.ego_state, &ego_shape)?;
        check_array("neighbors_state", &arrays.neighbors_state, &nb_shape)?;
        check_array("map_lanes", &arrays.map_lanes, &lane_shape)?;
        check_array("map_crosswalks", &arrays.map_crosswalks, &cw_shape)?;
        check_category("ego_state type", &arrays.ego_state, &ego_shape, 8, 4)?;
        check_category(
            "neighbors_state type",
            &arrays.neighbors_state,
            &nb_shape,
            8,
            4,
        )?;
        for (col, limit, name) in LANE_CATEGORIES {
            check_category(
                &format!("map_lanes {name}"),
                &arrays.map_lanes,
                &lane_shape,
                col,
                limit,
            )?;
        }
        let current = |rows: &[f32]| -> f32 {
            rows[(HISTORY - 1) * STATE_DIM..HISTORY * STATE_DIM]
                .iter()
                .sum()
        };
        if current(&arrays.ego_state) == 0.0 {
            return Err(Error::Invalid(
                "target agent 0 (ego_state) is padding: its current-step row sums to 0".into(),
            ));
        }
        if current(&arrays.neighbors_state[..HISTORY * STATE_DIM]) == 0.0 {
            return Err(Error::Invalid(
                "target agent 1 (neighbors_state row 0) is padding: its current-step row sums to 0"
                    .into(),
            ));
        }
        if let Some(gt) = &meta.ground_truth {
            check_array("ground_truth", &gt.states, &[PREDICTED, FUTURE, GT_DIM])?;
            if gt.valid.len() != PREDICTED * FUTURE {
                return Err(Error::Shape {
                    what: "ground_truth valid".into(),
                    expected: vec![PREDICTED, FUTURE],
                    found: format!("{} elements", gt.valid.len()),
                });
            }
        }
        if let Some(p) = &meta.pose
            && !(p.x.is_finite() && p.y.is_finite() && p.heading.is_finite())
        {
            return Err(Error::Invalid(format!("pose is not finite: {p:?}")));
        }
        Ok(Scene { arrays, meta })
    }

    /// The validated arrays.
    pub fn arrays(&self) -> &SceneArrays {
        &self.arrays
    }

    /// `ego_state`, `[11, 9]` flat.
    pub fn ego_state(&self) -> &[f32] {
        &self.arrays.ego_state
    }

    /// `neighbors_state`, `[33, 11, 9]` flat.
    pub fn neighbors_state(&self) -> &[f32] {
        &self.arrays.neighbors_state
    }

    /// `map_lanes`, `[2, 6, 100, 17]` flat.
    pub fn map_lanes(&self) -> &[f32] {
        &self.arrays.map_lanes
    }

    /// `map_crosswalks`, `[2, 4, 50, 3]` flat.
    pub fn map_crosswalks(&self) -> &[f32] {
        &self.arrays.map_crosswalks
    }

    /// The `[11, 9]` history of agent `a` (0 = ego, 1 = target agent 1, 2.. neighbours).
    pub fn agent_history(&self, a: usize) -> Option<&[f32]> {
        let n = HISTORY * STATE_DIM;
        match a {
            0 => Some(&self.arrays.ego_state),
            a if a <= NEIGHBORS => self.arrays.neighbors_state.get((a - 1) * n..a * n),
            _ => None,
        }
    }
}

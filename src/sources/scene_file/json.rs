//! The JSON form of a [`Scene`].
//!
//! ```json
//! {
//!   "ego_state":       [[x, y, heading, vx, vy, length, width, height, type], ... 11 rows],
//!   "neighbors_state": [ agent 1 as 11 rows, then up to 32 neighbours, each 11 rows ],
//!   "map_lanes":       [ [lane, ... up to 6] for agent 0, [...] for agent 1 ],
//!   "map_crosswalks":  [ [crosswalk, ... up to 4] for agent 0, [...] for agent 1 ],
//!   "name": "...", "scenario_id": "...",
//!   "pose": {"x": 0.0, "y": 0.0, "heading": 0.0},
//!   "track_ids": [1, 2], "object_types": [1, 1]
//! }
//! ```
//!
//! A lane is 100 points of 17 values, a crosswalk 50 points of 3 values (columns as in
//! [`crate::scene`]). Lists of agents, lanes and crosswalks may be shorter than their slots:
//! the missing ones are padding (zeros). Every row must have its full width. All metadata
//! fields are optional; `ground_truth` (`{"states": [...], "valid": [...]}`, flat) too. A
//! negative box size and an object type outside 0..=4 are errors (see [`super`]).

use crate::error::{Error, Result};
use crate::formats::{in_file, json};
use crate::limits;
use crate::scene::{
    CROSSWALK_DIM, CROSSWALK_POINTS, CROSSWALKS, HISTORY, LANE_DIM, LANE_POINTS, LANES, NEIGHBORS,
    PREDICTED, STATE_DIM, Scene, SceneArrays, SceneMeta,
};
use serde::{Deserialize, Serialize};
use std::path::Path;

type Rows = Vec<Vec<f32>>;

/// The serde form of a [`Scene`]; see the module documentation for the schema.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SceneJson {
    /// `[11][9]`
    pub ego_state: Rows,
    /// `[≤33][11][9]`
    pub neighbors_state: Vec<Rows>,
    /// `[2][≤6][100][17]`
    pub map_lanes: Vec<Vec<Rows>>,
    /// `[2][≤4][50][3]`
    pub map_crosswalks: Vec<Vec<Rows>>,
    /// Optional metadata.
    #[serde(flatten)]
    pub meta: SceneMeta,
}

fn flatten_rows(what: &str, rows: &Rows, n: usize, width: usize, out: &mut Vec<f32>) -> Result<()> {
    if rows.len() != n {
        return Err(Error::Shape {
            what: what.to_string(),
            expected: vec![n, width],
            found: format!("{} rows", rows.len()),
        });
    }
    for (i, row) in rows.iter().enumerate() {
        if row.len() != width {
            return Err(Error::Shape {
                what: format!("{what} row {i}"),
                expected: vec![width],
                found: format!("{} values", row.len()),
            });
        }
        out.extend_from_slice(row);
    }
    Ok(())
}

fn flatten_items(
    what: &str,
    items: &[Rows],
    slots: usize,
    n: usize,
    width: usize,
    out: &mut Vec<f32>,
) -> Result<()> {
    if items.len() > slots {
        return Err(Error::Shape {
            what: what.to_string(),
            expected: vec![slots, n, width],
            found: format!("{} entries (at most {slots})", items.len()),
        });
    }
    for (i, rows) in items.iter().enumerate() {
        flatten_rows(&format!("{what}[{i}]"), rows, n, width, out)?;
    }
    out.resize(out.len() + (slots - items.len()) * n * width, 0.0);
    Ok(())
}

fn flatten_map(
    what: &str,
    per_agent: &[Vec<Rows>],
    slots: usize,
    n: usize,
    width: usize,
) -> Result<Vec<f32>> {
    if per_agent.len() != PREDICTED {
        return Err(Error::Shape {
            what: what.to_string(),
            expected: vec![PREDICTED, slots, n, width],
            found: format!("{} target agents", per_agent.len()),
        });
    }
    let mut out = Vec::with_capacity(PREDICTED * slots * n * width);
    for (a, items) in per_agent.iter().enumerate() {
        flatten_items(&format!("{what}[{a}]"), items, slots, n, width, &mut out)?;
    }
    Ok(out)
}

fn nest(data: &[f32], width: usize) -> Rows {
    data.chunks_exact(width).map(<[f32]>::to_vec).collect()
}

/// Nested items of `n` rows, dropping trailing all-zero (padding) items.
fn nest_items(data: &[f32], n: usize, width: usize) -> Vec<Rows> {
    let mut items: Vec<Rows> = data
        .chunks_exact(n * width)
        .map(|c| nest(c, width))
        .collect();
    while items
        .last()
        .is_some_and(|rows| rows.iter().flatten().all(|&v| v == 0.0))
    {
        items.pop();
    }
    items
}

impl TryFrom<SceneJson> for Scene {
    type Error = Error;

    fn try_from(j: SceneJson) -> Result<Scene> {
        let mut ego_state = Vec::with_capacity(HISTORY * STATE_DIM);
        flatten_rows(
            "ego_state",
            &j.ego_state,
            HISTORY,
            STATE_DIM,
            &mut ego_state,
        )?;
        let mut neighbors_state = Vec::with_capacity(NEIGHBORS * HISTORY * STATE_DIM);
        flatten_items(
            "neighbors_state",
            &j.neighbors_state,
            NEIGHBORS,
            HISTORY,
            STATE_DIM,
            &mut neighbors_state,
        )?;
        let map_lanes = flatten_map("map_lanes", &j.map_lanes, LANES, LANE_POINTS, LANE_DIM)?;
        let map_crosswalks = flatten_map(
            "map_crosswalks",
            &j.map_crosswalks,
            CROSSWALKS,
            CROSSWALK_POINTS,
            CROSSWALK_DIM,
        )?;
        let arrays = SceneArrays {
            ego_state,
            neighbors_state,
            map_lanes,
            map_crosswalks,
        };
        super::check_boxes_and_types(&arrays, &j.meta)?;
        Scene::new(arrays, j.meta)
    }
}

impl From<&Scene> for SceneJson {
    fn from(s: &Scene) -> SceneJson {
        let a = s.arrays();
        let per_agent = |data: &[f32], n: usize, width: usize| -> Vec<Vec<Rows>> {
            data.chunks_exact(data.len() / PREDICTED)
                .map(|c| nest_items(c, n, width))
                .collect()
        };
        SceneJson {
            ego_state: nest(&a.ego_state, STATE_DIM),
            neighbors_state: nest_items(&a.neighbors_state, HISTORY, STATE_DIM),
            map_lanes: per_agent(&a.map_lanes, LANE_POINTS, LANE_DIM),
            map_crosswalks: per_agent(&a.map_crosswalks, CROSSWALK_POINTS, CROSSWALK_DIM),
            meta: s.meta.clone(),
        }
    }
}

impl Scene {
    /// Parses a scene from JSON text (schema in [`SceneJson`]'s module docs). The text may be
    /// at most [`limits::SCENE_JSON_MAX_BYTES`] long and nest [`limits::JSON_MAX_DEPTH`] deep.
    pub fn from_json_str(text: &str) -> Result<Scene> {
        let j: SceneJson = json::parse(
            text,
            "scene JSON",
            "SCENE_JSON_MAX_BYTES",
            limits::SCENE_JSON_MAX_BYTES,
        )?;
        Scene::try_from(j)
    }

    /// Reads a scene from a JSON file (limits as [`Scene::from_json_str`]).
    pub fn from_json(path: impl AsRef<Path>) -> Result<Scene> {
        let path = path.as_ref();
        let j: SceneJson = json::read(path, "SCENE_JSON_MAX_BYTES", limits::SCENE_JSON_MAX_BYTES)?;
        Scene::try_from(j).map_err(|e| in_file(path, e))
    }

    /// The scene as JSON text.
    pub fn to_json(&self) -> Result<String> {
        Ok(serde_json::to_string(&SceneJson::from(self))?)
    }
}

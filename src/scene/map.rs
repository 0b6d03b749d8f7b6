//! [`HdMap`]: the static part of a [`ScenarioInput`] — lanes with their graph, road lines and
//! edges, crosswalks, stop signs — as an autonomy stack loads it once at start-up (from WOMD,
//! a Lanelet2 file or its own HD map) and hands it to a [`crate::session::Session`].

use super::input::{Crosswalk, Lane, RoadEdge, RoadLine, ScenarioInput, StopSign};
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// A static HD map in one global metric frame, with the conventions of [`ScenarioInput`]
/// (ids unique per kind, map order kept, lane speed limits in mph).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct HdMap {
    /// Lane centre lines with their graph, in map order.
    pub lanes: Vec<Lane>,
    /// Painted road lines (lane boundaries).
    pub road_lines: Vec<RoadLine>,
    /// Road edges (lane boundaries).
    pub road_edges: Vec<RoadEdge>,
    /// Crosswalk polygons, in map order.
    pub crosswalks: Vec<Crosswalk>,
    /// Stop signs.
    pub stop_signs: Vec<StopSign>,
}

impl HdMap {
    /// The map part of a scenario (a copy of its five map fields).
    pub fn from_scenario(scenario: &ScenarioInput) -> Self {
        HdMap {
            lanes: scenario.lanes.clone(),
            road_lines: scenario.road_lines.clone(),
            road_edges: scenario.road_edges.clone(),
            crosswalks: scenario.crosswalks.clone(),
            stop_signs: scenario.stop_signs.clone(),
        }
    }

    /// Reads a map file: by its extension, `.json` — a `ScenarioInput` JSON (the map part is
    /// read; tracks, signals and targets are ignored) or an `HdMap` JSON, at most
    /// [`crate::limits::HD_MAP_JSON_MAX_BYTES`] — or `.tfrecord` (also `.tfrecord-NNNNN-of-NNNNN`)
    /// — a WOMD Scenario file, whose first scenario's map is taken.
    pub fn read(path: impl AsRef<Path>) -> Result<HdMap> {
        let path = path.as_ref();
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
        if name.ends_with(".json") {
            crate::formats::json::read(
                path,
                "HD_MAP_JSON_MAX_BYTES",
                crate::limits::HD_MAP_JSON_MAX_BYTES,
            )
        } else if name.ends_with(".tfrecord") || name.contains(".tfrecord-") {
            let first = crate::womd::read_scenarios(path)?.next().ok_or_else(|| {
                Error::Invalid(format!("{}: the file holds no scenario", path.display()))
            })??;
            Ok(HdMap::from_scenario(&first))
        } else {
            Err(Error::Invalid(format!(
                "{}: a map file is `.json` (ScenarioInput or HdMap JSON) or `.tfrecord` (WOMD \
                 Scenarios: the first one's map)",
                path.display()
            )))
        }
    }

    /// A scenario with this map and no tracks, signals or targets (the form `jam map` writes).
    pub fn into_scenario(self, scenario_id: impl Into<String>) -> ScenarioInput {
        ScenarioInput {
            scenario_id: scenario_id.into(),
            current_time_index: crate::scene::HISTORY - 1,
            lanes: self.lanes,
            road_lines: self.road_lines,
            road_edges: self.road_edges,
            crosswalks: self.crosswalks,
            stop_signs: self.stop_signs,
            ..ScenarioInput::default()
        }
    }
}

//! [`HdMap`]: the static part of a [`ScenarioInput`] — lanes with their graph, road lines and
//! edges, crosswalks, stop signs — as an autonomy stack loads it once at start-up (from WOMD,
//! a Lanelet2 file or its own HD map) and hands it to a [`crate::session::Session`].

use super::input::{Crosswalk, Lane, MapPoint, RoadEdge, RoadLine, ScenarioInput, StopSign};
use serde::{Deserialize, Serialize};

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

impl HdMap {
    /// `copies` copies of this map side by side on a square grid (the original first, in
    /// place), each shifted clear of the others by the map's extent plus 1 km, with every id
    /// (and every reference to one) renumbered per copy: a city-sized map made from a crop,
    /// for benchmarks and tests of map-size independence. Copy 0 keeps its ids.
    pub fn tiled(&self, copies: usize) -> HdMap {
        let points = self
            .lanes
            .iter()
            .flat_map(|l| &l.polyline)
            .chain(self.road_lines.iter().flat_map(|r| &r.polyline))
            .chain(self.road_edges.iter().flat_map(|r| &r.polyline))
            .chain(self.crosswalks.iter().flat_map(|c| &c.polygon));
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for p in points.filter(|p| p.is_finite()) {
            lo = [lo[0].min(p.x), lo[1].min(p.y)];
            hi = [hi[0].max(p.x), hi[1].max(p.y)];
        }
        let extent = if lo[0] <= hi[0] {
            (hi[0] - lo[0]).max(hi[1] - lo[1])
        } else {
            0.0
        };
        let pitch = extent + 1000.0;
        let ids = self
            .lanes
            .iter()
            .map(|l| l.id)
            .chain(self.road_lines.iter().map(|r| r.id))
            .chain(self.road_edges.iter().map(|r| r.id))
            .chain(self.crosswalks.iter().map(|c| c.id))
            .chain(self.stop_signs.iter().map(|s| s.id));
        // Ids lie in [-M, M]: copies k·(2M + 1) apart never meet.
        let stride = 2 * ids.map(|id| id.unsigned_abs()).max().unwrap_or(0) as i64 + 1;
        let side = (copies as f64).sqrt().ceil().max(1.0) as usize;
        let mut out = HdMap::default();
        for k in 0..copies {
            let (dx, dy) = ((k % side) as f64 * pitch, (k / side) as f64 * pitch);
            let id = |id: i64| id + k as i64 * stride;
            let shift = |p: &MapPoint| MapPoint {
                x: p.x + dx,
                y: p.y + dy,
                z: p.z,
            };
            let line = |v: &[MapPoint]| v.iter().map(shift).collect::<Vec<_>>();
            for lane in &self.lanes {
                let mut l = lane.clone();
                l.id = id(l.id);
                l.polyline = line(&lane.polyline);
                l.entry_lanes.iter_mut().for_each(|e| *e = id(*e));
                l.exit_lanes.iter_mut().for_each(|e| *e = id(*e));
                for b in l.left_boundaries.iter_mut().chain(&mut l.right_boundaries) {
                    b.boundary_feature_id = id(b.boundary_feature_id);
                }
                for n in l.left_neighbors.iter_mut().chain(&mut l.right_neighbors) {
                    n.feature_id = id(n.feature_id);
                }
                out.lanes.push(l);
            }
            for r in &self.road_lines {
                out.road_lines.push(RoadLine {
                    id: id(r.id),
                    line_type: r.line_type,
                    polyline: line(&r.polyline),
                });
            }
            for r in &self.road_edges {
                out.road_edges.push(RoadEdge {
                    id: id(r.id),
                    edge_type: r.edge_type,
                    polyline: line(&r.polyline),
                });
            }
            for c in &self.crosswalks {
                out.crosswalks.push(Crosswalk {
                    id: id(c.id),
                    polygon: line(&c.polygon),
                });
            }
            for s in &self.stop_signs {
                out.stop_signs.push(StopSign {
                    id: id(s.id),
                    lanes: s.lanes.iter().map(|&l| id(l)).collect(),
                    position: shift(&s.position),
                });
            }
        }
        out
    }
}

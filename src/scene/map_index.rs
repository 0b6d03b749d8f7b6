//! [`MapIndex`]: everything about a scenario's map that does not depend on the agent, computed
//! once per scenario and shared by every pair.
//!
//! The reference recomputes, for every agent, the polylines of all lanes and boundaries and, for
//! every lane point it emits, the nearest point of each covering boundary. All of that depends
//! only on the lane and the point index, so the index stores each lane point's complete
//! 17-column attribute row; a lane sequence is then a copy of precomputed rows.

use super::geometry::{polyline_headings, resample_index};
use super::input::{
    Crosswalk, Lane, LaneNeighbor, MPH_PER_MPS, MapPoint, RoadEdge, RoadLine, ScenarioInput,
    StopSign, TrafficSignal, all_finite,
};
use super::map::HdMap;
use super::nearest::NearestIndex;
use super::spatial::Grid;
use crate::error::Result;
use crate::limits::{MAX_BOUNDARY_MATCH_WORK, MAX_CROSSWALK_RING_POINTS, check};
use std::collections::{HashMap, HashSet};

/// Attribute columns of a lane point (the `map_lanes` columns of [`crate::scene`]).
pub const LANE_COLUMNS: usize = 17;
/// Points per crosswalk in the reference arrays.
pub const CROSSWALK_RING_POINTS: usize = 100;
/// Distance (m) from a signal's stop point under which a lane point is flagged (column 14).
const STOP_POINT_RADIUS: f64 = 3.0;

/// One lane, with its points' precomputed attribute rows.
#[derive(Clone, Debug)]
pub struct IndexedLane {
    /// Feature id.
    pub id: i64,
    /// Centre-line points (x, y).
    pub xy: Vec<[f64; 2]>,
    /// Exit lanes as indices into [`MapIndex::lanes`]; ids not in the map are dropped.
    pub exits: Vec<usize>,
    /// Entry lanes' ids, as given (a signal on this lane also applies to them).
    pub entry_lanes: Vec<i64>,
    /// Left neighbours, as given.
    pub left_neighbors: Vec<LaneNeighbor>,
    /// Right neighbours, as given.
    pub right_neighbors: Vec<LaneNeighbor>,
    /// The 17 attribute columns of each point, as the reference's lane cache holds them
    /// (rounded to float32, which the reference does before normalization), with the signal
    /// columns 13 and 14 zero (see [`SignalStates`]).
    pub rows: Vec<[f32; LANE_COLUMNS]>,
}

/// One crosswalk: its polygon and its densified, resampled ring.
#[derive(Clone, Debug)]
pub struct IndexedCrosswalk {
    /// Polygon vertices (x, y).
    pub polygon: Vec<[f64; 2]>,
    /// x, y, heading of the 100 ring points, float32.
    pub ring: Vec<[f32; 3]>,
}

/// A road line or edge used as a lane boundary.
struct Road {
    road_type: i32,
    xy: Vec<[f64; 2]>,
    headings: Vec<f64>,
    nearest: NearestIndex,
}

/// What a lane's attribute rows are computed from, besides the lane.
struct LaneContext<'m> {
    /// Names the map in errors (a scenario id).
    name: &'m str,
    /// Road lines and edges by id (an edge overrides a line with the same id).
    roads: HashMap<i64, Road>,
    /// Lanes controlled by a stop sign.
    stop_sign_lanes: HashSet<i64>,
    lane_by_id: &'m HashMap<i64, usize>,
}

impl LaneContext<'_> {
    /// The lane with its 17-column rows; adds the nearest-point search work to `work`.
    fn index_lane(&self, lane: &Lane, work: &mut u64) -> Result<IndexedLane> {
        let xy = xy(&lane.polyline);
        let headings = polyline_headings(&xy);
        let stop_sign = self.stop_sign_lanes.contains(&lane.id);
        let mut rows = Vec::with_capacity(xy.len());
        for k in 0..xy.len() {
            let mut row = [0f64; LANE_COLUMNS];
            row[0] = xy[k][0];
            row[1] = xy[k][1];
            row[2] = headings[k];
            row[10] = lane.lane_type as f64;
            for (boundaries, col, type_col) in [
                (&lane.left_boundaries, 3, 11),
                (&lane.right_boundaries, 6, 12),
            ] {
                for b in boundaries {
                    let Some(road) = self.roads.get(&b.boundary_feature_id) else {
                        continue;
                    };
                    let covered = b.lane_start_index <= k as i64 && k as i64 <= b.lane_end_index;
                    if !covered {
                        continue;
                    }
                    let nearest = road.nearest.nearest(xy[k], work);
                    check(
                        "MAX_BOUNDARY_MATCH_WORK",
                        MAX_BOUNDARY_MATCH_WORK,
                        "nearest-boundary-point search work",
                        format_args!("{}: lane {}", self.name, lane.id),
                        *work,
                    )?;
                    let Some(n) = nearest else { continue };
                    let boundary_type = if b.boundary_type == 0 {
                        road.road_type + 8
                    } else {
                        b.boundary_type
                    };
                    row[col] = road.xy[n][0];
                    row[col + 1] = road.xy[n][1];
                    row[col + 2] = road.headings[n];
                    row[type_col] = boundary_type as f64;
                }
            }
            row[9] = lane.speed_limit_mph / MPH_PER_MPS;
            // Columns 13 and 14 (signal state, near its stop point) change with the signals:
            // `SignalStates::apply` fills them when a sequence copies these rows.
            row[15] = lane.interpolating as u8 as f64;
            row[16] = stop_sign as u8 as f64;
            rows.push(row.map(|v| v as f32));
        }
        Ok(IndexedLane {
            id: lane.id,
            xy,
            exits: lane
                .exit_lanes
                .iter()
                .filter_map(|id| self.lane_by_id.get(id).copied())
                .collect(),
            entry_lanes: lane.entry_lanes.clone(),
            left_neighbors: lane.left_neighbors.clone(),
            right_neighbors: lane.right_neighbors.clone(),
            rows,
        })
    }
}

/// A scenario's map, indexed for the scene builder.
#[derive(Clone, Debug)]
pub struct MapIndex {
    /// Lanes in map order (a repeated id keeps its first position and its last value).
    pub lanes: Vec<IndexedLane>,
    /// Lane id → index into `lanes`.
    pub lane_by_id: HashMap<i64, usize>,
    /// Crosswalks in map order; polygons of fewer than 3 vertices (on which the reference
    /// crashes) and degenerate ones (non-finite, or absurdly large) are left out.
    pub crosswalks: Vec<IndexedCrosswalk>,
    /// `lanes` by cell (each segment of the centre line).
    pub lane_grid: Grid,
    /// `crosswalks` by cell (polygon bounding boxes).
    pub crosswalk_grid: Grid,
}

/// The map part of a scenario, borrowed: what [`MapIndex`] is built from.
#[derive(Clone, Debug)]
pub struct MapParts<'a> {
    /// Names the map in errors (`scenario <id>`, `map <name>`).
    pub name: String,
    /// Lanes.
    pub lanes: &'a [Lane],
    /// Road lines.
    pub road_lines: &'a [RoadLine],
    /// Road edges.
    pub road_edges: &'a [RoadEdge],
    /// Crosswalks.
    pub crosswalks: &'a [Crosswalk],
    /// Stop signs.
    pub stop_signs: &'a [StopSign],
}

impl<'a> MapParts<'a> {
    /// The map of a scenario.
    pub fn of_scenario(input: &'a ScenarioInput) -> Self {
        MapParts {
            name: format!("scenario {}", input.scenario_id),
            lanes: &input.lanes,
            road_lines: &input.road_lines,
            road_edges: &input.road_edges,
            crosswalks: &input.crosswalks,
            stop_signs: &input.stop_signs,
        }
    }

    /// A static HD map, named `name` in errors.
    pub fn of_map(map: &'a HdMap, name: &str) -> Self {
        MapParts {
            name: format!("map {name}"),
            lanes: &map.lanes,
            road_lines: &map.road_lines,
            road_edges: &map.road_edges,
            crosswalks: &map.crosswalks,
            stop_signs: &map.stop_signs,
        }
    }
}

/// The traffic-signal states at one step, by controlled lane: the columns 13 (state) and 14
/// (within 3 m of the stop point) of the lane rows, which [`MapIndex`] leaves zero.
#[derive(Clone, Debug, Default)]
pub struct SignalStates {
    by_lane: HashMap<i64, (i32, [f64; 2])>,
}

impl SignalStates {
    /// The reference's rule: each signal's state and stop point go to its lane and that lane's
    /// entry lanes; later entries overwrite earlier ones. Signals with a non-finite stop point
    /// are left out.
    pub fn new(map: &MapIndex, signals: &[TrafficSignal]) -> Self {
        let mut by_lane = HashMap::new();
        for signal in signals.iter().filter(|s| s.stop_point.is_finite()) {
            let value = (signal.state, [signal.stop_point.x, signal.stop_point.y]);
            by_lane.insert(signal.lane, value);
            if let Some(&i) = map.lane_by_id.get(&signal.lane) {
                for &entry in &map.lanes[i].entry_lanes {
                    by_lane.insert(entry, value);
                }
            }
        }
        SignalStates { by_lane }
    }

    /// Fills the signal columns of `rows`, the rows of `lane` from polyline index `start` on.
    pub fn apply(&self, lane: &IndexedLane, start: usize, rows: &mut [[f32; LANE_COLUMNS]]) {
        let Some(&(state, stop)) = self.by_lane.get(&lane.id) else {
            return;
        };
        for (row, &p) in rows.iter_mut().zip(&lane.xy[start.min(lane.xy.len())..]) {
            row[13] = state as f64 as f32;
            if super::geometry::dist(stop, p) < STOP_POINT_RADIUS {
                row[14] = 1.0;
            }
        }
    }
}

fn xy(points: &[MapPoint]) -> Vec<[f64; 2]> {
    points.iter().map(|p| [p.x, p.y]).collect()
}

/// Keyed by id, map order of first occurrence, last value wins (a Python dict's behaviour);
/// lanes with a non-finite number are left out first.
fn dedup_lanes(lanes: &[Lane]) -> (Vec<&Lane>, HashMap<i64, usize>) {
    let mut order: Vec<&Lane> = Vec::with_capacity(lanes.len());
    let mut by_id = HashMap::with_capacity(lanes.len());
    for lane in lanes.iter().filter(|l| l.is_finite()) {
        match by_id.get(&lane.id) {
            Some(&i) => order[i] = lane,
            None => {
                by_id.insert(lane.id, order.len());
                order.push(lane);
            }
        }
    }
    (order, by_id)
}

/// Points per edge of the densified ring: `1 + 2·ceil(d)` for an edge of length d
/// (`np.interp` over `0..=1+2·ceil(d)`, last point dropped).
fn ring_edge_points(polygon: &[[f64; 2]]) -> Vec<f64> {
    let n = polygon.len();
    (0..n)
        .map(|i| 1.0 + 2.0 * super::geometry::dist(polygon[(i + 1) % n], polygon[i]).ceil())
        .collect()
}

/// Whether the crosswalk's densified ring would be over [`MAX_CROSSWALK_RING_POINTS`] (or its
/// size is not finite): such a crosswalk is left out of the map.
pub(crate) fn crosswalk_too_large(polygon: &[MapPoint]) -> bool {
    let total: f64 = ring_edge_points(&xy(polygon)).iter().sum();
    !total.is_finite() || total > MAX_CROSSWALK_RING_POINTS as f64
}

/// `polygon_completion` of the reference, then the 100-point resampling: each edge of length
/// d gets `1 + 2·ceil(d)` evenly interpolated points (its end point dropped), headings point to
/// the next point. `None` for a degenerate polygon (non-finite, or a ring over
/// [`MAX_CROSSWALK_RING_POINTS`]).
fn crosswalk_ring(polygon: &[[f64; 2]]) -> Option<Vec<[f32; 3]>> {
    let n = polygon.len();
    let edge = |i: usize| (polygon[i], polygon[(i + 1) % n]);
    let counts = ring_edge_points(polygon);
    let total: f64 = counts.iter().sum();
    if !total.is_finite() || total > MAX_CROSSWALK_RING_POINTS as f64 {
        return None;
    }
    let mut ring: Vec<[f64; 2]> = Vec::with_capacity(total as usize);
    for (i, &last) in counts.iter().enumerate() {
        let (a, b) = edge(i);
        ring.push(a);
        for k in 1..last as usize {
            let t = k as f64;
            let interp = |p: f64, q: f64| (q - p) / last * t + p;
            ring.push([interp(a[0], b[0]), interp(a[1], b[1])]);
        }
    }
    let headings = polyline_headings(&ring);
    Some(
        (0..CROSSWALK_RING_POINTS)
            .map(|k| {
                let i = resample_index(k, ring.len(), CROSSWALK_RING_POINTS);
                [ring[i][0] as f32, ring[i][1] as f32, headings[i] as f32]
            })
            .collect(),
    )
}

impl MapIndex {
    /// Indexes the map of a scenario (see [`MapIndex::from_parts`]).
    pub fn new(input: &ScenarioInput) -> Result<Self> {
        Self::from_parts(MapParts::of_scenario(input))
    }

    /// Indexes a map: each lane point's attribute rows, the lane graph, the crosswalk rings
    /// and the spatial grids.
    ///
    /// Features with a non-finite number are left out (the rule of [`crate::scene::input`]).
    /// Fails when matching lane points to their nearest boundary points would take more than
    /// [`MAX_BOUNDARY_MATCH_WORK`].
    pub fn from_parts(parts: MapParts<'_>) -> Result<Self> {
        let (lanes, lane_by_id) = dedup_lanes(parts.lanes);

        let mut roads: HashMap<i64, Road> = HashMap::new();
        let lines = parts
            .road_lines
            .iter()
            .map(|r| (r.id, r.line_type, &r.polyline));
        let edges = parts
            .road_edges
            .iter()
            .map(|r| (r.id, r.edge_type, &r.polyline));
        for (id, road_type, polyline) in lines.chain(edges) {
            if !all_finite(polyline) {
                continue;
            }
            let xy = xy(polyline);
            let headings = polyline_headings(&xy);
            let nearest = NearestIndex::new(&xy);
            roads.insert(
                id,
                Road {
                    road_type,
                    xy,
                    headings,
                    nearest,
                },
            );
        }
        let stop_sign_lanes: HashSet<i64> = parts
            .stop_signs
            .iter()
            .filter(|s| s.position.is_finite())
            .flat_map(|s| s.lanes.iter().copied())
            .collect();

        let context = LaneContext {
            name: &parts.name,
            roads,
            stop_sign_lanes,
            lane_by_id: &lane_by_id,
        };
        // Nearest-point searches, counted against MAX_BOUNDARY_MATCH_WORK.
        let mut work = 0u64;
        let indexed = lanes
            .iter()
            .map(|lane| context.index_lane(lane, &mut work))
            .collect::<Result<Vec<_>>>()?;

        let crosswalks: Vec<IndexedCrosswalk> = parts
            .crosswalks
            .iter()
            .filter(|c| c.polygon.len() >= 3 && all_finite(&c.polygon))
            .filter_map(|c| {
                let polygon = xy(&c.polygon);
                let ring = crosswalk_ring(&polygon)?;
                Some(IndexedCrosswalk { polygon, ring })
            })
            .collect();

        let mut lane_grid = Grid::new();
        for lane in &indexed {
            lane_grid.add_polyline(&lane.xy);
        }
        let mut crosswalk_grid = Grid::new();
        for crosswalk in &crosswalks {
            crosswalk_grid.add_polygon(&crosswalk.polygon);
        }
        Ok(MapIndex {
            lanes: indexed,
            lane_by_id,
            crosswalks,
            lane_grid,
            crosswalk_grid,
        })
    }
}

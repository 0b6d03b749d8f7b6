//! [`MapIndex`]: everything about a scenario's map that does not depend on the agent, computed
//! once per scenario and shared by every pair.
//!
//! The reference recomputes, for every agent, the polylines of all lanes and boundaries and, for
//! every lane point it emits, the nearest point of each covering boundary. All of that depends
//! only on the lane and the point index, so the index stores each lane point's complete
//! 17-column attribute row; a lane sequence is then a copy of precomputed rows.

use super::geometry::{polyline_headings, resample_index};
use super::input::{Lane, LaneNeighbor, MPH_PER_MPS, MapPoint, ScenarioInput, all_finite};
use super::nearest::NearestIndex;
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
    /// Left neighbours, as given.
    pub left_neighbors: Vec<LaneNeighbor>,
    /// Right neighbours, as given.
    pub right_neighbors: Vec<LaneNeighbor>,
    /// The 17 attribute columns of each point, as the reference's lane cache holds them
    /// (rounded to float32, which the reference does before normalization).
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
    scenario_id: &'m str,
    /// Road lines and edges by id (an edge overrides a line with the same id).
    roads: HashMap<i64, Road>,
    /// Signal state and stop point by controlled lane id.
    signals: HashMap<i64, (i32, [f64; 2])>,
    /// Lanes controlled by a stop sign.
    stop_sign_lanes: HashSet<i64>,
    lane_by_id: &'m HashMap<i64, usize>,
}

impl LaneContext<'_> {
    /// The lane with its 17-column rows; adds the nearest-point search work to `work`.
    fn index_lane(&self, lane: &Lane, work: &mut u64) -> Result<IndexedLane> {
        let xy = xy(&lane.polyline);
        let headings = polyline_headings(&xy);
        let signal = self.signals.get(&lane.id).copied();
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
                        format_args!("scenario {}: lane {}", self.scenario_id, lane.id),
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
            row[15] = lane.interpolating as u8 as f64;
            if let Some((state, stop)) = signal {
                row[13] = state as f64;
                if super::geometry::dist(stop, xy[k]) < STOP_POINT_RADIUS {
                    row[14] = 1.0;
                }
            }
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
    /// Indexes the map of `input`, reading signals at step `current` (the reference's t = 10).
    ///
    /// Features with a non-finite number are left out (the rule of [`crate::scene::input`]).
    /// Fails when matching lane points to their nearest boundary points would take more than
    /// [`MAX_BOUNDARY_MATCH_WORK`].
    pub fn new(input: &ScenarioInput, current: usize) -> Result<Self> {
        let (lanes, lane_by_id) = dedup_lanes(&input.lanes);

        let mut roads: HashMap<i64, Road> = HashMap::new();
        let lines = input
            .road_lines
            .iter()
            .map(|r| (r.id, r.line_type, &r.polyline));
        let edges = input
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

        // Signal states at the current step, copied onto each controlled lane's entry lanes;
        // later entries overwrite earlier ones.
        let mut signals: HashMap<i64, (i32, [f64; 2])> = HashMap::new();
        let current_signals = input.traffic_signals.get(current).into_iter().flatten();
        for signal in current_signals.filter(|s| s.stop_point.is_finite()) {
            let value = (signal.state, [signal.stop_point.x, signal.stop_point.y]);
            signals.insert(signal.lane, value);
            if let Some(&i) = lane_by_id.get(&signal.lane) {
                for &entry in &lanes[i].entry_lanes {
                    signals.insert(entry, value);
                }
            }
        }
        let stop_sign_lanes: HashSet<i64> = input
            .stop_signs
            .iter()
            .filter(|s| s.position.is_finite())
            .flat_map(|s| s.lanes.iter().copied())
            .collect();

        let context = LaneContext {
            scenario_id: &input.scenario_id,
            roads,
            signals,
            stop_sign_lanes,
            lane_by_id: &lane_by_id,
        };
        // Nearest-point searches, counted against MAX_BOUNDARY_MATCH_WORK.
        let mut work = 0u64;
        let indexed = lanes
            .iter()
            .map(|lane| context.index_lane(lane, &mut work))
            .collect::<Result<Vec<_>>>()?;

        let crosswalks = input
            .crosswalks
            .iter()
            .filter(|c| c.polygon.len() >= 3 && all_finite(&c.polygon))
            .filter_map(|c| {
                let polygon = xy(&c.polygon);
                let ring = crosswalk_ring(&polygon)?;
                Some(IndexedCrosswalk { polygon, ring })
            })
            .collect();

        Ok(MapIndex {
            lanes: indexed,
            lane_by_id,
            crosswalks,
        })
    }
}

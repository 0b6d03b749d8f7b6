//! Per-agent map arrays: the lanes an agent may follow (`map_lanes[agent]`, 6 × 300 × 17) and
//! the crosswalks ahead of it (`map_crosswalks[agent]`, 4 × 100 × 3), as the reference's
//! `map_process` builds them (global frame; normalization comes later).
//!
//! The flow: find the agent's reference lanes → (non-pedestrians) add their left and right
//! neighbours → extend each along exit lanes, depth first, past 300 points → drop overlapping
//! sequences → concatenate each of the first 6 sequences' precomputed point rows (≤ 500) →
//! resample to 300 points. Crosswalks: those whose polygon meets a trapezoid ahead of the agent.

use super::geometry::{nearest_index, point_polyline_distance, polygons_intersect, resample_index};
use super::map_index::{CROSSWALK_RING_POINTS, LANE_COLUMNS, MapIndex, SignalStates};
use super::spatial::bounding_box;
use crate::error::Result;
use crate::limits::{MAX_LANE_SEARCH_DEPTH, MAX_LANE_SEARCH_WORK, check};
use std::collections::HashMap;

/// Lane sequences kept per agent.
pub const LANE_SEQUENCES: usize = 6;
/// Points per lane sequence in the reference arrays.
pub const LANE_SEQUENCE_POINTS: usize = 300;
/// Points a lane sequence may collect before resampling.
const LANE_CACHE_POINTS: usize = 500;
/// The forward search stops once a sequence holds more than this many points.
const FORWARD_POINTS: usize = 300;
/// Crosswalks kept per agent.
pub const CROSSWALK_SLOTS: usize = 4;

/// The agent as the map search sees it: its raw (float32) state at the current step.
#[derive(Clone, Copy, Debug)]
pub struct AgentPose {
    /// Global x.
    pub x: f32,
    /// Global y.
    pub y: f32,
    /// Global heading.
    pub heading: f32,
    /// Raw object type (2 = pedestrian selects the pedestrian rules).
    pub object_type: i32,
}

impl AgentPose {
    fn xy(&self) -> [f64; 2] {
        [self.x as f64, self.y as f64]
    }
}

/// Lanes chosen as starting points, with the polyline index each starts from, in the order the
/// reference's dict holds them (insertion order; an update keeps the position).
#[derive(Default)]
struct StartLanes {
    /// (lane, start) in insertion order.
    entries: Vec<(usize, usize)>,
    /// Lane → its position in `entries`.
    position: HashMap<usize, usize>,
}

impl StartLanes {
    fn get(&self, lane: usize) -> Option<usize> {
        self.position.get(&lane).map(|&i| self.entries[i].1)
    }

    fn contains(&self, lane: usize) -> bool {
        self.position.contains_key(&lane)
    }

    fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    fn set(&mut self, lane: usize, start: usize) {
        match self.position.get(&lane) {
            Some(&i) => self.entries[i].1 = start,
            None => {
                self.position.insert(lane, self.entries.len());
                self.entries.push((lane, start));
            }
        }
    }
}

/// How far (m, by box) the lane search looks: beyond the widest radius of either rule (49 m
/// for vehicles, 50 m for pedestrians), with a margin for rounding.
const SEARCH_BOX: f64 = 51.0;

/// The lanes near the agent, with their start indices. Non-pedestrians: every lane with a point
/// within r (r = 3.5, 7, …, 49 m, the first r that finds any), from its first such point.
/// Pedestrians: every lane of ≥ 2 points whose polyline is closer than r (r = 5, 10, …, 50 m),
/// from index 0.
///
/// Only the lanes the grid files within [`SEARCH_BOX`] are looked at, in map order: a lane
/// farther away cannot be found by either rule, so the result is the reference's scan over
/// every lane of the map.
fn reference_lanes(map: &MapIndex, agent: &AgentPose) -> StartLanes {
    let p = agent.xy();
    let candidates = map.lane_grid.near(p, SEARCH_BOX);
    let mut found = StartLanes::default();
    if agent.object_type == 2 {
        let distances: Vec<(usize, f64)> = candidates
            .iter()
            .map(|&lane| (lane, &map.lanes[lane].xy))
            .filter(|(_, xy)| xy.len() > 1)
            .map(|(lane, xy)| (lane, point_polyline_distance(p, xy)))
            .collect();
        for step in 1..=10 {
            let threshold = 5.0 * step as f64;
            for &(lane, d) in &distances {
                if d < threshold {
                    found.set(lane, 0);
                }
            }
            if !found.is_empty() {
                break;
            }
        }
    } else {
        let distances: Vec<(usize, Vec<f64>)> = candidates
            .iter()
            .map(|&lane| {
                let d = map.lanes[lane]
                    .xy
                    .iter()
                    .map(|&q| super::geometry::dist(p, q))
                    .collect();
                (lane, d)
            })
            .collect();
        for step in 1..=14 {
            let threshold = 3.5 * step as f64;
            for (lane, d) in &distances {
                if let Some(k) = d.iter().position(|&d| d <= threshold) {
                    found.set(*lane, k);
                }
            }
            if !found.is_empty() {
                break;
            }
        }
    }
    found
}

/// The left and right neighbours of the reference lanes at their start index (the last listed
/// neighbour covering it that is not itself a reference lane), each starting at its point
/// nearest the agent.
fn neighbor_lanes(map: &MapIndex, agent: &AgentPose, reference: &StartLanes) -> StartLanes {
    let mut found = StartLanes::default();
    for &(lane, start) in &reference.entries {
        let lane = &map.lanes[lane];
        let start = start as i64;
        for side in [&lane.left_neighbors, &lane.right_neighbors] {
            let chosen = side.iter().rfind(|n| {
                n.self_start_index <= start
                    && start <= n.self_end_index
                    && !map
                        .lane_by_id
                        .get(&n.feature_id)
                        .is_some_and(|&i| reference.contains(i))
            });
            let Some(&index) = chosen.and_then(|n| map.lane_by_id.get(&n.feature_id)) else {
                continue;
            };
            if let Some(k) = nearest_index(agent.xy(), &map.lanes[index].xy) {
                found.set(index, k);
            }
        }
    }
    found
}

/// The lane-sequence search of one agent, with its work count (see [`MAX_LANE_SEARCH_WORK`]).
struct Search<'m> {
    map: &'m MapIndex,
    work: u64,
}

impl Search<'_> {
    /// Counts `n` units of work done from `lane`; an error once over the budget.
    fn charge(&mut self, n: usize, lane: usize) -> Result<()> {
        self.work += n as u64;
        check(
            "MAX_LANE_SEARCH_WORK",
            MAX_LANE_SEARCH_WORK,
            "lane-sequence search work (lanes visited and compared)",
            format_args!("lane graph search from lane {}", self.map.lanes[lane].id),
            self.work,
        )
    }

    /// Depth-first extension of `lane` along exit lanes until a path holds more than 300
    /// points; appends every path (root first) to `out`. Each lane visited and each lane of a
    /// finished path count as one unit of work.
    fn forward(
        &mut self,
        lane: usize,
        points: usize,
        prefix: &mut Vec<usize>,
        out: &mut Vec<Vec<usize>>,
    ) -> Result<()> {
        let map = self.map;
        check(
            "MAX_LANE_SEARCH_DEPTH",
            MAX_LANE_SEARCH_DEPTH,
            "lanes on one path of the lane-sequence search (a cycle of empty lanes?)",
            format_args!("lane graph search from lane {}", map.lanes[lane].id),
            prefix.len() as u64,
        )?;
        self.charge(1, lane)?;
        prefix.push(lane);
        let exits = &map.lanes[lane].exits;
        if points > FORWARD_POINTS || exits.is_empty() {
            self.charge(prefix.len(), lane)?;
            out.push(prefix.clone());
        } else {
            for &child in exits {
                let child_points = points + map.lanes[child].xy.len();
                self.forward(child, child_points, prefix, out)?;
            }
        }
        prefix.pop();
        Ok(())
    }
}

/// Whether every element of sorted `b` is in sorted `a`.
fn sorted_subset(b: &[usize], a: &[usize]) -> bool {
    let mut a = a.iter();
    b.iter().all(|x| a.by_ref().any(|y| y == x))
}

/// The reference's `remove_overlapping_lane_seq`: for each sequence i not yet marked
/// redundant, mark every other sequence j that overlaps it — the same lanes after the first,
/// or j's lanes a subset of i's. Each pair compared costs the lengths of both sequences in
/// `search`'s work.
fn remove_overlapping(
    search: &mut Search<'_>,
    sequences: Vec<Vec<usize>>,
) -> Result<Vec<Vec<usize>>> {
    let sets: Vec<Vec<usize>> = sequences
        .iter()
        .map(|s| {
            let mut set = s.clone();
            set.sort_unstable();
            set.dedup();
            set
        })
        .collect();
    let mut redundant = vec![false; sequences.len()];
    for i in 0..sequences.len() {
        for j in 0..sequences.len() {
            if redundant[i] || i == j {
                continue;
            }
            search.charge(sequences[i].len() + sequences[j].len(), sequences[i][0])?;
            if sequences[i][1..] == sequences[j][1..] || sorted_subset(&sets[j], &sets[i]) {
                redundant[j] = true;
            }
        }
    }
    Ok(sequences
        .into_iter()
        .zip(redundant)
        .filter_map(|(s, r)| (!r).then_some(s))
        .collect())
}

/// `map_lanes[agent]` before normalization: `[6 × 300 × 17]` flat, float32.
///
/// Fails when the lane-sequence search goes deeper than [`MAX_LANE_SEARCH_DEPTH`] lanes or
/// takes more than [`MAX_LANE_SEARCH_WORK`] (a lane graph whose paths explode).
pub fn agent_lanes(map: &MapIndex, signals: &SignalStates, agent: &AgentPose) -> Result<Vec<f32>> {
    let mut starts = reference_lanes(map, agent);
    let mut search = Search { map, work: 0 };
    let mut sequences = Vec::new();
    let mut prefix = Vec::new();
    for &(lane, start) in &starts.entries {
        let points = map.lanes[lane].xy.len() - start;
        search.forward(lane, points, &mut prefix, &mut sequences)?;
    }
    if agent.object_type != 2 {
        let neighbors = neighbor_lanes(map, agent, &starts);
        for &(lane, start) in &neighbors.entries {
            let points = map.lanes[lane].xy.len() - start;
            search.forward(lane, points, &mut prefix, &mut sequences)?;
        }
        for (lane, start) in neighbors.entries {
            starts.set(lane, start);
        }
    }
    let sequences = remove_overlapping(&mut search, sequences)?;

    let stride = LANE_SEQUENCE_POINTS * LANE_COLUMNS;
    let mut out = vec![0f32; LANE_SEQUENCES * stride];
    let mut cache: Vec<[f32; LANE_COLUMNS]> = Vec::with_capacity(LANE_CACHE_POINTS);
    for (slot, sequence) in out.chunks_exact_mut(stride).zip(&sequences) {
        cache.clear();
        for &lane in sequence {
            if cache.len() >= LANE_CACHE_POINTS {
                break;
            }
            let start = starts.get(lane).unwrap_or(0);
            let indexed = &map.lanes[lane];
            let rows = indexed.rows.get(start..).unwrap_or(&[]);
            let room = LANE_CACHE_POINTS - cache.len();
            let first = cache.len();
            cache.extend_from_slice(&rows[..rows.len().min(room)]);
            signals.apply(indexed, start, &mut cache[first..]);
        }
        for (k, row) in slot.chunks_exact_mut(LANE_COLUMNS).enumerate() {
            let i = resample_index(k, cache.len(), LANE_SEQUENCE_POINTS);
            if let Some(src) = cache.get(i) {
                row.copy_from_slice(src);
            }
        }
    }
    Ok(out)
}

/// The detection trapezoid ahead of the agent, corners (0, −5), (50, −20), (50, 20), (0, 5) in
/// its frame, placed as shapely's translate-then-rotate places it.
fn detection_region(agent: &AgentPose) -> [[f64; 2]; 4] {
    let (x0, y0) = (agent.x as f64, agent.y as f64);
    let (mut sin, mut cos) = (agent.heading as f64).sin_cos();
    if cos.abs() < 2.5e-16 {
        cos = 0.0;
    }
    if sin.abs() < 2.5e-16 {
        sin = 0.0;
    }
    let xoff = x0 - x0 * cos + y0 * sin;
    let yoff = y0 - x0 * sin - y0 * cos;
    [[0.0, -5.0], [50.0, -20.0], [50.0, 20.0], [0.0, 5.0]].map(|[px, py]| {
        let (x, y) = (px + x0, py + y0);
        [cos * x - sin * y + xoff, sin * x + cos * y + yoff]
    })
}

/// `map_crosswalks[agent]` before normalization: `[4 × 100 × 3]` flat, float32 — the first 4
/// crosswalks (map order) meeting the detection region. Only the crosswalks whose bounding box
/// meets the region's are tested (a polygon outside that box cannot meet the region).
pub fn agent_crosswalks(map: &MapIndex, agent: &AgentPose) -> Vec<f32> {
    let region = detection_region(agent);
    let stride = CROSSWALK_RING_POINTS * 3;
    let mut out = vec![0f32; CROSSWALK_SLOTS * stride];
    let Some(region_box) = bounding_box(region) else {
        return out;
    };
    let hits = map
        .crosswalk_grid
        .query(&region_box)
        .into_iter()
        .map(|i| &map.crosswalks[i])
        .filter(|c| polygons_intersect(&region, &c.polygon));
    for (slot, crosswalk) in out.chunks_exact_mut(stride).zip(hits) {
        for (dst, src) in slot.chunks_exact_mut(3).zip(&crosswalk.ring) {
            dst.copy_from_slice(src);
        }
    }
    out
}

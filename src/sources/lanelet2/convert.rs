//! OSM elements → [`HdMap`], in the steps [`convert`] takes one after the other: the points
//! of every way, the line strings (road lines, road edges, stop lines, zebras), the lanelets
//! (lanes and crosswalk lanelets, with their centre lines and speed limits), the lane graph,
//! the crosswalk areas and zebra markings, the traffic lights and stop-sign elements, and the
//! stop lines no light uses.

use super::geometry::{self, P3};
use super::members;
use super::osm::{MemberKind, OsmData, Relation, tag};
use super::projection::{GeoOrigin, UtmProjector};
use super::tags::{self, LaneletKind, WayKind};
use super::{ControlledLane, Lanelet2Map, TrafficLight};
use crate::error::{Error, Result};
use crate::limits::{
    LANELET2_MAX_GEOMETRY_WORK, LANELET2_MAX_LANE_POINTS, MAX_LANE_LINKS, MAX_POLYLINE_POINTS,
    check,
};
use crate::scene::HdMap;
use crate::scene::input::{
    Boundary, Crosswalk, Lane, LaneNeighbor, MapPoint, RoadEdge, RoadLine, StopSign,
};
use std::collections::{BTreeMap, HashMap, HashSet};

/// Lane centre-line spacing (m), WOMD's.
pub(crate) const LANE_SPACING: f64 = 0.5;

/// One lane being built: a lanelet in one driving direction.
struct LaneRec {
    /// Lane id: the lanelet id, or its negation for the reversed direction of a two-way lanelet.
    id: i64,
    lanelet: i64,
    lane_type: i32,
    /// Left bound: way id, and whether it runs against the way.
    left: (i64, bool),
    right: (i64, bool),
    /// First and last node ids of the oriented bounds (left, right).
    left_ends: (i64, i64),
    right_ends: (i64, i64),
    center: Vec<P3>,
    speed_mph: f64,
    /// Whether this is the lanelet's stored direction (regulatory elements apply to it).
    forward: bool,
}

fn to_point(p: P3) -> MapPoint {
    MapPoint {
        x: p[0],
        y: p[1],
        z: p[2],
    }
}

/// The converter's state: node coordinates, way polylines, what was skipped.
struct Converter<'d> {
    data: &'d OsmData,
    name: &'d str,
    projector: Option<UtmProjector>,
    warnings: Vec<String>,
    skipped: BTreeMap<String, usize>,
    /// Way id → its points (dangling or unusable nodes left out).
    polylines: HashMap<i64, Vec<P3>>,
    points_made: u64,
}

impl Converter<'_> {
    fn skip(&mut self, reason: impl Into<String>) {
        *self.skipped.entry(reason.into()).or_default() += 1;
    }

    /// The coordinates of node `id`: `local_x`/`local_y`/`ele` when tagged, else the projected
    /// lat/lon (z = `ele` or 0). `Ok(None)` for a dangling or unusable node (with a warning);
    /// an error when the node needs an origin and none was given.
    fn node(&mut self, id: i64, way: i64) -> Result<Option<P3>> {
        let Some(node) = self.data.nodes.get(&id) else {
            self.warnings
                .push(format!("way {way}: node {id} is not in the file; skipped"));
            return Ok(None);
        };
        if node.bad_local {
            // Named when it was read (`osm::coordinate`).
            return Ok(None);
        }
        let z = node.ele.unwrap_or(0.0);
        match (node.local_x, node.local_y) {
            (Some(x), Some(y)) => return Ok(Some([x, y, z])),
            (Some(_), None) | (None, Some(_)) => {
                self.warnings.push(format!(
                    "node {id}: local_x without local_y, or the reverse; skipped"
                ));
                return Ok(None);
            }
            (None, None) => {}
        }
        let (Some(lat), Some(lon)) = (node.lat, node.lon) else {
            self.warnings.push(format!(
                "node {id}: no usable lat/lon and no local_x/local_y; skipped"
            ));
            return Ok(None);
        };
        let Some(projector) = self.projector else {
            return Err(Error::Invalid(format!(
                "{}: node {id} has lat/lon but no local_x/local_y tags, and no origin was \
                 given to project it (give the map's origin, e.g. --origin 49,8.4)",
                self.name
            )));
        };
        if !(-90.0 < lat && lat < 90.0) {
            self.warnings
                .push(format!("node {id}: latitude {lat} out of range; skipped"));
            return Ok(None);
        }
        if !(-180.0..=360.0).contains(&lon) {
            self.warnings
                .push(format!("node {id}: longitude {lon} out of range; skipped"));
            return Ok(None);
        }
        let (x, y) = projector.forward(lat, lon);
        if !(x.is_finite() && y.is_finite()) {
            self.warnings
                .push(format!("node {id}: projection not finite; skipped"));
            return Ok(None);
        }
        Ok(Some([x, y, z]))
    }

    /// The points of every way, in node order.
    fn build_polylines(&mut self) -> Result<()> {
        let data = self.data;
        for &way_id in &data.way_order {
            let way = &data.ways[&way_id];
            let mut points = Vec::with_capacity(way.nodes.len());
            for &n in &way.nodes {
                if let Some(p) = self.node(n, way_id)? {
                    points.push(p);
                }
            }
            self.polylines.insert(way_id, points);
        }
        Ok(())
    }

    /// Counts `n` generated points against [`LANELET2_MAX_LANE_POINTS`].
    fn made(&mut self, n: usize) -> Result<()> {
        self.points_made += n as u64;
        check(
            "LANELET2_MAX_LANE_POINTS",
            LANELET2_MAX_LANE_POINTS,
            "generated lane points",
            self.name,
            self.points_made,
        )
    }
}

/// The member way of `rel` with `role` (the first), if any.
fn member_way(rel: &Relation, role: &str) -> Option<i64> {
    rel.members
        .iter()
        .find(|m| m.kind == MemberKind::Way && m.role == role)
        .map(|m| m.id)
}

fn member_ways<'r>(rel: &'r Relation, role: &'r str) -> impl Iterator<Item = i64> + 'r {
    rel.members
        .iter()
        .filter(move |m| m.kind == MemberKind::Way && m.role == role)
        .map(|m| m.id)
}

/// The line strings that become map features, and those the later steps need by id.
#[derive(Default)]
struct LineStrings {
    /// Way → the boundary type it gives a lane (its road line type; 0 for a road edge).
    boundary_of: HashMap<i64, i32>,
    /// Virtual ways (lane borders without a marking).
    virtual_ways: HashSet<i64>,
    /// Stop lines with at least 2 points, in file order.
    stop_lines: Vec<i64>,
    /// Zebra markings, in file order.
    zebras: Vec<i64>,
}

/// What the lanelets give the later steps.
#[derive(Default)]
struct Lanelets {
    /// The lanes, in file order (a two-way lanelet's reverse lane after its forward one).
    lanes: Vec<LaneRec>,
    /// Lanelet → the regulatory elements it names.
    regs: HashMap<i64, Vec<i64>>,
    /// Lane ids taken.
    lane_ids: HashSet<i64>,
    /// Bounds of crosswalk lanelets (their zebra markings are not crosswalks of their own).
    crosswalk_bounds: HashSet<i64>,
}

/// A lanelet's bounds, oriented as Lanelet2 aligns them.
struct Bounds {
    /// Left bound: way id, and whether it runs against the way.
    left: (i64, bool),
    right: (i64, bool),
    left_pts: Vec<P3>,
    right_pts: Vec<P3>,
}

/// What the regulatory elements give the stop signs and the traffic lights.
#[derive(Default)]
struct Regulations {
    traffic_lights: Vec<TrafficLight>,
    /// Stop lines a traffic light uses (not stop signs).
    light_lines: HashSet<i64>,
    /// Stop line → the lanes whose regulatory elements name it.
    stop_line_lanes: HashMap<i64, Vec<i64>>,
    /// Stop-sign elements without a stop line: id, the sign's position, the lanes.
    stop_sign_elements: Vec<(i64, P3, Vec<i64>)>,
}

/// Converts the parsed file.
pub(crate) fn convert(
    data: &OsmData,
    origin: Option<GeoOrigin>,
    name: &str,
) -> Result<Lanelet2Map> {
    let projector = origin.map(UtmProjector::new).transpose()?;
    let mut c = Converter {
        data,
        name,
        projector,
        warnings: data.warnings.clone(),
        skipped: BTreeMap::new(),
        polylines: HashMap::new(),
        points_made: 0,
    };
    c.warnings.extend(members::check(data));
    c.build_polylines()?;
    let mut budget = geometry::Budget::new(LANELET2_MAX_GEOMETRY_WORK);
    let mut map = HdMap::default();
    let lines = c.line_strings(&mut map);
    let regulatory = regulatory_elements(data);
    let speeds = c.element_speeds(&regulatory);
    let lanelets = c.lanelets(&regulatory, &speeds, &mut map, &mut budget)?;
    let lanes = c.lane_graph(&lanelets.lanes, &lines);
    c.crosswalk_areas(&mut map);
    c.zebra_crosswalks(&lines.zebras, &lanelets.crosswalk_bounds, &mut map);
    let regulations = c.regulations(&lanelets, &mut budget);
    c.stop_signs(
        &lines.stop_lines,
        &lanelets.lanes,
        &regulations,
        &mut map,
        &mut budget,
    );
    map.lanes = lanes;
    if budget.exhausted {
        c.warnings.push(format!(
            "the geometry work went over LANELET2_MAX_GEOMETRY_WORK ({LANELET2_MAX_GEOMETRY_WORK}); \
             later centre lines are equal-fraction midpoints and later stop-line crossings were \
             not searched"
        ));
    }
    Ok(Lanelet2Map {
        map,
        traffic_lights: regulations.traffic_lights,
        warnings: c.warnings,
        skipped: c.skipped,
    })
}

/// The regulatory elements, by id.
fn regulatory_elements(data: &OsmData) -> HashMap<i64, &Relation> {
    data.relations
        .iter()
        .filter(|r| tag(&r.tags, "type") == Some("regulatory_element"))
        .map(|r| (r.id, r))
        .collect()
}

/// A closed ring without its closing point and repeated points.
fn open_ring(mut ring: Vec<P3>) -> Vec<P3> {
    ring.dedup();
    if ring.len() > 1 && ring.first() == ring.last() {
        ring.pop();
    }
    ring
}

impl Converter<'_> {
    /// Road lines and road edges into `map`; the stop lines, zebras, virtual ways and lane
    /// boundary types the later steps need.
    fn line_strings(&mut self, map: &mut HdMap) -> LineStrings {
        let data = self.data;
        let mut lines = LineStrings::default();
        for &way_id in &data.way_order {
            let kind = tags::way_kind(&data.ways[&way_id].tags);
            let points = &self.polylines[&way_id];
            let enough = points.len() >= 2;
            match kind {
                WayKind::RoadLine(t) if enough => {
                    lines.boundary_of.insert(way_id, t);
                    map.road_lines.push(RoadLine {
                        id: way_id,
                        line_type: t,
                        polyline: points.iter().map(|&p| to_point(p)).collect(),
                    });
                }
                WayKind::RoadEdge(t) if enough => {
                    lines.boundary_of.insert(way_id, 0);
                    map.road_edges.push(RoadEdge {
                        id: way_id,
                        edge_type: t,
                        polyline: points.iter().map(|&p| to_point(p)).collect(),
                    });
                }
                WayKind::StopLine if enough => lines.stop_lines.push(way_id),
                WayKind::Zebra => lines.zebras.push(way_id),
                WayKind::Skipped(reason) => {
                    if reason.starts_with("virtual") {
                        lines.virtual_ways.insert(way_id);
                    }
                    self.skip(reason);
                }
                _ => {
                    self.warnings
                        .push(format!("way {way_id}: fewer than 2 usable points; skipped"));
                    self.skip("line with fewer than 2 usable points");
                }
            }
        }
        lines
    }

    /// The speed limit (mph) of every `speed_limit` regulatory element that gives one: its
    /// `sign_type`, else its `speed_limit` tag, else the subtype of a sign it refers to. An
    /// unreadable `speed_limit` tag, and an element that gives no speed, are warned of.
    fn element_speeds(&mut self, regulatory: &HashMap<i64, &Relation>) -> HashMap<i64, f64> {
        let data = self.data;
        let mut speeds = HashMap::new();
        for reg in data
            .relations
            .iter()
            .filter(|r| regulatory.contains_key(&r.id))
        {
            if tag(&reg.tags, "subtype") != Some("speed_limit") {
                continue;
            }
            let sign_type = tag(&reg.tags, "sign_type");
            let speed_tag = tag(&reg.tags, "speed_limit");
            let from_tag = speed_tag.and_then(tags::speed_mph);
            if let (Some(v), None) = (speed_tag, from_tag) {
                self.warnings.push(format!(
                    "regulatory element {}: speed_limit `{v}` is not a speed (a number, km/h \
                     unless mph or m/s follows); ignored",
                    reg.id
                ));
            }
            let speed = sign_type
                .and_then(tags::sign_speed_mph)
                .or(from_tag)
                .or_else(|| {
                    member_ways(reg, "refers")
                        .filter_map(|w| data.ways.get(&w))
                        .find_map(|w| tag(&w.tags, "subtype").and_then(tags::sign_speed_mph))
                });
            match speed {
                Some(mph) => {
                    speeds.insert(reg.id, mph);
                }
                None => self.warnings.push(format!(
                    "regulatory element {}: a speed_limit element without a readable speed \
                     (sign_type {sign_type:?}, speed_limit {speed_tag:?}, its signs' subtypes); \
                     its lanelets take their own speed_limit tag, else 0 (unknown)",
                    reg.id
                )),
            }
        }
        speeds
    }

    /// Lanelets → lanes (in `Lanelets::lanes`) and crosswalk lanelets → crosswalks (in `map`).
    fn lanelets(
        &mut self,
        regulatory: &HashMap<i64, &Relation>,
        speeds: &HashMap<i64, f64>,
        map: &mut HdMap,
        budget: &mut geometry::Budget,
    ) -> Result<Lanelets> {
        let mut out = Lanelets::default();
        for rel in &self.data.relations {
            if tag(&rel.tags, "type") != Some("lanelet") {
                continue;
            }
            let kind = tags::lanelet_kind(&rel.tags);
            if let LaneletKind::Skipped(reason) = kind {
                self.skip(reason);
                continue;
            }
            let Some(bounds) = self.bounds(rel) else {
                continue;
            };
            if kind == LaneletKind::Crosswalk {
                crosswalk_lanelet(rel, &bounds, map, &mut out.crosswalk_bounds);
                continue;
            }
            let LaneletKind::Lane(lane_type) = kind else {
                continue;
            };
            if !out.lane_ids.insert(rel.id) {
                self.warnings.push(format!(
                    "lanelet {} appears twice; the first is used",
                    rel.id
                ));
                continue;
            }
            let Some(center) = self.center_line(rel, &bounds, budget)? else {
                continue;
            };
            let regs = self.lanelet_regulatory(rel, regulatory);
            let speed_mph = self.speed_limit(rel, &regs, speeds);
            out.regs.insert(rel.id, regs);
            self.push_lanes(rel, lane_type, &bounds, center, speed_mph, &mut out);
        }
        Ok(out)
    }

    /// The bounds of lanelet `rel`, aligned; `None` (with a warning) when one is missing,
    /// dangling or has fewer than 2 usable points.
    fn bounds(&mut self, rel: &Relation) -> Option<Bounds> {
        let (Some(lw), Some(rw)) = (member_way(rel, "left"), member_way(rel, "right")) else {
            self.warnings.push(format!(
                "lanelet {}: no left or right bound; skipped",
                rel.id
            ));
            self.skip("lanelet without both bounds");
            return None;
        };
        let (Some(left), Some(right)) = (self.polylines.get(&lw), self.polylines.get(&rw)) else {
            let dangling = if self.polylines.contains_key(&lw) {
                rw
            } else {
                lw
            };
            self.warnings.push(format!(
                "lanelet {}: bound way {dangling} is not in the file; skipped",
                rel.id
            ));
            self.skip("lanelet with a dangling bound");
            return None;
        };
        if left.len() < 2 || right.len() < 2 {
            self.warnings.push(format!(
                "lanelet {}: a bound has fewer than 2 usable points; skipped",
                rel.id
            ));
            self.skip("lanelet with a degenerate bound");
            return None;
        }
        let (inv_l, inv_r) = geometry::align(left, right);
        let orient = |pts: &Vec<P3>, inv: bool| -> Vec<P3> {
            if inv {
                pts.iter().rev().copied().collect()
            } else {
                pts.clone()
            }
        };
        Some(Bounds {
            left: (lw, inv_l),
            right: (rw, inv_r),
            left_pts: orient(left, inv_l),
            right_pts: orient(right, inv_r),
        })
    }

    /// The centre line of lanelet `rel`: its own `centerline` member when it has one, else
    /// computed from the bounds; sampled every 0.5 m at most, as WOMD samples lanes. `None`
    /// (with a warning) when it would need more than `MAX_POLYLINE_POINTS` points.
    fn center_line(
        &mut self,
        rel: &Relation,
        bounds: &Bounds,
        budget: &mut geometry::Budget,
    ) -> Result<Option<Vec<P3>>> {
        let (left, right) = (&bounds.left_pts, &bounds.right_pts);
        let longest = geometry::length(left).max(geometry::length(right));
        let estimate = (longest / LANE_SPACING * 4.0).ceil() + 2.0;
        if estimate > MAX_POLYLINE_POINTS as f64 {
            self.warnings.push(format!(
                "lanelet {}: {longest:.0} m long, its centre line would need more than \
                 MAX_POLYLINE_POINTS points; skipped",
                rel.id
            ));
            self.skip("lanelet too long for one lane");
            return Ok(None);
        }
        self.made(estimate as usize)?;
        let explicit = member_way(rel, "centerline")
            .and_then(|w| self.polylines.get(&w))
            .filter(|p| {
                p.len() >= 2
                    && geometry::length(p) * 2.0 / LANE_SPACING < MAX_POLYLINE_POINTS as f64
            });
        Ok(Some(match explicit {
            Some(p) => geometry::resample(p, LANE_SPACING),
            None => geometry::centerline(left, right, LANE_SPACING, budget),
        }))
    }

    /// The regulatory elements lanelet `rel` names; one that is not in the file, or that is
    /// not a regulatory element, is warned of (and kept: it controls nothing).
    fn lanelet_regulatory(
        &mut self,
        rel: &Relation,
        regulatory: &HashMap<i64, &Relation>,
    ) -> Vec<i64> {
        let regs: Vec<i64> = rel
            .members
            .iter()
            .filter(|m| m.kind == MemberKind::Relation && m.role == "regulatory_element")
            .map(|m| m.id)
            .collect();
        for &r in &regs {
            if regulatory.contains_key(&r) {
                continue;
            }
            let what = match self.data.relations.iter().find(|o| o.id == r) {
                Some(other) => format!("is {}, not a regulatory element", members::describe(other)),
                None => "is not in the file".into(),
            };
            self.warnings.push(format!(
                "lanelet {}: regulatory element {r} {what}; ignored",
                rel.id
            ));
        }
        regs
    }

    /// The speed limit (mph) of lanelet `rel`: a speed-limit regulatory element's first, then
    /// its `speed_limit:vehicle` or `speed_limit` tag (the order of Lanelet2's traffic rules);
    /// 0 (WOMD's "unknown") when neither gives one. An unreadable tag is warned of.
    fn speed_limit(&mut self, rel: &Relation, regs: &[i64], speeds: &HashMap<i64, f64>) -> f64 {
        let reg_speed = regs.iter().find_map(|r| speeds.get(r).copied());
        let key = if tag(&rel.tags, "speed_limit:vehicle").is_some() {
            "speed_limit:vehicle"
        } else {
            "speed_limit"
        };
        let text = tag(&rel.tags, key);
        let tag_speed = text.and_then(tags::speed_mph);
        if let (Some(v), None) = (text, tag_speed) {
            let used = match reg_speed {
                Some(_) => "its regulatory element's limit is used",
                None => "0 (unknown) is used",
            };
            self.warnings.push(format!(
                "lanelet {}: {key} `{v}` is not a speed (a number, km/h unless mph or m/s \
                 follows); {used}",
                rel.id
            ));
        }
        reg_speed.or(tag_speed).unwrap_or(0.0)
    }

    /// The lane of lanelet `rel` and, for a two-way lanelet, the lane of its other direction
    /// (bounds swapped and inverted, centre line reversed, id negated).
    fn push_lanes(
        &mut self,
        rel: &Relation,
        lane_type: i32,
        bounds: &Bounds,
        center: Vec<P3>,
        speed_mph: f64,
        out: &mut Lanelets,
    ) {
        let data = self.data;
        let ends = |(way, inv): (i64, bool)| {
            let nodes = &data.ways[&way].nodes;
            let (first, last) = (nodes[0], nodes[nodes.len() - 1]);
            if inv { (last, first) } else { (first, last) }
        };
        let (lw, inv_l) = bounds.left;
        let (rw, inv_r) = bounds.right;
        let two_way = tags::two_way(&rel.tags, lane_type);
        let (le, re) = (ends(bounds.left), ends(bounds.right));
        let reversed: Vec<P3> = if two_way {
            center.iter().rev().copied().collect()
        } else {
            Vec::new()
        };
        out.lanes.push(LaneRec {
            id: rel.id,
            lanelet: rel.id,
            lane_type,
            left: bounds.left,
            right: bounds.right,
            left_ends: le,
            right_ends: re,
            center,
            speed_mph,
            forward: true,
        });
        if !two_way {
            return;
        }
        match rel.id.checked_neg() {
            Some(rid) if !out.lane_ids.contains(&rid) => {
                out.lane_ids.insert(rid);
                out.lanes.push(LaneRec {
                    id: rid,
                    lanelet: rel.id,
                    lane_type,
                    left: (rw, !inv_r),
                    right: (lw, !inv_l),
                    left_ends: (re.1, re.0),
                    right_ends: (le.1, le.0),
                    center: reversed,
                    speed_mph,
                    forward: false,
                });
            }
            other => {
                self.warnings.push(format!(
                    "lanelet {}: two-way, but the lane id {other:?} of its reverse \
                     direction is taken; only its stored direction is a lane",
                    rel.id
                ));
            }
        }
    }
}

/// A crosswalk lanelet: its left bound, then its right bound reversed.
fn crosswalk_lanelet(
    rel: &Relation,
    bounds: &Bounds,
    map: &mut HdMap,
    crosswalk_bounds: &mut HashSet<i64>,
) {
    crosswalk_bounds.insert(bounds.left.0);
    crosswalk_bounds.insert(bounds.right.0);
    let mut polygon: Vec<MapPoint> = bounds.left_pts.iter().map(|&p| to_point(p)).collect();
    polygon.extend(bounds.right_pts.iter().rev().map(|&p| to_point(p)));
    map.crosswalks.push(Crosswalk {
        id: rel.id,
        polygon,
    });
}

/// The lanes by the keys of the lane graph's relations.
struct LaneIndex {
    /// (left start node, right start node) → lanes.
    by_start: HashMap<(i64, i64), Vec<usize>>,
    /// Oriented right bound → lanes.
    by_right_bound: HashMap<(i64, bool), Vec<usize>>,
    /// Oriented left bound → lanes.
    by_left_bound: HashMap<(i64, bool), Vec<usize>>,
}

impl LaneIndex {
    fn new(lanes: &[LaneRec]) -> Self {
        let mut index = LaneIndex {
            by_start: HashMap::new(),
            by_right_bound: HashMap::new(),
            by_left_bound: HashMap::new(),
        };
        for (i, l) in lanes.iter().enumerate() {
            index
                .by_start
                .entry((l.left_ends.0, l.right_ends.0))
                .or_default()
                .push(i);
            index.by_right_bound.entry(l.right).or_default().push(i);
            index.by_left_bound.entry(l.left).or_default().push(i);
        }
        index
    }
}

/// The lanes of `table[key]` other than lane `i`, at most `MAX_LANE_LINKS`, as neighbours of
/// lane `i` over the whole of both.
fn neighbours(
    lanes: &[LaneRec],
    i: usize,
    table: &HashMap<(i64, bool), Vec<usize>>,
    key: (i64, bool),
) -> Vec<LaneNeighbor> {
    let n = lanes[i].center.len() as i64;
    table
        .get(&key)
        .map(|v| {
            v.iter()
                .filter(|&&j| j != i)
                .take(MAX_LANE_LINKS as usize)
                .map(|&j| LaneNeighbor {
                    feature_id: lanes[j].id,
                    self_start_index: 0,
                    self_end_index: n - 1,
                    neighbor_start_index: 0,
                    neighbor_end_index: lanes[j].center.len() as i64 - 1,
                })
                .collect()
        })
        .unwrap_or_default()
}

impl Converter<'_> {
    /// The lanes with their graph: exits, neighbours and boundaries, then the entries.
    fn lane_graph(&mut self, lanes: &[LaneRec], lines: &LineStrings) -> Vec<Lane> {
        let index = LaneIndex::new(lanes);
        let cap = MAX_LANE_LINKS as usize;
        let mut truncated = 0usize;
        let mut built: Vec<Lane> = Vec::with_capacity(lanes.len());
        for (i, l) in lanes.iter().enumerate() {
            let lane = graph_lane(lanes, i, &index, lines);
            if lane.exit_lanes.len() == cap
                || lane.left_neighbors.len() == cap
                || lane.right_neighbors.len() == cap
            {
                truncated += 1;
            }
            debug_assert_eq!(lane.id, l.id);
            built.push(lane);
        }
        if truncated > 0 {
            self.warnings.push(format!(
                "{truncated} lane(s) have more than MAX_LANE_LINKS successors or neighbours; the \
                 list was cut there"
            ));
        }
        link_entries(&mut built);
        built
    }
}

/// Lane `i` with its exits, neighbours and boundaries (no entries yet).
fn graph_lane(lanes: &[LaneRec], i: usize, index: &LaneIndex, lines: &LineStrings) -> Lane {
    let l = &lanes[i];
    let n = l.center.len() as i64;
    // Following: the next lanelet starts where both bounds end (Lanelet2's `follows`).
    let exits: Vec<i64> = index
        .by_start
        .get(&(l.left_ends.1, l.right_ends.1))
        .map(|v| {
            v.iter()
                .filter(|&&j| j != i)
                .take(MAX_LANE_LINKS as usize)
                .map(|&j| lanes[j].id)
                .collect()
        })
        .unwrap_or_default();
    let boundary = |way: i64| {
        lines.boundary_of.get(&way).map(|&t| Boundary {
            lane_start_index: 0,
            lane_end_index: n - 1,
            boundary_feature_id: way,
            boundary_type: t,
        })
    };
    Lane {
        id: l.id,
        lane_type: l.lane_type,
        speed_limit_mph: l.speed_mph,
        // WOMD's interpolated lanes cross intersections without markings: a lanelet whose
        // two bounds are both virtual.
        interpolating: lines.virtual_ways.contains(&l.left.0)
            && lines.virtual_ways.contains(&l.right.0),
        polyline: l.center.iter().map(|&p| to_point(p)).collect(),
        entry_lanes: Vec::new(),
        exit_lanes: exits,
        left_boundaries: boundary(l.left.0).into_iter().collect(),
        right_boundaries: boundary(l.right.0).into_iter().collect(),
        // A left neighbour's right bound is this lane's left bound, in the same direction.
        left_neighbors: neighbours(lanes, i, &index.by_right_bound, l.left),
        right_neighbors: neighbours(lanes, i, &index.by_left_bound, l.right),
    }
}

/// Every lane's entries: the lanes that exit into it, at most `MAX_LANE_LINKS`.
fn link_entries(built: &mut [Lane]) {
    let index: HashMap<i64, usize> = built.iter().enumerate().map(|(i, l)| (l.id, i)).collect();
    let links: Vec<(usize, i64)> = built
        .iter()
        .flat_map(|l| l.exit_lanes.iter().map(move |&e| (e, l.id)))
        .filter_map(|(e, from)| index.get(&e).map(|&j| (j, from)))
        .collect();
    for (j, from) in links {
        if built[j].entry_lanes.len() < MAX_LANE_LINKS as usize {
            built[j].entry_lanes.push(from);
        }
    }
}

/// Where lane `lane` stops at `line`: where its centre line crosses it, else its centre
/// point nearest the line's middle.
fn stop_on(lane: &LaneRec, line: &[P3], budget: &mut geometry::Budget) -> P3 {
    match geometry::first_crossing(&lane.center, line, budget) {
        Some((_, p)) => p,
        None => {
            let mid = line[line.len() / 2];
            *lane
                .center
                .iter()
                .min_by(|a, b| {
                    let da = (a[0] - mid[0]).hypot(a[1] - mid[1]);
                    let db = (b[0] - mid[0]).hypot(b[1] - mid[1]);
                    da.total_cmp(&db)
                })
                .unwrap_or(&mid)
        }
    }
}

impl Converter<'_> {
    /// Crosswalk areas (multipolygons with `subtype=crosswalk`): their outer ring.
    fn crosswalk_areas(&mut self, map: &mut HdMap) {
        for rel in &self.data.relations {
            if tag(&rel.tags, "type") != Some("multipolygon")
                || tag(&rel.tags, "subtype") != Some("crosswalk")
            {
                continue;
            }
            let mut ring: Vec<P3> = Vec::new();
            for w in member_ways(rel, "outer") {
                match self.polylines.get(&w) {
                    Some(p) => ring.extend(p.iter().copied()),
                    None => self.warnings.push(format!(
                        "area {}: outer way {w} is not in the file; skipped",
                        rel.id
                    )),
                }
            }
            let ring = open_ring(ring);
            if ring.len() >= 3 {
                map.crosswalks.push(Crosswalk {
                    id: rel.id,
                    polygon: ring.into_iter().map(to_point).collect(),
                });
            } else {
                self.skip("crosswalk area with fewer than 3 points");
            }
        }
    }

    /// Zebra markings that bound no crosswalk lanelet: their points.
    fn zebra_crosswalks(
        &mut self,
        zebras: &[i64],
        crosswalk_bounds: &HashSet<i64>,
        map: &mut HdMap,
    ) {
        for &w in zebras {
            if crosswalk_bounds.contains(&w) {
                self.skip("zebra marking bounding a crosswalk lanelet (already a crosswalk)");
                continue;
            }
            let ring = open_ring(self.polylines[&w].clone());
            if ring.len() >= 3 {
                map.crosswalks.push(Crosswalk {
                    id: w,
                    polygon: ring.into_iter().map(to_point).collect(),
                });
            } else {
                self.skip("zebra marking with fewer than 3 points");
            }
        }
    }

    /// The regulatory elements: traffic lights with their lanes' stop points, stop-sign
    /// elements without a stop line, and the lanes each stop line is named for.
    fn regulations(&mut self, lanelets: &Lanelets, budget: &mut geometry::Budget) -> Regulations {
        let data = self.data;
        let lanes = &lanelets.lanes;
        let lane_index: HashMap<i64, usize> =
            lanes.iter().enumerate().map(|(i, l)| (l.id, i)).collect();
        let reg_lanes = lanes_by_element(lanes, &lanelets.regs);
        let mut out = Regulations::default();
        for rel in &data.relations {
            if tag(&rel.tags, "type") != Some("regulatory_element") {
                continue;
            }
            let controlled = reg_lanes.get(&rel.id).cloned().unwrap_or_default();
            let ref_lines: Vec<i64> = member_ways(rel, "ref_line")
                .filter(|w| self.polylines.get(w).is_some_and(|p| p.len() >= 2))
                .collect();
            for &w in &ref_lines {
                out.stop_line_lanes
                    .entry(w)
                    .or_default()
                    .extend(controlled.iter().copied());
            }
            match tag(&rel.tags, "subtype") {
                Some("traffic_light") => {
                    out.light_lines.extend(ref_lines.iter().copied());
                    let stop_line: Vec<P3> = ref_lines
                        .first()
                        .map(|w| self.polylines[w].clone())
                        .unwrap_or_default();
                    let controlled_lanes = controlled
                        .iter()
                        .filter_map(|id| lane_index.get(id).map(|&i| &lanes[i]));
                    out.traffic_lights.push(TrafficLight {
                        id: rel.id,
                        lanes: light_lanes(controlled_lanes, &stop_line, budget),
                        stop_line: stop_line.into_iter().map(to_point).collect(),
                    });
                }
                Some("traffic_sign") if ref_lines.is_empty() => {
                    if let Some(p) = self.stop_sign_position(rel) {
                        out.stop_sign_elements.push((rel.id, p, controlled));
                    }
                }
                _ => {}
            }
        }
        out
    }

    /// Where a traffic-sign element without a stop line stands, when it refers to a stop
    /// sign: the sign's first point.
    fn stop_sign_position(&self, rel: &Relation) -> Option<P3> {
        let data = self.data;
        let sign = member_ways(rel, "refers").find(|w| {
            data.ways
                .get(w)
                .is_some_and(|way| tag(&way.tags, "subtype").is_some_and(tags::is_stop_sign))
        });
        sign.and_then(|w| self.polylines.get(&w))
            .and_then(|p| p.first())
            .copied()
    }

    /// Stop signs: every stop line no traffic light uses, at its middle, for the lanes whose
    /// regulatory elements name it and the lanes whose centre line crosses it; then the
    /// stop-sign elements without a stop line.
    fn stop_signs(
        &mut self,
        stop_lines: &[i64],
        lanes: &[LaneRec],
        regulations: &Regulations,
        map: &mut HdMap,
        budget: &mut geometry::Budget,
    ) {
        let lane_boxes: Vec<[f64; 4]> = lanes.iter().map(|l| geometry::bbox(&l.center)).collect();
        let mut stop_line_lanes = regulations.stop_line_lanes.clone();
        for &w in stop_lines {
            if regulations.light_lines.contains(&w) {
                continue;
            }
            let line = &self.polylines[&w];
            let b = geometry::bbox(line);
            let mut controlled = stop_line_lanes.remove(&w).unwrap_or_default();
            for (i, l) in lanes.iter().enumerate() {
                let lb = lane_boxes[i];
                let overlaps = lb[0] <= b[2] && b[0] <= lb[2] && lb[1] <= b[3] && b[1] <= lb[3];
                if overlaps
                    && !controlled.contains(&l.id)
                    && geometry::first_crossing(&l.center, line, budget).is_some()
                {
                    controlled.push(l.id);
                }
            }
            let cum = geometry::length(line) / 2.0;
            let mid = geometry::resample(line, cum.max(1e-9))
                .get(1)
                .copied()
                .unwrap_or(line[0]);
            map.stop_signs.push(StopSign {
                id: w,
                lanes: controlled,
                position: to_point(mid),
            });
        }
        for (id, p, lanes) in &regulations.stop_sign_elements {
            map.stop_signs.push(StopSign {
                id: *id,
                lanes: lanes.clone(),
                position: to_point(*p),
            });
        }
    }
}

/// Regulatory element → the (forward) lanes whose lanelets name it.
fn lanes_by_element(lanes: &[LaneRec], regs: &HashMap<i64, Vec<i64>>) -> HashMap<i64, Vec<i64>> {
    let mut reg_lanes: HashMap<i64, Vec<i64>> = HashMap::new();
    for l in lanes.iter().filter(|l| l.forward) {
        for &r in regs.get(&l.lanelet).map(Vec::as_slice).unwrap_or(&[]) {
            reg_lanes.entry(r).or_default().push(l.id);
        }
    }
    reg_lanes
}

/// The stop point of each lane a traffic light controls: where its centre line crosses the
/// stop line (nearest centre point when it does not reach it), or the lane's end when the
/// light has no stop line (Lanelet2's convention).
fn light_lanes<'l>(
    lanes: impl Iterator<Item = &'l LaneRec>,
    stop_line: &[P3],
    budget: &mut geometry::Budget,
) -> Vec<ControlledLane> {
    lanes
        .filter_map(|lane| {
            let p = if stop_line.len() >= 2 {
                stop_on(lane, stop_line, budget)
            } else {
                *lane.center.last()?
            };
            Some(ControlledLane {
                lane: lane.id,
                stop_point: to_point(p),
            })
        })
        .collect()
}

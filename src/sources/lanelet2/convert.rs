//! OSM elements → [`HdMap`]: projection, line strings, lanelets and their graph, crosswalks
//! and regulatory elements.

use super::geometry::{self, P3};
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
        let z = node.ele.unwrap_or(0.0);
        if let (Some(x), Some(y)) = (node.local_x, node.local_y) {
            return Ok(Some([x, y, z]));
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
    c.build_polylines()?;
    let mut budget = geometry::Budget::new(LANELET2_MAX_GEOMETRY_WORK);
    let mut map = HdMap::default();

    // ---- Line strings: road lines, road edges, stop lines, zebra markings.
    let mut boundary_of: HashMap<i64, i32> = HashMap::new(); // way → boundary_type (0 = edge)
    let mut virtual_ways: HashSet<i64> = HashSet::new();
    let mut stop_lines: Vec<i64> = Vec::new();
    let mut zebras: Vec<i64> = Vec::new();
    for &way_id in &data.way_order {
        let kind = tags::way_kind(&data.ways[&way_id].tags);
        let points = &c.polylines[&way_id];
        let enough = points.len() >= 2;
        match kind {
            WayKind::RoadLine(t) if enough => {
                boundary_of.insert(way_id, t);
                map.road_lines.push(RoadLine {
                    id: way_id,
                    line_type: t,
                    polyline: points.iter().map(|&p| to_point(p)).collect(),
                });
            }
            WayKind::RoadEdge(t) if enough => {
                boundary_of.insert(way_id, 0);
                map.road_edges.push(RoadEdge {
                    id: way_id,
                    edge_type: t,
                    polyline: points.iter().map(|&p| to_point(p)).collect(),
                });
            }
            WayKind::StopLine if enough => stop_lines.push(way_id),
            WayKind::Zebra => zebras.push(way_id),
            WayKind::Skipped(reason) => {
                if reason.starts_with("virtual") {
                    virtual_ways.insert(way_id);
                }
                c.skip(reason);
            }
            _ => {
                c.warnings
                    .push(format!("way {way_id}: fewer than 2 usable points; skipped"));
                c.skip("line with fewer than 2 usable points");
            }
        }
    }

    // ---- Regulatory elements, by id.
    let regulatory: HashMap<i64, &Relation> = data
        .relations
        .iter()
        .filter(|r| tag(&r.tags, "type") == Some("regulatory_element"))
        .map(|r| (r.id, r))
        .collect();

    // ---- Lanelets → lanes (and crosswalk lanelets → crosswalks).
    let mut lanes: Vec<LaneRec> = Vec::new();
    let mut lanelet_regs: HashMap<i64, Vec<i64>> = HashMap::new();
    let mut lane_ids: HashSet<i64> = HashSet::new();
    let mut crosswalk_bounds: HashSet<i64> = HashSet::new();
    for rel in &data.relations {
        if tag(&rel.tags, "type") != Some("lanelet") {
            continue;
        }
        let kind = tags::lanelet_kind(&rel.tags);
        if let LaneletKind::Skipped(reason) = kind {
            c.skip(reason);
            continue;
        }
        let (Some(lw), Some(rw)) = (member_way(rel, "left"), member_way(rel, "right")) else {
            c.warnings.push(format!(
                "lanelet {}: no left or right bound; skipped",
                rel.id
            ));
            c.skip("lanelet without both bounds");
            continue;
        };
        let (Some(left), Some(right)) = (c.polylines.get(&lw), c.polylines.get(&rw)) else {
            c.warnings.push(format!(
                "lanelet {}: bound way {} is not in the file; skipped",
                rel.id,
                if c.polylines.contains_key(&lw) {
                    rw
                } else {
                    lw
                }
            ));
            c.skip("lanelet with a dangling bound");
            continue;
        };
        if left.len() < 2 || right.len() < 2 {
            c.warnings.push(format!(
                "lanelet {}: a bound has fewer than 2 usable points; skipped",
                rel.id
            ));
            c.skip("lanelet with a degenerate bound");
            continue;
        }
        let (inv_l, inv_r) = geometry::align(left, right);
        let orient = |pts: &Vec<P3>, inv: bool| -> Vec<P3> {
            if inv {
                pts.iter().rev().copied().collect()
            } else {
                pts.clone()
            }
        };
        let (left_pts, right_pts) = (orient(left, inv_l), orient(right, inv_r));
        if kind == LaneletKind::Crosswalk {
            crosswalk_bounds.insert(lw);
            crosswalk_bounds.insert(rw);
            let mut polygon: Vec<MapPoint> = left_pts.iter().map(|&p| to_point(p)).collect();
            polygon.extend(right_pts.iter().rev().map(|&p| to_point(p)));
            map.crosswalks.push(Crosswalk {
                id: rel.id,
                polygon,
            });
            continue;
        }
        let LaneletKind::Lane(lane_type) = kind else {
            continue;
        };
        if !lane_ids.insert(rel.id) {
            c.warnings.push(format!(
                "lanelet {} appears twice; the first is used",
                rel.id
            ));
            continue;
        }
        // The centre line: the lanelet's own `centerline` member when it has one, else
        // computed from the bounds; sampled every 0.5 m at most, as WOMD samples lanes.
        let longest = geometry::length(&left_pts).max(geometry::length(&right_pts));
        let estimate = (longest / LANE_SPACING * 4.0).ceil() + 2.0;
        if estimate > MAX_POLYLINE_POINTS as f64 {
            c.warnings.push(format!(
                "lanelet {}: {longest:.0} m long, its centre line would need more than \
                 MAX_POLYLINE_POINTS points; skipped",
                rel.id
            ));
            c.skip("lanelet too long for one lane");
            continue;
        }
        c.made(estimate as usize)?;
        let explicit = member_way(rel, "centerline")
            .and_then(|w| c.polylines.get(&w))
            .filter(|p| {
                p.len() >= 2
                    && geometry::length(p) * 2.0 / LANE_SPACING < MAX_POLYLINE_POINTS as f64
            });
        let center = match explicit {
            Some(p) => geometry::resample(p, LANE_SPACING),
            None => geometry::centerline(&left_pts, &right_pts, LANE_SPACING, &mut budget),
        };
        let ends = |way: i64, inv: bool| {
            let nodes = &data.ways[&way].nodes;
            let (first, last) = (nodes[0], nodes[nodes.len() - 1]);
            if inv { (last, first) } else { (first, last) }
        };
        let regs: Vec<i64> = rel
            .members
            .iter()
            .filter(|m| m.kind == MemberKind::Relation && m.role == "regulatory_element")
            .map(|m| m.id)
            .collect();
        for &r in &regs {
            if !regulatory.contains_key(&r) {
                c.warnings.push(format!(
                    "lanelet {}: regulatory element {r} is not in the file; ignored",
                    rel.id
                ));
            }
        }
        // Speed limit: a speed-limit regulatory element first, then the `speed_limit` tag (the
        // order of Lanelet2's traffic rules); 0 (WOMD's "unknown") when neither is there.
        let reg_speed = regs
            .iter()
            .filter_map(|r| regulatory.get(r))
            .find_map(|reg| {
                if tag(&reg.tags, "subtype") != Some("speed_limit") {
                    return None;
                }
                tag(&reg.tags, "sign_type")
                    .and_then(tags::sign_speed_mph)
                    .or_else(|| tag(&reg.tags, "speed_limit").and_then(tags::speed_mph))
                    .or_else(|| {
                        member_ways(reg, "refers")
                            .filter_map(|w| data.ways.get(&w))
                            .find_map(|w| tag(&w.tags, "subtype").and_then(tags::sign_speed_mph))
                    })
            });
        let tag_speed = tag(&rel.tags, "speed_limit:vehicle")
            .or_else(|| tag(&rel.tags, "speed_limit"))
            .and_then(tags::speed_mph);
        let speed_mph = reg_speed.or(tag_speed).unwrap_or(0.0);
        lanelet_regs.insert(rel.id, regs);
        let two_way = tags::two_way(&rel.tags, lane_type);
        let (le, re) = (ends(lw, inv_l), ends(rw, inv_r));
        let reversed: Vec<P3> = if two_way {
            center.iter().rev().copied().collect()
        } else {
            Vec::new()
        };
        lanes.push(LaneRec {
            id: rel.id,
            lanelet: rel.id,
            lane_type,
            left: (lw, inv_l),
            right: (rw, inv_r),
            left_ends: le,
            right_ends: re,
            center,
            speed_mph,
            forward: true,
        });
        if two_way {
            // The reversed direction: bounds swapped and inverted, centre line reversed, id
            // negated.
            match rel.id.checked_neg() {
                Some(rid) if !lane_ids.contains(&rid) => {
                    lane_ids.insert(rid);
                    lanes.push(LaneRec {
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
                    c.warnings.push(format!(
                        "lanelet {}: two-way, but the lane id {other:?} of its reverse \
                         direction is taken; only its stored direction is a lane",
                        rel.id
                    ));
                }
            }
        }
    }

    // ---- The lane graph.
    let mut by_start: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
    let mut by_right_bound: HashMap<(i64, bool), Vec<usize>> = HashMap::new();
    let mut by_left_bound: HashMap<(i64, bool), Vec<usize>> = HashMap::new();
    for (i, l) in lanes.iter().enumerate() {
        by_start
            .entry((l.left_ends.0, l.right_ends.0))
            .or_default()
            .push(i);
        by_right_bound.entry(l.right).or_default().push(i);
        by_left_bound.entry(l.left).or_default().push(i);
    }
    let mut built: Vec<Lane> = Vec::with_capacity(lanes.len());
    let mut truncated = 0usize;
    let cap = MAX_LANE_LINKS as usize;
    for (i, l) in lanes.iter().enumerate() {
        let n = l.center.len() as i64;
        // Following: the next lanelet starts where both bounds end (Lanelet2's `follows`).
        let exits: Vec<i64> = by_start
            .get(&(l.left_ends.1, l.right_ends.1))
            .map(|v| {
                v.iter()
                    .filter(|&&j| j != i)
                    .take(cap)
                    .map(|&j| lanes[j].id)
                    .collect()
            })
            .unwrap_or_default();
        let neighbours = |table: &HashMap<(i64, bool), Vec<usize>>, key: (i64, bool)| {
            table
                .get(&key)
                .map(|v| {
                    v.iter()
                        .filter(|&&j| j != i)
                        .take(cap)
                        .map(|&j| LaneNeighbor {
                            feature_id: lanes[j].id,
                            self_start_index: 0,
                            self_end_index: n - 1,
                            neighbor_start_index: 0,
                            neighbor_end_index: lanes[j].center.len() as i64 - 1,
                        })
                        .collect::<Vec<_>>()
                })
                .unwrap_or_default()
        };
        // A left neighbour's right bound is this lane's left bound, in the same direction.
        let left_neighbors = neighbours(&by_right_bound, l.left);
        let right_neighbors = neighbours(&by_left_bound, l.right);
        if exits.len() == cap || left_neighbors.len() == cap || right_neighbors.len() == cap {
            truncated += 1;
        }
        let boundary = |way: i64| {
            boundary_of.get(&way).map(|&t| Boundary {
                lane_start_index: 0,
                lane_end_index: n - 1,
                boundary_feature_id: way,
                boundary_type: t,
            })
        };
        built.push(Lane {
            id: l.id,
            lane_type: l.lane_type,
            speed_limit_mph: l.speed_mph,
            // WOMD's interpolated lanes cross intersections without markings: a lanelet whose
            // two bounds are both virtual.
            interpolating: virtual_ways.contains(&l.left.0) && virtual_ways.contains(&l.right.0),
            polyline: l.center.iter().map(|&p| to_point(p)).collect(),
            entry_lanes: Vec::new(),
            exit_lanes: exits,
            left_boundaries: boundary(l.left.0).into_iter().collect(),
            right_boundaries: boundary(l.right.0).into_iter().collect(),
            left_neighbors,
            right_neighbors,
        });
    }
    if truncated > 0 {
        c.warnings.push(format!(
            "{truncated} lane(s) have more than MAX_LANE_LINKS successors or neighbours; the \
             list was cut there"
        ));
    }
    let index: HashMap<i64, usize> = built.iter().enumerate().map(|(i, l)| (l.id, i)).collect();
    let links: Vec<(usize, i64)> = built
        .iter()
        .flat_map(|l| l.exit_lanes.iter().map(move |&e| (e, l.id)))
        .filter_map(|(e, from)| index.get(&e).map(|&j| (j, from)))
        .collect();
    for (j, from) in links {
        if built[j].entry_lanes.len() < cap {
            built[j].entry_lanes.push(from);
        }
    }

    // ---- Crosswalk areas (multipolygons) and zebra markings.
    for rel in &data.relations {
        if tag(&rel.tags, "type") == Some("multipolygon")
            && tag(&rel.tags, "subtype") == Some("crosswalk")
        {
            let mut ring: Vec<P3> = Vec::new();
            for w in member_ways(rel, "outer") {
                match c.polylines.get(&w) {
                    Some(p) => ring.extend(p.iter().copied()),
                    None => c.warnings.push(format!(
                        "area {}: outer way {w} is not in the file; skipped",
                        rel.id
                    )),
                }
            }
            ring.dedup();
            if ring.len() > 1 && ring.first() == ring.last() {
                ring.pop();
            }
            if ring.len() >= 3 {
                map.crosswalks.push(Crosswalk {
                    id: rel.id,
                    polygon: ring.into_iter().map(to_point).collect(),
                });
            } else {
                c.skip("crosswalk area with fewer than 3 points");
            }
        }
    }
    for w in zebras {
        if crosswalk_bounds.contains(&w) {
            c.skip("zebra marking bounding a crosswalk lanelet (already a crosswalk)");
            continue;
        }
        let mut ring = c.polylines[&w].clone();
        ring.dedup();
        if ring.len() > 1 && ring.first() == ring.last() {
            ring.pop();
        }
        if ring.len() >= 3 {
            map.crosswalks.push(Crosswalk {
                id: w,
                polygon: ring.into_iter().map(to_point).collect(),
            });
        } else {
            c.skip("zebra marking with fewer than 3 points");
        }
    }

    // ---- Traffic lights and stop lines.
    let lane_index: HashMap<i64, usize> =
        lanes.iter().enumerate().map(|(i, l)| (l.id, i)).collect();
    // Regulatory element → the (forward) lanes that reference it.
    let mut reg_lanes: HashMap<i64, Vec<i64>> = HashMap::new();
    for l in lanes.iter().filter(|l| l.forward) {
        for &r in lanelet_regs
            .get(&l.lanelet)
            .map(Vec::as_slice)
            .unwrap_or(&[])
        {
            reg_lanes.entry(r).or_default().push(l.id);
        }
    }
    let stop_on = |lane: &LaneRec, line: &[P3], budget: &mut geometry::Budget| -> P3 {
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
    };
    let mut traffic_lights = Vec::new();
    let mut light_lines: HashSet<i64> = HashSet::new();
    let mut stop_line_lanes: HashMap<i64, Vec<i64>> = HashMap::new();
    let mut stop_sign_elements: Vec<(i64, P3, Vec<i64>)> = Vec::new();
    for rel in &data.relations {
        if tag(&rel.tags, "type") != Some("regulatory_element") {
            continue;
        }
        let controlled = reg_lanes.get(&rel.id).cloned().unwrap_or_default();
        let ref_lines: Vec<i64> = member_ways(rel, "ref_line")
            .filter(|w| c.polylines.get(w).is_some_and(|p| p.len() >= 2))
            .collect();
        for &w in &ref_lines {
            stop_line_lanes
                .entry(w)
                .or_default()
                .extend(controlled.iter().copied());
        }
        match tag(&rel.tags, "subtype") {
            Some("traffic_light") => {
                light_lines.extend(ref_lines.iter().copied());
                let stop_line: Vec<P3> = ref_lines
                    .first()
                    .map(|w| c.polylines[w].clone())
                    .unwrap_or_default();
                // The stop point of each controlled lane: where its centre line crosses the
                // stop line (nearest centre point when it does not reach it), or the lane's
                // end when the light has no stop line (Lanelet2's convention).
                let lanes_here = controlled
                    .iter()
                    .filter_map(|id| lane_index.get(id).map(|&i| &lanes[i]))
                    .filter_map(|lane| {
                        let p = if stop_line.len() >= 2 {
                            stop_on(lane, &stop_line, &mut budget)
                        } else {
                            *lane.center.last()?
                        };
                        Some(ControlledLane {
                            lane: lane.id,
                            stop_point: to_point(p),
                        })
                    })
                    .collect();
                traffic_lights.push(TrafficLight {
                    id: rel.id,
                    stop_line: stop_line.into_iter().map(to_point).collect(),
                    lanes: lanes_here,
                });
            }
            Some("traffic_sign") if ref_lines.is_empty() => {
                // A stop sign without a stop line: the sign's position, its lanes.
                let sign = member_ways(rel, "refers").find(|w| {
                    data.ways.get(w).is_some_and(|way| {
                        tag(&way.tags, "subtype").is_some_and(tags::is_stop_sign)
                    })
                });
                if let Some(p) = sign
                    .and_then(|w| c.polylines.get(&w))
                    .and_then(|p| p.first())
                {
                    stop_sign_elements.push((rel.id, *p, controlled));
                }
            }
            _ => {}
        }
    }
    // Stop lines that no traffic light uses are stop signs, at the line's middle, for the
    // lanes whose regulatory elements name them and the lanes whose centre line crosses them.
    let lane_boxes: Vec<[f64; 4]> = lanes.iter().map(|l| geometry::bbox(&l.center)).collect();
    for w in stop_lines {
        if light_lines.contains(&w) {
            continue;
        }
        let line = &c.polylines[&w];
        let b = geometry::bbox(line);
        let mut controlled = stop_line_lanes.remove(&w).unwrap_or_default();
        for (i, l) in lanes.iter().enumerate() {
            let lb = lane_boxes[i];
            let overlaps = lb[0] <= b[2] && b[0] <= lb[2] && lb[1] <= b[3] && b[1] <= lb[3];
            if overlaps
                && !controlled.contains(&l.id)
                && geometry::first_crossing(&l.center, line, &mut budget).is_some()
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
    for (id, p, lanes) in stop_sign_elements {
        map.stop_signs.push(StopSign {
            id,
            lanes,
            position: to_point(p),
        });
    }
    map.lanes = built;
    if budget.exhausted {
        c.warnings.push(format!(
            "the geometry work went over LANELET2_MAX_GEOMETRY_WORK ({LANELET2_MAX_GEOMETRY_WORK}); \
             later centre lines are equal-fraction midpoints and later stop-line crossings were \
             not searched"
        ));
    }
    Ok(Lanelet2Map {
        map,
        traffic_lights,
        warnings: c.warnings,
        skipped: c.skipped,
    })
}

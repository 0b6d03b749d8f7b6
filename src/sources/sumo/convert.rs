//! A parsed SUMO network → [`HdMap`]: lanes with their graph, boundaries, crosswalks, stop
//! signs and the traffic lights' links.

use super::net::{Function, RawConnection, RawLane, RawNet};
use super::vclass::{self, Kind};
use super::{SumoMap, SumoTrafficLight, TlsLink};
use crate::error::Result;
use crate::limits::{MAX_LANE_LINKS, SUMO_MAX_LANE_POINTS, check};
use crate::scene::HdMap;
use crate::scene::input::{
    Boundary, Crosswalk, Lane, LaneNeighbor, MPH_PER_MPS, MapPoint, RoadEdge, RoadLine, StopSign,
    lane_type, road_edge_type, road_line_type,
};
use crate::sources::lanelet2::geometry::{P3, length, resample};
use std::collections::{BTreeMap, HashMap, HashSet};

/// Lane centre-line and boundary spacing (m), WOMD's.
const SPACING: f64 = 0.5;

/// Lowest speed (m/s) of a freeway lane: 80 km/h.
pub const FREEWAY_MIN_SPEED: f64 = 80.0 / 3.6;

/// Edge types (netconvert's OSM import) whose lanes are freeway lanes whatever their speed.
const FREEWAY_TYPES: [&str; 4] = [
    "highway.motorway",
    "highway.motorway_link",
    "highway.trunk",
    "highway.trunk_link",
];

fn to_point(p: P3) -> MapPoint {
    MapPoint {
        x: p[0],
        y: p[1],
        z: p[2],
    }
}

/// `line` offset sideways by `d` metres (positive: to the left of its direction): each vertex
/// moves along the bisector of its two segments' normals, as far as keeps both segments `d`
/// away (at most 4 |d| at a sharp corner). Repeated points are dropped first.
pub(crate) fn offset(line: &[P3], d: f64) -> Vec<P3> {
    let mut pts: Vec<P3> = Vec::with_capacity(line.len());
    for &p in line {
        if pts
            .last()
            .is_none_or(|q: &P3| (q[0] - p[0]).hypot(q[1] - p[1]) > 1e-9)
        {
            pts.push(p);
        }
    }
    if pts.len() < 2 {
        return pts;
    }
    let normal = |a: P3, b: P3| {
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let l = dx.hypot(dy);
        [-dy / l, dx / l]
    };
    let n = pts.len();
    (0..n)
        .map(|i| {
            let m = if i == 0 {
                normal(pts[0], pts[1])
            } else if i == n - 1 {
                normal(pts[n - 2], pts[n - 1])
            } else {
                let (a, b) = (normal(pts[i - 1], pts[i]), normal(pts[i], pts[i + 1]));
                let s = [a[0] + b[0], a[1] + b[1]];
                let l = s[0].hypot(s[1]);
                if l < 1e-9 {
                    a
                } else {
                    // Along the bisector, scaled by 1 / cos(half the turn).
                    let u = [s[0] / l, s[1] / l];
                    let cos = (u[0] * a[0] + u[1] * a[1]).max(0.25);
                    [u[0] / cos, u[1] / cos]
                }
            };
            [pts[i][0] + m[0] * d, pts[i][1] + m[1] * d, pts[i][2]]
        })
        .collect()
}

/// `line` resampled every [`SPACING`] metres at most, its points counted in `made` against
/// [`SUMO_MAX_LANE_POINTS`] before they are made (a hostile shape kilometres long, or with
/// coordinates near the float limits, is refused here, not allocated).
fn resample_counted(line: &[P3], made: &mut u64, name: &str) -> Result<Vec<P3>> {
    let n = (length(line) / SPACING).ceil() + 1.0;
    let n = if n.is_finite() { n as u64 } else { u64::MAX };
    *made = made.saturating_add(n);
    check(
        "SUMO_MAX_LANE_POINTS",
        SUMO_MAX_LANE_POINTS,
        "generated lane and boundary points",
        name,
        *made,
    )?;
    Ok(resample(line, SPACING))
}

/// One lane of the map being built.
struct Kept<'n> {
    raw: &'n RawLane,
    edge: usize,
    lane_type: i32,
    center: Vec<P3>,
}

struct Converter {
    warnings: Vec<String>,
    skipped: BTreeMap<String, usize>,
}

impl Converter {
    fn skip(&mut self, reason: &str) {
        *self.skipped.entry(reason.to_string()).or_default() += 1;
    }
}

/// The road-line type between two lanes of one edge (`right` below `left`): solid white where
/// one of them is a bike lane or where SUMO forbids passenger cars to change between them
/// (`changeLeft` of the right lane, `changeRight` of the left one), broken white otherwise.
fn line_between(right: &Kept<'_>, left: &Kept<'_>) -> i32 {
    let bike = |k: &Kept<'_>| k.lane_type == lane_type::BIKE_LANE;
    let forbids = |rule: &Option<String>| {
        rule.as_deref()
            .is_some_and(|r| !vclass::has_class(vclass::permissions(Some(r), None).0, "passenger"))
    };
    if bike(right)
        || bike(left)
        || forbids(&right.raw.change_left)
        || forbids(&left.raw.change_right)
    {
        road_line_type::SOLID_SINGLE_WHITE
    } else {
        road_line_type::BROKEN_SINGLE_WHITE
    }
}

/// Converts the parsed network.
pub(crate) fn convert(net: RawNet, name: &str) -> Result<SumoMap> {
    let mut c = Converter {
        warnings: net.warnings.clone(),
        skipped: BTreeMap::new(),
    };
    // ---- Edges by id (a repeated id: the first one is kept).
    let mut edge_by_id: HashMap<&str, usize> = HashMap::new();
    let mut usable = vec![true; net.edges.len()];
    for (i, e) in net.edges.iter().enumerate() {
        if edge_by_id.contains_key(e.id.as_str()) {
            c.warnings.push(format!(
                "edge {} appears twice; the first one is used",
                e.id
            ));
            usable[i] = false;
        } else {
            edge_by_id.insert(&e.id, i);
        }
    }
    // Lanes by id and by (edge, index).
    let mut lane_by_id: HashMap<&str, (usize, usize)> = HashMap::new();
    let mut lane_at: HashMap<(&str, u64), &str> = HashMap::new();
    for (i, e) in net.edges.iter().enumerate().filter(|(i, _)| usable[*i]) {
        for (j, l) in e.lanes.iter().enumerate() {
            if lane_by_id.insert(&l.id, (i, j)).is_some() {
                c.warnings.push(format!(
                    "lane {} appears twice; the later one is used",
                    l.id
                ));
            }
            lane_at.insert((&e.id, l.index), &l.id);
        }
    }

    // ---- Lanes: driving lanes of normal and internal edges; crossings → crosswalks.
    let mut map = HdMap::default();
    let mut kept: Vec<Kept<'_>> = Vec::new();
    let mut kept_by_name: HashMap<&str, usize> = HashMap::new();
    let mut crosswalk_names = Vec::new();
    let mut points = 0u64;
    for (ei, e) in net.edges.iter().enumerate().filter(|(i, _)| usable[*i]) {
        match e.function {
            Function::Normal | Function::Internal => {}
            Function::Crossing => {
                for l in &e.lanes {
                    let half = l.width / 2.0;
                    let mut ring = offset(&l.shape, half);
                    ring.extend(offset(&l.shape, -half).into_iter().rev());
                    if ring.len() >= 3 && half > 0.0 {
                        crosswalk_names.push(l.id.clone());
                        map.crosswalks.push(Crosswalk {
                            id: crosswalk_names.len() as i64,
                            polygon: ring.into_iter().map(to_point).collect(),
                        });
                    } else {
                        c.warnings.push(format!(
                            "crossing lane {}: degenerate shape or zero width; not a crosswalk",
                            l.id
                        ));
                    }
                }
                continue;
            }
            Function::WalkingArea => {
                c.skip("walking areas (function=\"walkingarea\")");
                continue;
            }
            Function::Other => {
                c.skip("edges of another function (connector, ...)");
                continue;
            }
        }
        let freeway_type = e
            .edge_type
            .as_deref()
            .is_some_and(|t| FREEWAY_TYPES.contains(&t));
        for l in &e.lanes {
            let (allowed, unknown) = vclass::permissions(l.allow.as_deref(), l.disallow.as_deref());
            for u in unknown {
                c.warnings.push(format!(
                    "lane {}: unknown vehicle class `{u}` in allow/disallow; ignored",
                    l.id
                ));
            }
            let lane_type = if vclass::has(allowed, Kind::Car) {
                if l.speed >= FREEWAY_MIN_SPEED || freeway_type {
                    lane_type::FREEWAY
                } else {
                    lane_type::SURFACE_STREET
                }
            } else if vclass::has(allowed, Kind::Bike) || vclass::has(allowed, Kind::Moped) {
                lane_type::BIKE_LANE
            } else if vclass::has(allowed, Kind::Walker) {
                c.skip("sidewalks (lanes for pedestrians only)");
                continue;
            } else {
                c.skip("lanes for no road vehicle (rail, tram, ship, ...)");
                continue;
            };
            if l.shape.len() < 2 {
                c.warnings.push(format!(
                    "lane {}: its shape has fewer than 2 points; skipped",
                    l.id
                ));
                continue;
            }
            let center = resample_counted(&l.shape, &mut points, name)?;
            kept_by_name.insert(&l.id, kept.len());
            kept.push(Kept {
                raw: l,
                edge: ei,
                lane_type,
                center,
            });
        }
    }
    let id_of = |k: usize| k as i64 + 1;
    let mut lanes: Vec<Lane> = kept
        .iter()
        .map(|k| Lane {
            id: 0,
            lane_type: k.lane_type,
            speed_limit_mph: k.raw.speed * MPH_PER_MPS,
            interpolating: net.edges[k.edge].function == Function::Internal,
            polyline: k.center.iter().map(|&p| to_point(p)).collect(),
            ..Lane::default()
        })
        .collect();
    for (k, l) in lanes.iter_mut().enumerate() {
        l.id = id_of(k);
    }

    // ---- Neighbours (adjacent indices of one edge; index 0 is the rightmost lane) and
    // boundaries (normal edges: road lines between lanes, road edges outside, the centre line
    // of a two-way road shared by both directions).
    let mut by_edge: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
    for (k, l) in kept.iter().enumerate() {
        by_edge.entry(l.edge).or_default().push(k);
    }
    let mut centre_lines: HashMap<(&str, &str), i64> = HashMap::new();
    let full = |k: usize| kept[k].center.len() as i64 - 1;
    for (&ei, group) in &mut by_edge {
        group.sort_by_key(|&k| kept[k].raw.index);
        let edge = &net.edges[ei];
        for w in group.windows(2) {
            let (r, l) = (w[0], w[1]);
            if kept[l].raw.index == kept[r].raw.index + 1 {
                lanes[r].left_neighbors.push(LaneNeighbor {
                    feature_id: id_of(l),
                    self_start_index: 0,
                    self_end_index: full(r),
                    neighbor_start_index: 0,
                    neighbor_end_index: full(l),
                });
                lanes[l].right_neighbors.push(LaneNeighbor {
                    feature_id: id_of(r),
                    self_start_index: 0,
                    self_end_index: full(l),
                    neighbor_start_index: 0,
                    neighbor_end_index: full(r),
                });
            }
        }
        if edge.function != Function::Normal {
            continue;
        }
        let boundary = |k: usize, id: i64, t: i32| Boundary {
            lane_start_index: 0,
            lane_end_index: full(k),
            boundary_feature_id: id,
            boundary_type: t,
        };
        let mut side = |k: usize, sign: f64| -> Result<Vec<MapPoint>> {
            let raw = kept[k].raw;
            let line = offset(&raw.shape, sign * raw.width / 2.0);
            Ok(resample_counted(&line, &mut points, name)?
                .into_iter()
                .map(to_point)
                .collect())
        };
        // The outer right side: a road edge.
        let first = group[0];
        let id = map.road_edges.len() as i64 + 1;
        map.road_edges.push(RoadEdge {
            id,
            edge_type: road_edge_type::BOUNDARY,
            polyline: side(first, -1.0)?,
        });
        lanes[first].right_boundaries.push(boundary(first, id, 0));
        // Between lanes: one road line, the boundary of both.
        for w in group.windows(2) {
            let (r, l) = (w[0], w[1]);
            let t = line_between(&kept[r], &kept[l]);
            let id = map.road_lines.len() as i64 + 1;
            map.road_lines.push(RoadLine {
                id,
                line_type: t,
                polyline: side(r, 1.0)?,
            });
            lanes[r].left_boundaries.push(boundary(r, id, t));
            lanes[l].right_boundaries.push(boundary(l, id, t));
        }
        // The outer left side: the centre line of a two-way road (an edge the other way
        // between the same junctions), else a road edge.
        let last = group[group.len() - 1];
        let two_way = match (&edge.from, &edge.to) {
            (Some(f), Some(t)) => net.edges.iter().any(|o| {
                o.function == Function::Normal
                    && o.from.as_deref() == Some(t.as_str())
                    && o.to.as_deref() == Some(f.as_str())
            }),
            _ => false,
        };
        if two_way && let (Some(f), Some(t)) = (edge.from.as_deref(), edge.to.as_deref()) {
            let key = if f <= t { (f, t) } else { (t, f) };
            let kind = road_line_type::SOLID_DOUBLE_YELLOW;
            let id = match centre_lines.get(&key) {
                Some(&id) => id,
                None => {
                    let id = map.road_lines.len() as i64 + 1;
                    map.road_lines.push(RoadLine {
                        id,
                        line_type: kind,
                        polyline: side(last, 1.0)?,
                    });
                    centre_lines.insert(key, id);
                    id
                }
            };
            lanes[last].left_boundaries.push(boundary(last, id, kind));
        } else {
            let id = map.road_edges.len() as i64 + 1;
            map.road_edges.push(RoadEdge {
                id,
                edge_type: road_edge_type::BOUNDARY,
                polyline: side(last, 1.0)?,
            });
            lanes[last].left_boundaries.push(boundary(last, id, 0));
        }
    }

    // ---- Connections → exit lanes (from → via, or from → to without a via; an internal
    // lane's own connection continues the chain), traffic-light links, stop signs.
    let resolve = |edge: &str, index: u64| lane_at.get(&(edge, index)).copied();
    let mut exits: Vec<Vec<i64>> = vec![Vec::new(); kept.len()];
    let mut starts_chain: HashSet<&str> = HashSet::new();
    for conn in &net.connections {
        if let Some(from) = resolve(&conn.from, conn.from_lane) {
            starts_chain.insert(from);
        }
    }
    let link = |c: &mut Converter, from: &str, to: &str, exits: &mut Vec<Vec<i64>>| match (
        kept_by_name.get(from),
        kept_by_name.get(to),
    ) {
        (Some(&f), Some(&t)) => {
            let e = &mut exits[f];
            if !e.contains(&id_of(t)) {
                if e.len() < MAX_LANE_LINKS as usize {
                    e.push(id_of(t));
                } else {
                    c.skip("exit lanes over MAX_LANE_LINKS");
                }
            }
        }
        _ => c.skip(
            "connections of lanes that are not map lanes (sidewalks, walking areas, crossings)",
        ),
    };
    let mut lights: Vec<SumoTrafficLight> = Vec::new();
    let mut light_index: HashMap<&str, usize> = HashMap::new();
    let mut stop_lanes: Vec<usize> = Vec::new();
    for conn in &net.connections {
        let Some((from, to)) = endpoints(&mut c, conn, &resolve, &edge_by_id) else {
            continue;
        };
        let via = match conn.via.as_deref() {
            Some(v) if lane_by_id.contains_key(v) => Some(v),
            Some(v) => {
                c.warnings.push(format!(
                    "{}: via lane {v} is not in the network; linked without it",
                    conn.label()
                ));
                None
            }
            None => None,
        };
        match via {
            Some(v) => {
                link(&mut c, from, v, &mut exits);
                if !starts_chain.contains(v) {
                    link(&mut c, v, to, &mut exits);
                }
            }
            None => link(&mut c, from, to, &mut exits),
        }
        // A traffic-light link controls its lane through the junction (the via lane; the
        // incoming lane without one), stopping where that lane starts (the incoming lane's
        // end).
        if let (Some(tl), Some(index)) = (conn.tl.as_deref(), conn.link_index) {
            let controlled = via
                .and_then(|v| kept_by_name.get(v).map(|&k| (k, kept[k].raw.shape[0])))
                .or_else(|| {
                    kept_by_name
                        .get(from)
                        .map(|&k| (k, *kept[k].raw.shape.last().unwrap_or(&[0.0; 3])))
                });
            match controlled {
                Some((k, stop)) => {
                    let i = *light_index.entry(tl).or_insert_with(|| {
                        lights.push(SumoTrafficLight {
                            id: tl.to_string(),
                            links: Vec::new(),
                        });
                        lights.len() - 1
                    });
                    lights[i].links.push(TlsLink {
                        link_index: index as usize,
                        lane: id_of(k),
                        stop_point: to_point(stop),
                    });
                }
                None => c.skip(
                    "traffic-light links of lanes that are not map lanes (pedestrian crossings)",
                ),
            }
        }
        // A stop sign (`s`: priority_stop's minor links; `w`: allway_stop) at the end of the
        // incoming lane.
        if matches!(conn.state.as_deref(), Some("s" | "w"))
            && let Some(&k) = kept_by_name.get(from)
            && !stop_lanes.contains(&k)
        {
            stop_lanes.push(k);
        }
    }
    for (k, e) in exits.into_iter().enumerate() {
        lanes[k].exit_lanes = e;
    }
    let links: Vec<(usize, i64)> = lanes
        .iter()
        .flat_map(|l| l.exit_lanes.iter().map(move |&e| ((e - 1) as usize, l.id)))
        .collect();
    for (j, from) in links {
        if lanes[j].entry_lanes.len() < MAX_LANE_LINKS as usize {
            lanes[j].entry_lanes.push(from);
        }
    }
    for k in stop_lanes {
        let id = map.stop_signs.len() as i64 + 1;
        map.stop_signs.push(StopSign {
            id,
            lanes: vec![id_of(k)],
            position: to_point(*kept[k].raw.shape.last().unwrap_or(&[0.0; 3])),
        });
    }
    let lane_names = kept.iter().map(|k| k.raw.id.clone()).collect();
    map.lanes = lanes;
    Ok(SumoMap {
        map,
        lane_names,
        crosswalk_names,
        traffic_lights: lights,
        programs: net.programs,
        net_offset: net.net_offset,
        warnings: c.warnings,
        skipped: c.skipped,
    })
}

/// The lane names a connection runs between, or none (with a warning) when its edges or lanes
/// are not in the network.
fn endpoints<'n>(
    c: &mut Converter,
    conn: &RawConnection,
    resolve: &impl Fn(&str, u64) -> Option<&'n str>,
    edges: &HashMap<&str, usize>,
) -> Option<(&'n str, &'n str)> {
    let mut missing = Vec::new();
    for (edge, lane) in [(&conn.from, conn.from_lane), (&conn.to, conn.to_lane)] {
        if !edges.contains_key(edge.as_str()) {
            missing.push(format!("edge {edge}"));
        } else if resolve(edge, lane).is_none() {
            missing.push(format!("lane {edge}_{lane}"));
        }
    }
    if !missing.is_empty() {
        c.warnings.push(format!(
            "{}: {} not in the network; skipped",
            conn.label(),
            missing.join(" and ")
        ));
        return None;
    }
    Some((
        resolve(&conn.from, conn.from_lane)?,
        resolve(&conn.to, conn.to_lane)?,
    ))
}

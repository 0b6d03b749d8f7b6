//! A parsed SUMO network → [`HdMap`]: lanes with their graph, boundaries, crosswalks, stop
//! signs and the traffic lights' links.

use super::net::{Function, RawConnection, RawEdge, RawLane, RawNet};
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

/// The network's items by id: edges (a repeated id: the first one is kept, the others are
/// not usable), lanes by id and by (edge, index).
struct Ids<'n> {
    edge_by_id: HashMap<&'n str, usize>,
    usable: Vec<bool>,
    lane_by_id: HashMap<&'n str, (usize, usize)>,
    lane_at: HashMap<(&'n str, u64), &'n str>,
}

impl<'n> Ids<'n> {
    /// Indexes `net`, with a warning for each repeated edge id, lane id and lane index.
    fn of(net: &'n RawNet, c: &mut Converter) -> Self {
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
                if let Some(earlier) = lane_at.insert((&e.id, l.index), &l.id) {
                    c.warnings.push(format!(
                        "edge {}: lanes {earlier} and {} both have index {}; connections to \
                         that index use {}",
                        e.id, l.id, l.index, l.id
                    ));
                }
            }
        }
        Ids {
            edge_by_id,
            usable,
            lane_by_id,
            lane_at,
        }
    }

    /// The lane at index `index` of edge `edge`.
    fn resolve(&self, edge: &str, index: u64) -> Option<&'n str> {
        self.lane_at.get(&(edge, index)).copied()
    }
}

/// Warns of `tlLogic` programs that repeat a light's id and program id (the first one is the
/// one [`SumoMap::add_program_signals`] follows).
fn check_programs(net: &RawNet, c: &mut Converter) {
    let mut seen = HashSet::new();
    for p in &net.programs {
        if !seen.insert((p.id.as_str(), p.program_id.as_str())) {
            c.warnings.push(format!(
                "tlLogic {} program {} appears twice; the first one is used",
                p.id, p.program_id
            ));
        }
    }
}

/// Converts the parsed network.
pub(crate) fn convert(net: RawNet, name: &str) -> Result<SumoMap> {
    let mut c = Converter {
        warnings: net.warnings.clone(),
        skipped: BTreeMap::new(),
    };
    let ids = Ids::of(&net, &mut c);
    check_programs(&net, &mut c);
    let mut map = HdMap::default();
    let mut points = 0u64;
    let kept = keep_lanes(&net, &ids, &mut c, &mut map, &mut points, name)?;
    let mut lanes = map_lanes(&net, &kept.lanes);
    bound_lanes(&net, &kept.lanes, &mut lanes, &mut map, &mut points, name)?;
    let links = connect(&net, &ids, &kept, &mut c);
    for (k, e) in links.exits.into_iter().enumerate() {
        lanes[k].exit_lanes = e;
    }
    add_entry_lanes(&mut lanes);
    for k in links.stop_lanes {
        let id = map.stop_signs.len() as i64 + 1;
        map.stop_signs.push(StopSign {
            id,
            lanes: vec![id_of(k)],
            position: to_point(end_of(&kept.lanes[k].raw.shape)),
        });
    }
    let lane_names = kept.lanes.iter().map(|k| k.raw.id.clone()).collect();
    map.lanes = lanes;
    Ok(SumoMap {
        map,
        lane_names,
        crosswalk_names: kept.crosswalk_names,
        traffic_lights: links.lights,
        programs: net.programs,
        net_offset: net.net_offset,
        warnings: c.warnings,
        skipped: c.skipped,
    })
}

/// The map id of kept lane `k`.
fn id_of(k: usize) -> i64 {
    k as i64 + 1
}

/// The last point of a kept lane's shape (it has at least two).
fn end_of(shape: &[P3]) -> P3 {
    shape.last().copied().unwrap_or_default()
}

/// The lanes that become map lanes, in file order, and the crosswalks' names.
struct KeptLanes<'n> {
    lanes: Vec<Kept<'n>>,
    by_name: HashMap<&'n str, usize>,
    crosswalk_names: Vec<String>,
}

/// Picks the map lanes: the driving and bike lanes of normal and internal edges (resampled);
/// crossings become crosswalks (added to `map`); the rest is counted as skipped.
fn keep_lanes<'n>(
    net: &'n RawNet,
    ids: &Ids<'n>,
    c: &mut Converter,
    map: &mut HdMap,
    points: &mut u64,
    name: &str,
) -> Result<KeptLanes<'n>> {
    let mut kept = KeptLanes {
        lanes: Vec::new(),
        by_name: HashMap::new(),
        crosswalk_names: Vec::new(),
    };
    for (ei, e) in net.edges.iter().enumerate().filter(|(i, _)| ids.usable[*i]) {
        match e.function {
            Function::Normal | Function::Internal => {}
            Function::Crossing => {
                add_crosswalks(&e.lanes, c, map, &mut kept.crosswalk_names);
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
            let Some(lane_type) = lane_type_of(l, freeway_type, c) else {
                continue;
            };
            if l.shape.len() < 2 {
                c.warnings.push(format!(
                    "lane {}: its shape has fewer than 2 points; skipped",
                    l.id
                ));
                continue;
            }
            let center = resample_counted(&l.shape, points, name)?;
            kept.by_name.insert(&l.id, kept.lanes.len());
            kept.lanes.push(Kept {
                raw: l,
                edge: ei,
                lane_type,
                center,
            });
        }
    }
    Ok(kept)
}

/// The crosswalks of a crossing's lanes: each shape offset by half its width on both sides
/// (a degenerate one is a warning).
fn add_crosswalks(lanes: &[RawLane], c: &mut Converter, map: &mut HdMap, names: &mut Vec<String>) {
    for l in lanes {
        let half = l.width / 2.0;
        let mut ring = offset(&l.shape, half);
        ring.extend(offset(&l.shape, -half).into_iter().rev());
        if ring.len() >= 3 && half > 0.0 {
            names.push(l.id.clone());
            map.crosswalks.push(Crosswalk {
                id: names.len() as i64,
                polygon: ring.into_iter().map(to_point).collect(),
            });
        } else {
            c.warnings.push(format!(
                "crossing lane {}: degenerate shape or zero width; not a crosswalk",
                l.id
            ));
        }
    }
}

/// The WOMD lane type of lane `l` by its permissions, or none (counted as skipped) for a
/// sidewalk or a lane for no road vehicle; unknown classes are warnings.
fn lane_type_of(l: &RawLane, freeway_type: bool, c: &mut Converter) -> Option<i32> {
    let (allowed, unknown) = vclass::permissions(l.allow.as_deref(), l.disallow.as_deref());
    for u in unknown {
        c.warnings.push(format!(
            "lane {}: unknown vehicle class `{u}` in allow/disallow; ignored",
            l.id
        ));
    }
    if vclass::has(allowed, Kind::Car) {
        Some(if l.speed >= FREEWAY_MIN_SPEED || freeway_type {
            lane_type::FREEWAY
        } else {
            lane_type::SURFACE_STREET
        })
    } else if vclass::has(allowed, Kind::Bike) || vclass::has(allowed, Kind::Moped) {
        Some(lane_type::BIKE_LANE)
    } else if vclass::has(allowed, Kind::Walker) {
        c.skip("sidewalks (lanes for pedestrians only)");
        None
    } else {
        c.skip("lanes for no road vehicle (rail, tram, ship, ...)");
        None
    }
}

/// The map lanes of the kept ones (ids 1, 2, …), without graph and boundaries.
fn map_lanes(net: &RawNet, kept: &[Kept<'_>]) -> Vec<Lane> {
    kept.iter()
        .enumerate()
        .map(|(k, l)| Lane {
            id: id_of(k),
            lane_type: l.lane_type,
            speed_limit_mph: l.raw.speed * MPH_PER_MPS,
            interpolating: net.edges[l.edge].function == Function::Internal,
            polyline: l.center.iter().map(|&p| to_point(p)).collect(),
            ..Lane::default()
        })
        .collect()
}

/// Neighbours (adjacent indices of one edge; index 0 is the rightmost lane) and boundaries
/// (normal edges: road lines between lanes, road edges outside, the centre line of a two-way
/// road shared by both directions).
fn bound_lanes(
    net: &RawNet,
    kept: &[Kept<'_>],
    lanes: &mut [Lane],
    map: &mut HdMap,
    points: &mut u64,
    name: &str,
) -> Result<()> {
    let mut by_edge: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
    for (k, l) in kept.iter().enumerate() {
        by_edge.entry(l.edge).or_default().push(k);
    }
    let mut centre_lines: HashMap<(&str, &str), i64> = HashMap::new();
    for (&ei, group) in &mut by_edge {
        group.sort_by_key(|&k| kept[k].raw.index);
        add_neighbours(kept, group, lanes);
        let edge = &net.edges[ei];
        if edge.function != Function::Normal {
            continue;
        }
        let mut b = Bounder {
            kept,
            lanes: &mut *lanes,
            map: &mut *map,
            points: &mut *points,
            name,
        };
        b.outer_right(group[0])?;
        for w in group.windows(2) {
            b.between(w[0], w[1])?;
        }
        b.outer_left(net, edge, group[group.len() - 1], &mut centre_lines)?;
    }
    Ok(())
}

/// The last index of kept lane `k`'s centre line.
fn full(kept: &[Kept<'_>], k: usize) -> i64 {
    kept[k].center.len() as i64 - 1
}

/// Neighbours between lanes of one edge (`group`, by index) whose indices are adjacent.
fn add_neighbours(kept: &[Kept<'_>], group: &[usize], lanes: &mut [Lane]) {
    let full = |k: usize| full(kept, k);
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
}

/// Makes the boundaries of one normal edge's lanes.
struct Bounder<'a, 'n> {
    kept: &'a [Kept<'n>],
    lanes: &'a mut [Lane],
    map: &'a mut HdMap,
    points: &'a mut u64,
    name: &'a str,
}

impl<'n> Bounder<'_, 'n> {
    /// A boundary segment over the whole of lane `k`.
    fn boundary(&self, k: usize, id: i64, t: i32) -> Boundary {
        Boundary {
            lane_start_index: 0,
            lane_end_index: full(self.kept, k),
            boundary_feature_id: id,
            boundary_type: t,
        }
    }

    /// Lane `k`'s side (`sign` 1: left, −1: right), half its width from its centre line.
    fn side(&mut self, k: usize, sign: f64) -> Result<Vec<MapPoint>> {
        let raw = self.kept[k].raw;
        let line = offset(&raw.shape, sign * raw.width / 2.0);
        Ok(resample_counted(&line, self.points, self.name)?
            .into_iter()
            .map(to_point)
            .collect())
    }

    /// A road edge along lane `k`'s side `sign`, its boundary there.
    fn road_edge(&mut self, k: usize, sign: f64) -> Result<Boundary> {
        let id = self.map.road_edges.len() as i64 + 1;
        let polyline = self.side(k, sign)?;
        self.map.road_edges.push(RoadEdge {
            id,
            edge_type: road_edge_type::BOUNDARY,
            polyline,
        });
        Ok(self.boundary(k, id, 0))
    }

    /// The outer right side: a road edge.
    fn outer_right(&mut self, first: usize) -> Result<()> {
        let b = self.road_edge(first, -1.0)?;
        self.lanes[first].right_boundaries.push(b);
        Ok(())
    }

    /// Between lanes `r` and `l` (left of `r`): one road line, the boundary of both.
    fn between(&mut self, r: usize, l: usize) -> Result<()> {
        let t = line_between(&self.kept[r], &self.kept[l]);
        let id = self.map.road_lines.len() as i64 + 1;
        let polyline = self.side(r, 1.0)?;
        self.map.road_lines.push(RoadLine {
            id,
            line_type: t,
            polyline,
        });
        let (br, bl) = (self.boundary(r, id, t), self.boundary(l, id, t));
        self.lanes[r].left_boundaries.push(br);
        self.lanes[l].right_boundaries.push(bl);
        Ok(())
    }

    /// The outer left side of `edge` (its leftmost lane `last`): the centre line of a two-way
    /// road (an edge the other way between the same junctions; one line for both, kept in
    /// `centre_lines`), else a road edge.
    fn outer_left(
        &mut self,
        net: &'n RawNet,
        edge: &'n RawEdge,
        last: usize,
        centre_lines: &mut HashMap<(&'n str, &'n str), i64>,
    ) -> Result<()> {
        let two_way = match (&edge.from, &edge.to) {
            (Some(f), Some(t)) => net.edges.iter().any(|o| {
                o.function == Function::Normal
                    && o.from.as_deref() == Some(t.as_str())
                    && o.to.as_deref() == Some(f.as_str())
            }),
            _ => false,
        };
        let b = if two_way && let (Some(f), Some(t)) = (edge.from.as_deref(), edge.to.as_deref()) {
            let key = if f <= t { (f, t) } else { (t, f) };
            let kind = road_line_type::SOLID_DOUBLE_YELLOW;
            let id = match centre_lines.get(&key) {
                Some(&id) => id,
                None => {
                    let id = self.map.road_lines.len() as i64 + 1;
                    let polyline = self.side(last, 1.0)?;
                    self.map.road_lines.push(RoadLine {
                        id,
                        line_type: kind,
                        polyline,
                    });
                    centre_lines.insert(key, id);
                    id
                }
            };
            self.boundary(last, id, kind)
        } else {
            self.road_edge(last, 1.0)?
        };
        self.lanes[last].left_boundaries.push(b);
        Ok(())
    }
}

/// What the connections make: exit lanes per kept lane, traffic lights, stop-sign lanes.
struct Links {
    exits: Vec<Vec<i64>>,
    lights: Vec<SumoTrafficLight>,
    stop_lanes: Vec<usize>,
}

/// Connections → exit lanes (from → via, or from → to without a via; an internal lane's own
/// connection continues the chain), traffic-light links, stop signs.
fn connect<'n>(net: &'n RawNet, ids: &Ids<'n>, kept: &KeptLanes<'n>, c: &mut Converter) -> Links {
    let mut starts_chain: HashSet<&str> = HashSet::new();
    for conn in &net.connections {
        if let Some(from) = ids.resolve(&conn.from, conn.from_lane) {
            starts_chain.insert(from);
        }
    }
    let mut links = Links {
        exits: vec![Vec::new(); kept.lanes.len()],
        lights: Vec::new(),
        stop_lanes: Vec::new(),
    };
    let mut light_index: HashMap<&str, usize> = HashMap::new();
    for conn in &net.connections {
        let Some((from, to)) = endpoints(c, conn, &|e, i| ids.resolve(e, i), &ids.edge_by_id)
        else {
            continue;
        };
        let via = via_of(conn, net, ids, c);
        match via {
            Some(v) => {
                link(c, kept, from, v, &mut links.exits);
                if !starts_chain.contains(v) {
                    link(c, kept, v, to, &mut links.exits);
                }
            }
            None => link(c, kept, from, to, &mut links.exits),
        }
        if let (Some(tl), Some(index)) = (conn.tl.as_deref(), conn.link_index) {
            check_light(net, conn, tl, index, c);
            light_link(
                kept,
                from,
                via,
                tl,
                index,
                c,
                &mut links.lights,
                &mut light_index,
            );
        }
        // A stop sign (`s`: priority_stop's minor links; `w`: allway_stop) at the end of the
        // incoming lane.
        if matches!(conn.state.as_deref(), Some("s" | "w"))
            && let Some(&k) = kept.by_name.get(from)
            && !links.stop_lanes.contains(&k)
        {
            links.stop_lanes.push(k);
        }
    }
    links
}

/// A connection's via lane when it is an internal lane of the network; a via lane that is not
/// there, or not on an internal edge, is a warning (the connection is linked without it).
fn via_of<'n>(
    conn: &'n RawConnection,
    net: &RawNet,
    ids: &Ids<'n>,
    c: &mut Converter,
) -> Option<&'n str> {
    let v = conn.via.as_deref()?;
    match ids.lane_by_id.get(v) {
        Some(&(e, _)) if net.edges[e].function == Function::Internal => Some(v),
        Some(&(e, _)) => {
            c.warnings.push(format!(
                "{}: via lane {v} is on edge {}, not an internal edge; linked without it",
                conn.label(),
                net.edges[e].id
            ));
            None
        }
        None => {
            c.warnings.push(format!(
                "{}: via lane {v} is not in the network; linked without it",
                conn.label()
            ));
            None
        }
    }
}

/// Links map lane `from` to map lane `to` (at most [`MAX_LANE_LINKS`] exits; a lane that is
/// not a map lane is counted as skipped).
fn link(c: &mut Converter, kept: &KeptLanes<'_>, from: &str, to: &str, exits: &mut [Vec<i64>]) {
    match (kept.by_name.get(from), kept.by_name.get(to)) {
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
    }
}

/// Warns when a connection's light has no `tlLogic` in the network, or when its link index is
/// past the end of a program's state strings.
fn check_light(net: &RawNet, conn: &RawConnection, tl: &str, index: u64, c: &mut Converter) {
    let mut programs = net.programs.iter().filter(|p| p.id == tl).peekable();
    if programs.peek().is_none() {
        c.warnings.push(format!(
            "{}: traffic light {tl} has no tlLogic in the network",
            conn.label()
        ));
        return;
    }
    for p in programs {
        if let Some(phase) = p
            .phases
            .iter()
            .find(|ph| ph.state.chars().count() as u64 <= index)
        {
            c.warnings.push(format!(
                "{}: linkIndex {index} is past the end of tlLogic {tl} program {}'s state \
                 \"{}\"",
                conn.label(),
                p.program_id,
                phase.state
            ));
            return;
        }
    }
}

/// A traffic-light link controls its lane through the junction (the via lane; the incoming
/// lane without one), stopping where that lane starts (the incoming lane's end).
#[allow(clippy::too_many_arguments)]
fn light_link<'n>(
    kept: &KeptLanes<'n>,
    from: &str,
    via: Option<&str>,
    tl: &'n str,
    index: u64,
    c: &mut Converter,
    lights: &mut Vec<SumoTrafficLight>,
    light_index: &mut HashMap<&'n str, usize>,
) {
    let controlled = via
        .and_then(|v| {
            kept.by_name
                .get(v)
                .map(|&k| (k, kept.lanes[k].raw.shape[0]))
        })
        .or_else(|| {
            kept.by_name
                .get(from)
                .map(|&k| (k, end_of(&kept.lanes[k].raw.shape)))
        });
    let Some((k, stop)) = controlled else {
        c.skip("traffic-light links of lanes that are not map lanes (pedestrian crossings)");
        return;
    };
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

/// Entry lanes: the reverse of the exit lanes (at most [`MAX_LANE_LINKS`] each).
fn add_entry_lanes(lanes: &mut [Lane]) {
    let links: Vec<(usize, i64)> = lanes
        .iter()
        .flat_map(|l| l.exit_lanes.iter().map(move |&e| ((e - 1) as usize, l.id)))
        .collect();
    for (j, from) in links {
        if lanes[j].entry_lanes.len() < MAX_LANE_LINKS as usize {
            lanes[j].entry_lanes.push(from);
        }
    }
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

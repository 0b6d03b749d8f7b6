//! Lanelet2 maps and INTERACTION tracks (`jam::sources`) on the files under `tests/data/lanelet2/`:
//! Lanelet2's example map of Karlsruhe and the INTERACTION dataset's test map and track file.
//!
//! Expected values come from elsewhere than the converter: the file's tags counted here with
//! roxmltree, a UTM formula written here (Snyder's series, not the converter's Krüger series),
//! the routing graph of Lanelet2's own Python package (ids listed below; the full comparison is
//! `python/tests/test_lanelet2.py`), and the INTERACTION files' documented geometry.

use crate::fuzz_lanelet2;

use jam::scene::input::{Lane, MapPoint, ScenarioInput, Track, TrackState, lane_type};
use jam::scene::{AgentPair, PairMode, SceneBuilder};
use jam::sources::interaction;
use jam::sources::lanelet2::{GeoOrigin, Lanelet2Map};
use std::collections::{HashMap, HashSet};
use std::path::PathBuf;
use std::sync::OnceLock;

const ORIGIN: GeoOrigin = GeoOrigin {
    lat: 49.0,
    lon: 8.4,
};

fn data(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/lanelet2")
        .join(rel)
}

fn example() -> &'static Lanelet2Map {
    static MAP: OnceLock<Lanelet2Map> = OnceLock::new();
    MAP.get_or_init(|| Lanelet2Map::read(data("mapping_example.osm"), Some(ORIGIN)).unwrap())
}

fn example_text() -> &'static str {
    static TEXT: OnceLock<String> = OnceLock::new();
    TEXT.get_or_init(|| std::fs::read_to_string(data("mapping_example.osm")).unwrap())
}

fn lane(m: &Lanelet2Map, id: i64) -> &Lane {
    m.map
        .lanes
        .iter()
        .find(|l| l.id == id)
        .unwrap_or_else(|| panic!("lane {id} missing"))
}

/// UTM easting/northing (zone 32 N) by Snyder's series ("Map Projections: A Working Manual",
/// USGS 1987, eqs. 8-9 to 8-15), an independent formulation of the Transverse Mercator.
fn snyder_utm(lat: f64, lon: f64) -> (f64, f64) {
    let a = 6_378_137.0f64;
    let f = 1.0 / 298.257_223_563;
    let k0 = 0.9996;
    let e2 = f * (2.0 - f);
    let ep2 = e2 / (1.0 - e2);
    let phi = lat.to_radians();
    let lam = (lon - 9.0).to_radians();
    let n = a / (1.0 - e2 * phi.sin().powi(2)).sqrt();
    let t = phi.tan().powi(2);
    let c = ep2 * phi.cos().powi(2);
    let aa = phi.cos() * lam;
    let (e4, e6) = (e2 * e2, e2 * e2 * e2);
    let m = a
        * ((1.0 - e2 / 4.0 - 3.0 * e4 / 64.0 - 5.0 * e6 / 256.0) * phi
            - (3.0 * e2 / 8.0 + 3.0 * e4 / 32.0 + 45.0 * e6 / 1024.0) * (2.0 * phi).sin()
            + (15.0 * e4 / 256.0 + 45.0 * e6 / 1024.0) * (4.0 * phi).sin()
            - (35.0 * e6 / 3072.0) * (6.0 * phi).sin());
    let x = k0
        * n
        * (aa
            + (1.0 - t + c) * aa.powi(3) / 6.0
            + (5.0 - 18.0 * t + t * t + 72.0 * c - 58.0 * ep2) * aa.powi(5) / 120.0);
    let y = k0
        * (m + n
            * phi.tan()
            * (aa * aa / 2.0
                + (5.0 - t + 9.0 * c + 4.0 * c * c) * aa.powi(4) / 24.0
                + (61.0 - 58.0 * t + t * t + 600.0 * c - 330.0 * ep2) * aa.powi(6) / 720.0));
    (x + 500_000.0, y)
}

/// The file's elements, read here with roxmltree.
struct Osm<'a> {
    doc: roxmltree::Document<'a>,
}

impl<'a> Osm<'a> {
    fn new(text: &'a str) -> Self {
        Osm {
            doc: roxmltree::Document::parse(text).unwrap(),
        }
    }

    fn elements(&self, kind: &'a str) -> impl Iterator<Item = roxmltree::Node<'_, 'a>> + '_ {
        self.doc.descendants().filter(move |n| n.has_tag_name(kind))
    }

    fn tag(node: roxmltree::Node, key: &str) -> Option<String> {
        node.children()
            .rfind(|c| c.has_tag_name("tag") && c.attribute("k") == Some(key))
            .and_then(|c| c.attribute("v").map(str::to_string))
    }

    fn id(node: roxmltree::Node) -> i64 {
        node.attribute("id").unwrap().parse().unwrap()
    }

    fn members(node: roxmltree::Node, role: &str) -> Vec<i64> {
        node.children()
            .filter(|c| c.has_tag_name("member") && c.attribute("role") == Some(role))
            .map(|c| c.attribute("ref").unwrap().parse().unwrap())
            .collect()
    }

    fn local_nodes(&self) -> HashMap<i64, (f64, f64)> {
        let (e0, n0) = snyder_utm(ORIGIN.lat, ORIGIN.lon);
        self.elements("node")
            .map(|n| {
                let lat: f64 = n.attribute("lat").unwrap().parse().unwrap();
                let lon: f64 = n.attribute("lon").unwrap().parse().unwrap();
                let (e, nn) = snyder_utm(lat, lon);
                (Self::id(n), (e - e0, nn - n0))
            })
            .collect()
    }

    fn way_nodes(&self) -> HashMap<i64, Vec<i64>> {
        self.elements("way")
            .map(|w| {
                let nodes = w
                    .children()
                    .filter(|c| c.has_tag_name("nd"))
                    .map(|c| c.attribute("ref").unwrap().parse().unwrap())
                    .collect();
                (Self::id(w), nodes)
            })
            .collect()
    }
}

#[test]
fn projection_is_within_a_centimetre_of_an_independent_utm_formula() {
    let m = example();
    let osm = Osm::new(example_text());
    let nodes = osm.local_nodes();
    let ways = osm.way_nodes();
    let mut worst = 0f64;
    let mut checked = 0;
    for edge in m.map.road_edges.iter().take(20) {
        for (p, n) in edge.polyline.iter().zip(&ways[&edge.id]) {
            let (x, y) = nodes[n];
            worst = worst.max((p.x - x).hypot(p.y - y));
            checked += 1;
        }
    }
    assert!(checked >= 40, "{checked}");
    assert!(worst < 0.01, "worst difference {worst} m");
}

#[test]
fn every_road_lanelet_is_a_lane_and_counts_match_the_tags() {
    let m = example();
    let osm = Osm::new(example_text());
    let lane_ids: HashSet<i64> = m.map.lanes.iter().map(|l| l.id).collect();
    let lanelets: Vec<_> = osm
        .elements("relation")
        .filter(|r| Osm::tag(*r, "type").as_deref() == Some("lanelet"))
        .collect();
    let of_subtype = |s: &str| {
        lanelets
            .iter()
            .filter(|r| Osm::tag(**r, "subtype").as_deref() == Some(s))
            .map(|r| Osm::id(*r))
            .collect::<Vec<_>>()
    };
    let (road, highway, bike) = (
        of_subtype("road"),
        of_subtype("highway"),
        of_subtype("bicycle_lane"),
    );
    assert_eq!((road.len(), highway.len(), bike.len()), (337, 8, 14));
    for id in road.iter().chain(&highway).chain(&bike) {
        assert!(lane_ids.contains(id), "lanelet {id} is not a lane");
    }
    for id in &highway {
        assert_eq!(lane(m, *id).lane_type, lane_type::FREEWAY);
    }
    for id in &bike {
        assert_eq!(lane(m, *id).lane_type, lane_type::BIKE_LANE);
    }
    // Two-way lanelets give a second lane, -id.
    let two_way = lanelets
        .iter()
        .filter(|r| {
            let sub = Osm::tag(**r, "subtype").unwrap_or_default();
            Osm::tag(**r, "one_way").as_deref() == Some("no")
                && ["road", "highway", "bicycle_lane"].contains(&sub.as_str())
        })
        .count();
    assert_eq!(m.map.lanes.len(), 337 + 8 + 14 + two_way);

    let way_type = |w: roxmltree::Node| Osm::tag(w, "type").unwrap_or_default();
    let count_ways = |types: &[&str]| {
        osm.elements("way")
            .filter(|w| types.contains(&way_type(*w).as_str()))
            .count()
    };
    let lines = count_ways(&["line_thin", "line_thick", "bike_marking", "zig-zag"]);
    let edges = count_ways(&["road_border", "curbstone", "guard_rail", "wall", "fence"]);
    assert_eq!(m.map.road_lines.len(), lines);
    assert_eq!(m.map.road_edges.len(), edges);
    // Crosswalks: crosswalk lanelets, crosswalk areas, zebra markings (none of which bounds a
    // crosswalk lanelet in this file).
    let areas = osm
        .elements("relation")
        .filter(|r| {
            Osm::tag(*r, "type").as_deref() == Some("multipolygon")
                && Osm::tag(*r, "subtype").as_deref() == Some("crosswalk")
        })
        .count();
    let zebras = count_ways(&["zebra_marking"]);
    assert_eq!(
        m.map.crosswalks.len(),
        of_subtype("crosswalk").len() + areas + zebras
    );
    // Stop points: each stop line is a traffic light's (a ref_line of a traffic_light element)
    // or a stop sign.
    let lights: Vec<_> = osm
        .elements("relation")
        .filter(|r| Osm::tag(*r, "subtype").as_deref() == Some("traffic_light"))
        .collect();
    let light_lines: HashSet<i64> = lights
        .iter()
        .flat_map(|r| Osm::members(*r, "ref_line"))
        .collect();
    let stop_lines: HashSet<i64> = osm
        .elements("way")
        .filter(|w| way_type(*w) == "stop_line")
        .map(Osm::id)
        .collect();
    assert_eq!(stop_lines.len(), 28);
    assert_eq!(m.traffic_lights.len(), lights.len());
    assert_eq!(
        m.map.stop_signs.len(),
        stop_lines.difference(&light_lines).count()
    );
    // Every lane a light controls references it, and has a stop point on its centre line.
    for light in &m.traffic_lights {
        for c in &light.lanes {
            let l = lane(m, c.lane);
            let d = l
                .polyline
                .iter()
                .map(|p| (p.x - c.stop_point.x).hypot(p.y - c.stop_point.y))
                .fold(f64::INFINITY, f64::min);
            assert!(
                d < 0.5,
                "stop point of lane {} is {d} m off its centre line",
                c.lane
            );
        }
    }
    assert!(
        m.traffic_lights
            .iter()
            .map(|t| t.lanes.len())
            .sum::<usize>()
            > 0
    );
}

/// Whether `p` is inside the closed ring `ring` (even-odd rule).
fn contains(ring: &[(f64, f64)], p: (f64, f64)) -> bool {
    let mut inside = false;
    for w in ring.windows(2) {
        let (a, b) = (w[0], w[1]);
        if (a.1 > p.1) != (b.1 > p.1) && p.0 < a.0 + (p.1 - a.1) / (b.1 - a.1) * (b.0 - a.0) {
            inside = !inside;
        }
    }
    inside
}

/// The distance from `p` to the polyline `line`.
fn distance_to(p: (f64, f64), line: &[(f64, f64)]) -> f64 {
    nearest(p, line).0
}

/// The distance from `p` to `line`, and whether its nearest point is not an end of `line`.
fn nearest(p: (f64, f64), line: &[(f64, f64)]) -> (f64, bool) {
    let (first, last) = (line[0], line[line.len() - 1]);
    let (d, q) = line
        .windows(2)
        .map(|w| {
            let (a, b) = (w[0], w[1]);
            let (dx, dy) = (b.0 - a.0, b.1 - a.1);
            let n = dx * dx + dy * dy;
            let t = if n == 0.0 {
                0.0
            } else {
                (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / n).clamp(0.0, 1.0)
            };
            let q = (a.0 + t * dx, a.1 + t * dy);
            ((p.0 - q.0).hypot(p.1 - q.1), q)
        })
        .fold(
            (f64::INFINITY, first),
            |best, c| if c.0 < best.0 { c } else { best },
        );
    let end = |e: (f64, f64)| (q.0 - e.0).hypot(q.1 - e.1) < 1e-6;
    (d, !end(first) && !end(last))
}

#[test]
fn centre_lines_lie_on_the_bounds_midline() {
    let m = example();
    let osm = Osm::new(example_text());
    let nodes = osm.local_nodes();
    let ways = osm.way_nodes();
    let points = |w: i64| ways[&w].iter().map(|n| nodes[n]).collect::<Vec<_>>();
    let mut worst = (0f64, 0i64);
    let mut checked = 0;
    for r in osm.elements("relation") {
        if Osm::tag(r, "type").as_deref() != Some("lanelet") {
            continue;
        }
        let id = Osm::id(r);
        let Some(l) = m.map.lanes.iter().find(|l| l.id == id) else {
            continue;
        };
        let left = points(Osm::members(r, "left")[0]);
        let right = points(Osm::members(r, "right")[0]);
        // The lanelet's outline: the left bound, then the right bound back. The bounds run
        // the same way when their first points are nearer each other than crosswise (by the
        // sum of the two end gaps).
        let d = |p: (f64, f64), q: (f64, f64)| (p.0 - q.0).hypot(p.1 - q.1);
        let (l0, l1) = (left[0], left[left.len() - 1]);
        let (r0, r1) = (right[0], right[right.len() - 1]);
        let mut ring = left.clone();
        if d(l0, r0) + d(l1, r1) <= d(l0, r1) + d(l1, r0) {
            ring.extend(right.iter().rev());
        } else {
            ring.extend(right.iter());
        }
        ring.push(ring[0]);
        // The midline is where the distances to the two bounds are equal: a centre point's
        // distance from it is half the difference of its distances to the bounds. It is
        // defined where both bounds run alongside the point (the nearest point of each is not
        // one of its ends); towards skewed lanelet ends the centre line runs to the midpoint
        // of the bounds' end points, as Lanelet2's does.
        for p in &l.polyline {
            let ((dl, l_in), (dr, r_in)) =
                (nearest((p.x, p.y), &left), nearest((p.x, p.y), &right));
            let inside = contains(&ring, (p.x, p.y)) || distance_to((p.x, p.y), &ring) < 0.01;
            assert!(
                inside,
                "lane {id}: centre point ({}, {}) outside the lanelet",
                p.x, p.y
            );
            if !(l_in && r_in) {
                continue;
            }
            let off = (dl - dr).abs() / 2.0;
            if off > worst.0 {
                worst = (off, id);
            }
            checked += 1;
        }
        let spacing = l
            .polyline
            .windows(2)
            .map(|w| (w[0].x - w[1].x).hypot(w[0].y - w[1].y))
            .fold(0.0, f64::max);
        assert!(spacing <= 0.5 + 1e-9, "lane {id}: points {spacing} m apart");
    }
    assert!(checked > 5_000, "{checked}");
    assert!(
        worst.0 <= 0.25,
        "lane {}: {} m off the midline",
        worst.1,
        worst.0
    );
}

/// Lanelets checked by id against Lanelet2 1.2.3's routing graph for vehicles (Germany), as
/// `graph.following`, `left`/`adjacentLeft`, `right`/`adjacentRight` give them (reverse
/// directions as -id). The first was also checked by hand in the file: 44964's left way 43536
/// ends at node 40238, where 44970's left way 43654 begins, and its right way 43538 (stored
/// backwards) ends at 40244, where 44970's right way 43658 (stored backwards too) begins.
#[test]
fn successors_and_neighbours_of_hand_checked_lanelets() {
    let m = example();
    // (lane, successors, left, right)
    type Case = (i64, &'static [i64], Option<i64>, Option<i64>);
    let cases: [Case; 9] = [
        (44964, &[44970], Some(44966), Some(44962)),
        (44962, &[44968], Some(44964), None),
        (42526, &[45132], Some(45062), None),
        (45392, &[45400], None, Some(45394)),
        (45394, &[45402], Some(45392), Some(45396)),
        (45404, &[], Some(45402), Some(45406)),
        (43672, &[45326], None, None),
        (-43672, &[-43685], None, None),
        (-45262, &[45258], None, None),
    ];
    let vehicle = |id: &i64| {
        m.map
            .lanes
            .iter()
            .any(|l| l.id == *id && l.lane_type != lane_type::BIKE_LANE)
    };
    for (id, next, left, right) in cases {
        let l = lane(m, id);
        let exits: Vec<i64> = l.exit_lanes.iter().copied().filter(vehicle).collect();
        assert_eq!(exits, next, "successors of {id}");
        let side = |n: &[jam::scene::input::LaneNeighbor]| {
            n.iter()
                .map(|n| n.feature_id)
                .filter(vehicle)
                .collect::<Vec<_>>()
        };
        assert_eq!(
            side(&l.left_neighbors),
            left.into_iter().collect::<Vec<_>>(),
            "left of {id}"
        );
        assert_eq!(
            side(&l.right_neighbors),
            right.into_iter().collect::<Vec<_>>(),
            "right of {id}"
        );
        for e in &l.exit_lanes {
            assert!(
                lane(m, *e).entry_lanes.contains(&id),
                "{e} does not list {id} as entry"
            );
        }
    }
}

/// A track standing still at `points[k]` for 11 steps, heading along the lane.
fn track_on(id: i64, lane: &Lane, k: usize) -> Track {
    let (p, q) = (lane.polyline[k], lane.polyline[k + 1]);
    let heading = (q.y - p.y).atan2(q.x - p.x) as f32;
    let states = (0..11)
        .map(|s| {
            let j = k - 10 + s;
            let p = lane.polyline[j];
            TrackState {
                x: p.x,
                y: p.y,
                z: 0.0,
                heading,
                vx: 5.0 * heading.cos(),
                vy: 5.0 * heading.sin(),
                length: 4.5,
                width: 1.8,
                height: 1.5,
                valid: true,
            }
        })
        .collect();
    Track {
        id,
        object_type: 1,
        states,
    }
}

#[test]
fn scenes_on_the_map_hold_the_agents_lane_and_its_successors_then_predict() {
    let m = example();
    // Agent 0 on highway lanelet 45392 (successor 45400, Lanelet2's routing graph), agent 1
    // on its right neighbour 45394 (successor 45402).
    let (l0, l1) = (lane(m, 45392), lane(m, 45394));
    let k = 12.min(l0.polyline.len() - 2).max(10);
    let mut scenario: ScenarioInput = m.map.clone().into_scenario("karlsruhe");
    scenario.tracks = vec![
        track_on(1, l0, k),
        track_on(2, l1, k.min(l1.polyline.len() - 2)),
    ];
    scenario.tracks_to_predict = vec![0, 1];
    let builder = SceneBuilder::new(&scenario).unwrap();
    let scene = builder
        .scene(
            AgentPair {
                agents: [0, 1],
                interest: true,
            },
            PairMode::Test,
        )
        .unwrap();
    let pose = scene.meta.pose.unwrap();
    let to_scene = |p: &MapPoint| pose.to_scene(p.x, p.y);
    let chain = |first: &Lane| {
        let mut pts: Vec<(f64, f64)> = first.polyline.iter().map(to_scene).collect();
        for next in &first.exit_lanes {
            pts.extend(lane(m, *next).polyline.iter().map(to_scene));
        }
        pts
    };
    // Agent 0's lanes are [6, 100, 17] rows of x, y, ...; agent 1's the next block (in agent
    // 0's frame too).
    let lanes = scene.map_lanes();
    let rows = 100 * 17;
    for (agent, first) in [(0usize, l0), (1, l1)] {
        let expected = chain(first);
        let on_chain = (0..6).any(|s| {
            let seq = &lanes[(agent * 6 + s) * rows..(agent * 6 + s + 1) * rows];
            let pts: Vec<(f64, f64)> = seq
                .chunks_exact(17)
                .map(|r| (r[0] as f64, r[1] as f64))
                .filter(|p| *p != (0.0, 0.0))
                .collect();
            pts.len() > 20 && pts.iter().all(|&p| distance_to(p, &expected) < 0.01)
        });
        assert!(
            on_chain,
            "agent {agent}: no lane sequence runs along lane {} and its successors",
            first.id
        );
    }
    let predictor = jam::Predictor::load(
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/weights/jam_paper_f16.safetensors"
        ),
        &candle_core::Device::Cpu,
    )
    .unwrap();
    let modes = predictor.predict(&scene).unwrap();
    assert_eq!(modes.modes.len(), 6);
}

#[test]
fn interaction_test_map_and_tracks() {
    let m = Lanelet2Map::read(
        data("interaction_test_map.osm"),
        Some(GeoOrigin { lat: 0.0, lon: 0.0 }),
    )
    .unwrap();
    // Lanelet 20 (y 1…4) runs east; 21 (y 4…7) shares way 11 as its left bound, so it runs
    // west; they share no bound in the same direction, so they are not neighbours.
    let (a, b) = (lane(&m, 20), lane(&m, 21));
    assert!(a.polyline.first().unwrap().x < a.polyline.last().unwrap().x);
    assert!(b.polyline.first().unwrap().x > b.polyline.last().unwrap().x);
    assert!(a.left_neighbors.is_empty() && b.left_neighbors.is_empty());
    let frames =
        interaction::read_tracks(&[data("interaction_test_vehicle_tracks_000.csv")]).unwrap();
    assert_eq!(frames.len(), 100);
    assert!((frames[0].time - 0.1).abs() < 1e-12);
    // The cars drive on the centre lines: car 1 at y = 2.5 (lanelet 20), car 2 at y = 5.5 (21).
    for (lane, y) in [(a, 2.5), (b, 5.5)] {
        for p in &lane.polyline {
            assert!((p.y - y).abs() < 0.01, "lane {}: y {} vs {y}", lane.id, p.y);
        }
    }
    let scenario = interaction::scenario_at(&m.map, &frames, 5.0, "t").unwrap();
    assert_eq!(scenario.tracks.len(), 2);
    assert_eq!(interaction::full_history_pairs(&scenario), vec![[0, 1]]);
    // At 3.5 s car 2 (from frame 31) has 5 steps: no pair.
    let early = interaction::scenario_at(&m.map, &frames, 3.5, "t").unwrap();
    assert!(interaction::full_history_pairs(&early).is_empty());
}

#[cfg(all(feature = "cli", feature = "render"))]
fn jam() -> std::process::Command {
    std::process::Command::new(env!("CARGO_BIN_EXE_jam"))
}

#[test]
#[cfg(all(feature = "cli", feature = "render"))]
fn jam_predict_and_render_on_the_interaction_files_and_jam_map() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("preds.json");
    let status = jam()
        .args(["predict", "--lanelet2"])
        .arg(data("interaction_test_map.osm"))
        .args(["--origin", "0,0", "--tracks"])
        .arg(data("interaction_test_vehicle_tracks_000.csv"))
        .args(["--at-ms", "5000", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    let preds: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let predictions = preds["predictions"].as_array().unwrap();
    assert_eq!(predictions.len(), 1);
    assert!(
        predictions[0]
            .to_string()
            .contains("interaction_test_map_5000ms_1_2")
    );
    // Too early for 11 steps of car 2: a named error.
    let early = jam()
        .args(["predict", "--lanelet2"])
        .arg(data("interaction_test_map.osm"))
        .args(["--origin", "0,0", "--tracks"])
        .arg(data("interaction_test_vehicle_tracks_000.csv"))
        .args(["--at-ms", "3500"])
        .output()
        .unwrap();
    assert!(!early.status.success());
    assert!(String::from_utf8_lossy(&early.stderr).contains("11 steps"));

    let render = jam()
        .args(["render", "--no-predict", "--lanelet2"])
        .arg(data("interaction_test_map.osm"))
        .args(["--origin", "0,0", "--tracks"])
        .arg(data("interaction_test_vehicle_tracks_000.csv"))
        .args(["--at-ms", "5000", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(
        render.status.success(),
        "{}",
        String::from_utf8_lossy(&render.stderr)
    );
    assert!(
        std::fs::read_dir(dir.path())
            .unwrap()
            .any(|e| { e.unwrap().path().extension().is_some_and(|x| x == "png") })
    );

    let json = dir.path().join("map.json");
    let map = jam()
        .arg("map")
        .arg(data("mapping_example.osm"))
        .args(["--origin", "49,8.4", "--out"])
        .arg(&json)
        .output()
        .unwrap();
    assert!(
        map.status.success(),
        "{}",
        String::from_utf8_lossy(&map.stderr)
    );
    let summary = String::from_utf8_lossy(&map.stdout);
    assert!(summary.contains("lanes: "), "{summary}");
    assert!(summary.contains("virtual line"), "{summary}");
    let back: ScenarioInput =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(back.lanes, example().map.lanes);
    // No origin, no local coordinates: a named error.
    let no_origin = jam()
        .arg("map")
        .arg(data("mapping_example.osm"))
        .output()
        .unwrap();
    assert!(!no_origin.status.success());
    assert!(String::from_utf8_lossy(&no_origin.stderr).contains("no origin"));
}

#[test]
fn fuzz_regression_inputs_are_handled_without_a_panic() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fuzz_regressions/lanelet2");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    assert!(
        files.len() >= 5,
        "{}: too few regression inputs",
        dir.display()
    );
    let mut failures = Vec::new();
    for file in files {
        let bytes = std::fs::read(&file).unwrap();
        if std::panic::catch_unwind(|| fuzz_lanelet2::lanelet2(&bytes)).is_err() {
            failures.push(file.display().to_string());
        }
    }
    assert!(failures.is_empty(), "inputs that panicked: {failures:#?}");
}

#[test]
fn oversized_claims_are_limits() {
    // A relation with more members than LANELET2_MAX_MEMBERS fails before storing them.
    let mut xml = String::from("<osm><relation id='1'>");
    for i in 0..=jam::limits::LANELET2_MAX_MEMBERS {
        xml += &format!("<member type='way' ref='{i}' role='x'/>");
    }
    xml += "</relation></osm>";
    let err = Lanelet2Map::from_bytes(xml.as_bytes(), None, "big").unwrap_err();
    assert!(err.to_string().contains("LANELET2_MAX_MEMBERS"), "{err}");
}

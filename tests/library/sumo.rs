//! SUMO networks, floating-car data and traffic-light states (`jam::sources::sumo`) on the SUMO-made
//! files under `tests/data/sumo/` and on small hand-written files.
//!
//! Expected values come from elsewhere than the converter: the network and state files parsed
//! here with roxmltree, and conventions worked out by hand.

use jam::scene::input::{MPH_PER_MPS, lane_type, object_type, signal_state};
use jam::sources::sumo::{
    SumoMap, SumoObject, TlsStates, VehicleTypes, read_fcd, read_fcd_from, signal_state_of,
};
use std::collections::{HashMap, HashSet};
use std::path::PathBuf;
use std::sync::OnceLock;

fn data(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/sumo")
        .join(rel)
}

fn net() -> &'static SumoMap {
    static NET: OnceLock<SumoMap> = OnceLock::new();
    NET.get_or_init(|| SumoMap::read(data("jam.net.xml")).unwrap())
}

fn net_text() -> &'static str {
    static TEXT: OnceLock<String> = OnceLock::new();
    TEXT.get_or_init(|| std::fs::read_to_string(data("jam.net.xml")).unwrap())
}

fn doc() -> roxmltree::Document<'static> {
    roxmltree::Document::parse(net_text()).unwrap()
}

/// A shape attribute as points, parsed here.
fn shape(text: &str) -> Vec<[f64; 2]> {
    text.split_whitespace()
        .map(|p| {
            let v: Vec<f64> = p.split(',').map(|c| c.parse().unwrap()).collect();
            [v[0], v[1]]
        })
        .collect()
}

/// The lanes of the file that should be map lanes: those of normal and internal edges that
/// are not pedestrian-only (sidewalks), by SUMO lane id → (the `<lane>` node).
fn expected_lanes<'a>(d: &'a roxmltree::Document<'a>) -> Vec<roxmltree::Node<'a, 'a>> {
    d.descendants()
        .filter(|n| n.has_tag_name("edge"))
        .filter(|e| matches!(e.attribute("function"), None | Some("internal")))
        .flat_map(|e| e.children().filter(|n| n.has_tag_name("lane")))
        .filter(|l| l.attribute("allow") != Some("pedestrian"))
        .collect()
}

fn lane<'m>(m: &'m SumoMap, name: &str) -> &'m jam::scene::input::Lane {
    let id = m
        .lane_id(name)
        .unwrap_or_else(|| panic!("lane {name} is not a map lane"));
    &m.map.lanes[(id - 1) as usize]
}

fn names(m: &SumoMap, ids: &[i64]) -> HashSet<String> {
    ids.iter()
        .map(|&id| m.lane_name(id).unwrap().to_string())
        .collect()
}

#[test]
fn every_driving_lane_is_a_lane_with_its_speed_type_and_shape() {
    let d = doc();
    let m = net();
    let expected = expected_lanes(&d);
    assert_eq!(m.map.lanes.len(), expected.len());
    // The test network: 18 normal driving lanes and 32 internal ones (counted in the file).
    assert_eq!(expected.len(), 50);
    for l in &expected {
        let id = l.attribute("id").unwrap();
        let lane = lane(m, id);
        let speed: f64 = l.attribute("speed").unwrap().parse().unwrap();
        assert!(
            (lane.speed_limit_mph - speed * MPH_PER_MPS).abs() < 1e-9,
            "{id}"
        );
        let want = if l.attribute("allow") == Some("bicycle") {
            lane_type::BIKE_LANE
        } else if speed >= 80.0 / 3.6 {
            lane_type::FREEWAY
        } else {
            lane_type::SURFACE_STREET
        };
        assert_eq!(lane.lane_type, want, "{id}");
        assert_eq!(lane.interpolating, id.starts_with(':'), "{id}");
        let s = shape(l.attribute("shape").unwrap());
        let (first, last) = (lane.polyline[0], lane.polyline[lane.polyline.len() - 1]);
        assert!((first.x - s[0][0]).abs() < 1e-9 && (first.y - s[0][1]).abs() < 1e-9);
        let end = s[s.len() - 1];
        assert!((last.x - end[0]).abs() < 1e-9 && (last.y - end[1]).abs() < 1e-9);
        for w in lane.polyline.windows(2) {
            assert!(
                (w[0].x - w[1].x).hypot(w[0].y - w[1].y) <= 0.5 + 1e-9,
                "{id}"
            );
        }
    }
    // The freeway arm (25 m/s) has 4 lanes, the bike lanes are EEN_0, ENE_0 and 4 internal
    // ones; the 6 sidewalks and 9 walking areas are counted as skipped.
    let count = |t| m.map.lanes.iter().filter(|l| l.lane_type == t).count();
    assert_eq!(count(lane_type::FREEWAY), 4);
    assert_eq!(count(lane_type::BIKE_LANE), 6);
    assert_eq!(m.skipped["sidewalks (lanes for pedestrians only)"], 6);
    assert_eq!(m.skipped["walking areas (function=\"walkingarea\")"], 9);
    assert!(m.warnings.is_empty(), "{:?}", m.warnings);
    assert_eq!(m.net_offset, [150.0, 90.0]);
}

#[test]
fn every_connection_runs_through_its_via_lane() {
    let d = doc();
    let m = net();
    let map_lanes: HashSet<String> = expected_lanes(&d)
        .iter()
        .map(|l| l.attribute("id").unwrap().to_string())
        .collect();
    let lane_of = |edge: &str, index: &str| format!("{edge}_{index}");
    let mut vias_of: HashMap<String, HashSet<String>> = HashMap::new();
    let mut checked = 0;
    for c in d.descendants().filter(|n| n.has_tag_name("connection")) {
        let from = lane_of(
            c.attribute("from").unwrap(),
            c.attribute("fromLane").unwrap(),
        );
        let to = lane_of(c.attribute("to").unwrap(), c.attribute("toLane").unwrap());
        if from.starts_with(':') || !map_lanes.contains(&from) || !map_lanes.contains(&to) {
            continue;
        }
        let via = c.attribute("via").unwrap().to_string();
        let exits = names(m, &lane(m, &from).exit_lanes);
        assert!(
            exits.contains(&via),
            "{from} → {via} → {to}: exits {exits:?}"
        );
        assert!(names(m, &lane(m, &via).entry_lanes).contains(&from));
        // From the via lane, through internal lanes only, to the target lane.
        let mut frontier = vec![via.clone()];
        let mut reached = false;
        for _ in 0..3 {
            let mut next = Vec::new();
            for l in &frontier {
                for e in names(m, &lane(m, l).exit_lanes) {
                    if e == to {
                        reached = true;
                        assert!(names(m, &lane(m, &to).entry_lanes).contains(l));
                    } else if e.starts_with(':') {
                        next.push(e);
                    }
                }
            }
            frontier = next;
        }
        assert!(reached, "{from} → {via} does not reach {to}");
        vias_of.entry(from).or_default().insert(via);
        checked += 1;
    }
    // 23 vehicle connections at the two junctions (counted in the file).
    assert_eq!(checked, 23);
    // A normal lane leads into its connections' via lanes and nothing else.
    for (from, vias) in &vias_of {
        assert_eq!(&names(m, &lane(m, from).exit_lanes), vias, "{from}");
    }
    // Lanes that end at the network's border lead nowhere.
    assert!(lane(m, "CW_0").exit_lanes.is_empty());
}

#[test]
fn neighbours_and_boundaries_follow_the_lane_order() {
    let m = net();
    // CE: 0 sidewalk, 1 and 2 driving lanes (index 0 is the rightmost).
    let (ce1, ce2) = (lane(m, "CE_1"), lane(m, "CE_2"));
    let id = |n| m.lane_id(n).unwrap();
    assert_eq!(ce1.left_neighbors[0].feature_id, id("CE_2"));
    assert_eq!(ce2.right_neighbors[0].feature_id, id("CE_1"));
    assert!(ce1.right_neighbors.is_empty() && ce2.left_neighbors.is_empty());
    assert_eq!(
        ce1.left_neighbors[0].self_end_index as usize,
        ce1.polyline.len() - 1
    );
    // Between them a broken white line at y = 85.2 + 3.2 / 2 (the lanes' shapes and width).
    let between = ce1.left_boundaries[0].boundary_feature_id;
    assert_eq!(ce2.right_boundaries[0].boundary_feature_id, between);
    let line = m.map.road_lines.iter().find(|l| l.id == between).unwrap();
    assert_eq!(line.line_type, 1);
    assert!(line.polyline.iter().all(|p| (p.y - 86.8).abs() < 1e-9));
    // Right of CE_1 the curb (a road edge at y = 85.2 − 1.6), left of CE_2 the centre line,
    // shared with EC_2 (the other direction between the same junctions).
    let curb = ce1.right_boundaries[0].boundary_feature_id;
    let edge = m.map.road_edges.iter().find(|e| e.id == curb).unwrap();
    assert!(edge.polyline.iter().all(|p| (p.y - 83.6).abs() < 1e-9));
    let centre = &ce2.left_boundaries[0];
    assert_eq!(centre.boundary_type, 7);
    assert_eq!(
        lane(m, "EC_2").left_boundaries[0].boundary_feature_id,
        centre.boundary_feature_id
    );
    let centre = m
        .map
        .road_lines
        .iter()
        .find(|l| l.id == centre.boundary_feature_id)
        .unwrap();
    assert!(centre.polyline.iter().all(|p| (p.y - 90.0).abs() < 1e-9));
    // A bike lane beside a driving lane: solid white.
    let een0 = lane(m, "EEN_0");
    assert_eq!(een0.left_boundaries[0].boundary_type, 2);
}

#[test]
fn crossings_become_crosswalks() {
    let d = doc();
    let m = net();
    let crossings: Vec<_> = d
        .descendants()
        .filter(|n| n.has_tag_name("edge") && n.attribute("function") == Some("crossing"))
        .flat_map(|e| e.children().filter(|n| n.has_tag_name("lane")))
        .collect();
    assert_eq!(crossings.len(), 4);
    assert_eq!(m.map.crosswalks.len(), crossings.len());
    for (c, l) in m.map.crosswalks.iter().zip(&crossings) {
        assert_eq!(
            m.crosswalk_names[(c.id - 1) as usize],
            l.attribute("id").unwrap()
        );
        // A straight crossing: the rectangle of its shape widened by `width` (hand formula).
        let s = shape(l.attribute("shape").unwrap());
        let w: f64 = l.attribute("width").unwrap().parse().unwrap();
        let (a, b) = (s[0], s[1]);
        let len = (b[0] - a[0]).hypot(b[1] - a[1]);
        let n = [
            -(b[1] - a[1]) / len * w / 2.0,
            (b[0] - a[0]) / len * w / 2.0,
        ];
        let want = [
            [a[0] + n[0], a[1] + n[1]],
            [b[0] + n[0], b[1] + n[1]],
            [b[0] - n[0], b[1] - n[1]],
            [a[0] - n[0], a[1] - n[1]],
        ];
        assert_eq!(c.polygon.len(), 4);
        for (p, q) in c.polygon.iter().zip(want) {
            assert!(
                (p.x - q[0]).abs() < 1e-9 && (p.y - q[1]).abs() < 1e-9,
                "{c:?}"
            );
        }
    }
}

#[test]
fn traffic_light_links_control_their_via_lanes() {
    let d = doc();
    let m = net();
    assert_eq!(m.traffic_lights.len(), 1);
    let light = &m.traffic_lights[0];
    assert_eq!(light.id, "C");
    let lanes: HashMap<&str, Vec<[f64; 2]>> = d
        .descendants()
        .filter(|n| n.has_tag_name("lane"))
        .map(|l| {
            (
                l.attribute("id").unwrap(),
                shape(l.attribute("shape").unwrap()),
            )
        })
        .collect();
    let mut expected = 0;
    for c in d.descendants().filter(|n| n.has_tag_name("connection")) {
        let (Some("C"), Some(index), Some(via)) = (
            c.attribute("tl"),
            c.attribute("linkIndex"),
            c.attribute("via"),
        ) else {
            continue;
        };
        let index: usize = index.parse().unwrap();
        let link = light
            .links
            .iter()
            .find(|l| l.link_index == index)
            .unwrap_or_else(|| panic!("link {index}"));
        assert_eq!(m.lane_name(link.lane), Some(via));
        let start = lanes[via][0];
        assert_eq!([link.stop_point.x, link.stop_point.y], start);
        expected += 1;
    }
    // 14 vehicle links; the 3 pedestrian crossing links (14-16) have no via and are left out.
    assert_eq!(expected, 14);
    assert_eq!(light.links.len(), expected);
    assert_eq!(
        m.skipped["traffic-light links of lanes that are not map lanes (pedestrian crossings)"],
        3
    );
    assert_eq!(m.programs[0].phases.len(), 6);
}

#[test]
fn tls_output_gives_each_frame_its_signals() {
    let tls = TlsStates::read(data("tls.xml")).unwrap();
    let text = std::fs::read_to_string(data("tls.xml")).unwrap();
    let d = roxmltree::Document::parse(&text).unwrap();
    let switches: Vec<(f64, String)> = d
        .descendants()
        .filter(|n| n.has_tag_name("tlsState"))
        .map(|n| {
            (
                n.attribute("time").unwrap().parse().unwrap(),
                n.attribute("state").unwrap().to_string(),
            )
        })
        .collect();
    assert_eq!(switches.len(), 3);
    let m = net();
    let types = VehicleTypes::read(&[data("types.add.xml"), data("bikes.trips.xml")]).unwrap();
    let mut tracks = read_fcd(data("fcd.xml"), &types).unwrap();
    m.add_signals(&mut tracks.frames, &tls);
    for f in &tracks.frames {
        // The state in force: the last switch at or before the frame.
        let state = &switches
            .iter()
            .rfind(|(t, _)| *t <= f.time + 1e-6)
            .unwrap()
            .1;
        let chars: Vec<char> = state.chars().collect();
        assert_eq!(f.signals.len(), 14, "{}", f.time);
        for s in &f.signals {
            let link = m.traffic_lights[0]
                .links
                .iter()
                .find(|l| l.lane == s.lane)
                .unwrap();
            assert_eq!(Some(s.state), signal_state_of(chars[link.link_index]));
        }
    }
    // At 9 s the yellow phase: link 4 (EC_1 straight on) yellow → caution, link 0 red → stop.
    let at9 = tracks
        .frames
        .iter()
        .find(|f| (f.time - 9.0).abs() < 1e-9)
        .unwrap();
    let state_of = |via: &str| {
        let id = m.lane_id(via).unwrap();
        at9.signals.iter().find(|s| s.lane == id).unwrap().state
    };
    assert_eq!(state_of(":C_4_0"), signal_state::CAUTION);
    assert_eq!(state_of(":C_0_0"), signal_state::STOP);
}

#[test]
fn the_simulated_fcd_reads_as_frames() {
    let types = VehicleTypes::read(&[data("types.add.xml"), data("bikes.trips.xml")]).unwrap();
    let tracks = read_fcd(data("fcd.xml"), &types).unwrap();
    let text = std::fs::read_to_string(data("fcd.xml")).unwrap();
    let d = roxmltree::Document::parse(&text).unwrap();
    let steps: Vec<_> = d
        .descendants()
        .filter(|n| n.has_tag_name("timestep"))
        .collect();
    assert_eq!(tracks.frames.len(), steps.len());
    assert_eq!(steps.len(), 150);
    assert!(tracks.warnings.is_empty(), "{:?}", tracks.warnings);
    for (f, s) in tracks.frames.iter().zip(&steps) {
        let t: f64 = s.attribute("time").unwrap().parse().unwrap();
        assert_eq!(f.time, t);
        let rows: Vec<_> = s.children().filter(|n| n.is_element()).collect();
        assert_eq!(f.objects.len(), rows.len());
        for (o, r) in f.objects.iter().zip(&rows) {
            let sumo = r.attribute("id").unwrap().to_string();
            let key = if r.has_tag_name("person") {
                SumoObject::Person(sumo.clone())
            } else {
                SumoObject::Vehicle(sumo.clone())
            };
            assert_eq!(tracks.id_of(&key), Some(o.id));
            // Types by the trips' prefixes: car (types.add.xml: 4.5 m), bike (bicycle), ped.
            let (kind, length) = match &sumo[..3] {
                "car" => (object_type::VEHICLE, 4.5f32),
                "bik" => (object_type::CYCLIST, 1.6),
                _ => (object_type::PEDESTRIAN, 0.215),
            };
            assert_eq!((o.object_type, o.length), (kind, length), "{sumo}");
        }
    }
}

const TYPES: &str = r#"<routes>
    <vType id="car4" vClass="passenger" length="4" width="2" height="1.6"/>
    <vType id="hover" vClass="hovercraft"/>
    <vTypeDistribution id="mix"><vType id="bus" vClass="bus"/></vTypeDistribution>
</routes>"#;

const FCD: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fcd-export>
    <timestep time="0.00">
        <vehicle id="a" x="10.00" y="5.00" angle="90.00" type="car4" speed="10.00" pos="1" lane="e_0" slope="0.00"/>
        <vehicle id="b" x="0.00" y="0.00" angle="0.00" type="car4" speed="2.00"/>
        <vehicle id="c" x="1.00" y="1.00" angle="225.00" type="car4" speed="1.00"/>
        <person id="a" x="3.00" y="4.00" angle="180.00" type="DEFAULT_PEDTYPE" speed="1.20" edge="e"/>
        <vehicle id="d" x="0" y="0" angle="270" type="DEFAULT_BIKETYPE" speed="5" z="2.5"/>
        <vehicle id="e" x="0" y="0" angle="0" type="mystery" speed="0"/>
        <vehicle id="f" x="0" y="0" angle="0" type="hover" speed="0"/>
        <vehicle id="g" x="0" y="0" angle="0" type="bus" speed="0"/>
        <person id="rider" x="0" y="0" angle="0" speed="0" vehicle="g"/>
        <container id="box" x="0" y="0" angle="0" speed="0"/>
    </timestep>
    <timestep time="0.10">
        <vehicle id="b" x="0.00" y="0.20" angle="0.00" type="car4" speed="2.00"/>
    </timestep>
</fcd-export>"#;

#[test]
fn fcd_conventions_against_hand_computed_values() {
    let types = VehicleTypes::from_bytes(TYPES.as_bytes(), "types").unwrap();
    assert_eq!(types.warnings.len(), 1);
    assert!(
        types.warnings[0].contains("hovercraft"),
        "{:?}",
        types.warnings
    );
    let t = read_fcd_from(FCD.as_bytes(), &types, "fcd").unwrap();
    assert_eq!(t.frames.len(), 2);
    assert_eq!(t.frames[1].time, 0.1);
    let f = &t.frames[0];
    let by = |key: SumoObject| {
        let id = t.id_of(&key).unwrap();
        *f.objects.iter().find(|o| o.id == id).unwrap()
    };
    let close = |a: f64, b: f64| (a - b).abs() < 1e-9;
    let close32 = |a: f32, b: f64| (f64::from(a) - b).abs() < 1e-6;
    // a: angle 90° (east) → heading 0; front bumper at (10, 5), 4 m long → centre (8, 5);
    // 10 m/s east.
    let a = by(SumoObject::Vehicle("a".into()));
    assert!(close32(a.heading, 0.0));
    assert!(close(a.x, 8.0) && close(a.y, 5.0), "{a:?}");
    assert!(close32(a.vx, 10.0) && close32(a.vy, 0.0));
    assert_eq!(
        (a.length, a.width, a.height, a.object_type),
        (4.0, 2.0, 1.6, 1)
    );
    // b: angle 0° (north) → heading π/2; centre 2 m south of (0, 0); 2 m/s north.
    let b = by(SumoObject::Vehicle("b".into()));
    assert!(close32(b.heading, std::f64::consts::FRAC_PI_2));
    assert!(close(b.x, 0.0) && close(b.y, -2.0), "{b:?}");
    assert!(close32(b.vx, 0.0) && close32(b.vy, 2.0));
    // c: angle 225° (south-west) → heading −3π/4; centre 2 m north-east of (1, 1).
    let c = by(SumoObject::Vehicle("c".into()));
    assert!(close32(c.heading, -3.0 * std::f64::consts::FRAC_PI_4));
    let r = 2.0 / 2f64.sqrt();
    assert!(close(c.x, 1.0 + r) && close(c.y, 1.0 + r), "{c:?}");
    assert!(close32(c.vx, -(0.5f64.sqrt())) && close32(c.vy, -(0.5f64.sqrt())));
    // The person "a" is not the vehicle "a": angle 180° (south) → heading −π/2, SUMO's
    // pedestrian box (0.215 m long) → centre 0.1075 m north of (3, 4); 1.2 m/s south.
    let p = by(SumoObject::Person("a".into()));
    assert_ne!(p.id, a.id);
    assert_eq!(p.object_type, object_type::PEDESTRIAN);
    assert!(close32(p.heading, -std::f64::consts::FRAC_PI_2));
    assert!(close(p.x, 3.0) && close(p.y, 4.1075), "{p:?}");
    assert!(close32(p.vy, -1.2));
    // d: SUMO's bicycle (1.6 m) going west (270° → heading π): centre 0.8 m east; z kept.
    let d = by(SumoObject::Vehicle("d".into()));
    assert_eq!(d.object_type, object_type::CYCLIST);
    assert!(close32(d.heading, std::f64::consts::PI));
    assert!(close(d.x, 0.8) && close(d.z, 2.5), "{d:?}");
    // An undefined type: SUMO's passenger car (5 m), with a warning naming it.
    let e = by(SumoObject::Vehicle("e".into()));
    assert_eq!((e.object_type, e.length), (object_type::VEHICLE, 5.0));
    assert!(
        t.warnings.iter().any(|w| w.contains("mystery")),
        "{:?}",
        t.warnings
    );
    // An unknown class: other; a bus from a distribution: a 12 m vehicle.
    assert_eq!(
        by(SumoObject::Vehicle("f".into())).object_type,
        object_type::OTHER
    );
    let g = by(SumoObject::Vehicle("g".into()));
    assert_eq!((g.object_type, g.length), (object_type::VEHICLE, 12.0));
    // Riders and containers are left out; ids follow first appearance.
    assert_eq!(f.objects.len(), 8);
    assert_eq!(t.skipped["persons riding a vehicle"], 1);
    assert_eq!(t.skipped["containers"], 1);
    assert_eq!(t.objects[0], SumoObject::Vehicle("a".into()));
    assert_eq!(t.frames[1].objects[0].id, b.id);
}

/// A hand-written network: one junction J with a stop sign on its minor approach, a lane
/// whose lane changes are forbidden, an unknown class and a connection to a missing lane.
const NET: &str = r#"<net version="1.20">
    <location netOffset="0.00,0.00"/>
    <edge id=":J_0" function="internal">
        <lane id=":J_0_0" index="0" speed="10.00" length="10.00" shape="100,0 110,0"/>
    </edge>
    <edge id="a" from="X" to="J">
        <lane id="a_0" index="0" speed="13.89" length="100" shape="0,0 100,0" changeLeft="bus"/>
        <lane id="a_1" index="1" speed="13.89" length="100" width="3.5" shape="0,3.3 100,3.3" disallow="hovercraft"/>
    </edge>
    <edge id="b" from="J" to="Y">
        <lane id="b_0" index="0" speed="40" length="100" shape="110,0 210,0"/>
    </edge>
    <edge id="r" from="Z" to="Y">
        <lane id="r_0" index="0" allow="rail" speed="40" length="100" shape="0,50 100,50"/>
    </edge>
    <connection from="a" to="b" fromLane="0" toLane="0" via=":J_0_0" dir="s" state="s"/>
    <connection from=":J_0" to="b" fromLane="0" toLane="0" dir="s" state="M"/>
    <connection from="a" to="b" fromLane="1" toLane="7" dir="s" state="M"/>
    <connection from="a" to="nowhere" fromLane="1" toLane="0" dir="s" state="M"/>
</net>"#;

#[test]
fn a_hand_written_network() {
    let m = SumoMap::from_bytes(NET.as_bytes(), "hand").unwrap();
    // File order: the internal edge comes first.
    assert_eq!(
        m.lane_names,
        [":J_0_0", "a_0", "a_1", "b_0"].map(String::from)
    );
    let id = |n| m.lane_id(n).unwrap();
    let lane = |n| &m.map.lanes[(id(n) - 1) as usize];
    let a0 = lane("a_0");
    assert_eq!(a0.exit_lanes, [id(":J_0_0")]);
    assert_eq!(lane(":J_0_0").exit_lanes, [id("b_0")]);
    assert_eq!(lane("b_0").entry_lanes, [id(":J_0_0")]);
    assert!(lane("a_1").exit_lanes.is_empty());
    // changeLeft="bus": passenger cars may not change from a_0 to a_1 → solid white.
    assert_eq!(a0.left_boundaries[0].boundary_type, 2);
    // a_1 is 3.5 m wide: its outer edge is 1.75 m left of its centre; a one-way road.
    let outer = &lane("a_1").left_boundaries[0];
    assert_eq!(outer.boundary_type, 0);
    let edge = m
        .map
        .road_edges
        .iter()
        .find(|e| e.id == outer.boundary_feature_id)
        .unwrap();
    assert!(edge.polyline.iter().all(|p| (p.y - 5.05).abs() < 1e-9));
    // 40 m/s: freeway; the rail lane is not a lane.
    assert_eq!(lane("b_0").lane_type, lane_type::FREEWAY);
    assert_eq!(
        m.skipped["lanes for no road vehicle (rail, tram, ship, ...)"],
        1
    );
    // The stop sign at the end of a_0 (state "s").
    assert_eq!(m.map.stop_signs.len(), 1);
    assert_eq!(m.map.stop_signs[0].lanes, [id("a_0")]);
    assert_eq!(
        (
            m.map.stop_signs[0].position.x,
            m.map.stop_signs[0].position.y
        ),
        (100.0, 0.0)
    );
    // Warnings name the unknown class and the missing lane and edge.
    let w = m.warnings.join("\n");
    assert!(
        w.contains("lane a_1: unknown vehicle class `hovercraft`"),
        "{w}"
    );
    assert!(
        w.contains("connection a_1 → b_7: lane b_7 not in the network"),
        "{w}"
    );
    assert!(
        w.contains("connection a_1 → nowhere_0: edge nowhere not in the network"),
        "{w}"
    );
}

fn net_error(xml: &str) -> String {
    SumoMap::from_bytes(xml.as_bytes(), "bad.net.xml")
        .unwrap_err()
        .to_string()
}

#[test]
fn hostile_networks_are_errors_that_name_the_problem() {
    assert!(net_error("").contains("empty file"));
    assert!(net_error("  \n").contains("empty file"));
    let e = net_error("<osm version='0.6'><node id='1'/></osm>");
    assert!(
        e.contains("not a SUMO network") && e.contains("<osm>"),
        "{e}"
    );
    let nan = NET.replace("shape=\"0,0 100,0\"", "shape=\"0,0 NaN,0\"");
    let e = net_error(&nan);
    assert!(e.contains("lane a_0") && e.contains("NaN,0"), "{e}");
    let e = net_error(&NET.replace("shape=\"0,0 100,0\"", "shape=\"0,0 100\""));
    assert!(e.contains("lane a_0") && e.contains("shape point 1"), "{e}");
    let e = net_error(&NET.replace("speed=\"40\"", "speed=\"-4\""));
    assert!(e.contains("lane b_0") && e.contains("negative"), "{e}");
    let e = net_error(&NET.replace("width=\"3.5\"", "width=\"inf\""));
    assert!(
        e.contains("lane a_1") && e.contains("not a finite number"),
        "{e}"
    );
    let e = net_error(&NET[..NET.len() / 2]);
    assert!(e.contains("truncated") || e.contains("XML error"), "{e}");
    // A lane a billion kilometres long (or longer than a float holds) is refused before its
    // points are made.
    for far in ["0,0 1e12,0", "-1e308,0 1e308,0"] {
        let e = net_error(&NET.replace("shape=\"0,0 100,0\"", &format!("shape=\"{far}\"")));
        assert!(e.contains("SUMO_MAX_LANE_POINTS"), "{e}");
    }
    let e = net_error(&"<net>".repeat(40));
    assert!(e.contains("SUMO_MAX_DEPTH"), "{e}");
    let e = net_error(&NET.replace(
        "fromLane=\"1\" toLane=\"7\"",
        "fromLane=\"-1\" toLane=\"7\"",
    ));
    assert!(e.contains("fromLane") && e.contains("-1"), "{e}");
    // Missing files are I/O errors.
    let e = SumoMap::read(data("no_such.net.xml")).unwrap_err();
    assert_eq!(e.kind(), jam::ErrorKind::Io);
}

#[test]
fn every_truncation_of_the_real_files_is_an_error_not_a_panic() {
    let text = net_text().as_bytes();
    let body = text.len() - 20;
    for k in 1..=60 {
        let cut = body * k / 61;
        // The XML prologue and comment come first: a cut there has no element yet.
        assert!(
            SumoMap::from_bytes(&text[..cut], "cut").is_err(),
            "cut at {cut}"
        );
    }
    let fcd = std::fs::read(data("fcd.xml")).unwrap();
    let types = VehicleTypes::default();
    for k in 1..=30 {
        let cut = (fcd.len() - 20) * k / 31;
        assert!(
            read_fcd_from(&fcd[..cut], &types, "cut").is_err(),
            "cut at {cut}"
        );
    }
}

fn fcd_error(xml: &str) -> String {
    read_fcd_from(xml.as_bytes(), &VehicleTypes::default(), "bad.fcd.xml")
        .unwrap_err()
        .to_string()
}

#[test]
fn hostile_fcd_and_state_files_are_errors_that_name_the_problem() {
    assert!(fcd_error("").contains("empty file"));
    assert!(fcd_error("<net/>").contains("not a SUMO FCD file"));
    let step = |t: &str, row: &str| format!("<timestep time=\"{t}\">{row}</timestep>");
    let ok = "<vehicle id=\"v\" x=\"1\" y=\"2\" angle=\"0\" speed=\"1\"/>";
    let doc = |body: String| format!("<fcd-export>{body}</fcd-export>");
    let e = fcd_error(&doc(step("0.2", ok) + &step("0.1", ok)));
    assert!(e.contains("0.1") && e.contains("not after"), "{e}");
    let e = fcd_error(&doc(step("0.1", ok) + &step("0.1", ok)));
    assert!(e.contains("not after"), "{e}");
    let e = fcd_error(&doc(step("0", &ok.replace("x=\"1\"", "x=\"nan\""))));
    assert!(
        e.contains("vehicle v at 0 s") && e.contains("x=\"nan\""),
        "{e}"
    );
    let e = fcd_error(&doc(step("0", &ok.replace("angle=\"0\" ", ""))));
    assert!(e.contains("vehicle v") && e.contains("no angle"), "{e}");
    let e = fcd_error(&doc(step("0", &format!("{ok}{ok}"))));
    assert!(e.contains("appears twice"), "{e}");
    let e = fcd_error(&doc(step("inf", ok)));
    assert!(e.contains("timestep") && e.contains("inf"), "{e}");
    // Steps other than 0.1 s are read, with a warning; gaps of whole steps are fine.
    for (times, warns) in [
        (["0", "1", "2"], true),
        (["0", "0.25", "0.5"], true),
        (["0", "0.1", "0.5"], false),
    ] {
        let body: String = times.iter().map(|t| step(t, ok)).collect();
        let t = read_fcd_from(doc(body).as_bytes(), &VehicleTypes::default(), "steps").unwrap();
        assert_eq!(t.frames.len(), 3);
        assert_eq!(
            t.warnings.iter().any(|w| w.contains("--step-length 0.1")),
            warns,
            "{times:?}: {:?}",
            t.warnings
        );
    }
    // Vehicle types: negative or non-finite sizes name the type.
    for bad in ["length=\"-1\"", "width=\"NaN\""] {
        let xml = format!("<additional><vType id=\"t\" {bad}/></additional>");
        let e = VehicleTypes::from_bytes(xml.as_bytes(), "types")
            .unwrap_err()
            .to_string();
        assert!(e.contains("vType t"), "{e}");
    }
    // TLS states: out of order, and the wrong root.
    let tls = "<tlsStates><tlsState time=\"5\" id=\"C\" state=\"G\"/>\
               <tlsState time=\"4\" id=\"C\" state=\"r\"/></tlsStates>";
    let e = TlsStates::from_bytes(tls.as_bytes(), "tls")
        .unwrap_err()
        .to_string();
    assert!(e.contains("out of order"), "{e}");
    let e = TlsStates::from_bytes(b"<fcd-export/>", "tls")
        .unwrap_err()
        .to_string();
    assert!(e.contains("not a SUMO TLS state file"), "{e}");
}

#[test]
fn a_prediction_on_the_sumo_scene() {
    // The map and the FCD at 5 s make a scenario the scene builder accepts: every agent seen
    // at all 11 steps is paired (car0, bike0 and ped0 from 0 s, car1 from 3 s).
    let types = VehicleTypes::read(&[data("types.add.xml"), data("bikes.trips.xml")]).unwrap();
    let tracks = read_fcd(data("fcd.xml"), &types).unwrap();
    let scenario =
        jam::sources::interaction::scenario_at(&net().map, &tracks.frames, 5.0, "sumo").unwrap();
    let pairs = jam::sources::interaction::full_history_pairs(&scenario);
    assert!(pairs.len() >= 2, "{pairs:?}");
    let builder = jam::scene::SceneBuilder::new(&scenario).unwrap();
    for [a, b] in pairs {
        let pair = jam::scene::AgentPair {
            agents: [a, b],
            interest: false,
        };
        builder.scene(pair, jam::scene::PairMode::Test).unwrap();
    }
}

#[test]
fn the_static_program_gives_the_states_sumo_recorded() {
    // The network's fixed-time program of light C against SUMO's own record of the switches
    // in `tls.xml`, at every FCD frame.
    let m = net();
    let tls = TlsStates::read(data("tls.xml")).unwrap();
    let program = &m.programs[0];
    assert_eq!(
        (program.id.as_str(), program.kind.as_str()),
        ("C", "static")
    );
    for k in 0..150 {
        let t = k as f64 / 10.0;
        assert_eq!(program.state_at(t), tls.state_at("C", t), "{t} s");
    }
    let types = VehicleTypes::default();
    let mut a = read_fcd(data("fcd.xml"), &types).unwrap().frames;
    let mut b = a.clone();
    m.add_signals(&mut a, &tls);
    m.add_program_signals(&mut b);
    assert_eq!(a, b);
    // With offset 3 s, SUMO 1.29 started phase 0 at 3 s (the last phase, all red, before it),
    // phase 1 at 11 s and phase 0 again at 39 s (a 36 s cycle), as it recorded running this
    // network with offset="3".
    let mut shifted = program.clone();
    shifted.offset = 3.0;
    let phase = |t: f64| {
        let s = shifted.state_at(t).unwrap();
        shifted.phases.iter().position(|p| p.state == s).unwrap()
    };
    assert_eq!(
        [0.0, 2.9, 3.0, 10.9, 11.0, 16.0, 34.0, 38.9, 39.0].map(phase),
        [5, 5, 0, 0, 1, 2, 5, 5, 0]
    );
    let mut actuated = program.clone();
    actuated.kind = "actuated".into();
    assert_eq!(actuated.state_at(1.0), None);
}

#[test]
fn mutated_files_never_panic() {
    // Single-byte mutations of the hand-written network and FCD, at positions from a fixed
    // linear congruential sequence: Ok or Err, never a panic.
    let mut seed: u64 = 0x5eed;
    let mut next = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 33) as usize
    };
    let swaps = b"\"<>/=9-., e:";
    let types = VehicleTypes::from_bytes(TYPES.as_bytes(), "types").unwrap();
    for _ in 0..400 {
        let mut net = NET.as_bytes().to_vec();
        let i = next() % net.len();
        net[i] = swaps[next() % swaps.len()];
        if let Ok(m) = SumoMap::from_bytes(&net, "mutant") {
            let _ = jam::scene::SceneBuilder::new(&m.map.into_scenario("mutant"));
        }
        let mut fcd = FCD.as_bytes().to_vec();
        let i = next() % fcd.len();
        fcd[i] = swaps[next() % swaps.len()];
        let _ = read_fcd_from(&fcd[..], &types, "mutant");
    }
}

#[test]
fn fuzz_regression_inputs_are_handled_without_a_panic() {
    // Every input under tests/fuzz_regressions/sumo/ and every seed of the `sumo` fuzz target
    // (fuzz/corpus/sumo/seed-*) through the target's own function.
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for dir in ["tests/fuzz_regressions/sumo", "fuzz/corpus/sumo"] {
        let dir = root.join(dir);
        let found: Vec<PathBuf> = std::fs::read_dir(&dir)
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
            .map(|e| e.unwrap().path())
            .filter(|p| p.is_file())
            .collect();
        assert!(!found.is_empty(), "{}: no inputs", dir.display());
        files.extend(found);
    }
    files.sort();
    let mut failures = Vec::new();
    for file in files {
        let bytes = std::fs::read(&file).unwrap();
        if std::panic::catch_unwind(|| crate::fuzz_sumo::sumo(&bytes)).is_err() {
            failures.push(file.display().to_string());
        }
    }
    assert!(failures.is_empty(), "inputs that panicked: {failures:#?}");
}

#[test]
fn the_fuzz_seed_is_the_test_files_and_cuts_a_scenario() {
    // The seed `seed-jam` is the network, the FCD, the TLS states and the vehicle types of
    // tests/data/sumo, joined at NUL bytes: each part reads as its file does, and the FCD cut
    // at the target's stride has scenarios (so the fuzzer starts from the whole pipeline).
    let seed =
        std::fs::read(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus/sumo/seed-jam"))
            .unwrap();
    let [net, fcd, tls, types] = crate::fuzz_sumo::parts(&seed);
    let files = ["jam.net.xml", "fcd.xml", "tls.xml", "types.add.xml"]
        .map(|f| std::fs::read(data(f)).unwrap());
    assert_eq!([net, fcd, tls, types], files.each_ref().map(Vec::as_slice));
    assert_eq!(crate::fuzz_sumo::join([net, fcd, tls, types]), seed);
    let m = SumoMap::from_bytes(net, "net").unwrap();
    let types = VehicleTypes::from_bytes(types, "types").unwrap();
    let mut tracks = read_fcd_from(fcd, &types, "fcd").unwrap();
    m.add_signals(
        &mut tracks.frames,
        &TlsStates::from_bytes(tls, "tls").unwrap(),
    );
    let options = jam::sources::sumo::scenarios::CutOptions { stride_s: 1.0 };
    let cut =
        jam::sources::sumo::scenarios::cut_scenarios(&m, &tracks.frames, "seed", &options).unwrap();
    assert!(!cut.scenarios.is_empty(), "{cut:?}");
    // Fewer than four parts: the missing ones are empty.
    assert_eq!(
        crate::fuzz_sumo::parts(b"a\0b"),
        [&b"a"[..], b"b", b"", b""]
    );
    assert_eq!(crate::fuzz_sumo::parts(b"a\0b\0c\0d\0e")[3], b"d\0e");
}

/// Frames of one vehicle at the given times (s), for the cutter.
fn frames_at(times: &[f64]) -> Vec<jam::session::Frame> {
    times
        .iter()
        .map(|&time| jam::session::Frame {
            time,
            objects: vec![jam::session::Object {
                id: 1,
                object_type: object_type::VEHICLE,
                x: 0.0,
                y: 0.0,
                z: 0.0,
                heading: 0.0,
                vx: 1.0,
                vy: 0.0,
                length: 4.0,
                width: 2.0,
                height: 1.5,
            }],
            signals: Vec::new(),
        })
        .collect()
}

#[test]
fn far_apart_or_huge_frame_times_are_errors_not_overflows_or_endless_windows() {
    // Found with hand-made inputs through the `sumo` fuzz target
    // (tests/fuzz_regressions/sumo/hand-{huge-values,far-timesteps}): a timestep at 1e300 s
    // overflowed the window arithmetic (a panic with overflow checks), and two timesteps 1e16 s
    // apart made 2·10^15 windows (out of memory).
    use jam::sources::sumo::scenarios::{CutOptions, MAX_TIME_S, cut_scenarios};
    let net = SumoMap::default();
    let options = CutOptions::default();
    for times in [[0.0, 1e300], [-1e300, 0.0], [0.0, 1e16], [-1e16, 0.0]] {
        let e = cut_scenarios(&net, &frames_at(&times), "far", &options).unwrap_err();
        assert_eq!(e.kind(), jam::ErrorKind::Input, "{e}");
        assert!(
            e.to_string().contains("windows are cut at times within"),
            "{e}"
        );
    }
    // Within ±2^53 ms the times are cut; 10^9 s at a 5 s stride would be 2·10^8 windows.
    assert_eq!(MAX_TIME_S, 2f64.powi(53) / 1000.0);
    let e = cut_scenarios(&net, &frames_at(&[0.0, 1e9]), "far", &options).unwrap_err();
    assert_eq!(e.kind(), jam::ErrorKind::Limit, "{e}");
    assert!(e.to_string().contains("SUMO_MAX_WINDOWS"), "{e}");
    // 10^7 s: windows start every 5 s while start + 9 s <= 10^7 s + 20 ms, so k = 0 ..=
    // floor((10^10 + 20 - 9000) / 5000) = 1 999 998: 1 999 999 windows, every one skipped
    // (one vehicle, no pair), each told from its first and last step.
    let cut = cut_scenarios(&net, &frames_at(&[0.0, 1e7]), "far", &options).unwrap();
    assert!(cut.scenarios.is_empty());
    assert_eq!(cut.skipped, 1_999_999);
}

//! The conversion on a small hand-drawn map whose every expected value is worked out by hand.

use super::*;
use crate::scene::input::{lane_type, road_line_type};

/// Two lanes eastward (y 0–3.5 and 3.5–7) over x 0–10 and 10–20; the upper right segment's
/// left way stored westward; a two-way virtual lanelet at y −13…−10; a crosswalk lanelet, a
/// zebra marking, a traffic light with its stop line at x = 8, a stop line at x = 15, and two
/// dangling references.
const MAP: &str = r#"<?xml version="1.0"?>
<osm version="0.6">
  <node id="1"><tag k="local_x" v="0"/><tag k="local_y" v="0"/></node>
  <node id="2"><tag k="local_x" v="10"/><tag k="local_y" v="0"/></node>
  <node id="3"><tag k="local_x" v="20"/><tag k="local_y" v="0"/></node>
  <node id="4"><tag k="local_x" v="0"/><tag k="local_y" v="3.5"/></node>
  <node id="5"><tag k="local_x" v="10"/><tag k="local_y" v="3.5"/></node>
  <node id="6"><tag k="local_x" v="20"/><tag k="local_y" v="3.5"/></node>
  <node id="7"><tag k="local_x" v="0"/><tag k="local_y" v="7"/><tag k="ele" v="2"/></node>
  <node id="8"><tag k="local_x" v="10"/><tag k="local_y" v="7"/><tag k="ele" v="2"/></node>
  <node id="9"><tag k="local_x" v="20"/><tag k="local_y" v="7"/></node>
  <node id="20"><tag k="local_x" v="8"/><tag k="local_y" v="0"/></node>
  <node id="21"><tag k="local_x" v="8"/><tag k="local_y" v="7"/></node>
  <node id="22"><tag k="local_x" v="15"/><tag k="local_y" v="-0.5"/></node>
  <node id="23"><tag k="local_x" v="15"/><tag k="local_y" v="3"/></node>
  <node id="30"><tag k="local_x" v="30"/><tag k="local_y" v="0"/></node>
  <node id="31"><tag k="local_x" v="34"/><tag k="local_y" v="0"/></node>
  <node id="32"><tag k="local_x" v="30"/><tag k="local_y" v="7"/></node>
  <node id="33"><tag k="local_x" v="34"/><tag k="local_y" v="7"/></node>
  <node id="40"><tag k="local_x" v="0"/><tag k="local_y" v="-10"/></node>
  <node id="41"><tag k="local_x" v="10"/><tag k="local_y" v="-10"/></node>
  <node id="42"><tag k="local_x" v="0"/><tag k="local_y" v="-13"/></node>
  <node id="43"><tag k="local_x" v="10"/><tag k="local_y" v="-13"/></node>
  <node id="50"><tag k="local_x" v="40"/><tag k="local_y" v="0"/></node>
  <node id="51"><tag k="local_x" v="44"/><tag k="local_y" v="0"/></node>
  <node id="52"><tag k="local_x" v="44"/><tag k="local_y" v="7"/></node>
  <node id="53"><tag k="local_x" v="40"/><tag k="local_y" v="7"/></node>
  <node id="60"><tag k="local_x" v="5"/><tag k="local_y" v="8"/></node>
  <way id="101"><nd ref="1"/><nd ref="2"/><tag k="type" v="road_border"/></way>
  <way id="102"><nd ref="2"/><nd ref="3"/><tag k="type" v="curbstone"/><tag k="subtype" v="high"/></way>
  <way id="103"><nd ref="4"/><nd ref="5"/><tag k="type" v="line_thin"/><tag k="subtype" v="dashed"/></way>
  <way id="104"><nd ref="5"/><nd ref="6"/><tag k="type" v="line_thin"/><tag k="subtype" v="dashed"/></way>
  <way id="105"><nd ref="7"/><nd ref="8"/><tag k="type" v="line_thin"/><tag k="subtype" v="solid"/><tag k="color" v="yellow"/></way>
  <way id="106"><nd ref="9"/><nd ref="8"/><tag k="type" v="line_thin"/><tag k="subtype" v="solid"/></way>
  <way id="200"><nd ref="20"/><nd ref="21"/><tag k="type" v="stop_line"/></way>
  <way id="201"><nd ref="22"/><nd ref="23"/><tag k="type" v="stop_line"/></way>
  <way id="202"><nd ref="60"/><tag k="type" v="traffic_light"/></way>
  <way id="203"><nd ref="60"/><tag k="type" v="traffic_sign"/><tag k="subtype" v="de274-60"/></way>
  <way id="301"><nd ref="32"/><nd ref="30"/><tag k="type" v="pedestrian_marking"/></way>
  <way id="302"><nd ref="33"/><nd ref="31"/><tag k="type" v="pedestrian_marking"/></way>
  <way id="303"><nd ref="50"/><nd ref="51"/><nd ref="52"/><nd ref="53"/><nd ref="50"/><tag k="type" v="zebra_marking"/></way>
  <way id="401"><nd ref="40"/><nd ref="41"/><tag k="type" v="virtual"/></way>
  <way id="402"><nd ref="42"/><nd ref="43"/><tag k="type" v="virtual"/></way>
  <way id="500"><nd ref="1"/><nd ref="9999"/><nd ref="3"/><tag k="type" v="line_thin"/><tag k="subtype" v="solid_dashed"/></way>
  <relation id="1001"><member type="way" ref="103" role="left"/><member type="way" ref="101" role="right"/>
    <member type="relation" ref="2001" role="regulatory_element"/><member type="relation" ref="2002" role="regulatory_element"/>
    <tag k="type" v="lanelet"/><tag k="subtype" v="road"/></relation>
  <relation id="1002"><member type="way" ref="105" role="left"/><member type="way" ref="103" role="right"/>
    <tag k="type" v="lanelet"/><tag k="subtype" v="road"/><tag k="speed_limit" v="30 mph"/></relation>
  <relation id="1003"><member type="way" ref="104" role="left"/><member type="way" ref="102" role="right"/>
    <member type="relation" ref="7777" role="regulatory_element"/>
    <tag k="type" v="lanelet"/><tag k="subtype" v="highway"/></relation>
  <relation id="1004"><member type="way" ref="106" role="left"/><member type="way" ref="104" role="right"/>
    <tag k="type" v="lanelet"/><tag k="subtype" v="road"/></relation>
  <relation id="1005"><member type="way" ref="301" role="left"/><member type="way" ref="302" role="right"/>
    <tag k="type" v="lanelet"/><tag k="subtype" v="crosswalk"/></relation>
  <relation id="1006"><member type="way" ref="401" role="left"/><member type="way" ref="402" role="right"/>
    <tag k="type" v="lanelet"/><tag k="subtype" v="bicycle_lane"/><tag k="one_way" v="no"/></relation>
  <relation id="1007"><member type="way" ref="999" role="left"/><member type="way" ref="101" role="right"/>
    <tag k="type" v="lanelet"/><tag k="subtype" v="road"/></relation>
  <relation id="2001"><member type="way" ref="203" role="refers"/>
    <tag k="type" v="regulatory_element"/><tag k="subtype" v="speed_limit"/></relation>
  <relation id="2002"><member type="way" ref="200" role="ref_line"/><member type="way" ref="202" role="refers"/>
    <tag k="type" v="regulatory_element"/><tag k="subtype" v="traffic_light"/></relation>
</osm>"#;

fn lane(m: &Lanelet2Map, id: i64) -> &crate::scene::input::Lane {
    m.map
        .lanes
        .iter()
        .find(|l| l.id == id)
        .unwrap_or_else(|| panic!("lane {id}"))
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-9
}

#[test]
fn lanes_graph_and_types_are_as_drawn() {
    let m = Lanelet2Map::from_bytes(MAP.as_bytes(), None, "hand").unwrap();
    let ids: Vec<i64> = m.map.lanes.iter().map(|l| l.id).collect();
    assert_eq!(ids, vec![1001, 1002, 1003, 1004, 1006, -1006]);
    let l1 = lane(&m, 1001);
    assert_eq!(l1.lane_type, lane_type::SURFACE_STREET);
    assert_eq!(lane(&m, 1003).lane_type, lane_type::FREEWAY);
    assert_eq!(lane(&m, 1006).lane_type, lane_type::BIKE_LANE);
    // Centre line y = 1.75 from x = 0 to 10 every 0.5 m.
    assert_eq!(l1.polyline.len(), 21);
    for (i, p) in l1.polyline.iter().enumerate() {
        assert!(close(p.x, 0.5 * i as f64) && close(p.y, 1.75), "{p:?}");
    }
    // z from `ele`: left bound at 2, right at 0 → 1 in the middle of lane 1002.
    assert!(close(lane(&m, 1002).polyline[0].z, 1.0));
    // Lanelet 1004's left way runs west; after alignment the lane still runs east.
    let l4 = lane(&m, 1004);
    assert!(l4.polyline[0].x < l4.polyline[l4.polyline.len() - 1].x);
    assert_eq!(l1.exit_lanes, vec![1003]);
    assert_eq!(lane(&m, 1002).exit_lanes, vec![1004]);
    assert_eq!(lane(&m, 1003).entry_lanes, vec![1001]);
    assert_eq!(lane(&m, 1004).entry_lanes, vec![1002]);
    let left: Vec<i64> = l1.left_neighbors.iter().map(|n| n.feature_id).collect();
    assert_eq!(left, vec![1002]);
    assert_eq!(l1.left_neighbors[0].self_end_index, 20);
    assert_eq!(l1.left_neighbors[0].neighbor_end_index, 20);
    let right: Vec<i64> = lane(&m, 1002)
        .right_neighbors
        .iter()
        .map(|n| n.feature_id)
        .collect();
    assert_eq!(right, vec![1001]);
    assert_eq!(lane(&m, 1003).left_neighbors[0].feature_id, 1004);
    assert!(l1.right_neighbors.is_empty());
    // Boundaries: dashed line on the left, the road border (an edge: type 0) on the right.
    assert_eq!(l1.left_boundaries[0].boundary_feature_id, 103);
    assert_eq!(
        l1.left_boundaries[0].boundary_type,
        road_line_type::BROKEN_SINGLE_WHITE
    );
    assert_eq!(l1.right_boundaries[0].boundary_feature_id, 101);
    assert_eq!(l1.right_boundaries[0].boundary_type, 0);
    assert_eq!(
        lane(&m, 1002).left_boundaries[0].boundary_type,
        road_line_type::SOLID_SINGLE_YELLOW
    );
    // Two-way virtual bike lanelet: two lanes, opposite directions, both interpolating.
    let (a, b) = (lane(&m, 1006), lane(&m, -1006));
    assert!(a.interpolating && b.interpolating && !l1.interpolating);
    assert!(close(a.polyline[0].x, 0.0) && close(b.polyline[0].x, 10.0));
    assert!(close(a.polyline[0].y, -11.5));
    assert!(a.left_boundaries.is_empty());
}

#[test]
fn speeds_lights_stops_crosswalks_and_warnings() {
    let m = Lanelet2Map::from_bytes(MAP.as_bytes(), None, "hand").unwrap();
    // Sign de274-60 through the speed-limit element; "30 mph" as a tag; none → 0.
    assert!(close(lane(&m, 1001).speed_limit_mph, 60.0 / 1.609_344));
    assert!(close(lane(&m, 1002).speed_limit_mph, 30.0));
    assert!(close(lane(&m, 1003).speed_limit_mph, 0.0));
    // The light at x = 8 controls lane 1001 at its centre line.
    assert_eq!(m.traffic_lights.len(), 1);
    let tl = &m.traffic_lights[0];
    assert_eq!(tl.id, 2002);
    assert_eq!(tl.lanes.len(), 1);
    assert_eq!(tl.lanes[0].lane, 1001);
    assert!(close(tl.lanes[0].stop_point.x, 8.0) && close(tl.lanes[0].stop_point.y, 1.75));
    let signals = m.signals(|id| (id == 2002).then_some(4));
    assert_eq!(signals.len(), 1);
    assert_eq!((signals[0].lane, signals[0].state), (1001, 4));
    // Only the stop line no light uses is a stop sign: at its middle, for lane 1003.
    assert_eq!(m.map.stop_signs.len(), 1);
    let s = &m.map.stop_signs[0];
    assert_eq!(s.id, 201);
    assert_eq!(s.lanes, vec![1003]);
    assert!(close(s.position.x, 15.0) && close(s.position.y, 1.25));
    // Crosswalk lanelet (4 corners) and the closed zebra marking (4 corners, not 5).
    assert_eq!(m.map.crosswalks.len(), 2);
    assert_eq!(m.map.crosswalks[0].id, 1005);
    assert_eq!(m.map.crosswalks[0].polygon.len(), 4);
    assert_eq!(m.map.crosswalks[1].id, 303);
    assert_eq!(m.map.crosswalks[1].polygon.len(), 4);
    // Lines: 103, 104, 105, 106 and 500 (its dangling node left out); edges 101, 102.
    let lines: Vec<i64> = m.map.road_lines.iter().map(|l| l.id).collect();
    assert_eq!(lines, vec![103, 104, 105, 106, 500]);
    assert_eq!(m.map.road_lines[4].polyline.len(), 2);
    assert_eq!(
        m.map.road_lines[4].line_type,
        road_line_type::SOLID_DOUBLE_WHITE
    );
    assert_eq!(m.map.road_edges.len(), 2);
    let warned = |s: &str| m.warnings.iter().any(|w| w.contains(s));
    assert!(warned("node 9999"), "{:?}", m.warnings);
    assert!(warned("lanelet 1007"), "{:?}", m.warnings);
    assert!(warned("regulatory element 7777"), "{:?}", m.warnings);
    assert_eq!(
        m.skipped.get("virtual line (neither road line nor edge)"),
        Some(&2)
    );
}

#[test]
fn lat_lon_needs_an_origin() {
    let xml = r#"<osm><node id="1" lat="49" lon="8.4"/><node id="2" lat="49.001" lon="8.4"/>
        <way id="3"><nd ref="1"/><nd ref="2"/><tag k="type" v="curbstone"/></way></osm>"#;
    let err = Lanelet2Map::from_bytes(xml.as_bytes(), None, "geo").unwrap_err();
    assert!(err.to_string().contains("no origin"), "{err}");
    let m = Lanelet2Map::from_bytes(
        xml.as_bytes(),
        Some(GeoOrigin {
            lat: 49.0,
            lon: 8.4,
        }),
        "geo",
    )
    .unwrap();
    let p = m.map.road_edges[0].polyline[1];
    // 0.001° of latitude at 49° N is about 111.2 m north, and UTM's grid is nearly north
    // there (the zone's central meridian is 9° E).
    assert!(p.x.abs() < 2.0 && (p.y - 111.2).abs() < 0.5, "{p:?}");
}

#[test]
fn hostile_inputs_are_errors_or_warnings_not_panics() {
    for xml in [
        "",
        "<osm>",
        "<osm><relation id='1'><member type='way' ref='2' role='left'/></relation></osm>",
        "<osm><way id='1'><nd ref='1'/></way><relation id='5'><member type='way' ref='1' role='left'/><member type='way' ref='1' role='right'/><tag k='type' v='lanelet'/></relation></osm>",
        "<osm><node id='x'/></osm>",
        "<osm><node id='1' lat='95' lon='0'/></osm>",
        "\u{0}\u{ff}<<<>>>",
    ] {
        let _ =
            Lanelet2Map::from_bytes(xml.as_bytes(), Some(GeoOrigin { lat: 0.0, lon: 0.0 }), "h");
    }
    // A lanelet 10 000 km long would need 2·10^7 centre points: skipped with a warning.
    let xml = r#"<osm>
      <node id="1"><tag k="local_x" v="0"/><tag k="local_y" v="0"/></node>
      <node id="2"><tag k="local_x" v="1e7"/><tag k="local_y" v="0"/></node>
      <node id="3"><tag k="local_x" v="0"/><tag k="local_y" v="3"/></node>
      <node id="4"><tag k="local_x" v="1e7"/><tag k="local_y" v="3"/></node>
      <way id="10"><nd ref="3"/><nd ref="4"/></way><way id="11"><nd ref="1"/><nd ref="2"/></way>
      <relation id="20"><member type="way" ref="10" role="left"/><member type="way" ref="11" role="right"/>
      <tag k="type" v="lanelet"/></relation></osm>"#;
    let m = Lanelet2Map::from_bytes(xml.as_bytes(), None, "long").unwrap();
    assert!(m.map.lanes.is_empty());
    assert!(
        m.warnings
            .iter()
            .any(|w| w.contains("too long") || w.contains("MAX_POLYLINE_POINTS"))
    );
}

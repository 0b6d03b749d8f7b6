//! Hostile Lanelet2 maps and INTERACTION track files through the public API: each is a named
//! error, or converts with a warning that names the item (node, way or relation id, role,
//! member, line, value), never a silent default.

use jam::Error;
use jam::sources::interaction;
use jam::sources::lanelet2::{GeoOrigin, Lanelet2Map};
use std::path::{Path, PathBuf};

use crate::fuzz_lanelet2;

// ---- Lanelet2 -------------------------------------------------------------------------------

fn map(xml: &str) -> Lanelet2Map {
    Lanelet2Map::from_bytes(xml.as_bytes(), None, "hostile.osm")
        .unwrap_or_else(|e| panic!("{e}\n{xml}"))
}

fn map_at_origin(xml: &str) -> Lanelet2Map {
    let origin = GeoOrigin {
        lat: 49.0,
        lon: 8.4,
    };
    Lanelet2Map::from_bytes(xml.as_bytes(), Some(origin), "hostile.osm")
        .unwrap_or_else(|e| panic!("{e}\n{xml}"))
}

/// The one warning that contains every one of `parts`.
fn warned<'m>(m: &'m Lanelet2Map, parts: &[&str]) -> &'m str {
    let found: Vec<&String> = m
        .warnings
        .iter()
        .filter(|w| parts.iter().all(|p| w.contains(p)))
        .collect();
    assert_eq!(
        found.len(),
        1,
        "one warning with {parts:?} expected: {:#?}",
        m.warnings
    );
    found[0]
}

/// A format error for `file` whose message contains every one of `parts`.
fn format_error(err: &Error, file: &str, parts: &[&str]) {
    match err {
        Error::Format { path, message } => {
            assert_eq!(path, Path::new(file), "{err}");
            for p in parts {
                assert!(message.contains(p), "`{p}` not in: {err}");
            }
        }
        other => panic!("expected Error::Format, got {other:?}"),
    }
}

/// A local node.
fn node(id: i64, x: f64, y: f64) -> String {
    format!(r#"<node id="{id}"><tag k="local_x" v="{x}"/><tag k="local_y" v="{y}"/></node>"#)
}

/// Two bounds (ways 10 left at y = 3, 11 right at y = 0, nodes 1–4) over x 0–10.
fn two_bounds() -> String {
    [
        node(1, 0.0, 0.0),
        node(2, 10.0, 0.0),
        node(3, 0.0, 3.0),
        node(4, 10.0, 3.0),
        r#"<way id="10"><nd ref="3"/><nd ref="4"/><tag k="type" v="line_thin"/><tag k="subtype" v="solid"/></way>"#.into(),
        r#"<way id="11"><nd ref="1"/><nd ref="2"/><tag k="type" v="road_border"/></way>"#.into(),
    ]
    .concat()
}

/// A road lanelet `id` on the two bounds, with extra members and tags.
fn lanelet(id: i64, extra: &str) -> String {
    format!(
        r#"<relation id="{id}"><member type="way" ref="10" role="left"/><member type="way" ref="11" role="right"/>{extra}<tag k="type" v="lanelet"/><tag k="subtype" v="road"/></relation>"#
    )
}

fn osm(body: &str) -> String {
    format!("<?xml version=\"1.0\"?>\n<osm version=\"0.6\">\n{body}\n</osm>\n")
}

#[test]
fn an_empty_or_non_osm_file_is_a_format_error_naming_the_file() {
    for empty in ["", "   \n", "<?xml version=\"1.0\"?>\n", "<!-- nothing -->"] {
        let err = Lanelet2Map::from_bytes(empty.as_bytes(), None, "empty.osm").unwrap_err();
        format_error(&err, "empty.osm", &["empty file", "<osm>"]);
    }
    let gpx = r#"<?xml version="1.0"?><gpx><node id="1"><tag k="local_x" v="0"/><tag k="local_y" v="0"/></node></gpx>"#;
    let err = Lanelet2Map::from_bytes(gpx.as_bytes(), None, "track.gpx").unwrap_err();
    format_error(&err, "track.gpx", &["<gpx>", "not <osm>"]);
    let two_roots = "<osm></osm><osm></osm>";
    let err = Lanelet2Map::from_bytes(two_roots.as_bytes(), None, "two.osm").unwrap_err();
    format_error(&err, "two.osm", &["second root element <osm>"]);
    // Through the file reader too.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("empty.osm");
    std::fs::write(&path, "").unwrap();
    let err = Lanelet2Map::read(&path, None).unwrap_err();
    format_error(&err, &path.display().to_string(), &["empty file"]);
    // An OSM file without elements is an empty map, not an error.
    assert!(
        Lanelet2Map::from_bytes(b"<osm/>", None, "x")
            .unwrap()
            .map
            .lanes
            .is_empty()
    );
}

#[test]
fn unusable_local_coordinates_skip_the_node_with_a_warning_naming_it() {
    // Node 2 (local_x `abc`) and node 5 (local_y `inf`) cannot be placed: skipped, even
    // though node 2 has a lat/lon (projecting it would put it in another frame).
    let xml = osm(&[
        node(1, 0.0, 0.0),
        r#"<node id="2" lat="49.0" lon="8.4"><tag k="local_x" v="abc"/><tag k="local_y" v="0"/></node>"#.into(),
        node(3, 10.0, 0.0),
        r#"<node id="5"><tag k="local_x" v="1"/><tag k="local_y" v="inf"/></node>"#.into(),
        r#"<node id="6"><tag k="local_x" v="1"/></node>"#.into(),
        r#"<way id="10"><nd ref="1"/><nd ref="2"/><nd ref="5"/><nd ref="6"/><nd ref="3"/><tag k="type" v="curbstone"/></way>"#.into(),
    ]
    .concat());
    let m = map(&xml);
    warned(&m, &["node 2", "local_x", "`abc`", "skipped"]);
    warned(&m, &["node 5", "local_y", "`inf`", "skipped"]);
    warned(&m, &["node 6", "local_x without local_y", "skipped"]);
    let line: Vec<(f64, f64)> = m.map.road_edges[0]
        .polyline
        .iter()
        .map(|p| (p.x, p.y))
        .collect();
    assert_eq!(line, vec![(0.0, 0.0), (10.0, 0.0)]);
}

#[test]
fn a_non_finite_elevation_is_z_zero_with_a_warning() {
    let xml = osm(&[
        String::from(r#"<node id="1"><tag k="local_x" v="0"/><tag k="local_y" v="0"/><tag k="ele" v="NaN"/></node>"#),
        r#"<node id="2"><tag k="local_x" v="10"/><tag k="local_y" v="0"/><tag k="ele" v="2"/></node>"#.into(),
        r#"<way id="10"><nd ref="1"/><nd ref="2"/><tag k="type" v="curbstone"/></way>"#.into(),
    ]
    .concat());
    let m = map(&xml);
    warned(&m, &["node 1", "ele", "`NaN`", "z = 0"]);
    let z: Vec<f64> = m.map.road_edges[0].polyline.iter().map(|p| p.z).collect();
    assert_eq!(z, vec![0.0, 2.0]);
}

#[test]
fn an_unusable_lat_lon_skips_the_node_with_a_warning_naming_the_value() {
    let xml = osm(
        r#"<node id="1" lat="49.0" lon="8.4"/><node id="2" lat="north" lon="8.4"/>
        <node id="3" lat="49.0" lon="500"/><node id="4" lat="49.001" lon="8.4"/>
        <way id="10"><nd ref="1"/><nd ref="2"/><nd ref="3"/><nd ref="4"/><tag k="type" v="curbstone"/></way>"#,
    );
    let m = map_at_origin(&xml);
    warned(&m, &["node 2", "lat", "`north`"]);
    warned(&m, &["node 3", "longitude 500", "skipped"]);
    assert_eq!(m.map.road_edges[0].polyline.len(), 2);
    // A node that needs the origin when none is given stays an error naming it.
    let err = Lanelet2Map::from_bytes(xml.as_bytes(), None, "geo.osm").unwrap_err();
    assert!(err.to_string().contains("node 1"), "{err}");
}

#[test]
fn a_relation_that_refers_to_itself_is_named_and_ignored() {
    let xml = osm(&format!(
        "{}{}",
        two_bounds(),
        lanelet(
            100,
            r#"<member type="relation" ref="100" role="regulatory_element"/>"#
        )
    ));
    let m = map(&xml);
    warned(&m, &["relation 100", "`regulatory_element`", "itself"]);
    // Not mistaken for a missing regulatory element.
    assert!(
        !m.warnings.iter().any(|w| w.contains("not in the file")),
        "{:#?}",
        m.warnings
    );
    assert_eq!(m.map.lanes.len(), 1);
}

#[test]
fn members_of_the_wrong_kind_for_their_role_are_named() {
    let body = [
        two_bounds(),
        node(5, 5.0, 5.0),
        // Lanelet 100's left is node 5; its regulatory element is way 10.
        r#"<relation id="100"><member type="node" ref="5" role="left"/><member type="way" ref="11" role="right"/>
           <member type="way" ref="10" role="regulatory_element"/><tag k="type" v="lanelet"/></relation>"#.into(),
        // A traffic light whose `refers` is node 5 and whose stop line is relation 100.
        r#"<relation id="200"><member type="node" ref="5" role="refers"/><member type="relation" ref="100" role="ref_line"/>
           <tag k="type" v="regulatory_element"/><tag k="subtype" v="traffic_light"/></relation>"#.into(),
        // Lanelet 101 names lanelet 100 as its regulatory element, and has two left bounds.
        lanelet(101, r#"<member type="way" ref="11" role="left"/><member type="relation" ref="100" role="regulatory_element"/>"#),
    ]
    .concat();
    let m = map(&osm(&body));
    warned(&m, &["lanelet 100", "member `left`", "node 5", "not a way"]);
    warned(
        &m,
        &[
            "lanelet 100",
            "member `regulatory_element`",
            "way 10",
            "not a relation",
        ],
    );
    warned(
        &m,
        &[
            "regulatory element 200",
            "member `refers`",
            "node 5",
            "not a way",
        ],
    );
    warned(
        &m,
        &[
            "regulatory element 200",
            "member `ref_line`",
            "relation 100",
            "not a way",
        ],
    );
    warned(
        &m,
        &[
            "lanelet 101",
            "regulatory element 100",
            "lanelet 100",
            "not a regulatory element",
        ],
    );
    warned(&m, &["lanelet 101", "`left` ways ([10, 11])", "way 10"]);
    // Lanelet 101 is a lane on its first left bound (y 0…3, centre 1.5).
    let ids: Vec<i64> = m.map.lanes.iter().map(|l| l.id).collect();
    assert_eq!(ids, vec![101]);
    assert!((m.map.lanes[0].polyline[0].y - 1.5).abs() < 1e-9);
}

#[test]
fn unparsable_speed_limits_are_named_with_the_default_used() {
    let body = [
        two_bounds(),
        lanelet(100, r#"<tag k="speed_limit" v="fast"/>"#),
        lanelet(101, r#"<tag k="speed_limit:vehicle" v="50 parsecs"/>"#),
        // The element's tag is unreadable, its sign_type gives 60 km/h.
        lanelet(102, r#"<member type="relation" ref="200" role="regulatory_element"/><tag k="speed_limit" v="-5"/>"#),
        lanelet(103, r#"<member type="relation" ref="201" role="regulatory_element"/><tag k="speed_limit" v="30 mph"/>"#),
        r#"<relation id="200"><tag k="type" v="regulatory_element"/><tag k="subtype" v="speed_limit"/>
           <tag k="sign_type" v="de274-60"/><tag k="speed_limit" v="sixty"/></relation>"#.into(),
        r#"<relation id="201"><tag k="type" v="regulatory_element"/><tag k="subtype" v="speed_limit"/>
           <tag k="sign_type" v="de205"/></relation>"#.into(),
    ]
    .concat();
    let m = map(&osm(&body));
    let speed = |id: i64| {
        m.map
            .lanes
            .iter()
            .find(|l| l.id == id)
            .unwrap_or_else(|| panic!("lane {id}"))
            .speed_limit_mph
    };
    warned(
        &m,
        &["lanelet 100", "speed_limit `fast`", "0 (unknown) is used"],
    );
    assert_eq!(speed(100), 0.0);
    warned(
        &m,
        &[
            "lanelet 101",
            "speed_limit:vehicle `50 parsecs`",
            "0 (unknown)",
        ],
    );
    assert_eq!(speed(101), 0.0);
    warned(
        &m,
        &[
            "lanelet 102",
            "speed_limit `-5`",
            "regulatory element's limit is used",
        ],
    );
    assert!((speed(102) - 60.0 / 1.609_344).abs() < 1e-9);
    warned(&m, &["regulatory element 200", "speed_limit `sixty`"]);
    warned(
        &m,
        &[
            "regulatory element 201",
            "without a readable speed",
            "de205",
        ],
    );
    assert_eq!(speed(103), 30.0);
}

#[test]
fn a_repeated_relation_id_keeps_the_first_with_a_warning() {
    // Speed-limit element 200 twice: 60 km/h, then 30 km/h. The first is used.
    let body = [
        two_bounds(),
        lanelet(100, r#"<member type="relation" ref="200" role="regulatory_element"/>"#),
        r#"<relation id="200"><tag k="type" v="regulatory_element"/><tag k="subtype" v="speed_limit"/><tag k="sign_type" v="de274-60"/></relation>"#.into(),
        r#"<relation id="200"><tag k="type" v="regulatory_element"/><tag k="subtype" v="speed_limit"/><tag k="sign_type" v="de274_1"/></relation>"#.into(),
    ]
    .concat();
    let m = map(&osm(&body));
    warned(&m, &["relation 200 appears twice", "the first is used"]);
    assert!((m.map.lanes[0].speed_limit_mph - 60.0 / 1.609_344).abs() < 1e-9);
}

#[test]
fn stray_tags_and_references_are_named() {
    let body = [
        two_bounds(),
        r#"<way id="12"><nd ref="1"/><nd ref="2"/><tag k="type"/></way>"#.into(),
        r#"<node id="9"><nd ref="1"/><tag k="local_x" v="0"/><tag k="local_y" v="0"/></node>"#
            .into(),
        r#"<way id="13"><member type="way" ref="10" role="left"/><nd ref="1"/><nd ref="2"/></way>"#
            .into(),
    ]
    .concat();
    let m = map(&osm(&body));
    warned(&m, &["way 12", "<tag> without k or v"]);
    warned(&m, &["<nd> outside a <way>"]);
    warned(&m, &["<member> outside a <relation>"]);
}

// ---- INTERACTION ----------------------------------------------------------------------------

const VEHICLES: &str = "track_id,frame_id,timestamp_ms,agent_type,x,y,vx,vy,psi_rad,length,width\n";
const PEDESTRIANS: &str = "track_id,frame_id,timestamp_ms,agent_type,x,y,vx,vy\n";

fn tracks_error(head: &str, rows: &str) -> Error {
    match interaction::parse_tracks(&format!("{head}{rows}"), "tracks.csv") {
        Ok(frames) => panic!("{rows}: accepted as {} frames", frames.len()),
        Err(e) => e,
    }
}

#[test]
fn a_row_with_the_wrong_number_of_fields_is_an_error_naming_the_line() {
    let good = "1,1,100,car,0,0,1,0,0,4,1.8\n";
    // One field short (no width: no silent default), one too many, and one short at line 3.
    for (rows, line, how) in [
        (
            "1,1,100,car,0,0,1,0,0,4\n",
            "line 2",
            "10 fields, the header has 11",
        ),
        (
            "1,1,100,car,0,0,1,0,0,4,1.8,7\n",
            "line 2",
            "12 fields, the header has 11",
        ),
        (
            &*format!("{good}1,2,200,car,0,0,1,0\n"),
            "line 3",
            "8 fields",
        ),
        ("1,1,100,car,0,0,1,0,0,4,1.8,\n", "line 2", "12 fields"),
    ] {
        format_error(&tracks_error(VEHICLES, rows), "tracks.csv", &[line, how]);
    }
    let err = tracks_error("track_id,x,timestamp_ms,agent_type,x,y,vx,vy\n", "");
    format_error(&err, "tracks.csv", &["column `x` appears twice"]);
}

#[test]
fn a_negative_or_non_finite_box_is_an_error_naming_the_line_and_track() {
    for (rows, parts) in [
        (
            "7,1,100,car,0,0,1,0,0,-4,1.8\n",
            &["line 2", "track 7", "negative box"][..],
        ),
        (
            "7,1,100,car,0,0,1,0,0,4,-0.1\n",
            &["line 2", "track 7", "negative box"],
        ),
        (
            "7,1,100,car,0,0,1,0,0,inf,1.8\n",
            &["line 2", "`inf`", "length"],
        ),
        // Finite as f64, infinite as the f32 the frame keeps.
        (
            "7,1,100,car,0,0,1,0,0,4,1e39\n",
            &["line 2", "`1e39`", "width", "too large"],
        ),
        (
            "7,1,100,car,0,0,1e39,0,0,4,1.8\n",
            &["line 2", "`1e39`", "vx"],
        ),
    ] {
        format_error(&tracks_error(VEHICLES, rows), "tracks.csv", parts);
    }
    // A box of zero is a point, accepted.
    let f =
        interaction::parse_tracks(&format!("{VEHICLES}7,1,100,car,0,0,1,0,0,0,0\n"), "t").unwrap();
    assert_eq!((f[0].objects[0].length, f[0].objects[0].width), (0.0, 0.0));
}

#[test]
fn an_unknown_agent_type_is_an_error_naming_the_line_and_type() {
    let err = tracks_error(
        PEDESTRIANS,
        "P1,1,100,pedestrian,0,0,0,0\nP2,1,100,spaceship,0,0,0,0\n",
    );
    format_error(&err, "tracks.csv", &["line 3", "track -2", "`spaceship`"]);
    // Every name the reader took before is still taken, in any case.
    use jam::scene::input::object_type::{CYCLIST, PEDESTRIAN, VEHICLE};
    for (name, kind) in [
        ("car", VEHICLE),
        ("Truck", VEHICLE),
        ("bus", VEHICLE),
        ("vehicle", VEHICLE),
        ("bicycle", CYCLIST),
        ("cyclist", CYCLIST),
        ("pedestrian", PEDESTRIAN),
        ("pedestrian/bicycle", PEDESTRIAN),
    ] {
        assert_eq!(interaction::object_type_of(name), Some(kind), "{name}");
        let f = interaction::parse_tracks(&format!("{PEDESTRIANS}1,1,100,{name},0,0,0,0\n"), "t")
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(f[0].objects[0].object_type, kind, "{name}");
    }
    assert_eq!(interaction::object_type_of("other"), None);
}

#[test]
fn ids_that_would_collide_and_tracks_that_change_class_are_errors() {
    for id in ["-3", "P0", "P-3"] {
        let err = tracks_error(PEDESTRIANS, &format!("{id},1,100,pedestrian,0,0,0,0\n"));
        format_error(&err, "tracks.csv", &["line 2", &format!("track id `{id}`")]);
    }
    let err = tracks_error(
        PEDESTRIANS,
        "4,1,100,car,0,0,0,0\n4,2,200,pedestrian,0,0,0,0\n",
    );
    format_error(
        &err,
        "tracks.csv",
        &["line 3", "track 4", "`pedestrian`", "line 2"],
    );
    // car and truck are one class.
    interaction::parse_tracks(
        &format!("{PEDESTRIANS}4,1,100,car,0,0,0,0\n4,2,200,truck,0,0,0,0\n"),
        "t",
    )
    .unwrap();
}

#[test]
fn non_finite_timestamps_and_positions_stay_errors() {
    for (rows, parts) in [
        (
            "1,1,NaN,car,0,0,0,0\n",
            &["line 2", "`NaN`", "timestamp_ms"][..],
        ),
        ("1,1,100,car,0,inf,0,0\n", &["line 2", "`inf`", "`y`"]),
    ] {
        format_error(&tracks_error(PEDESTRIANS, rows), "tracks.csv", parts);
    }
}

#[test]
fn the_shipped_track_files_still_read() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/lanelet2");
    for file in [
        "interaction_test_vehicle_tracks_000.csv",
        "karlsruhe_synthetic_tracks.csv",
    ] {
        let frames = interaction::read_tracks(&[dir.join(file)]).unwrap_or_else(|e| panic!("{e}"));
        assert!(!frames.is_empty(), "{file}");
    }
}

#[test]
fn interaction_fuzz_regression_inputs_are_handled_without_a_panic() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fuzz_regressions/interaction");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.expect("directory entry").path())
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    assert!(!files.is_empty(), "{}: no regression inputs", dir.display());
    let mut failures = Vec::new();
    for file in files {
        let bytes = std::fs::read(&file).expect("read regression input");
        if std::panic::catch_unwind(|| fuzz_lanelet2::interaction(&bytes)).is_err() {
            failures.push(file.display().to_string());
        }
    }
    assert!(failures.is_empty(), "inputs that panicked: {failures:#?}");
}

//! Hostile inputs to the SUMO, scene-file, WOMD and session-frame readers: each is an error of
//! the right variant, or a warning, that names the item.

use jam::Error;
use jam::scene::{Frame, Object};
use jam::sources::sumo::{SumoMap, TlsStates, VehicleTypes, read_fcd_from};

fn frame_with(o: Object) -> Frame {
    Frame {
        time: 0.0,
        objects: vec![o],
        signals: Vec::new(),
    }
}

fn car() -> Object {
    Object {
        id: 7,
        object_type: 1,
        length: 4.5,
        width: 1.9,
        height: 1.5,
        ..Object::default()
    }
}

#[test]
fn a_frame_with_a_negative_box_is_invalid_naming_the_object() {
    for field in ["length", "width", "height"] {
        let mut o = car();
        match field {
            "length" => o.length = -1.0,
            "width" => o.width = -1.0,
            _ => o.height = -1.0,
        }
        let err = frame_with(o).check("cam").unwrap_err();
        assert!(matches!(err, Error::Invalid(_)), "{err:?}");
        let m = err.to_string();
        assert!(
            m.contains("object 0") && m.contains("track id 7") && m.contains(field),
            "{m}"
        );
    }
    assert!(frame_with(car()).check("cam").is_ok());
}

/// A one-lane network with `extra` inside `<net>`.
fn net(extra: &str) -> String {
    format!(
        r#"<net><edge id="e"><lane id="e_0" index="0" speed="10" shape="0,0 50,0"/></edge>{extra}</net>"#
    )
}

#[test]
fn a_phase_without_duration_or_state_or_with_an_unknown_state_is_an_error() {
    for (phase, word) in [
        (r#"<phase state="G"/>"#, "duration"),
        (r#"<phase duration="5"/>"#, "state"),
        (r#"<phase duration="5" state="GX"/>"#, "`X`"),
    ] {
        let text = net(&format!(
            r#"<tlLogic id="J" type="static">{phase}</tlLogic>"#
        ));
        let err = SumoMap::from_bytes(text.as_bytes(), "t.net.xml").unwrap_err();
        assert!(matches!(err, Error::Format { .. }), "{err:?}");
        let m = err.to_string();
        assert!(m.contains("tlLogic J phase 0") && m.contains(word), "{m}");
    }
}

#[test]
fn a_tls_state_with_an_unknown_character_is_an_error() {
    let text = r#"<tlsStates><tlsState time="0" id="J" state="Gq"/></tlsStates>"#;
    let err = TlsStates::from_bytes(text.as_bytes(), "tls.xml").unwrap_err();
    assert!(matches!(err, Error::Format { .. }), "{err:?}");
    assert!(err.to_string().contains("tlsState of J") && err.to_string().contains("`q`"));
}

#[test]
fn dangling_and_repeated_network_items_are_warnings_naming_them() {
    let text = r#"<net><edge id="e"><lane id="e_0" index="0" speed="10" shape="0,0 50,0"/><lane id="e_x" index="0" speed="10" shape="0,3 50,3"/></edge>
        <edge id="f" function="bogus"><lane id="f_0" index="0" speed="10" shape="50,0 90,0"/></edge>
        <edge id="g"><lane id="g_0" index="0" speed="10" shape="50,0 90,0"/></edge>
        <tlLogic id="J" programID="0"><phase duration="5" state="G"/></tlLogic>
        <tlLogic id="J" programID="0"><phase duration="5" state="G"/></tlLogic>
        <connection from="e" to="g" fromLane="0" toLane="0" tl="K" linkIndex="0"/>
        <connection from="e" to="g" fromLane="0" toLane="0" tl="J"/>
        <connection from="e" to="g" fromLane="0" toLane="0" tl="J" linkIndex="3"/>
        <connection from="e" to="g" fromLane="0" toLane="0" via="g_0"/></net>"#;
    let map = SumoMap::from_bytes(text.as_bytes(), "t.net.xml").expect("reads");
    let w = map.warnings.join("\n");
    for needle in [
        "edge e: lanes e_0 and e_x both have index 0",
        "edge f: unknown function `bogus`",
        "tlLogic J program 0 appears twice",
        "traffic light K has no tlLogic",
        "tl=\"J\" without a linkIndex",
        "linkIndex 3 is past the end of tlLogic J",
        "via lane g_0 is on edge g, not an internal edge",
    ] {
        assert!(w.contains(needle), "no `{needle}` in:\n{w}");
    }
}

#[test]
fn an_unknown_vclass_is_a_warning_naming_the_type() {
    let text = r#"<additional><vType id="hover" vClass="hovercraft"/></additional>"#;
    let types = VehicleTypes::from_bytes(text.as_bytes(), "t.add.xml").expect("reads");
    assert!(
        types
            .warnings
            .iter()
            .any(|w| w.contains("vType hover") && w.contains("hovercraft"))
    );
    let text = r#"<additional><vType id="v" length="-2"/></additional>"#;
    let err = VehicleTypes::from_bytes(text.as_bytes(), "t.add.xml").unwrap_err();
    assert!(matches!(err, Error::Format { .. }) && err.to_string().contains("vType v"));
}

#[test]
fn an_fcd_row_past_f32_range_is_an_error_naming_it() {
    let types = VehicleTypes::from_bytes(
        br#"<additional><vType id="big" length="1e300"/></additional>"#,
        "t.add.xml",
    )
    .expect("reads");
    let fcd = br#"<fcd-export><timestep time="0"><vehicle id="v1" x="0" y="0" angle="90" speed="1" type="big"/></timestep></fcd-export>"#;
    let err = read_fcd_from(&fcd[..], &types, "f.xml").unwrap_err();
    assert!(matches!(err, Error::Format { .. }), "{err:?}");
    assert!(err.to_string().contains("vehicle v1 at 0 s"), "{err}");
}

#[test]
fn session_frames_regression_inputs_do_not_panic() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fuzz_regressions/session_frames");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).expect("regression folder") {
        let data = std::fs::read(entry.expect("entry").path()).expect("read");
        session_frames::session_frames(&data);
        n += 1;
    }
    assert!(n > 0, "no regression inputs in {}", dir.display());
}

#[path = "../../fuzz/bodies/session_frames.rs"]
mod session_frames;

#[test]
fn a_scene_json_with_a_negative_box_or_an_unknown_type_is_refused() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/intersection.json");
    let text = std::fs::read_to_string(path).expect("example");
    let mut j: serde_json::Value = serde_json::from_str(&text).expect("json");
    j["ego_state"][10][6] = serde_json::json!(-1.0);
    let err = jam::Scene::from_json_str(&j.to_string()).unwrap_err();
    assert!(matches!(err, Error::Invalid(_)), "{err:?}");
    assert!(
        err.to_string().contains("ego_state: agent 0 step 10 width"),
        "{err}"
    );
    let mut j: serde_json::Value = serde_json::from_str(&text).expect("json");
    j["object_types"] = serde_json::json!([1, 9]);
    let err = jam::Scene::from_json_str(&j.to_string()).unwrap_err();
    assert!(matches!(err, Error::Category { .. }), "{err:?}");
    assert!(err.to_string().contains("object_types[1]"), "{err}");
}

#[test]
fn a_womd_valid_state_with_a_negative_box_is_invalid_naming_the_track() {
    use jam::sources::womd::proto;
    use prost::Message;
    let state = |valid, length| proto::ObjectState {
        center_x: 0.0,
        center_y: 0.0,
        center_z: 0.0,
        length,
        width: 2.0,
        height: 1.5,
        heading: 0.0,
        velocity_x: 0.0,
        velocity_y: 0.0,
        valid,
    };
    let scenario = |s: proto::ObjectState| proto::Scenario {
        scenario_id: "s".into(),
        timestamps_seconds: vec![],
        current_time_index: 0,
        tracks: vec![proto::Track {
            id: 42,
            object_type: 1,
            states: vec![state(false, -1.0), s],
        }],
        dynamic_map_states: vec![],
        map_features: vec![],
        sdc_track_index: 0,
        objects_of_interest: vec![],
        tracks_to_predict: vec![],
    };
    let bytes = scenario(state(true, -3.0)).encode_to_vec();
    let err = jam::sources::womd::decode_scenario(&bytes, "rec").unwrap_err();
    assert!(matches!(err, Error::Invalid(_)), "{err:?}");
    assert!(
        err.to_string().contains("track id 42 (index 0) step 1"),
        "{err}"
    );
    let bytes = scenario(state(true, 4.0)).encode_to_vec();
    assert!(jam::sources::womd::decode_scenario(&bytes, "rec").is_ok());
}

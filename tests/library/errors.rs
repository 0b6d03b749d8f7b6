//! Bad input gets a clear error naming what is wrong — never a panic, never a NaN.

use crate::common;

use candle_core::{DType, Device, Tensor};
use common::fixture;
use jam::model::Jam;
use jam::model::weights::Weights;
use jam::scene::{HISTORY, STATE_DIM};
use jam::{Error, Predictor, Scene, SceneArrays, SceneMeta};
use std::collections::HashMap;

/// A small valid scene: two moving vehicles, one lane each.
fn arrays() -> SceneArrays {
    let mut ego = vec![0.0; 11 * 9];
    let mut nb = vec![0.0; 33 * 11 * 9];
    for t in 0..11 {
        let dt = (t as f32 - 10.0) * 0.1;
        ego[t * 9..t * 9 + 9].copy_from_slice(&[5.0 * dt, 0.0, 0.0, 5.0, 0.0, 4.5, 2.0, 1.5, 1.0]);
        nb[t * 9..t * 9 + 9].copy_from_slice(&[
            10.0,
            5.0 + 3.0 * dt,
            1.57,
            0.0,
            3.0,
            4.5,
            2.0,
            1.5,
            1.0,
        ]);
    }
    let mut lanes = vec![0.0; 2 * 6 * 100 * 17];
    for a in 0..2 {
        for p in 0..100 {
            let row = &mut lanes[(a * 600 + p) * 17..(a * 600 + p + 1) * 17];
            row[0] = -5.0 + 0.5 * p as f32;
            row[1] = a as f32 * 3.0 + 0.1;
            row[9] = 11.0;
            row[10] = 2.0;
        }
    }
    SceneArrays {
        ego_state: ego,
        neighbors_state: nb,
        map_lanes: lanes,
        map_crosswalks: vec![0.0; 2 * 4 * 50 * 3],
    }
}

fn err(a: SceneArrays) -> Error {
    Scene::new(a, SceneMeta::default()).expect_err("invalid scene accepted")
}

#[test]
fn valid_scene_is_accepted() {
    Scene::new(arrays(), SceneMeta::default()).unwrap();
}

#[test]
fn wrong_shape_names_the_array() {
    let mut a = arrays();
    a.ego_state.pop();
    let e = err(a);
    assert!(
        matches!(&e, Error::Shape { what, expected, .. } if what == "ego_state" && expected == &vec![11, 9]),
        "{e}"
    );
    let mut a = arrays();
    a.map_lanes.extend([0.0; 17]);
    assert!(err(a).to_string().contains("map_lanes"));
}

#[test]
fn nan_and_infinity_are_rejected_with_their_index() {
    let mut a = arrays();
    a.neighbors_state[(2 * HISTORY + 3) * STATE_DIM + 4] = f32::NAN;
    let e = err(a);
    assert!(
        matches!(&e, Error::NonFinite { what, index, .. } if what == "neighbors_state" && index == &vec![2, 3, 4]),
        "{e}"
    );
    let mut a = arrays();
    a.map_crosswalks[7] = f32::INFINITY;
    assert!(err(a).to_string().contains("map_crosswalks"));
}

#[test]
fn type_codes_out_of_range_are_rejected() {
    let mut a = arrays();
    a.neighbors_state[5 * HISTORY * STATE_DIM + 10 * STATE_DIM + 8] = 4.0;
    let e = err(a);
    assert!(matches!(&e, Error::Category { limit: 4, .. }), "{e}");
    let mut a = arrays();
    a.ego_state[8] = -1.0;
    assert!(matches!(err(a), Error::Category { .. }));
}

#[test]
fn lane_categories_out_of_range_are_rejected() {
    for (col, limit) in [(10, 4), (11, 11), (12, 11), (13, 9), (14, 2), (15, 2)] {
        let mut a = arrays();
        a.map_lanes[3 * 17 + col] = limit as f32;
        let e = err(a);
        assert!(
            matches!(&e, Error::Category { limit: l, index, .. } if *l == limit && index[3] == col),
            "col {col}: {e}"
        );
    }
}

#[test]
fn padding_target_agents_are_rejected() {
    let mut a = arrays();
    a.ego_state[10 * 9..].fill(0.0);
    assert!(err(a).to_string().contains("target agent 0"));
    let mut a = arrays();
    a.neighbors_state[10 * 9..11 * 9].fill(0.0);
    assert!(err(a).to_string().contains("target agent 1"));
}

#[test]
fn bad_json_is_rejected() {
    assert!(matches!(Scene::from_json_str("{"), Err(Error::Json(_))));
    let mut j: serde_json::Value = serde_json::from_str(
        &Scene::new(arrays(), SceneMeta::default())
            .unwrap()
            .to_json()
            .unwrap(),
    )
    .unwrap();
    j["ego_state"][3] = serde_json::json!([1.0, 2.0]);
    let e = Scene::from_json_str(&j.to_string()).unwrap_err();
    assert!(e.to_string().contains("ego_state row 3"), "{e}");
}

#[test]
fn json_round_trip_keeps_the_scene() {
    let s = Scene::new(
        arrays(),
        SceneMeta {
            name: Some("x".into()),
            ..Default::default()
        },
    )
    .unwrap();
    let back = Scene::from_json_str(&s.to_json().unwrap()).unwrap();
    assert_eq!(s, back);
}

fn golden_weights() -> Option<HashMap<String, Tensor>> {
    let path = fixture("golden/jam_paper.safetensors")?;
    Some(candle_core::safetensors::load(path, &Device::Cpu).unwrap())
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn missing_weight_is_named() {
    let Some(mut w) = golden_weights() else {
        return;
    };
    w.remove("decoder.initial_stage.keypoint_encoder.pre_mlp.2.bias");
    let e = Jam::new(Weights::from_tensors(w, DType::F32, &Device::Cpu).unwrap())
        .err()
        .expect("missing weight accepted");
    assert!(
        matches!(&e, Error::MissingWeight { name } if name == "decoder.initial_stage.keypoint_encoder.pre_mlp.2.bias"),
        "{e}"
    );
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn misshapen_weight_is_named_with_both_shapes() {
    let Some(mut w) = golden_weights() else {
        return;
    };
    w.insert(
        "encoder.lane_encoder.self_line.weight".into(),
        Tensor::zeros((128, 4), DType::F32, &Device::Cpu).unwrap(),
    );
    let e = Jam::new(Weights::from_tensors(w, DType::F32, &Device::Cpu).unwrap())
        .err()
        .expect("misshapen weight accepted");
    match &e {
        Error::WeightShape {
            name,
            expected,
            found,
        } => {
            assert_eq!(name, "encoder.lane_encoder.self_line.weight");
            assert_eq!(expected, &vec![128, 3]);
            assert_eq!(found, &vec![128, 4]);
        }
        other => panic!("unexpected error {other}"),
    }
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn inconsistent_config_is_rejected() {
    let Some(mut w) = golden_weights() else {
        return;
    };
    w.insert(
        "decoder.initial_stage.decoder.gaussian.3.weight".into(),
        Tensor::zeros((200, 512), DType::F32, &Device::Cpu).unwrap(),
    );
    let e = Jam::new(Weights::from_tensors(w, DType::F32, &Device::Cpu).unwrap())
        .err()
        .expect("accepted");
    assert!(matches!(e, Error::Config(_)), "{e}");
}

#[test]
fn truncated_and_foreign_weight_files_are_rejected() {
    let dir = tempfile::tempdir().unwrap();
    let default = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/weights/jam_paper_f16.safetensors"
    );
    let bytes = std::fs::read(default).unwrap();
    let truncated = dir.path().join("truncated.safetensors");
    std::fs::write(&truncated, &bytes[..bytes.len() / 2]).unwrap();
    let e = Predictor::from_safetensors(&truncated, &Device::Cpu)
        .err()
        .expect("truncated accepted");
    assert!(
        matches!(&e, Error::Format { path, .. } if path == &truncated),
        "{e}"
    );
    let foreign = dir.path().join("foreign.safetensors");
    std::fs::write(&foreign, b"this is not a weight file").unwrap();
    assert!(matches!(
        Predictor::from_safetensors(&foreign, &Device::Cpu),
        Err(Error::Format { .. })
    ));
    let pth = dir.path().join("foreign.pth");
    std::fs::write(&pth, b"not a zip either").unwrap();
    assert!(matches!(
        Predictor::from_checkpoint(&pth, &Device::Cpu),
        Err(Error::Format { .. })
    ));
    let missing = dir.path().join("missing.safetensors");
    assert!(matches!(
        Predictor::from_safetensors(&missing, &Device::Cpu),
        Err(Error::Io { .. })
    ));
}

#[test]
fn empty_batch_is_an_error() {
    let default = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/weights/jam_paper_f16.safetensors"
    );
    let predictor = Predictor::from_safetensors(default, &Device::Cpu).unwrap();
    assert!(matches!(
        predictor.predict_batch(&[]),
        Err(Error::Invalid(_))
    ));
}

/// The cases the C API's and the Python package's tests feed their front ends too
/// (`tests/data/error_cases.json`): the Rust library reports each with the kind named there.
#[test]
fn the_shared_bad_inputs_have_their_kinds() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join("tests/data/error_cases.json")).unwrap();
    let cases: serde_json::Value = serde_json::from_str(&text).unwrap();
    let kind_of = |name: &str| {
        jam::ErrorKind::ALL
            .into_iter()
            .find(|k| k.name() == name)
            .unwrap_or_else(|| panic!("unknown kind {name}"))
    };
    let predictor =
        Predictor::load(root.join("weights/jam_paper_f16.safetensors"), &Device::Cpu).unwrap();
    let mut checked = 0;
    for (group, load) in [("weights", true), ("pairs", false)] {
        for case in cases[group].as_array().unwrap() {
            let path = root.join(case["path"].as_str().unwrap());
            let want = kind_of(case["kind"].as_str().unwrap());
            let err = if load {
                Predictor::load(&path, &Device::Cpu).err()
            } else {
                Scene::from_npz(&path)
                    .and_then(|scene| predictor.predict(&scene))
                    .err()
            };
            let err = err.unwrap_or_else(|| panic!("{}: no error", path.display()));
            assert_eq!(err.kind(), want, "{}: {err}", path.display());
            checked += 1;
        }
    }
    assert_eq!(checked, 11);
}

//! The public pipeline (`Scene` → `Predictor` → `JointModes`) against the reference, weight
//! loading routes, and the frames of `JointModes`.

use crate::common;

use candle_core::{DType, Device, IndexOp, Tensor};
use common::{fixture, load_tensors, max_abs_diff};
use jam::{Predictor, Scene, SceneArrays, SceneMeta};
use std::collections::HashMap;

fn flat(t: &Tensor) -> Vec<f32> {
    t.flatten_all().unwrap().to_vec1::<f32>().unwrap()
}

fn scenes(g: &HashMap<String, Tensor>) -> Vec<Scene> {
    let b = g["ego_state"].dim(0).unwrap();
    (0..b)
        .map(|i| {
            let arrays = SceneArrays {
                ego_state: flat(&g["ego_state"].i(i).unwrap()),
                neighbors_state: flat(&g["neighbors_state"].i(i).unwrap()),
                map_lanes: flat(&g["map_lanes"].i(i).unwrap()),
                map_crosswalks: flat(&g["map_crosswalks"].i(i).unwrap()),
            };
            Scene::new(arrays, SceneMeta::default()).expect("golden inputs are valid scenes")
        })
        .collect()
}

fn max_diff(a: &[f32], b: &[f32]) -> f32 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f32::max)
}

/// Raw outputs and scene-level probabilities of `predict_batch` and `predict` against the
/// reference (1e-4 on tensors, 1e-5 on probabilities, as issue #2 names them).
fn check_predictor(predictor: &Predictor, file: &str) {
    let Some(path) = fixture(file) else { return };
    let g = load_tensors(&path);
    let scenes = scenes(&g);
    let batch = predictor.predict_batch(&scenes).expect("predict_batch");
    for (i, scene) in scenes.iter().enumerate() {
        let single = predictor.predict(scene).expect("predict");
        for (what, modes) in [("batch", &batch[i]), ("single", &single)] {
            let r = &modes.raw;
            let cases = [
                (
                    "marginal_interactions",
                    &r.marginal_interactions,
                    "out.marginal_interactions",
                ),
                ("marginal_scores", &r.marginal_scores, "out.marginal_scores"),
                (
                    "joint_interactions",
                    &r.joint_interactions,
                    "out.joint_interactions",
                ),
                ("joint_scores", &r.joint_scores, "out.joint_scores"),
            ];
            for (name, ours, key) in cases {
                let d = max_diff(ours, &flat(&g[key].i(i).unwrap()));
                assert!(
                    d <= 1e-4,
                    "{file} sample {i} ({what}): {name} differs by {d:e}"
                );
            }
            let probs = modes.probabilities_in_network_order();
            let d = max_diff(&probs, &flat(&g["out.joint_probs"].i(i).unwrap()));
            assert!(
                d <= 1e-5,
                "{file} sample {i} ({what}): joint_probs differ by {d:e}"
            );
            // Modes come most probable first.
            assert!(
                modes
                    .modes
                    .windows(2)
                    .all(|w| w[0].probability >= w[1].probability)
            );
            // The trajectory means are the raw tensor's channels 0 and 1.
            let best = &modes.modes[0];
            let k = r.joint_modes;
            let t = r.future_len;
            let off = best.index * t * 4;
            assert_eq!(best.agents[0].scene[0].x, r.joint_interactions[off]);
            let off1 = (k + best.index) * t * 4 + (t - 1) * 4 + 1;
            assert_eq!(best.agents[1].scene[t - 1].y, r.joint_interactions[off1]);
        }
    }
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn golden_predictor_synthetic() {
    let Some(w) = fixture("golden/jam_paper.safetensors") else {
        return;
    };
    let predictor = Predictor::from_safetensors(&w, &Device::Cpu).unwrap();
    check_predictor(&predictor, "golden/synthetic.safetensors");
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn golden_predictor_womd() {
    let Some(w) = fixture("golden/jam_paper.safetensors") else {
        return;
    };
    let predictor = Predictor::from_safetensors(&w, &Device::Cpu).unwrap();
    check_predictor(&predictor, "golden/womd_ee519cf571686d19.safetensors");
}

/// Weights read from memory predict as the reference does; unreadable bytes name the buffer.
#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn golden_predictor_from_buffer() {
    let Some(w) = fixture("golden/jam_paper.safetensors") else {
        return;
    };
    let bytes = std::fs::read(&w).unwrap();
    let predictor = Predictor::from_safetensors_buffer(&bytes, &Device::Cpu).unwrap();
    check_predictor(&predictor, "golden/womd_ee519cf571686d19.safetensors");
    match Predictor::from_safetensors_buffer(b"not safetensors", &Device::Cpu) {
        Ok(_) => panic!("garbage bytes loaded as weights"),
        Err(e) => assert!(e.to_string().contains("<memory buffer>"), "{e}"),
    }
}

/// The reference training checkpoint loads and computes exactly what the safetensors file does.
#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn golden_checkpoint_matches_safetensors() {
    let (Some(st), Some(ckpt), Some(g)) = (
        fixture("golden/jam_paper.safetensors"),
        fixture("golden/jam_paper_ckpt.pth"),
        fixture("golden/womd_ee519cf571686d19.safetensors"),
    ) else {
        return;
    };
    let a = Predictor::from_safetensors(&st, &Device::Cpu).unwrap();
    let b = Predictor::from_checkpoint(&ckpt, &Device::Cpu).unwrap();
    assert_eq!(a.config(), b.config());
    assert_eq!(a.config().encoder_layers, 6);
    assert_eq!(a.config().marginal_modes, 64);
    assert_eq!(a.config().joint_modes, 6);
    assert_eq!(a.config().future_len, 80);
    let scenes = scenes(&load_tensors(&g));
    let ra = a.predict_batch(&scenes[..2]).unwrap();
    let rb = b.predict_batch(&scenes[..2]).unwrap();
    for (x, y) in ra.iter().zip(&rb) {
        assert_eq!(x.raw, y.raw);
    }
    check_predictor(&b, "golden/womd_ee519cf571686d19.safetensors");
}

/// `export_safetensors` (what `jam export-weights` runs) writes a file that loads back to the
/// same outputs, with the configuration in its metadata.
#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn golden_exported_weights_match() {
    let (Some(ckpt), Some(g)) = (
        fixture("golden/jam_paper_ckpt.pth"),
        fixture("golden/womd_ee519cf571686d19.safetensors"),
    ) else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("exported.safetensors");
    let jam = jam::model::Jam::from_checkpoint(&ckpt, &Device::Cpu, DType::F32).unwrap();
    jam.export_safetensors(&out, DType::F32).unwrap();
    let bytes = std::fs::read(&out).unwrap();
    let (_, header) = safetensors::SafeTensors::read_metadata(&bytes).unwrap();
    let meta = header.metadata().as_ref().expect("metadata");
    let cfg: jam::JamConfig = serde_json::from_str(&meta["jam_config"]).unwrap();
    assert_eq!(&cfg, jam.config());
    let predictor = Predictor::from_safetensors(&out, &Device::Cpu).unwrap();
    check_predictor(&predictor, "golden/womd_ee519cf571686d19.safetensors");
    let _ = g;
}

/// The shipped default weights are the golden weights rounded to f16, and they predict.
#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn default_weights_are_golden_in_f16() {
    let default = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/weights/jam_paper_f16.safetensors"
    );
    let ours = candle_core::safetensors::load(default, &Device::Cpu).unwrap();
    assert_eq!(ours.len(), 223);
    if let Some(golden) = fixture("golden/jam_paper.safetensors") {
        let golden = load_tensors(&golden);
        for (name, g) in &golden {
            let o = &ours[name];
            if g.dtype() == DType::F32 {
                assert_eq!(o.dtype(), DType::F16, "{name}");
                let rounded = g.to_dtype(DType::F16).unwrap();
                assert_eq!(max_abs_diff(o, &rounded), 0.0, "{name}");
            } else {
                assert_eq!(
                    flat(&o.to_dtype(DType::F32).unwrap()),
                    flat(&g.to_dtype(DType::F32).unwrap())
                );
            }
        }
    }
    let predictor = Predictor::from_safetensors(default, &Device::Cpu).unwrap();
    let scene = Scene::from_json(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/intersection.json"
    ))
    .unwrap();
    let modes = predictor.predict(&scene).unwrap();
    let total: f32 = modes.modes.iter().map(|m| m.probability).sum();
    assert!((total - 1.0).abs() < 1e-5);
}

/// Global-frame trajectories: the scene point rotated by the pose heading and moved to the
/// pose position (worked by hand: pose (10, 20, π/2) takes scene (1, 0) to (10, 21) and
/// scene (0, 1) to (9, 20)).
#[test]
fn global_frame_follows_the_pose() {
    let pose = jam::Pose {
        x: 10.0,
        y: 20.0,
        heading: std::f64::consts::FRAC_PI_2,
    };
    let (x, y) = pose.to_global(1.0, 0.0);
    assert!((x - 10.0).abs() < 1e-12 && (y - 21.0).abs() < 1e-12);
    let (x, y) = pose.to_global(0.0, 1.0);
    assert!((x - 9.0).abs() < 1e-12 && (y - 20.0).abs() < 1e-12);
    let (x, y) = pose.to_scene(9.0, 20.0);
    assert!((x - 0.0).abs() < 1e-12 && (y - 1.0).abs() < 1e-12);

    let default = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/weights/jam_paper_f16.safetensors"
    );
    let predictor = Predictor::from_safetensors(default, &Device::Cpu).unwrap();
    let mut scene = Scene::from_json(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/intersection.json"
    ))
    .unwrap();
    scene.meta.pose = Some(pose);
    let modes = predictor.predict(&scene).unwrap();
    for mode in &modes.modes {
        for agent in &mode.agents {
            let global = agent.global.as_ref().expect("pose known → global frame");
            for (s, g) in agent.scene.iter().zip(global) {
                // R(π/2)·(x, y) = (−y, x).
                assert!(
                    (g.x - (10.0 - s.y)).abs() < 1e-4,
                    "{} vs {}",
                    g.x,
                    10.0 - s.y
                );
                assert!((g.y - (20.0 + s.x)).abs() < 1e-4);
                assert_eq!(g.std_x, s.std_x);
                assert_eq!(g.speed, s.speed);
            }
        }
    }
}

/// Computing in f64 (weights converted on load) also reproduces the reference at the same
/// tolerances: the float32 reference is within its own float32-vs-float64 spread of exact.
#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn golden_predictor_f64() {
    let Some(w) = fixture("golden/jam_paper.safetensors") else {
        return;
    };
    let predictor = Predictor::from_safetensors_in(&w, &Device::Cpu, DType::F64).unwrap();
    assert_eq!(predictor.model().dtype(), DType::F64);
    check_predictor(&predictor, "golden/womd_ee519cf571686d19.safetensors");
}

/// `Predictor::load` tells the format by the first bytes, not the name: safetensors named
/// `.pth`, a checkpoint named `.safetensors` (a checkpoint without JAM's weights: parsed as a
/// checkpoint, it fails on the missing weight, not on the format), bytes in memory, and
/// garbage refused as neither format.
#[test]
fn load_sniffs_the_format() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let shipped = root.join("weights/jam_paper_f16.safetensors");
    let dir = tempfile::tempdir().unwrap();
    let renamed = dir.path().join("weights.pth");
    std::fs::copy(&shipped, &renamed).unwrap();
    let by_path = Predictor::load(&shipped, &Device::Cpu).unwrap();
    let by_renamed = Predictor::load(&renamed, &Device::Cpu).unwrap();
    let bytes = std::fs::read(&shipped).unwrap();
    let by_bytes = Predictor::load(&bytes, jam::PredictorOptions::default()).unwrap();
    assert_eq!(by_path.config(), by_renamed.config());
    assert_eq!(by_path.config(), by_bytes.config());

    let checkpoint = dir.path().join("tiny.safetensors");
    std::fs::copy(root.join("tests/formats_support/tiny.pth"), &checkpoint).unwrap();
    let e = Predictor::load(&checkpoint, &Device::Cpu)
        .err()
        .expect("not a JAM model");
    assert_eq!(e.kind(), jam::ErrorKind::Weights, "{e}");

    for garbage in [&b"not weights at all"[..], b"", b"PK"] {
        let e = Predictor::load(garbage, &Device::Cpu)
            .err()
            .expect("garbage accepted");
        assert_eq!(e.kind(), jam::ErrorKind::Format, "{e}");
        assert!(e.to_string().contains("<memory buffer>"), "{e}");
    }
    let e = Predictor::load(&b"not weights at all"[..], &Device::Cpu)
        .err()
        .unwrap();
    assert!(e.to_string().contains("neither a safetensors file"), "{e}");
}

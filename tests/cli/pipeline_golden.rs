//! The whole path — WOMD TFRecord → scene builder → network — against the reference model's
//! golden outputs for the same scenario, and `jam predict`'s files.

use crate::common;

use candle_core::{Device, IndexOp, Tensor};
use common::{fixture, load_tensors};
use jam::Predictor;
use jam::scene::PairMode;
use jam::scene::scenario_pairs;
use jam::sinks::predictions::PredictionFile;
use std::collections::HashMap;
use std::process::Command;

fn flat(t: &Tensor) -> Vec<f32> {
    t.flatten_all().unwrap().to_vec1::<f32>().unwrap()
}

fn max_diff(a: &[f32], b: &[f32]) -> f32 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f32::max)
}

const OUTPUTS: [&str; 4] = [
    "marginal_interactions",
    "marginal_scores",
    "joint_interactions",
    "joint_scores",
];

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn golden_tfrecord_to_predictions() {
    let (Some(tf), Some(w), Some(g)) = (
        fixture("womd/womd_scenario_input.tfrecord"),
        fixture("golden/jam_paper.safetensors"),
        fixture("golden/womd_ee519cf571686d19.safetensors"),
    ) else {
        return;
    };
    let input = jam::sources::womd::read_scenarios(&tf)
        .unwrap()
        .next()
        .unwrap()
        .unwrap();
    let pairs = scenario_pairs(&input, PairMode::Training).unwrap();
    let names: Vec<String> = pairs.iter().map(|p| p.name.clone()).collect();
    assert_eq!(names, common::golden_pairs(&g), "pair list");
    let scenes: Vec<_> = pairs.into_iter().map(|p| p.scene.unwrap()).collect();
    let predictor = Predictor::from_safetensors(&w, &Device::Cpu).unwrap();
    let modes = predictor.predict_batch(&scenes).unwrap();
    let g = load_tensors(&g);
    for (i, m) in modes.iter().enumerate() {
        let ours: HashMap<&str, &Vec<f32>> = OUTPUTS
            .iter()
            .copied()
            .zip([
                &m.raw.marginal_interactions,
                &m.raw.marginal_scores,
                &m.raw.joint_interactions,
                &m.raw.joint_scores,
            ])
            .collect();
        for name in OUTPUTS {
            let d = max_diff(ours[name], &flat(&g[&format!("out.{name}")].i(i).unwrap()));
            println!("pair {i} {name}: {d:.3e}");
            assert!(d <= 1e-4, "pair {} {name}: {d:e}", names[i]);
        }
        let d = max_diff(
            &m.probabilities_in_network_order(),
            &flat(&g["out.joint_probs"].i(i).unwrap()),
        );
        assert!(d <= 1e-5, "pair {} joint_probs: {d:e}", names[i]);
        // The scenario's pose is agent 0's raw global state, so global outputs exist.
        assert!(m.pose.is_some());
    }
}

fn jam_bin() -> &'static str {
    env!("CARGO_BIN_EXE_jam")
}

/// `jam predict --npz` keeps argument order in `--raw-out`, names the pairs in its metadata,
/// and its tensors are the reference's outputs.
#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn golden_predict_cli_npz_raw_out() {
    let (Some(w), Some(g), Some(dir)) = (
        fixture("golden/jam_paper.safetensors"),
        fixture("golden/womd_ee519cf571686d19.safetensors"),
        fixture("womd/reference"),
    ) else {
        return;
    };
    let order = common::golden_pairs(&g);
    // Reverse order on the command line.
    let files: Vec<_> = order
        .iter()
        .rev()
        .map(|n| dir.join(format!("{n}.npz")))
        .collect();
    let tmp = tempfile::tempdir().unwrap();
    let raw = tmp.path().join("raw.safetensors");
    let out = tmp.path().join("preds.json");
    let status = Command::new(jam_bin())
        .arg("predict")
        .arg("--weights")
        .arg(&w)
        .arg("--out")
        .arg(&out)
        .arg("--raw-out")
        .arg(&raw)
        .arg("--npz")
        .args(&files)
        .status()
        .unwrap();
    assert!(status.success());
    let bytes = std::fs::read(&raw).unwrap();
    let (_, header) = safetensors::SafeTensors::read_metadata(&bytes).unwrap();
    let pairs: Vec<String> =
        serde_json::from_str(&header.metadata().as_ref().unwrap()["pairs"]).unwrap();
    let reversed: Vec<String> = order.iter().rev().cloned().collect();
    assert_eq!(pairs, reversed);
    let ours = load_tensors(&raw);
    let g = load_tensors(&g);
    let n = order.len();
    for name in OUTPUTS {
        for i in 0..n {
            let d = max_diff(
                &flat(&ours[name].i(n - 1 - i).unwrap()),
                &flat(&g[&format!("out.{name}")].i(i).unwrap()),
            );
            assert!(d <= 1e-4, "{name} row {}: {d:e}", n - 1 - i);
        }
    }
    let file: PredictionFile =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(file.predictions.len(), n);
    assert!(file.errors.is_empty());
    let p = &file.predictions[0];
    assert_eq!(p.frame, "global");
    assert_eq!(p.modes.len(), 6);
    assert_eq!(p.modes[0].agents[0].x.len(), 80);
}

/// `jam predict --scenario` predicts the pairs `jam preprocess` writes, sorted by name, and a
/// scenario the reference cannot handle in test mode gives a clear error.
#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn golden_predict_cli_scenario() {
    let (Some(tf), Some(w), Some(g)) = (
        fixture("womd/womd_scenario_input.tfrecord"),
        fixture("golden/jam_paper.safetensors"),
        fixture("golden/womd_ee519cf571686d19.safetensors"),
    ) else {
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let raw = tmp.path().join("raw.safetensors");
    let status = Command::new(jam_bin())
        .arg("predict")
        .arg("--scenario")
        .arg(&tf)
        .arg("--weights")
        .arg(&w)
        .arg("--out")
        .arg(tmp.path().join("p.json"))
        .arg("--raw-out")
        .arg(&raw)
        .status()
        .unwrap();
    assert!(status.success());
    let bytes = std::fs::read(&raw).unwrap();
    let (_, header) = safetensors::SafeTensors::read_metadata(&bytes).unwrap();
    let pairs: Vec<String> =
        serde_json::from_str(&header.metadata().as_ref().unwrap()["pairs"]).unwrap();
    assert_eq!(pairs, common::golden_pairs(&g));
    let ours = load_tensors(&raw);
    let g = load_tensors(&g);
    for name in OUTPUTS {
        let d = max_diff(&flat(&ours[name]), &flat(&g[&format!("out.{name}")]));
        assert!(d <= 1e-4, "{name}: {d:e}");
    }
    // Test mode: the one interactive pair.
    let out = tmp.path().join("test.json");
    let status = Command::new(jam_bin())
        .arg("predict")
        .arg("--scenario")
        .arg(&tf)
        .arg("--weights")
        .arg(&w)
        .arg("--test-mode")
        .arg("--out")
        .arg(&out)
        .status()
        .unwrap();
    assert!(status.success());
    let file: PredictionFile =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let names: Vec<&str> = file.predictions.iter().map(|p| p.pair.as_str()).collect();
    assert_eq!(names, ["ee519cf571686d19_234_18_interest"]);
    if let Some(other) = fixture("womd/motion_data_one_scenario.tfrecord") {
        let output = Command::new(jam_bin())
            .arg("predict")
            .arg("--scenario")
            .arg(&other)
            .arg("--weights")
            .arg(&w)
            .arg("--test-mode")
            .output()
            .unwrap();
        assert!(!output.status.success());
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(stderr.contains("test mode"), "{stderr}");
    }
}

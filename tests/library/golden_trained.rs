//! Golden tests of the shipped trained weights (`weights/jam_sumo_f16.safetensors`) against the
//! reference PyTorch model's outputs for them on held-out SUMO pairs
//! (`tests/data/sumo_trained.safetensors`, written by `training/golden.py`), and the pairs'
//! metrics: the reference's joint minADE and minFDE at 8 s (in the file's metadata, by the
//! definitions in that script) must be kept within 1 %.

use crate::common;

use candle_core::{DType, Device, Tensor};
use common::{load_tensors, max_abs_diff};
use jam::model::{Inputs, Jam, Kernels};
use std::collections::HashMap;
use std::path::PathBuf;

/// The golden tests' tolerances: outputs 1e-4 absolute, joint probabilities 1e-5.
const TOL: f32 = 1e-4;
const TOL_PROBS: f32 = 1e-5;

fn repo_file(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(rel)
}

fn golden() -> (HashMap<String, Tensor>, HashMap<String, String>) {
    let path = repo_file("tests/data/sumo_trained.safetensors");
    let bytes = std::fs::read(&path).unwrap();
    let (_, header) = safetensors::SafeTensors::read_metadata(&bytes).unwrap();
    let meta = header.metadata().clone().expect("metadata");
    (load_tensors(&path), meta)
}

fn run(
    kernels: Kernels,
) -> (
    HashMap<String, Tensor>,
    HashMap<String, String>,
    jam::model::Outputs,
) {
    let (g, meta) = golden();
    let jam = Jam::from_safetensors_with(
        &repo_file("weights/jam_sumo_f16.safetensors"),
        &Device::Cpu,
        DType::F32,
        kernels,
    )
    .expect("trained weights load");
    let inputs = Inputs {
        ego_state: g["ego_state"].clone(),
        neighbors_state: g["neighbors_state"].clone(),
        map_lanes: g["map_lanes"].clone(),
        map_crosswalks: g["map_crosswalks"].clone(),
    };
    let out = jam.infer(&inputs).expect("infer");
    (g, meta, out)
}

fn outputs_match(kernels: Kernels) {
    let (g, _, out) = run(kernels);
    let probs = candle_nn::ops::softmax_last_dim(&out.joint_scores().sum(1).unwrap()).unwrap();
    let checks = [
        (
            "out.joint_interactions",
            out.joint_interactions().clone(),
            TOL,
        ),
        ("out.joint_scores", out.joint_scores().clone(), TOL),
        ("out.marginal_scores", out.marginal_scores().clone(), TOL),
        ("out.joint_probs", probs, TOL_PROBS),
    ];
    let mut failures = Vec::new();
    for (name, ours, tol) in checks {
        let diff = max_abs_diff(&ours, &g[name]);
        println!("{kernels:?} {name:24} max |diff| = {diff:.3e} (tol {tol:.0e})");
        if diff.is_nan() || diff > tol {
            failures.push(format!("{name}: {diff:e} > {tol:e}"));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn golden_trained_outputs() {
    outputs_match(Kernels::Auto);
}

#[test]
fn golden_trained_outputs_candle_only() {
    outputs_match(Kernels::CandleOnly);
}

/// Joint minADE and minFDE at 8 s of the pairs, by `training/golden.py`'s definitions, from
/// jam's outputs, within 1 % of the reference's.
#[test]
fn golden_trained_metrics_are_kept() {
    let (g, meta, out) = run(Kernels::Auto);
    let flat = |t: &Tensor| t.flatten_all().unwrap().to_vec1::<f32>().unwrap();
    let (traj, gt) = (flat(out.joint_interactions()), flat(&g["ground_truth"]));
    let (rows, modes, steps) = match out.joint_interactions().dims() {
        [b, 2, m, t, 4] => (*b, *m, *t),
        other => panic!("joint_interactions {other:?}"),
    };
    // joint_interactions [B, 2, M, T, 4], ground truth [B, 2, T, 5]
    let at = |b: usize, a: usize, m: usize, t: usize| {
        &traj[(((b * 2 + a) * modes + m) * steps + t) * 4..][..2]
    };
    let truth = |b: usize, a: usize, t: usize| &gt[((b * 2 + a) * steps + t) * 5..][..2];
    let (mut ade_sum, mut fde_sum, mut fde_pairs) = (0.0f64, 0.0f64, 0usize);
    for b in 0..rows {
        let valid = |a: usize, t: usize| truth(b, a, t)[0] + truth(b, a, t)[1] != 0.0;
        // the mean over the agents with ground truth at step t of the mode's distance
        let error = |m: usize, t: usize| -> Option<f64> {
            let d: Vec<f64> = (0..2)
                .filter(|&a| valid(a, t))
                .map(|a| {
                    let (p, q) = (at(b, a, m, t), truth(b, a, t));
                    f64::from(p[0] - q[0]).hypot(f64::from(p[1] - q[1]))
                })
                .collect();
            (!d.is_empty()).then(|| d.iter().sum::<f64>() / d.len() as f64)
        };
        let ade = (0..modes)
            .map(|m| {
                let e: Vec<f64> = (0..steps).filter_map(|t| error(m, t)).collect();
                e.iter().sum::<f64>() / e.len().max(1) as f64
            })
            .fold(f64::INFINITY, f64::min);
        ade_sum += ade;
        if valid(0, steps - 1) && valid(1, steps - 1) {
            let fde = (0..modes)
                .filter_map(|m| error(m, steps - 1))
                .fold(f64::INFINITY, f64::min);
            fde_sum += fde;
            fde_pairs += 1;
        }
    }
    let min_ade = ade_sum / rows as f64;
    let min_fde = fde_sum / fde_pairs as f64;
    let expected_ade: f64 = meta["min_ade"].parse().unwrap();
    let expected_fde: f64 = meta["min_fde_8s"].parse().unwrap();
    println!(
        "minADE {min_ade:.4} (reference {expected_ade:.4}), minFDE@8s {min_fde:.4} (reference {expected_fde:.4}) over {fde_pairs} pairs"
    );
    assert_eq!(fde_pairs.to_string(), meta["pairs_with_final_step"]);
    assert!(
        (min_ade - expected_ade).abs() <= 0.01 * expected_ade,
        "minADE {min_ade} vs {expected_ade}"
    );
    assert!(
        (min_fde - expected_fde).abs() <= 0.01 * expected_fde,
        "minFDE {min_fde} vs {expected_fde}"
    );
}

/// The file describes the shipped trained weights, and they are not the untrained test ones.
#[test]
fn golden_trained_file_describes_the_trained_weights() {
    let (_, meta) = golden();
    assert!(
        meta["weights"].contains("jam_sumo_f16.safetensors"),
        "{:?}",
        meta["weights"]
    );
}

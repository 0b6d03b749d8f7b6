//! Golden tests of the shipped trained weights (`weights/jam_sumo_f16.safetensors`) against the
//! reference PyTorch model's outputs for them on held-out SUMO pairs
//! (`tests/data/sumo_trained.safetensors`, written by `training/golden.py`), and the pairs'
//! metrics: the reference's joint minADE and minFDE at 8 s (in the file's metadata, by the
//! definitions in that script) must be kept within 1 %.

use crate::common;

use candle_core::{DType, Device, Tensor};
use common::{load_tensors, max_abs_diff};
use jam::Precision;
use jam::model::weights::Weights;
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
    let out = jam.infer(&golden_inputs(&g)).expect("infer");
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

/// Joint minADE and minFDE at 8 s (by `training/golden.py`'s definitions) of `out` against
/// the golden file's ground truth, and the number of pairs with a final step.
fn min_ade_fde(g: &HashMap<String, Tensor>, out: &jam::model::Outputs) -> (f64, f64, usize) {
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
    (ade_sum / rows as f64, fde_sum / fde_pairs as f64, fde_pairs)
}

/// The reference's minADE and minFDE at 8 s on the pairs, from the file's metadata.
fn reference_metrics(meta: &HashMap<String, String>) -> (f64, f64) {
    (
        meta["min_ade"].parse().unwrap(),
        meta["min_fde_8s"].parse().unwrap(),
    )
}

/// Joint minADE and minFDE at 8 s of the pairs, by `training/golden.py`'s definitions, from
/// jam's outputs, within 1 % of the reference's.
#[test]
fn golden_trained_metrics_are_kept() {
    let (g, meta, out) = run(Kernels::Auto);
    let (min_ade, min_fde, fde_pairs) = min_ade_fde(&g, &out);
    let (expected_ade, expected_fde) = reference_metrics(&meta);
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

/// The trained model with its dense layers in `precision` (under `Kernels::Required`).
fn trained_in(precision: Precision) -> Jam {
    let weights = Weights::from_safetensors(
        &repo_file("weights/jam_sumo_f16.safetensors"),
        DType::F32,
        &Device::Cpu,
    )
    .unwrap()
    .with_kernels(Kernels::Required)
    .with_precision(precision)
    .unwrap();
    Jam::new(weights).unwrap()
}

fn golden_inputs(g: &HashMap<String, Tensor>) -> Inputs {
    Inputs {
        ego_state: g["ego_state"].clone(),
        neighbors_state: g["neighbors_state"].clone(),
        map_lanes: g["map_lanes"].clone(),
        map_crosswalks: g["map_crosswalks"].clone(),
    }
}

/// int8 and bf16 on the held-out pairs, by the bars a reduced precision must meet: minADE
/// and minFDE at 8 s within 2 % of the reference's (f32), the same top mode as the f32 path
/// with each agent's endpoint within 0.3 m of f32's, and the joint modes in the same order.
///
/// The order bar is a share over a population (≥ 95 % of the pairs of the held-out test
/// networks; `jam eval --compare-to f32` measures it there). On these 12 pairs one reordered
/// pair is 8 %: a path that keeps the order in 95 % of pairs shows at least 10 of 12 with
/// probability 0.98 (binomial), and one whose scores are noise shows about none, so the test
/// asks for 10.
#[test]
fn reduced_precisions_keep_the_trained_accuracy() {
    let (g, meta) = golden();
    let (expected_ade, expected_fde) = reference_metrics(&meta);
    let inputs = golden_inputs(&g);
    let exact = trained_in(Precision::F32).infer(&inputs).unwrap();
    let ranking = |out: &jam::model::Outputs| -> Vec<Vec<usize>> {
        let probs = out.joint_scores().sum(1).unwrap().to_vec2::<f32>().unwrap();
        probs
            .iter()
            .map(|p| {
                let mut order: Vec<usize> = (0..p.len()).collect();
                order.sort_by(|&a, &b| p[b].total_cmp(&p[a]));
                order
            })
            .collect()
    };
    for precision in [Precision::Int8, Precision::Bf16] {
        if let Some(why) = precision.unsupported() {
            eprintln!(
                "SKIPPED: {precision} on the trained weights needs what this CPU lacks: {why}"
            );
            continue;
        }
        let out = trained_in(precision).infer(&inputs).unwrap();
        let (ade, fde, _) = min_ade_fde(&g, &out);
        println!(
            "{precision}: minADE {ade:.4} (reference {expected_ade:.4}), minFDE@8s {fde:.4} (reference {expected_fde:.4})"
        );
        assert!(
            (ade - expected_ade).abs() <= 0.02 * expected_ade,
            "{precision} minADE {ade}"
        );
        assert!(
            (fde - expected_fde).abs() <= 0.02 * expected_fde,
            "{precision} minFDE {fde}"
        );
        let (ours, theirs) = (ranking(&out), ranking(&exact));
        let same = ours.iter().zip(&theirs).filter(|(a, b)| a == b).count();
        println!(
            "{precision}: same ranking in {same} of {} pairs",
            ours.len()
        );
        assert!(
            same >= 10,
            "{precision}: the same order in {same} of {}",
            ours.len()
        );
        let same_top = ours
            .iter()
            .zip(&theirs)
            .filter(|(a, b)| a[0] == b[0])
            .count();
        assert_eq!(same_top, ours.len(), "{precision}: another top mode");
        // joint_interactions [B, 2, M, T, 4]: the last step's (x, y) of agent a in mode m
        let end = |o: &jam::model::Outputs, b: usize, a: usize, m: usize| -> (f32, f32) {
            let t = o
                .joint_interactions()
                .get(b)
                .unwrap()
                .get(a)
                .unwrap()
                .get(m)
                .unwrap();
            let last = t
                .get(t.dim(0).unwrap() - 1)
                .unwrap()
                .to_vec1::<f32>()
                .unwrap();
            (last[0], last[1])
        };
        let mut worst = 0f64;
        for (b, order) in theirs.iter().enumerate() {
            for a in 0..2 {
                let (p, q) = (end(&out, b, a, ours[b][0]), end(&exact, b, a, order[0]));
                worst = worst.max(f64::from(p.0 - q.0).hypot(f64::from(p.1 - q.1)));
            }
        }
        println!("{precision}: worst top-mode endpoint distance {worst:.4} m");
        assert!(
            worst <= 0.3,
            "{precision}: top-mode endpoints {worst} m apart"
        );
    }
}

/// Encoding the identical parts of a batch once changes no output bit: a batch with repeated
/// rows (rows 0 and 3 the same pair, every row's padding agents) through `infer_sharing`
/// and `infer`.
#[test]
fn sharing_identical_inputs_changes_no_bit() {
    let (g, _) = golden();
    let rows = Tensor::new(&[0u32, 1, 2, 0, 4, 1], &Device::Cpu).unwrap();
    let pick = |name: &str| g[name].index_select(&rows, 0).unwrap();
    let inputs = Inputs {
        ego_state: pick("ego_state"),
        neighbors_state: pick("neighbors_state"),
        map_lanes: pick("map_lanes"),
        map_crosswalks: pick("map_crosswalks"),
    };
    for precision in [Precision::F32, Precision::Int8] {
        if precision.unsupported().is_some() {
            eprintln!("SKIPPED: sharing under {precision}: the CPU lacks it");
            continue;
        }
        let jam = trained_in(precision);
        let plain = jam.infer(&inputs).unwrap();
        let shared = jam.infer_sharing(&inputs, &mut |_| {}).unwrap();
        let bits = |t: &Tensor| -> Vec<u32> {
            t.flatten_all()
                .unwrap()
                .to_vec1::<f32>()
                .unwrap()
                .iter()
                .map(|v| v.to_bits())
                .collect()
        };
        for (name, a, b) in [
            (
                "joint_interactions",
                plain.joint_interactions(),
                shared.joint_interactions(),
            ),
            ("joint_scores", plain.joint_scores(), shared.joint_scores()),
            (
                "marginal_scores",
                plain.marginal_scores(),
                shared.marginal_scores(),
            ),
        ] {
            assert!(bits(a) == bits(b), "{precision}: {name} changed by sharing");
        }
    }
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

//! Golden tests on what the repository ships: the shipped f16 weights against the reference
//! PyTorch model's outputs for those weights (`tests/data/shipped_f16.safetensors`, copied from
//! the shared fixtures' `golden/shipped_f16.safetensors`: 3 synthetic and 4 real WOMD rows, the
//! weights upcast to f32 by the reference). They need nothing outside the repository, so a fresh
//! clone proves the network against the reference.

use crate::common;

use candle_core::{DType, Device, IndexOp, Tensor};
use common::{load_tensors, max_abs_diff};
use jam::model::{Inputs, Jam, Kernels, Outputs};
use std::collections::HashMap;
use std::path::PathBuf;

/// Outputs: 1e-4 absolute, joint probabilities 1e-5 (the tolerances of the other golden tests).
const TOL: f32 = 1e-4;
const TOL_PROBS: f32 = 1e-5;

fn repo_file(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(rel)
}

fn model(kernels: Kernels) -> Jam {
    Jam::from_safetensors_with(
        &repo_file("weights/jam_paper_f16.safetensors"),
        &Device::Cpu,
        DType::F32,
        kernels,
    )
    .expect("shipped weights load")
}

fn golden() -> HashMap<String, Tensor> {
    load_tensors(&repo_file("tests/data/shipped_f16.safetensors"))
}

fn inputs(g: &HashMap<String, Tensor>) -> Inputs {
    Inputs {
        ego_state: g["ego_state"].clone(),
        neighbors_state: g["neighbors_state"].clone(),
        map_lanes: g["map_lanes"].clone(),
        map_crosswalks: g["map_crosswalks"].clone(),
    }
}

/// Every output against the reference; returns the failures (and prints each comparison).
fn compare(label: &str, g: &HashMap<String, Tensor>, out: &Outputs) -> Vec<String> {
    let probs = candle_nn::ops::softmax_last_dim(&out.joint_scores().sum(1).unwrap()).unwrap();
    let checks = [
        (
            "out.marginal_interactions",
            out.marginal_interactions().clone(),
            TOL,
        ),
        ("out.marginal_scores", out.marginal_scores().clone(), TOL),
        (
            "out.joint_interactions",
            out.joint_interactions().clone(),
            TOL,
        ),
        ("out.joint_scores", out.joint_scores().clone(), TOL),
        ("out.joint_probs", probs, TOL_PROBS),
    ];
    let mut failures = Vec::new();
    for (name, ours, tol) in checks {
        let diff = max_abs_diff(&ours, &g[name]);
        println!("{label:24} {name:28} max |diff| = {diff:.3e} (tol {tol:.0e})");
        if diff.is_nan() || diff > tol {
            failures.push(format!("{label} {name}: {diff:e} > {tol:e}"));
        }
    }
    failures
}

/// The batch through both passes: `forward` (every intermediate kept) and `infer` (the
/// predictor's, without the encoder's trace).
fn batch(kernels: Kernels) {
    let g = golden();
    let jam = model(kernels);
    let traced = jam.forward(&inputs(&g)).expect("forward");
    assert!(traced.encoder.trace.is_some());
    let mut failures = compare(&format!("forward, 7 rows ({kernels:?})"), &g, &traced);
    let lean = jam.infer(&inputs(&g)).expect("infer");
    assert!(lean.encoder.trace.is_none());
    failures.extend(compare(&format!("infer, 7 rows ({kernels:?})"), &g, &lean));
    assert!(failures.is_empty(), "{failures:#?}");
}

fn single(kernels: Kernels) {
    let g = golden();
    let jam = model(kernels);
    let rows = g["ego_state"].dim(0).unwrap();
    assert_eq!(rows, 7, "the shipped golden file has 7 rows");
    let mut failures = Vec::new();
    for i in 0..rows {
        let one: HashMap<String, Tensor> = g
            .iter()
            .map(|(k, t)| (k.clone(), t.i(i..i + 1).unwrap()))
            .collect();
        let out = jam.infer(&inputs(&one)).expect("infer");
        failures.extend(compare(
            &format!("infer, row {i} ({kernels:?})"),
            &one,
            &out,
        ));
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn golden_shipped_batch() {
    batch(Kernels::Auto);
}

#[test]
fn golden_shipped_single() {
    single(Kernels::Auto);
}

/// The device-neutral path (plain candle ops), forced on the CPU.
#[test]
fn golden_shipped_batch_candle_only() {
    batch(Kernels::CandleOnly);
}

/// Every op on its fast CPU kernel (`Kernels::Required`: a kernel that does not run is an
/// error), at the same tolerances.
#[test]
fn golden_shipped_batch_required() {
    batch(Kernels::Required);
}

/// Each row alone, every op on its fast CPU kernel.
#[test]
fn golden_shipped_single_required() {
    single(Kernels::Required);
}

/// Each row alone through the device-neutral path.
#[test]
fn golden_shipped_single_candle_only() {
    single(Kernels::CandleOnly);
}

/// The file really is the reference for the shipped f16 weights, not the f32 golden ones: the
/// f16 rounding moves outputs by up to 7.6e-3 (its README), far above the tolerance, so a
/// mix-up of the two weight files cannot pass the tests above.
#[test]
fn golden_shipped_file_describes_the_shipped_weights() {
    let bytes = std::fs::read(repo_file("tests/data/shipped_f16.safetensors")).unwrap();
    let (_, header) = safetensors::SafeTensors::read_metadata(&bytes).unwrap();
    let meta = header.metadata().as_ref().expect("metadata");
    assert!(
        meta["weights"].contains("weights/jam_paper_f16.safetensors"),
        "{:?}",
        meta["weights"]
    );
}

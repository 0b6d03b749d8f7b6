//! Golden tests: the network against the reference PyTorch model's outputs and intermediates.

use crate::common;

use candle_core::{D, Device, IndexOp, Tensor};
use common::{fixture, load_tensors, max_abs_diff, max_abs_diff_rows};
use jam::model::decoder::{find_keypoints, gmm_state_process};
use jam::model::{Inputs, Jam, Kernels, Outputs};
use std::collections::HashMap;

/// Outputs, encodings and intermediates: 1e-4 absolute (issue #2).
const TOL: f32 = 1e-4;
/// The proposal heading channel of `last_level_traj`, computed ill-conditioned by the reference.
const TOL_THETA: f32 = 5e-3;

fn model(kernels: Kernels) -> Option<Jam> {
    let path = fixture("golden/jam_paper.safetensors")?;
    Some(
        Jam::from_safetensors_with(&path, &Device::Cpu, candle_core::DType::F32, kernels)
            .expect("golden weights load"),
    )
}

fn inputs(g: &HashMap<String, Tensor>) -> Inputs {
    Inputs {
        ego_state: g["ego_state"].clone(),
        neighbors_state: g["neighbors_state"].clone(),
        map_lanes: g["map_lanes"].clone(),
        map_crosswalks: g["map_crosswalks"].clone(),
    }
}

/// Collects (name, ours, reference) for every `out.*` / `mid.*` tensor the fixture has.
fn check_all(g: &HashMap<String, Tensor>, out: &Outputs) -> Vec<String> {
    let enc = &out.encoder;
    let trace = enc
        .trace
        .as_ref()
        .expect("Jam::forward keeps the encoder's trace");
    let dec = &out.decoder;
    let valid = g["out.masks"].eq(0.0f32).unwrap();
    let mut failures = Vec::new();
    let mut report = |name: &str, diff: f32, tol: f32| {
        println!("{name:32} max |diff| = {diff:.3e} (tol {tol:.0e})");
        if diff.is_nan() || diff > tol {
            failures.push(format!("{name}: {diff:e} > {tol:e}"));
        }
    };
    // Outputs. Encodings are compared on valid tokens (padding tokens are never attended to).
    report(
        "out.encodings (valid tokens)",
        max_abs_diff_rows(&enc.encodings, &g["out.encodings"], &valid),
        TOL,
    );
    report("out.masks", max_abs_diff(&enc.masks, &g["out.masks"]), 0.0);
    report(
        "out.marginal_interactions",
        max_abs_diff(out.marginal_interactions(), &g["out.marginal_interactions"]),
        TOL,
    );
    report(
        "out.marginal_scores",
        max_abs_diff(out.marginal_scores(), &g["out.marginal_scores"]),
        TOL,
    );
    report(
        "out.joint_interactions",
        max_abs_diff(out.joint_interactions(), &g["out.joint_interactions"]),
        TOL,
    );
    report(
        "out.joint_scores",
        max_abs_diff(out.joint_scores(), &g["out.joint_scores"]),
        TOL,
    );
    let probs = candle_nn::ops::softmax_last_dim(&out.joint_scores().sum(1).unwrap()).unwrap();
    report(
        "out.joint_probs",
        max_abs_diff(&probs, &g["out.joint_probs"]),
        1e-5,
    );

    // Intermediates, where the fixture has them.
    let agent_valid = g["mid.agent_mask"].eq(0.0f32).unwrap();
    let layer_names: Vec<String> = (0..trace.agent2map_layers.len())
        .map(|i| format!("mid.agent2map_layer{i}"))
        .collect();
    let mut mids: Vec<(&str, Tensor, Option<Tensor>)> = vec![
        ("mid.agent_features", trace.agent_features.clone(), None),
        ("mid.agent_cur_pos", trace.agent_cur_pos.clone(), None),
        ("mid.agent_mask", trace.agent_mask.clone(), None),
        (
            "mid.agent2agent",
            trace.agent2agent.clone(),
            Some(agent_valid),
        ),
        ("mid.lane_features", trace.lane_features.clone(), None),
        ("mid.lane_cur_pos", trace.lane_cur_pos.clone(), None),
        (
            "mid.crosswalk_features",
            trace.crosswalk_features.clone(),
            None,
        ),
        (
            "mid.crosswalk_cur_pos",
            trace.crosswalk_cur_pos.clone(),
            None,
        ),
        ("mid.fusion_input", trace.fusion_input.clone(), None),
        (
            "mid.marginal_mode2scene",
            dec.marginal.mode2scene.clone(),
            None,
        ),
        ("mid.marginal_content", dec.marginal.content.clone(), None),
        (
            "mid.marginal_local_gmm",
            dec.marginal.local_gmm.clone(),
            None,
        ),
        (
            "mid.keypoint_encoder",
            dec.joint.keypoint_encoder.clone(),
            None,
        ),
        (
            "mid.joint_before_mode2mode",
            dec.joint.before_mode2mode.clone(),
            None,
        ),
        ("mid.joint_agent2agent", dec.joint.agent2agent.clone(), None),
        ("mid.joint_mode2scene", dec.joint.mode2scene.clone(), None),
        ("mid.joint_content", dec.joint.content.clone(), None),
        ("mid.joint_local_gmm", dec.joint.local_gmm.clone(), None),
    ];
    for (i, layer) in trace.agent2map_layers.iter().enumerate() {
        mids.push((layer_names[i].as_str(), layer.clone(), Some(valid.clone())));
    }
    for (name, ours, keep) in mids {
        let Some(reference) = g.get(name) else {
            continue;
        };
        let diff = match keep {
            Some(k) => max_abs_diff_rows(&ours, reference, &k),
            None if name == "mid.fusion_input" => max_abs_diff_rows(&ours, reference, &valid),
            None => max_abs_diff(&ours, reference),
        };
        let tol = if name == "mid.agent_mask" { 0.0 } else { TOL };
        report(name, diff, tol);
    }
    // Velocity-derived intermediates. `gmm_state_process` differences consecutive proposal
    // points and divides by 0.1 s, multiplying the reference's own float32 noise on the
    // proposals (≈7e-6; its float32-vs-float64 spread on vx/vy is 9.5e-5 and on
    // `future_encoder` 1.3e-4) by up to 20. Chained, only the channels that do not go through
    // that amplification are held to the tolerance; the velocity channels and the modules fed
    // by them are checked on the reference's own inputs below (`check_isolated`).
    let xy_ls = |t: &Tensor| t.narrow(D::Minus1, 0, 4).unwrap();
    let theta = |t: &Tensor| t.narrow(D::Minus1, 4, 1).unwrap();
    if let Some(reference) = g.get("mid.last_level_traj") {
        let ours = &dec.last_level_traj;
        report(
            "mid.last_level_traj (theta)",
            max_abs_diff(&theta(ours), &theta(reference)),
            TOL_THETA,
        );
        report(
            "mid.last_level_traj (x, y, scales)",
            max_abs_diff(&xy_ls(ours), &xy_ls(reference)),
            TOL,
        );
    }
    let xy = |t: &Tensor| t.narrow(D::Minus1, 0, 2).unwrap();
    report(
        "mid.keypoints (x, y)",
        max_abs_diff(&xy(&dec.keypoints), &xy(&g["mid.keypoints"])),
        TOL,
    );
    failures
}

/// Modules fed by the proposal velocities, run on the reference's own inputs.
fn check_isolated(jam: &Jam, g: &HashMap<String, Tensor>) -> Vec<String> {
    let mut failures = Vec::new();
    let mut report = |name: &str, diff: f32, tol: f32| {
        println!("{name:32} max |diff| = {diff:.3e} (tol {tol:.0e}, on reference inputs)");
        if diff.is_nan() || diff > tol {
            failures.push(format!("{name} (isolated): {diff:e} > {tol:e}"));
        }
    };
    let current = Tensor::stack(
        &[
            g["ego_state"].i((.., 10)).unwrap(),
            g["neighbors_state"].i((.., 0, 10)).unwrap(),
        ],
        1,
    )
    .unwrap();
    // gmm_state_process on the reference's proposals.
    let traj = gmm_state_process(
        &g["out.marginal_interactions"],
        &current,
        jam.weights().kernels(),
    )
    .unwrap();
    if let Some(reference) = g.get("mid.last_level_traj") {
        let theta = |t: &Tensor| t.narrow(D::Minus1, 4, 1).unwrap();
        let rest = |t: &Tensor| {
            Tensor::cat(
                &[
                    t.narrow(D::Minus1, 0, 4).unwrap(),
                    t.narrow(D::Minus1, 5, 5).unwrap(),
                ],
                D::Minus1,
            )
            .unwrap()
        };
        report(
            "mid.last_level_traj (theta)",
            max_abs_diff(&theta(&traj), &theta(reference)),
            TOL_THETA,
        );
        report(
            "mid.last_level_traj (other)",
            max_abs_diff(&rest(&traj), &rest(reference)),
            TOL,
        );
    }
    // Keypoints (all four channels) from the reference's proposals.
    report(
        "mid.keypoints",
        max_abs_diff(&find_keypoints(&traj).unwrap(), &g["mid.keypoints"]),
        TOL,
    );
    // The proposal and keypoint encoders on the reference's own proposal states / keypoints.
    let stage2 = jam.decoder().initial_stage();
    if let (Some(traj), Some(reference)) =
        (g.get("mid.last_level_traj"), g.get("mid.future_encoder"))
    {
        let ours = stage2.future_encoder().forward(traj, &current).unwrap();
        report("mid.future_encoder", max_abs_diff(&ours, reference), TOL);
    }
    if let Some(reference) = g.get("mid.keypoint_encoder") {
        let ours = stage2
            .keypoint_encoder()
            .forward(&g["mid.keypoints"], &current)
            .unwrap();
        report("mid.keypoint_encoder", max_abs_diff(&ours, reference), TOL);
    }
    failures
}

fn golden_batch(file: &str, kernels: Kernels) {
    let Some(jam) = model(kernels) else { return };
    let Some(path) = fixture(file) else { return };
    let g = load_tensors(&path);
    let out = jam.forward(&inputs(&g)).expect("forward");
    let mut failures = check_all(&g, &out);
    failures.extend(check_isolated(&jam, &g));
    assert!(failures.is_empty(), "{file}: {failures:#?}");
}

/// Each sample alone (batch size 1) against the batched reference.
fn golden_single(file: &str, kernels: Kernels) {
    let Some(jam) = model(kernels) else { return };
    let Some(path) = fixture(file) else { return };
    let g = load_tensors(&path);
    let b = g["ego_state"].dim(0).unwrap();
    let mut failures = Vec::new();
    for i in 0..b {
        let one: HashMap<String, Tensor> = g
            .iter()
            .filter(|(_, t)| t.dim(0).ok() == Some(b))
            .map(|(k, t)| (k.clone(), t.i(i..i + 1).unwrap()))
            .collect();
        let out = jam.forward(&inputs(&one)).expect("forward");
        failures.extend(
            check_all(&one, &out)
                .into_iter()
                .map(|f| format!("sample {i}: {f}")),
        );
    }
    assert!(failures.is_empty(), "{file}: {failures:#?}");
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn golden_synthetic_batch() {
    golden_batch("golden/synthetic.safetensors", Kernels::Auto);
}

/// The same through the device-neutral path (plain candle ops), forced on the CPU.
#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn golden_synthetic_batch_candle_only() {
    golden_batch("golden/synthetic.safetensors", Kernels::CandleOnly);
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn golden_synthetic_single() {
    golden_single("golden/synthetic.safetensors", Kernels::Auto);
}

/// The same through the device-neutral path (plain candle ops), forced on the CPU.
#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn golden_synthetic_single_candle_only() {
    golden_single("golden/synthetic.safetensors", Kernels::CandleOnly);
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn golden_womd_batch() {
    golden_batch("golden/womd_ee519cf571686d19.safetensors", Kernels::Auto);
}

/// The same through the device-neutral path (plain candle ops), forced on the CPU.
#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn golden_womd_batch_candle_only() {
    golden_batch(
        "golden/womd_ee519cf571686d19.safetensors",
        Kernels::CandleOnly,
    );
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn golden_womd_single() {
    golden_single("golden/womd_ee519cf571686d19.safetensors", Kernels::Auto);
}

/// The same through the device-neutral path (plain candle ops), forced on the CPU.
#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn golden_womd_single_candle_only() {
    golden_single(
        "golden/womd_ee519cf571686d19.safetensors",
        Kernels::CandleOnly,
    );
}

/// The same with every op on its fast CPU kernel (`Kernels::Required`: a kernel that does not
/// run is an error), at the same tolerances.
#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn golden_synthetic_batch_required() {
    golden_batch("golden/synthetic.safetensors", Kernels::Required);
}

/// The same with every op on its fast CPU kernel (`Kernels::Required`: a kernel that does not
/// run is an error), at the same tolerances.
#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn golden_synthetic_single_required() {
    golden_single("golden/synthetic.safetensors", Kernels::Required);
}

/// The same with every op on its fast CPU kernel (`Kernels::Required`: a kernel that does not
/// run is an error), at the same tolerances.
#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn golden_womd_batch_required() {
    golden_batch(
        "golden/womd_ee519cf571686d19.safetensors",
        Kernels::Required,
    );
}

/// The same with every op on its fast CPU kernel (`Kernels::Required`: a kernel that does not
/// run is an error), at the same tolerances.
#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn golden_womd_single_required() {
    golden_single(
        "golden/womd_ee519cf571686d19.safetensors",
        Kernels::Required,
    );
}

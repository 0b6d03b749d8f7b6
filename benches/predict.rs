//! Latency of the network: end to end at batch 1 and 8, and each stage alone.
//!
//! `cargo bench --bench predict` (uses the shipped weights and example scene; no fixtures).
//!
//! With the shared fixtures present (`JAM_FIXTURES`, else `../shared`), the group `womd` also
//! times the network on the golden real WOMD batch with the f32 golden weights — row 0 at
//! batch 1, all 8 rows at batch 8 — the same inputs the reference PyTorch and ONNX Runtime
//! timings in BENCHMARKS.md use.

use candle_core::{Device, IndexOp};
use criterion::{Criterion, criterion_group, criterion_main};
use jam::model::decoder::{find_keypoints, gmm_state_process};
use jam::model::{Inputs, Jam, Kernels};
use jam::{Predictor, Scene};
use std::hint::black_box;

const WEIGHTS: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/weights/jam_paper_f16.safetensors"
);
const SCENE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/intersection.json");

fn bench(c: &mut Criterion) {
    let device = Device::Cpu;
    let predictor = Predictor::from_safetensors(WEIGHTS, &device).expect("weights");
    let scene = Scene::from_json(SCENE).expect("scene");
    let mut g = c.benchmark_group("predict");
    g.sample_size(20);
    g.bench_function("end_to_end_b1", |b| {
        b.iter(|| black_box(predictor.predict(&scene).expect("predict")))
    });
    let batch: Vec<Scene> = (0..8).map(|_| scene.clone()).collect();
    g.bench_function("end_to_end_b8", |b| {
        b.iter(|| black_box(predictor.predict_batch(&batch).expect("predict")))
    });
    g.finish();

    let jam: &Jam = predictor.model();
    let inputs =
        jam::predictor::batch::inputs(std::slice::from_ref(&scene), &device).expect("inputs");
    let enc = jam
        .encoder()
        .forward(
            &inputs.ego_state,
            &inputs.neighbors_state,
            &inputs.map_lanes,
            &inputs.map_crosswalks,
            false,
            false,
        )
        .expect("encoder");
    let current = enc
        .agents
        .i((.., ..2, 10))
        .and_then(|t| t.contiguous())
        .expect("current");
    let marginal = jam
        .decoder()
        .pre_initial_stage()
        .forward(&enc, &current)
        .expect("marginal");
    let traj = gmm_state_process(&marginal.interactions, &current, Kernels::Auto).expect("traj");
    let keypoints = find_keypoints(&traj).expect("keypoints");

    let mut g = c.benchmark_group("stage_b1");
    g.sample_size(20);
    g.bench_function("encoder", |b| {
        b.iter(|| {
            black_box(
                jam.encoder()
                    .forward(
                        &inputs.ego_state,
                        &inputs.neighbors_state,
                        &inputs.map_lanes,
                        &inputs.map_crosswalks,
                        false,
                        false,
                    )
                    .expect("encoder"),
            )
        })
    });
    g.bench_function("marginal_decoder", |b| {
        b.iter(|| {
            black_box(
                jam.decoder()
                    .pre_initial_stage()
                    .forward(&enc, &current)
                    .expect("marginal"),
            )
        })
    });
    g.bench_function("proposal_states_keypoints", |b| {
        b.iter(|| {
            let t =
                gmm_state_process(&marginal.interactions, &current, Kernels::Auto).expect("traj");
            black_box(find_keypoints(&t).expect("keypoints"))
        })
    });
    g.bench_function("joint_decoder", |b| {
        b.iter(|| {
            black_box(
                jam.decoder()
                    .initial_stage()
                    .forward(&enc, &current, &traj, &keypoints, &marginal)
                    .expect("joint"),
            )
        })
    });
    g.finish();
}

/// The golden WOMD batch and weights, when the fixtures are there.
fn womd_fixture() -> Option<(std::path::PathBuf, std::path::PathBuf)> {
    let root = match std::env::var_os("JAM_FIXTURES") {
        Some(p) => std::path::PathBuf::from(p),
        None => std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared"),
    };
    let weights = root.join("golden/jam_paper.safetensors");
    let batch = root.join("golden/womd_ee519cf571686d19.safetensors");
    if weights.exists() && batch.exists() {
        Some((weights, batch))
    } else {
        eprintln!("womd group skipped: no fixtures under {}", root.display());
        None
    }
}

fn bench_womd(c: &mut Criterion) {
    let Some((weights, batch)) = womd_fixture() else {
        return;
    };
    let device = Device::Cpu;
    let jam = Jam::from_safetensors(&weights, &device, candle_core::DType::F32).expect("weights");
    let tensors = candle_core::safetensors::load(&batch, &device).expect("batch");
    let rows = |n: usize| Inputs {
        ego_state: tensors["ego_state"].narrow(0, 0, n).expect("ego"),
        neighbors_state: tensors["neighbors_state"]
            .narrow(0, 0, n)
            .expect("neighbors"),
        map_lanes: tensors["map_lanes"].narrow(0, 0, n).expect("lanes"),
        map_crosswalks: tensors["map_crosswalks"]
            .narrow(0, 0, n)
            .expect("crosswalks"),
    };
    let mut g = c.benchmark_group("womd");
    g.sample_size(20);
    for n in [1, 8] {
        let inputs = rows(n);
        g.bench_function(format!("forward_b{n}"), |b| {
            b.iter(|| black_box(jam.forward(&inputs).expect("forward")))
        });
    }
    g.finish();
}

criterion_group! {
    name = benches;
    // No plots: criterion's plotting back end needs system fonts a bare machine lacks.
    config = Criterion::default().without_plots();
    targets = bench, bench_womd
}
criterion_main!(benches);

//! Latency of the network: end to end at batch 1 and 8, and each stage alone.
//!
//! `cargo bench --bench predict` (uses the shipped weights and example scene; no fixtures).

use candle_core::{Device, IndexOp};
use criterion::{Criterion, criterion_group, criterion_main};
use jam::model::decoder::{find_keypoints, gmm_state_process};
use jam::model::{Inputs, Jam};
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
    let inputs = Inputs::from_scenes(std::slice::from_ref(&scene), &device).expect("inputs");
    let enc = jam
        .encoder()
        .forward(
            &inputs.ego_state,
            &inputs.neighbors_state,
            &inputs.map_lanes,
            &inputs.map_crosswalks,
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
    let traj = gmm_state_process(&marginal.interactions, &current).expect("traj");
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
            let t = gmm_state_process(&marginal.interactions, &current).expect("traj");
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

criterion_group!(benches, bench);
criterion_main!(benches);

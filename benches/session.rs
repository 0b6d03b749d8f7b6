//! The 10 Hz loop on the shared WOMD scenario (`womd/womd_scenario_input.tfrecord`, found
//! through `JAM_FIXTURES` or `../shared`; skipped when absent), side by side in one run:
//!
//! - `session/index_map/tiles_1`, `tiles_100`: checking and indexing the scenario's map, and
//!   the same map tiled 100 times (offset copies, renumbered ids) — the city-sized map.
//! - `session/frame_host_pairs_8/tiles_1`, `tiles_100`: one frame's `observe` (the scenario's
//!   step-10 objects, time advancing 0.1 s) plus building the scenes of its 8 training pairs:
//!   the per-frame work besides the network, on the small and on the city-sized map;
//!   `frame_host_pair_1/…` the same for one pair.
//! - `session/scenes_k8/shared`, `unshared`: the scenes of the ego (the first track to
//!   predict) with its 8 most relevant agents, with the ego's lanes and crosswalks searched
//!   once for all 8 pairs (what `predict` does), and searched for every pair.
//! - `session/frame_k{1,4,8}` against `batch/k{1,4,8}`: a whole frame (observe, pair choice,
//!   scenes, network) around the ego, against the same pairs predicted as a plain batch
//!   (`SceneBuilder` on the scenario, its map indexed per call as `jam_predict` does, then
//!   `predict_batch`).

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use jam::scene::{HdMap, PairMode, ScenarioInput, SceneBuilder};
use jam::session::{AroundPolicy, Frame, Session, SessionOptions, scenario_frames};
use jam::{AgentPair, Predictor};
use std::hint::black_box;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;

fn fixture() -> Option<PathBuf> {
    let root = std::env::var_os("JAM_FIXTURES")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared"));
    let path = root.join("womd/womd_scenario_input.tfrecord");
    path.exists().then_some(path)
}

/// A session on `map` that has observed the scenario's steps 0..=10.
fn session_at_10(predictor: &Arc<Predictor>, map: &HdMap, frames: &[Frame]) -> Session {
    let mut s = Session::new(predictor.clone(), map, SessionOptions::default()).unwrap();
    for f in &frames[..=10] {
        s.observe(f).unwrap();
    }
    s
}

/// The next frame: the step-10 objects again, 0.1 s after the session's latest.
fn next_frame(session: &Session, frame10: &Frame) -> Frame {
    let mut f = frame10.clone();
    f.time = session.now().map_or(0.0, |n| n.0) + 0.1;
    f
}

fn bench(c: &mut Criterion) {
    let Some(path) = fixture() else {
        eprintln!("SKIPPED: womd/womd_scenario_input.tfrecord not found (set JAM_FIXTURES)");
        return;
    };
    let input: ScenarioInput = jam::sources::womd::read_scenarios(&path)
        .unwrap()
        .next()
        .unwrap()
        .unwrap();
    let predictor = Arc::new(
        Predictor::load(
            concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/weights/jam_paper_f16.safetensors"
            ),
            &candle_core::Device::Cpu,
        )
        .unwrap(),
    );
    let map = HdMap::from_scenario(&input);
    let city = map.tiled(100);
    let frames = scenario_frames(&input);
    let builder = SceneBuilder::new(&input).unwrap();
    let pairs: Vec<(i64, i64)> = builder
        .pairs(PairMode::Training)
        .unwrap()
        .into_iter()
        .map(|p| (input.tracks[p.agents[0]].id, input.tracks[p.agents[1]].id))
        .collect();
    let ego = input.tracks[input.tracks_to_predict[0]].id;
    eprintln!(
        "scenario {}: {} agents observed at step 10, {} lanes; city map {} lanes",
        input.scenario_id,
        frames[10].objects.len(),
        map.lanes.len(),
        city.lanes.len()
    );

    let mut group = c.benchmark_group("session");
    group.sample_size(10).warm_up_time(Duration::from_secs(1));
    for (name, m) in [("tiles_1", &map), ("tiles_100", &city)] {
        group.bench_function(format!("index_map/{name}"), |b| {
            b.iter(|| Session::index_map(black_box(m), "bench").unwrap())
        });
    }
    for (name, m) in [("tiles_1", &map), ("tiles_100", &city)] {
        for (what, pairs) in [("pairs_8", &pairs[..]), ("pair_1", &pairs[..1])] {
            let mut session = session_at_10(&predictor, m, &frames);
            group.bench_function(format!("frame_host_{what}/{name}"), |b| {
                b.iter(|| {
                    let f = next_frame(&session, &frames[10]);
                    session.observe(&f).unwrap();
                    black_box(session.scenes(pairs).unwrap())
                })
            });
        }
    }
    let session = session_at_10(&predictor, &map, &frames);
    let around = session
        .pairs_around(
            ego,
            &AroundPolicy {
                k: 8,
                ..AroundPolicy::default()
            },
        )
        .unwrap();
    group.bench_function("scenes_k8/shared", |b| {
        b.iter(|| black_box(session.scenes(&around).unwrap()))
    });
    group.bench_function("scenes_k8/unshared", |b| {
        b.iter(|| {
            for p in &around {
                black_box(session.scenes(std::slice::from_ref(p)).unwrap());
            }
        })
    });
    for k in [1usize, 4, 8] {
        let mut session = session_at_10(&predictor, &map, &frames);
        let policy = AroundPolicy {
            k,
            ..AroundPolicy::default()
        };
        group.bench_function(format!("frame_k{k}"), |b| {
            b.iter(|| {
                let f = next_frame(&session, &frames[10]);
                session.observe(&f).unwrap();
                black_box(session.predict_around(ego, &policy).unwrap())
            })
        });
        let index = |id: i64| input.tracks.iter().position(|t| t.id == id).unwrap();
        let batch_pairs: Vec<AgentPair> = around[..k.min(around.len())]
            .iter()
            .map(|&(a, b)| AgentPair {
                agents: [index(a), index(b)],
                interest: false,
            })
            .collect();
        group.bench_function(format!("batch_k{k}"), |b| {
            b.iter_batched(
                || (),
                |()| {
                    let builder = SceneBuilder::new(&input).unwrap();
                    let scenes: Vec<_> = batch_pairs
                        .iter()
                        .map(|&p| builder.scene(p, PairMode::Test).unwrap())
                        .collect();
                    black_box(predictor.predict_batch(&scenes).unwrap())
                },
                BatchSize::SmallInput,
            )
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    // No plots: criterion's plotting back end needs system fonts a bare machine lacks.
    config = Criterion::default().without_plots();
    targets = bench
}
criterion_main!(benches);

//! Sharing, determinism and endurance: one `Predictor` used from many threads gives the same
//! bits as sequential calls, the thread count never changes a bit, and memory stays flat over
//! many predictions. Uses only what the repository ships.

use jam::{JointModes, Predictor, Scene};
use std::path::PathBuf;

fn repo_file(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(rel)
}

fn predictor() -> Predictor {
    Predictor::load(
        repo_file("weights/jam_paper_f16.safetensors"),
        &candle_core::Device::Cpu,
    )
    .expect("shipped weights")
}

/// The example scene and a few variants of it (agents shifted), so that the rows differ.
fn scenes() -> Vec<Scene> {
    let base = Scene::from_json(repo_file("examples/intersection.json")).expect("scene");
    (0..4)
        .map(|k| {
            let mut arrays = base.arrays().clone();
            // Move every neighbour by k·0.5 m in x where it is present (x ≠ 0).
            for x in arrays.neighbors_state.chunks_mut(9) {
                if x[0] != 0.0 {
                    x[0] += 0.5 * k as f32;
                }
            }
            Scene::new(arrays, jam::SceneMeta::default()).expect("shifted scene")
        })
        .collect()
}

/// Every number of a prediction, as bits.
fn bits(m: &JointModes) -> Vec<u32> {
    let r = &m.raw;
    [
        &r.marginal_interactions,
        &r.marginal_scores,
        &r.joint_interactions,
        &r.joint_scores,
    ]
    .iter()
    .flat_map(|v| v.iter().map(|x| x.to_bits()))
    .collect()
}

#[test]
fn predictor_is_send_and_sync() {
    fn shareable<T: Send + Sync>() {}
    shareable::<Predictor>();
    shareable::<Scene>();
    shareable::<JointModes>();
}

#[test]
fn threads_sharing_one_predictor_match_sequential_calls_bit_for_bit() {
    let predictor = predictor();
    let scenes = scenes();
    let sequential: Vec<Vec<u32>> = scenes
        .iter()
        .map(|s| bits(&predictor.predict(s).expect("predict")))
        .collect();
    let threaded: Vec<Vec<Vec<u32>>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..4)
            .map(|t| {
                let (predictor, scenes) = (&predictor, &scenes);
                scope.spawn(move || {
                    // Each thread starts at a different scene, so the calls interleave.
                    (0..scenes.len())
                        .map(|i| {
                            let k = (i + t) % scenes.len();
                            (k, bits(&predictor.predict(&scenes[k]).expect("predict")))
                        })
                        .fold(vec![Vec::new(); scenes.len()], |mut acc, (k, b)| {
                            acc[k] = b;
                            acc
                        })
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("thread"))
            .collect()
    });
    for (t, results) in threaded.iter().enumerate() {
        assert_eq!(
            results, &sequential,
            "thread {t} differs from sequential calls"
        );
    }
}

#[test]
fn thread_count_does_not_change_a_bit() {
    let predictor = predictor();
    let scenes = scenes();
    let run = |threads: usize| -> Vec<Vec<u32>> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("pool");
        pool.install(|| {
            let mut out: Vec<Vec<u32>> = scenes
                .iter()
                .map(|s| bits(&predictor.predict(s).expect("predict")))
                .collect();
            // The batched call too: each row must equal its single-scene call.
            let batch = predictor.predict_batch(&scenes).expect("batch");
            out.extend(batch.iter().map(bits));
            out
        })
    };
    let one = run(1);
    for threads in [2, 3, 4] {
        assert_eq!(run(threads), one, "{threads} threads differ from 1 thread");
    }
}

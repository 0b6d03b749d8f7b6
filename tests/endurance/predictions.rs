//! Endurance: resident memory stays flat over many predictions. In its own test binary, so
//! that no other test's threads or allocations share the measured process.

use jam::{Predictor, Scene};
use std::path::PathBuf;

fn repo_file(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// Resident memory in kB (`VmRSS`), where the OS reports it.
fn rss_kb() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmRSS:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

/// Predicts `n` times after a warm-up and returns the growth of the resident set in kB.
fn rss_growth(n: usize) -> Option<i64> {
    let predictor = Predictor::load(
        repo_file("weights/jam_paper_f16.safetensors"),
        &candle_core::Device::Cpu,
    )
    .expect("shipped weights");
    let scenes = [Scene::from_json(repo_file("examples/intersection.json")).expect("scene")];
    for s in &scenes {
        predictor.predict(s).expect("warm-up");
    }
    let before = rss_kb()?;
    for i in 0..n {
        std::hint::black_box(
            predictor
                .predict(&scenes[i % scenes.len()])
                .expect("predict"),
        );
    }
    Some(rss_kb()? as i64 - before as i64)
}

/// Allowed growth: allocator noise, far below what a per-call leak of even one output's
/// tensors (about 170 kB per prediction) would add up to over the runs below.
const RSS_SLACK_KB: i64 = 16 * 1024;

#[test]
#[ignore = "slow check (endurance, about 40 s): run by .ci/run, or cargo test --release --test endurance -- --ignored --skip memory_stays_flat_over_10000_predictions"]
fn memory_stays_flat_over_300_predictions() {
    let _alone = crate::alone();
    let Some(growth) = rss_growth(300) else {
        panic!("no /proc/self/status on this system: cannot measure the resident set");
    };
    println!("RSS growth over 300 predictions: {growth} kB");
    assert!(
        growth < RSS_SLACK_KB,
        "RSS grew by {growth} kB over 300 predictions"
    );
}

/// The endurance run: `cargo test --release --test endurance -- --ignored`.
#[test]
#[ignore = "endurance run (10^4 predictions, minutes): run with --ignored"]
fn memory_stays_flat_over_10000_predictions() {
    let _alone = crate::alone();
    let growth = rss_growth(10_000).expect("VmRSS");
    println!("RSS growth over 10000 predictions: {growth} kB");
    assert!(
        growth < RSS_SLACK_KB,
        "RSS grew by {growth} kB over 10000 predictions"
    );
}

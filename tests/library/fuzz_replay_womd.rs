//! Replays the regression inputs of the WOMD fuzz targets (`tests/fuzz_regressions/tfrecord/`
//! and `.../scenario/`) through the targets' own bodies (`fuzz/bodies/womd.rs`) on stable Rust,
//! so CI needs no nightly. Each input must return without panicking; an empty folder fails, so
//! the test cannot pass vacuously. Each input is also run in well under the fuzzers' 10 s
//! timeout.

use crate::fuzz_womd as womd;

use std::path::PathBuf;
use std::time::{Duration, Instant};

fn replay(target: &str, body: fn(&[u8])) {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fuzz_regressions")
        .join(target);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|entry| entry.unwrap().path())
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    assert!(!files.is_empty(), "{}: no regression inputs", dir.display());
    let mut failures = Vec::new();
    for file in &files {
        let data = std::fs::read(file).unwrap();
        let start = Instant::now();
        let result = std::panic::catch_unwind(|| body(&data));
        let took = start.elapsed();
        if result.is_err() {
            failures.push(format!("{}: panicked", file.display()));
        } else if took > Duration::from_secs(5) {
            failures.push(format!("{}: took {took:?}", file.display()));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
    println!("{target}: {} inputs replayed", files.len());
}

#[test]
fn tfrecord_regressions_do_not_panic() {
    replay("tfrecord", womd::tfrecord);
}

#[test]
fn scenario_regressions_do_not_panic() {
    replay("scenario", womd::scenario);
}

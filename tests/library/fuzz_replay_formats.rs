//! Replays every regression input of the file-format fuzz targets on stable Rust: each file
//! under `tests/fuzz_regressions/<target>/` goes through the same function the `cargo fuzz`
//! target runs (`tests/fuzz_support/formats.rs`). `Ok` or `Err` are both fine; a panic fails.
//! A target folder that is missing or empty fails too, so this cannot pass vacuously.
//!
//! The inputs are crashes found by fuzzing (before their fix) and hand-made inputs of every
//! class the hardening issue names (deep and self-doubling pickles, 10^12-element claims,
//! allow-list breaches, broken configurations, ...).

use crate::fuzz_formats as formats;

use std::path::PathBuf;

#[test]
fn every_format_regression_input_is_handled_without_a_panic() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fuzz_regressions");
    let mut failures = Vec::new();
    for (target, run) in formats::TARGETS {
        let dir = root.join(target);
        let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
            .map(|entry| entry.expect("directory entry").path())
            .filter(|p| p.is_file())
            .collect();
        files.sort();
        assert!(!files.is_empty(), "{}: no regression inputs", dir.display());
        for file in files {
            let data = std::fs::read(&file).expect("read regression input");
            let outcome = std::panic::catch_unwind(|| run(&data));
            if outcome.is_err() {
                failures.push(file.display().to_string());
            }
        }
    }
    assert!(failures.is_empty(), "inputs that panicked: {failures:#?}");
}

//! The `ros2` fuzz target's regression inputs (`tests/fuzz_regressions/ros2/` at the
//! repository root), replayed through the target's own body: none may panic, and the folder
//! may not be empty.

#[path = "../../../fuzz/bodies/ros2.rs"]
mod body;

#[test]
fn ros2_regression_inputs_do_not_panic() {
    let dir =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/fuzz_regressions/ros2");
    let mut entries: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    assert!(!entries.is_empty(), "{} holds no input", dir.display());
    let mut panicked = Vec::new();
    for path in entries {
        let data = std::fs::read(&path).unwrap();
        if std::panic::catch_unwind(|| body::ros2(&data)).is_err() {
            panicked.push(path.display().to_string());
        }
    }
    assert!(panicked.is_empty(), "inputs that panic: {panicked:?}");
}

//! Finding the shared fixtures: `JAM_FIXTURES` if set, else `../shared` beside the crate.
#![allow(dead_code)]

use std::path::PathBuf;

/// The fixture root (the folder holding `golden/` and `womd/`).
pub fn fixtures_root() -> PathBuf {
    match std::env::var_os("JAM_FIXTURES") {
        Some(p) => PathBuf::from(p),
        None => PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared"),
    }
}

/// The path of fixture `rel` (e.g. `golden/synthetic.safetensors`), or `None` when it is
/// absent outside CI — the caller then returns early, after this has said how to get it.
/// Under CI (`CI=true`) a missing fixture fails the test.
pub fn fixture(rel: &str) -> Option<PathBuf> {
    let path = fixtures_root().join(rel);
    if path.exists() {
        return Some(path);
    }
    let msg = format!(
        "fixture {} not found: set JAM_FIXTURES to the folder holding golden/ and womd/ \
         (the project's shared fixtures), or place it at ../shared beside the crate",
        path.display()
    );
    if std::env::var("CI").is_ok_and(|v| v == "true") {
        panic!("{msg}");
    }
    eprintln!("SKIPPED: {msg}");
    None
}

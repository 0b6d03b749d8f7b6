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

/// The path of fixture `rel` (e.g. `golden/synthetic.safetensors`); a missing fixture fails the
/// test. (It returns `Some` whenever it returns, so that helpers can forward it with `?`.)
///
/// Tests that call this are marked
/// `#[cfg_attr(not(jam_fixtures), ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)")]`:
/// `build.rs` sets `jam_fixtures` when the fixtures are there or under CI (`CI=true`), so on a
/// clone without them the runner lists these tests as ignored, never as passed.
pub fn fixture(rel: &str) -> Option<PathBuf> {
    let path = fixtures_root().join(rel);
    assert!(
        path.exists(),
        "fixture {} not found: set JAM_FIXTURES to the folder holding golden/ and womd/ \
         (the project's shared fixtures), or place it at ../shared beside the crate",
        path.display()
    );
    Some(path)
}

use candle_core::{DType, Device, Tensor};
use std::collections::HashMap;

/// Loads every tensor of a safetensors fixture on the CPU.
pub fn load_tensors(path: &std::path::Path) -> HashMap<String, Tensor> {
    candle_core::safetensors::load(path, &Device::Cpu)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Max |a − b| over all elements (shapes must match).
pub fn max_abs_diff(a: &Tensor, b: &Tensor) -> f32 {
    assert_eq!(a.dims(), b.dims(), "shape mismatch");
    let a = a
        .to_dtype(DType::F32)
        .unwrap()
        .flatten_all()
        .unwrap()
        .to_vec1::<f32>()
        .unwrap();
    let b = b
        .to_dtype(DType::F32)
        .unwrap()
        .flatten_all()
        .unwrap()
        .to_vec1::<f32>()
        .unwrap();
    a.iter()
        .zip(&b)
        .map(|(x, y)| {
            if x.is_finite() && y.is_finite() {
                (x - y).abs()
            } else {
                f32::INFINITY
            }
        })
        .fold(0.0, f32::max)
}

/// Max |a − b| over the rows (leading dims of `keep`) where `keep` is nonzero; `a`, `b` have
/// `keep`'s shape plus one trailing feature dimension.
pub fn max_abs_diff_rows(a: &Tensor, b: &Tensor, keep: &Tensor) -> f32 {
    assert_eq!(a.dims(), b.dims(), "shape mismatch");
    let d = *a.dims().last().unwrap();
    let keep = keep
        .to_dtype(DType::F32)
        .unwrap()
        .flatten_all()
        .unwrap()
        .to_vec1::<f32>()
        .unwrap();
    let a = a
        .to_dtype(DType::F32)
        .unwrap()
        .flatten_all()
        .unwrap()
        .to_vec1::<f32>()
        .unwrap();
    let b = b
        .to_dtype(DType::F32)
        .unwrap()
        .flatten_all()
        .unwrap()
        .to_vec1::<f32>()
        .unwrap();
    assert_eq!(keep.len() * d, a.len(), "mask shape mismatch");
    let mut worst = 0.0f32;
    for (r, &k) in keep.iter().enumerate() {
        if k != 0.0 {
            for i in r * d..(r + 1) * d {
                let diff = (a[i] - b[i]).abs();
                worst = worst.max(if diff.is_finite() {
                    diff
                } else {
                    f32::INFINITY
                });
            }
        }
    }
    worst
}

/// A golden file's pair order: the stems of its `source_files` metadata.
pub fn golden_pairs(path: &std::path::Path) -> Vec<String> {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let (_, header) = safetensors::SafeTensors::read_metadata(&bytes).expect("safetensors header");
    let meta = header.metadata().as_ref().expect("golden metadata");
    let files: Vec<String> = serde_json::from_str(&meta["source_files"]).expect("source_files");
    files
        .iter()
        .map(|f| f.trim_end_matches(".npz").to_string())
        .collect()
}

/// Runs a binary of the crate (`env!("CARGO_BIN_EXE_<name>")`) with `args`, capturing its output.
pub fn run_bin(bin: &str, args: &[&std::ffi::OsStr]) -> std::process::Output {
    std::process::Command::new(bin)
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("run {bin}: {e}"))
}

/// `p` as a command-line argument.
pub fn os<P: AsRef<std::ffi::OsStr> + ?Sized>(p: &P) -> &std::ffi::OsStr {
    p.as_ref()
}

/// A process output stream as text.
pub fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

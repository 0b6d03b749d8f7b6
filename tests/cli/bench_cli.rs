//! `jam bench --save-inputs`: the file holds the exact batch jam times (the input's rows,
//! cycled up to the batch size) and jam's outputs on it, for the side-by-side harness
//! (`benches/reference/`) to time and check the reference engines on.

use crate::common::{fixture, load_tensors, max_abs_diff, os, run_bin, text};
use candle_core::{IndexOp, Tensor};
use std::path::{Path, PathBuf};

const JAM: &str = env!("CARGO_BIN_EXE_jam");
/// The golden tests' tolerance on the network outputs.
const TOL: f32 = 1e-4;
const INPUTS: [&str; 4] = [
    "ego_state",
    "neighbors_state",
    "map_lanes",
    "map_crosswalks",
];
const OUTPUTS: [&str; 4] = [
    "marginal_interactions",
    "marginal_scores",
    "joint_interactions",
    "joint_scores",
];

fn save_inputs(weights: Option<&Path>, input: &Path, batch: usize, out: &Path) -> String {
    let batch = batch.to_string();
    let mut args = vec![
        os("bench"),
        os("--input"),
        os(input),
        os("--batch"),
        os(&batch),
        os("--iters"),
        os("1"),
        os("--threads"),
        os("2"),
        os("--json"),
        os("--save-inputs"),
        os(out),
    ];
    if let Some(w) = weights {
        args.extend([os("--weights"), os(w)]);
    }
    let o = run_bin(JAM, &args);
    assert!(o.status.success(), "jam bench failed: {}", text(&o.stderr));
    text(&o.stdout)
}

/// Row `i` of `t` as a flat vector.
fn row(t: &Tensor, i: usize) -> Vec<f32> {
    t.i(i).unwrap().flatten_all().unwrap().to_vec1().unwrap()
}

#[test]
fn saved_inputs_are_the_scene_rows_cycled() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("inputs.safetensors");
    let example = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples/intersection.json");
    let stdout = save_inputs(None, &example, 2, &out);
    assert!(stdout.contains("\"batch\":2"), "{stdout}");

    // What the scene file itself holds, read with serde_json alone.
    let scene: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&example).unwrap()).unwrap();
    let saved = load_tensors(&out);
    let shapes: [&[usize]; 4] = [
        &[2, 11, 9],
        &[2, 33, 11, 9],
        &[2, 2, 6, 100, 17],
        &[2, 2, 4, 50, 3],
    ];
    for (name, shape) in INPUTS.iter().zip(shapes) {
        let t = &saved[*name];
        assert_eq!(t.dims(), shape, "{name}");
        let want: Vec<f32> = padded(&scene[*name], &shape[1..]);
        for i in 0..2 {
            assert_eq!(row(t, i), want, "{name} row {i}");
        }
    }
    for name in OUTPUTS {
        let t = &saved[&format!("out.{name}")];
        assert_eq!(t.dim(0).unwrap(), 2, "out.{name}");
        assert_eq!(row(t, 0), row(t, 1), "out.{name}: the same scene twice");
    }
}

/// The numbers of a nested JSON array, in order.
/// `v` as a flat array of `shape`, by the scene JSON's definition: a list shorter than its
/// slots is followed by padding (zeros), at every level; a row has its full width.
fn padded(v: &serde_json::Value, shape: &[usize]) -> Vec<f32> {
    let Some((&n, inner)) = shape.split_first() else {
        return vec![v.as_f64().unwrap() as f32];
    };
    let items = v.as_array().unwrap();
    assert!(items.len() <= n, "{} items for {n} slots", items.len());
    let size: usize = inner.iter().product();
    let mut out = Vec::with_capacity(n * size);
    for item in items {
        out.extend(padded(item, inner));
    }
    out.resize(n * size, 0.0);
    out
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn saved_golden_batch_holds_its_rows_and_the_reference_outputs() {
    let golden_path = fixture("golden/womd_ee519cf571686d19.safetensors").unwrap();
    let weights = fixture("golden/jam_paper.safetensors").unwrap();
    let golden = load_tensors(&golden_path);
    let n = golden["ego_state"].dim(0).unwrap();
    let batch = n + 1;
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("inputs.safetensors");
    save_inputs(Some(&weights), &golden_path, batch, &out);
    let saved = load_tensors(&out);
    for name in INPUTS {
        assert_eq!(saved[name].dim(0).unwrap(), batch, "{name}");
        for i in 0..batch {
            assert_eq!(
                row(&saved[name], i),
                row(&golden[name], i % n),
                "{name} row {i}"
            );
        }
    }
    // jam's outputs in the file against the reference PyTorch model's (the golden file's).
    for name in OUTPUTS {
        let ours = &saved[&format!("out.{name}")];
        let reference = &golden[&format!("out.{name}")];
        let cycled = Tensor::cat(&[reference, &reference.i(0..1).unwrap()], 0).unwrap();
        let diff = max_abs_diff(ours, &cycled);
        assert!(
            diff <= TOL,
            "out.{name}: {diff:e} from the reference's outputs"
        );
    }
}

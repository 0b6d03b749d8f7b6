//! Golden tests: the scene builder against the reference preprocessing's `.npz` files for
//! scenario ee519cf571686d19 (`womd/reference/`), built from `womd/womd_scenario_input.tfrecord`.

use crate::common;

use candle_core::{DType, npy::NpzTensors};
use jam::scene::{PairArrays, PairMode, SceneBuilder};
use jam::{ScenarioInput, Scene};
use std::path::{Path, PathBuf};

const TOLERANCE: f32 = 1e-4;

fn scenario() -> Option<ScenarioInput> {
    let path = common::fixture("womd/womd_scenario_input.tfrecord")?;
    let mut scenarios: Vec<_> = jam::sources::womd::read_scenarios(&path)
        .expect("open")
        .collect::<jam::Result<_>>()
        .expect("decode");
    assert_eq!(scenarios.len(), 1);
    scenarios.pop()
}

fn reference_files() -> Option<Vec<PathBuf>> {
    let dir = common::fixture("womd/reference")?;
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .expect("read reference dir")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "npz"))
        .collect();
    files.sort();
    Some(files)
}

fn stem(p: &Path) -> String {
    p.file_stem().unwrap().to_string_lossy().into_owned()
}

fn read<T: candle_core::WithDType>(
    npz: &NpzTensors,
    name: &str,
    dtype: DType,
) -> (Vec<usize>, Vec<T>) {
    let t = npz
        .get(name)
        .expect("npz")
        .unwrap_or_else(|| panic!("missing {name}"));
    assert_eq!(t.dtype(), dtype, "{name} dtype");
    (
        t.dims().to_vec(),
        t.flatten_all().unwrap().to_vec1::<T>().unwrap(),
    )
}

/// Compares a float32 array: columns listed in `exact` (of the last axis) must match exactly,
/// the others within TOLERANCE. Returns the worst difference over the continuous columns.
fn compare(what: &str, ours: &[f32], reference: &[f32], width: usize, exact: &[usize]) -> f32 {
    assert_eq!(ours.len(), reference.len(), "{what}: length");
    let mut worst = 0f32;
    for (i, (&a, &b)) in ours.iter().zip(reference).enumerate() {
        let col = i % width;
        if exact.contains(&col) {
            assert_eq!(a, b, "{what}: categorical column {col} at flat index {i}");
        } else {
            let d = (a - b).abs();
            assert!(
                d <= TOLERANCE,
                "{what}: flat index {i} (column {col}): ours {a}, reference {b}"
            );
            worst = worst.max(d);
        }
    }
    worst
}

/// Checks one pair against its reference file; returns the worst difference per array.
fn check_pair(ours: &PairArrays, file: &Path, with_gt: bool) -> Vec<(&'static str, f32)> {
    let npz = NpzTensors::new(file).expect("open npz");
    let name = stem(file);
    let mut worst = Vec::new();
    let (shape, ego) = read::<f32>(&npz, "ego", DType::F32);
    assert_eq!(shape, [2, 11, 9]);
    worst.push((
        "ego",
        compare(&format!("{name} ego"), &ours.ego, &ego, 9, &[8]),
    ));
    let (shape, nb) = read::<f32>(&npz, "neighbors", DType::F32);
    assert_eq!(shape, [32, 11, 9]);
    worst.push((
        "neighbors",
        compare(&format!("{name} neighbors"), &ours.neighbors, &nb, 9, &[8]),
    ));
    let (shape, lanes) = read::<f32>(&npz, "map_lanes", DType::F32);
    assert_eq!(shape, [2, 6, 300, 17]);
    worst.push((
        "map_lanes",
        compare(
            &format!("{name} map_lanes"),
            &ours.map_lanes,
            &lanes,
            17,
            &[10, 11, 12, 13, 14, 15, 16],
        ),
    ));
    let (shape, cw) = read::<f32>(&npz, "map_crosswalks", DType::F32);
    assert_eq!(shape, [2, 4, 100, 3]);
    worst.push((
        "map_crosswalks",
        compare(
            &format!("{name} map_crosswalks"),
            &ours.map_crosswalks,
            &cw,
            3,
            &[],
        ),
    ));
    let (_, ot) = read::<i64>(&npz, "object_type", DType::I64);
    assert_eq!(ot, ours.object_type, "{name} object_type");
    let (_, oi) = read::<i64>(&npz, "object_index", DType::I64);
    assert_eq!(oi, ours.object_index, "{name} object_index");
    let (shape, cs) = read::<f64>(&npz, "current_state", DType::F64);
    assert_eq!(shape, [4]);
    assert_eq!(cs, ours.current_state, "{name} current_state");
    let (shape, region) = read::<f64>(&npz, "region_6", DType::F64);
    assert_eq!(shape, [6, 2]);
    assert!(region.iter().all(|&v| v == 0.0));
    if with_gt {
        let (shape, gt) = read::<f32>(&npz, "gt_future_states", DType::F32);
        assert_eq!(shape, [2, 80, 5]);
        let ours_gt = ours
            .gt_future_states
            .as_ref()
            .expect("training mode has ground truth");
        worst.push((
            "gt_future_states",
            compare(&format!("{name} gt"), ours_gt, &gt, 5, &[]),
        ));
    } else {
        assert!(ours.gt_future_states.is_none());
    }
    worst
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn golden_preprocess_pair_list_matches_reference() {
    let (Some(input), Some(files)) = (scenario(), reference_files()) else {
        return;
    };
    let builder = SceneBuilder::new(&input).unwrap();
    let mut ours: Vec<String> = builder
        .pairs(PairMode::Training)
        .unwrap()
        .iter()
        .map(|p| p.file_stem(&input.scenario_id))
        .collect();
    ours.sort();
    let reference: Vec<String> = files.iter().map(|f| stem(f)).collect();
    assert_eq!(ours, reference);
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn golden_preprocess_training_arrays_match_reference() {
    let (Some(input), Some(files)) = (scenario(), reference_files()) else {
        return;
    };
    assert!(!files.is_empty());
    let builder = SceneBuilder::new(&input).unwrap();
    let built = builder.build_all(PairMode::Training).unwrap();
    let mut worst: Vec<(&str, f32)> = Vec::new();
    for file in &files {
        let name = stem(file);
        let (_, arrays) = built
            .iter()
            .find(|(p, _)| p.file_stem(&input.scenario_id) == name)
            .unwrap_or_else(|| panic!("pair {name} not built"));
        let arrays = arrays.as_ref().unwrap_or_else(|e| panic!("{name}: {e}"));
        for (what, d) in check_pair(arrays, file, true) {
            match worst.iter_mut().find(|(w, _)| *w == what) {
                Some(entry) => entry.1 = entry.1.max(d),
                None => worst.push((what, d)),
            }
        }
    }
    for (what, d) in worst {
        println!("worst |ours - reference| {what}: {d:e}");
    }
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn golden_preprocess_test_mode_pair() {
    let (Some(input), Some(files)) = (scenario(), reference_files()) else {
        return;
    };
    let builder = SceneBuilder::new(&input).unwrap();
    let pairs = builder.pairs(PairMode::Test).unwrap();
    assert_eq!(pairs.len(), 1);
    let name = pairs[0].file_stem(&input.scenario_id);
    assert_eq!(name, "ee519cf571686d19_234_18_interest");
    let file = files
        .iter()
        .find(|f| stem(f) == name)
        .expect("reference file");
    let arrays = builder.build(pairs[0], PairMode::Test).unwrap();
    check_pair(&arrays, file, false);
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn golden_preprocess_scene_matches_from_npz() {
    let (Some(input), Some(files)) = (scenario(), reference_files()) else {
        return;
    };
    let builder = SceneBuilder::new(&input).unwrap();
    for file in &files {
        let reference = Scene::from_npz(file).unwrap();
        let name = stem(file);
        let pair = builder
            .pairs(PairMode::Training)
            .unwrap()
            .into_iter()
            .find(|p| p.file_stem(&input.scenario_id) == name)
            .unwrap();
        let ours = builder
            .build(pair, PairMode::Training)
            .unwrap()
            .to_scene()
            .unwrap();
        for (what, a, b) in [
            ("ego_state", ours.ego_state(), reference.ego_state()),
            (
                "neighbors_state",
                ours.neighbors_state(),
                reference.neighbors_state(),
            ),
            ("map_lanes", ours.map_lanes(), reference.map_lanes()),
            (
                "map_crosswalks",
                ours.map_crosswalks(),
                reference.map_crosswalks(),
            ),
        ] {
            assert_eq!(a.len(), b.len(), "{name} {what}");
            for (i, (x, y)) in a.iter().zip(b).enumerate() {
                assert!((x - y).abs() <= TOLERANCE, "{name} {what}[{i}]: {x} vs {y}");
            }
        }
        let (m, r) = (&ours.meta, &reference.meta);
        assert_eq!(m.name, r.name);
        assert_eq!(m.scenario_id, r.scenario_id);
        assert_eq!(m.pose, r.pose);
        assert_eq!(m.track_ids, r.track_ids);
        assert_eq!(m.object_types, r.object_types);
        let (gm, gr) = (
            m.ground_truth.as_ref().unwrap(),
            r.ground_truth.as_ref().unwrap(),
        );
        for (i, (x, y)) in gm.states.iter().zip(&gr.states).enumerate() {
            assert!((x - y).abs() <= TOLERANCE, "{name} gt[{i}]: {x} vs {y}");
        }
        // Real validity: every step the reference file marks valid (a non-zero row) is valid in
        // the scenario, and steps with all-zero rows are invalid here (raw zeros in WOMD).
        assert_eq!(gm.valid, gr.valid, "{name} ground-truth validity");
    }
}

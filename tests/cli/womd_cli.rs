//! `jam preprocess` end to end: the files it writes have the reference's names, keys, dtypes,
//! shapes and values.

use crate::common;

use candle_core::{DType, npy::NpzTensors};
use std::path::PathBuf;
use std::process::Command;

fn out_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("jam-preprocess-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn names(dir: &PathBuf) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn preprocess_cli_writes_the_reference_files() {
    let (Some(input), Some(reference)) = (
        common::fixture("womd/womd_scenario_input.tfrecord"),
        common::fixture("womd/reference"),
    ) else {
        return;
    };
    let out = out_dir("train");
    let status = Command::new(env!("CARGO_BIN_EXE_jam"))
        .arg("preprocess")
        .arg(&input)
        .arg("--out")
        .arg(&out)
        .status()
        .unwrap();
    assert!(status.success());
    assert_eq!(names(&out), names(&reference));
    for name in names(&reference) {
        let ours = NpzTensors::new(out.join(&name)).unwrap();
        let theirs = NpzTensors::new(reference.join(&name)).unwrap();
        let mut keys: Vec<String> = ours.names().into_iter().cloned().collect();
        let mut ref_keys: Vec<String> = theirs.names().into_iter().cloned().collect();
        keys.sort();
        ref_keys.sort();
        assert_eq!(keys, ref_keys, "{name}");
        for key in &ref_keys {
            let a = ours.get(key).unwrap().unwrap();
            let b = theirs.get(key).unwrap().unwrap();
            assert_eq!(a.dtype(), b.dtype(), "{name} {key}");
            assert_eq!(a.dims(), b.dims(), "{name} {key}");
            let a = a
                .to_dtype(DType::F64)
                .unwrap()
                .flatten_all()
                .unwrap()
                .to_vec1::<f64>()
                .unwrap();
            let b = b
                .to_dtype(DType::F64)
                .unwrap()
                .flatten_all()
                .unwrap()
                .to_vec1::<f64>()
                .unwrap();
            let worst = a
                .iter()
                .zip(&b)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max);
            assert!(worst <= 1e-4, "{name} {key}: worst difference {worst}");
        }
    }
    std::fs::remove_dir_all(&out).ok();
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn preprocess_cli_test_mode_writes_one_pair_and_fails_on_unusable_scenario() {
    let (Some(good), Some(bad)) = (
        common::fixture("womd/womd_scenario_input.tfrecord"),
        common::fixture("womd/motion_data_one_scenario.tfrecord"),
    ) else {
        return;
    };
    let out = out_dir("test");
    let run = |input: &PathBuf| {
        Command::new(env!("CARGO_BIN_EXE_jam"))
            .args(["preprocess", "--test-mode", "--out"])
            .arg(&out)
            .arg(input)
            .output()
            .unwrap()
    };
    let ok = run(&good);
    assert!(ok.status.success());
    assert_eq!(names(&out), ["ee519cf571686d19_234_18_interest.npz"]);
    let npz = NpzTensors::new(out.join("ee519cf571686d19_234_18_interest.npz")).unwrap();
    assert!(npz.get("gt_future_states").unwrap().is_none());
    let failed = run(&bad);
    assert!(!failed.status.success());
    let stderr = String::from_utf8_lossy(&failed.stderr);
    assert!(
        stderr.contains("637f20cafde22ff8") && stderr.contains("test mode"),
        "{stderr}"
    );
    assert_eq!(
        names(&out).len(),
        1,
        "nothing written for the unusable scenario"
    );
    std::fs::remove_dir_all(&out).ok();
}

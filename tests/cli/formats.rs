//! Hostile and unusual files for every format reader (npz, `.pth`, safetensors, JSON, metrics
//! configuration): each is read or refused with an error naming the limit or the thing, never
//! a panic, an abort or a memory bomb.
//!
//! The npz and `.pth` fixtures in `tests/formats_support/` are written by numpy and by
//! Python's own `zipfile` and `pickle` (`make_fixtures.py` there), not by our code; expected
//! values come from that script's definitions.

use candle_core::{DType, Device, Tensor};
use jam::metrics::{MeasurementStepConfig, MetricsCase, MotionMetricsConfig};
use jam::model::weights::Weights;
use jam::{Error, Predictor, Scene};
use std::path::PathBuf;

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/formats_support")
        .join(name)
}

fn example(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("examples")
        .join(name)
}

fn message<T>(r: Result<T, Error>) -> String {
    match r {
        Ok(_) => panic!("accepted"),
        Err(e) => e.to_string(),
    }
}

fn assert_contains(text: &str, parts: &[&str]) {
    for p in parts {
        assert!(text.contains(p), "`{p}` missing from: {text}");
    }
}

// ---------------------------------------------------------------- npz

/// `np.savez_compressed` of the example scene's arrays, laid out as the reference writes
/// them (twice the points, padding past them): read, sliced, and equal to the JSON scene.
#[test]
fn compressed_npz_reads_as_the_scene_it_was_written_from() {
    let expected = Scene::from_json(example("intersection.json")).unwrap();
    let scene = Scene::from_npz(fixture("pair_compressed.npz")).unwrap();
    assert_eq!(scene.arrays(), expected.arrays());
    assert_eq!(scene.meta.track_ids, expected.meta.track_ids);
    assert_eq!(scene.meta.object_types, expected.meta.object_types);
    assert_eq!(scene.meta.pose, expected.meta.pose);
    assert_eq!(scene.meta.name.as_deref(), Some("pair_compressed"));
    let bytes = std::fs::read(fixture("pair_compressed.npz")).unwrap();
    let from_bytes = Scene::from_npz_bytes(&bytes).unwrap();
    assert_eq!(from_bytes.arrays(), expected.arrays());
    assert_eq!(from_bytes.meta.name, None);
}

#[test]
fn npz_arrays_of_the_wrong_dtype_name_the_array_and_both_types() {
    let e = message(Scene::from_npz(fixture("ego_int32.npz")));
    assert_contains(
        &e,
        &["ego_int32.npz", "array `ego`", "int32", "expected float32"],
    );
    let e = message(Scene::from_npz(fixture("lanes_float64.npz")));
    assert_contains(&e, &["array `map_lanes`", "float64", "expected float32"]);
}

/// `np.savez` (stored entries) is read too; this file holds only `ego`.
#[test]
fn stored_npz_is_read_and_a_missing_array_is_named() {
    let e = message(Scene::from_npz(fixture("ego_stored.npz")));
    assert_contains(&e, &["ego_stored.npz", "array `neighbors` is missing"]);
}

#[test]
fn npz_shape_claims_are_checked_against_the_bytes() {
    let e = message(Scene::from_npz(fixture("claims_1e12.npz")));
    assert_contains(
        &e,
        &["array `ego`", "[1000000, 1000000]", "the array holds 8"],
    );
}

#[test]
fn npz_entries_claiming_more_than_deflate_can_encode_are_refused() {
    let e = Scene::from_npz(fixture("bomb.npz")).unwrap_err();
    assert!(
        matches!(
            &e,
            Error::Limit {
                name: "ZIP_MAX_DEFLATE_RATIO",
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn truncated_and_corrupt_npz_files_are_errors() {
    let bytes = std::fs::read(fixture("pair_compressed.npz")).unwrap();
    for cut in [0, 10, bytes.len() / 2, bytes.len() - 1] {
        assert!(
            Scene::from_npz_bytes(&bytes[..cut]).is_err(),
            "cut at {cut}"
        );
    }
    let mut corrupt = bytes.clone();
    corrupt[bytes.len() / 3] ^= 0x55;
    assert!(Scene::from_npz_bytes(&corrupt).is_err());
}

// ---------------------------------------------------------------- .pth

fn checkpoint(name: &str) -> Result<Weights, Error> {
    Weights::from_checkpoint(&fixture(name), DType::F32, &Device::Cpu)
}

fn values(w: &Weights, name: &str) -> Vec<f32> {
    let t = w.get_any(name).unwrap();
    t.to_dtype(DType::F32)
        .unwrap()
        .flatten_all()
        .unwrap()
        .to_vec1()
        .unwrap()
}

#[test]
fn a_small_checkpoint_gives_the_tensors_it_holds() {
    let w = checkpoint("tiny.pth").unwrap();
    let mut names: Vec<&String> = w.names().collect();
    names.sort();
    assert_eq!(names, ["a", "a_t", "count", "half", "slice"]);
    assert_eq!(w.get_any("a").unwrap().dims(), [2, 3]);
    assert_eq!(values(&w, "a"), [0.0, 1.0, 2.0, 3.0, 4.0, 5.0]);
    // The transpose view (stride (1, 3)) gathered in row-major order.
    assert_eq!(w.get_any("a_t").unwrap().dims(), [3, 2]);
    assert_eq!(values(&w, "a_t"), [0.0, 3.0, 1.0, 4.0, 2.0, 5.0]);
    assert_eq!(values(&w, "slice"), [2.0, 3.0, 4.0]);
    let count = w.get_any("count").unwrap();
    assert_eq!(count.dtype(), DType::I64);
    assert_eq!(count.to_vec1::<i64>().unwrap(), [7, -3]);
    // A half weight, converted to the compute dtype.
    let half = w.get_any("half").unwrap();
    assert_eq!(half.dtype(), DType::F32);
    assert_eq!(values(&w, "half"), [1.0, 2.0, 3.0, 4.0]);
    // The integer buffer is not a float weight.
    let e = message(w.get("count", &[2]));
    assert_contains(&e, &["weight `count`", "I64", "float"]);
}

#[test]
fn foreign_globals_are_refused_by_name_and_never_run() {
    let e = message(checkpoint("os_system.pth"));
    assert_contains(&e, &["os_system.pth", "`posix.system` is not allowed"]);
    assert!(!PathBuf::from("jam_pickle_ran").exists());
    let e = message(checkpoint("unknown_global.pth"));
    assert_contains(&e, &["`__main__.Unknown` is not allowed"]);
    let e = message(checkpoint("rebuild_from_type_v2.pth"));
    assert_contains(
        &e,
        &["`torch._tensor._rebuild_from_type_v2` is not allowed"],
    );
}

#[test]
fn malformed_storages_and_tensors_are_named() {
    let e = message(checkpoint("short_storage_tuple.pth"));
    assert_contains(&e, &["persistent id has 5 fields", "this one has 3"]);
    let e = message(checkpoint("missing_storage.pth"));
    assert_contains(
        &e,
        &[
            "tensor `module.b`",
            "storage `5`",
            "missing_storage/data/5",
            "missing",
        ],
    );
    let e = message(checkpoint("claims_1e12_elements.pth"));
    assert_contains(
        &e,
        &["tensor `module.b`", "more elements than its storage `0`"],
    );
    let e = message(checkpoint("storage_claims_1e12.pth"));
    assert_contains(
        &e,
        &[
            "storage `3` claims 1000000000000 elements",
            "holds 24 bytes",
        ],
    );
}

#[test]
fn deep_and_self_doubling_pickles_are_bounded() {
    let e = checkpoint("deep.pth").err().expect("accepted");
    assert!(
        matches!(
            &e,
            Error::Limit {
                name: "PICKLE_MAX_DEPTH",
                value: 257,
                ..
            }
        ),
        "{e}"
    );
    // 106 doublings: shared, not copied, so it runs in microseconds to a plain error.
    let e = message(checkpoint("memo_doubler.pth"));
    assert_contains(&e, &["the checkpoint is a tuple, expected a dict"]);
}

/// A flipped bit in a stored storage entry is caught by its CRC.
#[test]
fn corrupt_storages_fail_their_crc() {
    let mut bytes = std::fs::read(fixture("tiny.pth")).unwrap();
    let storage: Vec<u8> = (0..6).flat_map(|i| (i as f32).to_le_bytes()).collect();
    let at = bytes
        .windows(storage.len())
        .position(|w| w == storage.as_slice())
        .expect("storage 0 in the archive");
    bytes[at + 5] ^= 1;
    let e = message(Weights::from_checkpoint_bytes(
        &bytes,
        DType::F32,
        &Device::Cpu,
    ));
    assert_contains(&e, &["entry `tiny/data/0`", "CRC mismatch"]);
}

#[test]
fn truncated_checkpoints_are_errors() {
    let bytes = std::fs::read(fixture("tiny.pth")).unwrap();
    for cut in [0, 4, 100, bytes.len() / 2, bytes.len() - 1] {
        let r = Weights::from_checkpoint_bytes(&bytes[..cut], DType::F32, &Device::Cpu);
        assert!(r.is_err(), "cut at {cut}");
    }
}

// ---------------------------------------------------------------- safetensors

fn shipped_weights() -> Vec<(String, Tensor)> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("weights/jam_paper_f16.safetensors");
    let mut v: Vec<_> = candle_core::safetensors::load(path, &Device::Cpu)
        .unwrap()
        .into_iter()
        .collect();
    v.sort_by(|a, b| a.0.cmp(&b.0));
    v
}

fn save(tensors: Vec<(String, Tensor)>) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("w.safetensors");
    safetensors::serialize_to_file(tensors, None, &path).unwrap();
    (dir, path)
}

/// A safetensors file written by hand from the format's definition (`make_fixtures.py`).
#[test]
fn a_small_safetensors_file_gives_its_tensors() {
    let w =
        Weights::from_safetensors(&fixture("small.safetensors"), DType::F32, &Device::Cpu).unwrap();
    assert_eq!(values(&w, "w32"), [1.0, 2.0, 3.0, 4.0]);
    assert_eq!(w.get_any("w32").unwrap().dims(), [2, 2]);
    assert_eq!(values(&w, "w16"), [0.5, 1.5, 2.5]);
    assert_eq!(w.get_any("w16").unwrap().dtype(), DType::F32);
    let count = w.get_any("count").unwrap();
    assert_eq!(count.to_vec1::<i64>().unwrap(), [7, -3]);
    let mask = w.get_any("mask").unwrap();
    assert_eq!(mask.to_vec1::<u8>().unwrap(), [1, 2]);
    let e = message(w.get("mask", &[2]));
    assert_contains(&e, &["weight `mask`", "U8"]);
}

/// The weight the compute dtype used to be taken from, stored as u8: named at load time.
#[test]
fn an_integer_weight_where_a_float_is_expected_is_named() {
    let name = "encoder.agent_encoder.type_emb.weight";
    let tensors = shipped_weights()
        .into_iter()
        .map(|(n, t)| {
            let t = if n == name {
                t.to_dtype(DType::U8).unwrap()
            } else {
                t
            };
            (n, t)
        })
        .collect();
    let (_dir, path) = save(tensors);
    let e = Predictor::from_safetensors(&path, &Device::Cpu)
        .err()
        .expect("accepted");
    assert!(matches!(&e, Error::Config(_)), "{e}");
    assert_contains(&e.to_string(), &[name, "U8"]);
}

#[test]
fn unsupported_safetensors_dtypes_are_named() {
    let t = Tensor::zeros(4, DType::F32, &Device::Cpu)
        .unwrap()
        .to_dtype(DType::F8E4M3)
        .unwrap();
    let (_dir, path) = save(vec![("w".to_string(), t)]);
    let e = message(Weights::from_safetensors(&path, DType::F32, &Device::Cpu));
    assert_contains(&e, &["tensor `w`", "F8_E4M3", "not supported"]);
}

#[test]
fn safetensors_header_claims_are_checked() {
    // A header length larger than the file.
    let mut bytes = 1000u64.to_le_bytes().to_vec();
    bytes.extend(b"{}");
    let e = message(Weights::from_safetensors_bytes(
        &bytes,
        DType::F32,
        &Device::Cpu,
    ));
    assert_contains(&e, &["1000-byte header", "only 2 bytes follow"]);
    // A header present but over the limit.
    let len = jam::limits::SAFETENSORS_MAX_HEADER_BYTES + 1;
    let mut bytes = len.to_le_bytes().to_vec();
    bytes.resize(8 + len as usize, b' ');
    let e = Weights::from_safetensors_bytes(&bytes, DType::F32, &Device::Cpu)
        .err()
        .expect("accepted");
    assert!(
        matches!(
            &e,
            Error::Limit {
                name: "SAFETENSORS_MAX_HEADER_BYTES",
                ..
            }
        ),
        "{e}"
    );
    // An offset far past the data.
    let header = br#"{"w":{"dtype":"F32","shape":[2],"data_offsets":[0,18446744073709551615]}}"#;
    let mut bytes = (header.len() as u64).to_le_bytes().to_vec();
    bytes.extend(header);
    bytes.extend([0u8; 8]);
    let e = message(Weights::from_safetensors_bytes(
        &bytes,
        DType::F32,
        &Device::Cpu,
    ));
    assert_contains(&e, &["tensor `w` ends at byte 18446744073709551615"]);
}

// ---------------------------------------------------------------- candle errors

/// candle puts a backtrace into its errors' text when `RUST_BACKTRACE` is set; ours drop it.
#[test]
fn candle_errors_lose_their_backtraces() {
    let inner = candle_core::Error::Msg("the message".into());
    let wrapped = candle_core::Error::WithBacktrace {
        inner: Box::new(inner),
        backtrace: Box::new(std::backtrace::Backtrace::force_capture()),
    };
    assert!(wrapped.to_string().lines().count() > 1);
    assert_eq!(Error::from(wrapped).to_string(), "the message");
    let in_context = candle_core::Error::Context {
        inner: Box::new(candle_core::Error::WithBacktrace {
            inner: Box::new(candle_core::Error::Msg("deep".into())),
            backtrace: Box::new(std::backtrace::Backtrace::force_capture()),
        }),
        context: Box::new("while loading"),
    };
    assert_eq!(Error::from(in_context).to_string(), "while loading\ndeep");
}

/// The CLI prints messages alone, one line each, with `RUST_BACKTRACE=1` too.
#[test]
fn cli_errors_are_one_line_with_backtraces_enabled() {
    let dir = tempfile::tempdir().unwrap();
    let runs: [(&[&str], &str); 2] = [
        (
            &["export-weights", "os_system.pth", "out.safetensors"],
            "`posix.system` is not allowed",
        ),
        (
            &["predict", "--npz", "ego_int32.npz"],
            "array `ego`: dtype int32",
        ),
    ];
    for (args, expected) in runs {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_jam"))
            .args(args)
            .current_dir(fixture(""))
            .env("RUST_BACKTRACE", "1")
            .env("TMPDIR", dir.path())
            .output()
            .unwrap();
        assert!(!out.status.success(), "{args:?} succeeded");
        let stderr = String::from_utf8_lossy(&out.stderr);
        // Every line is an error message (`jam predict` reports the file, then the total).
        assert!(
            stderr.lines().all(|l| l.starts_with("error: ")),
            "{args:?}: {stderr}"
        );
        assert!(
            stderr.lines().next().is_some_and(|l| l.contains(expected)),
            "{args:?}: {stderr}"
        );
        assert!(!fixture("out.safetensors").exists());
    }
}

// ---------------------------------------------------------------- JSON

#[test]
fn deep_and_huge_json_is_a_named_limit() {
    let deep = format!(
        "{{\"ego_state\": {}{}}}",
        "[".repeat(100_000),
        "]".repeat(100_000)
    );
    let e = Scene::from_json_str(&deep).unwrap_err();
    assert!(
        matches!(
            &e,
            Error::Limit {
                name: "JSON_MAX_DEPTH",
                value: 100_001,
                ..
            }
        ),
        "{e}"
    );
    let e = MetricsCase::from_json_str(&deep).unwrap_err();
    assert!(
        matches!(
            &e,
            Error::Limit {
                name: "JSON_MAX_DEPTH",
                ..
            }
        ),
        "{e}"
    );
    let dir = tempfile::tempdir().unwrap();
    let big = dir.path().join("big.json");
    std::fs::write(
        &big,
        vec![b' '; jam::limits::SCENE_JSON_MAX_BYTES as usize + 1],
    )
    .unwrap();
    let e = Scene::from_json(&big).unwrap_err();
    assert!(
        matches!(&e, Error::Limit { name: "SCENE_JSON_MAX_BYTES", input, .. } if input.contains("big.json")),
        "{e}"
    );
}

// ---------------------------------------------------------------- metrics configuration

#[test]
fn metrics_configs_that_would_index_past_or_wrap_are_errors() {
    let base = MotionMetricsConfig::default;
    let step = |s| MeasurementStepConfig {
        measurement_step: s,
        lateral_miss_threshold: 1.0,
        longitudinal_miss_threshold: 2.0,
    };
    let limited = [
        (
            MotionMetricsConfig {
                track_history_samples: usize::MAX,
                ..base()
            },
            "METRICS_MAX_TRACK_SAMPLES",
        ),
        (
            MotionMetricsConfig {
                track_future_samples: usize::MAX / 2,
                ..base()
            },
            "METRICS_MAX_TRACK_SAMPLES",
        ),
        (
            MotionMetricsConfig {
                track_steps_per_second: usize::MAX,
                ..base()
            },
            "METRICS_MAX_STEPS_PER_SECOND",
        ),
    ];
    for (c, limit) in limited {
        let e = c.validate().unwrap_err();
        assert!(
            matches!(&e, Error::Limit { name, .. } if *name == limit),
            "{e}"
        );
    }
    let invalid = [
        MotionMetricsConfig {
            track_future_samples: 0,
            step_configurations: vec![],
            ..base()
        },
        MotionMetricsConfig {
            track_future_samples: 0,
            ..base()
        },
        // One prediction point: the overlap heading needs two.
        MotionMetricsConfig {
            track_future_samples: 5,
            step_configurations: vec![step(0)],
            ..base()
        },
        MotionMetricsConfig {
            step_configurations: vec![],
            ..base()
        },
        MotionMetricsConfig {
            speed_scale_lower: 0.0,
            ..base()
        },
        MotionMetricsConfig {
            speed_scale_upper: f32::NAN,
            ..base()
        },
        MotionMetricsConfig {
            speed_lower_bound: f32::NEG_INFINITY,
            speed_upper_bound: f32::INFINITY,
            ..base()
        },
    ];
    for c in invalid {
        let e = c.validate().unwrap_err();
        assert!(matches!(&e, Error::Invalid(_)), "{c:?}: {e}");
    }
    // The same through JSON, as `jam metrics` reads it.
    let e =
        MetricsCase::from_json_str(r#"{"config": {"track_future_samples": 0}, "scenarios": []}"#)
            .unwrap_err();
    assert!(e.to_string().contains("prediction points"), "{e}");
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("config.json");
    std::fs::write(&path, r#"{"track_history_samples": 18446744073709551615}"#).unwrap();
    let e = MotionMetricsConfig::from_json_file(&path).unwrap_err();
    assert!(
        matches!(
            &e,
            Error::Limit {
                name: "METRICS_MAX_TRACK_SAMPLES",
                ..
            }
        ),
        "{e}"
    );
}

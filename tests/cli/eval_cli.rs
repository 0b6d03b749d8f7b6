//! `jam eval` on the shared WOMD scenarios: the table, the skipped pair, the same report for
//! any number of workers, the numbers against the reference model's own outputs, bad inputs.

use crate::common;

use candle_core::{IndexOp, Tensor};
use common::{fixture, load_tensors};
use jam::eval::{EvalReport, SkipStage, eval_tracks};
use jam::metrics::{EvalScenario, MetricsAccumulator, MotionMetricsConfig};
use jam::scene::PairMode;
use jam::scene::scenario_pairs;
use jam::{JointModes, RawOutputs};
use std::path::PathBuf;
use std::process::{Command, Output};

/// The test-style pair of `ee519cf571686d19` (the reference's `--test` output).
const INTEREST_PAIR: &str = "ee519cf571686d19_234_18_interest";

fn jam(args: &[&std::ffi::OsStr]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_jam"))
        .arg("eval")
        .args(args)
        .output()
        .expect("run jam")
}

fn os<P: AsRef<std::ffi::OsStr> + ?Sized>(p: &P) -> &std::ffi::OsStr {
    p.as_ref()
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// Both shared scenario files, in a fixed order, or `None` without the fixtures.
fn shared_scenarios() -> Option<[PathBuf; 2]> {
    Some([
        fixture("womd/womd_scenario_input.tfrecord")?,
        fixture("womd/motion_data_one_scenario.tfrecord")?,
    ])
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn eval_prints_the_table_and_reports_the_skipped_pair() {
    let Some([ee519, f637]) = shared_scenarios() else {
        return;
    };
    let out = jam(&[os(&ee519), os(&f637)]);
    let (stdout, stderr) = (text(&out.stdout), text(&out.stderr));
    assert!(out.status.success(), "{stdout}\n{stderr}");
    println!("{stdout}\n{stderr}");
    // The interest pair is a pedestrian (234) and a vehicle (18): the pedestrian buckets.
    for row in [
        "TYPE_PEDESTRIAN_5 (3 s)",
        "TYPE_PEDESTRIAN_9 (5 s)",
        "TYPE_PEDESTRIAN_15 (8 s)",
        "All (Avg)",
    ] {
        assert!(stdout.contains(row), "{row} missing:\n{stdout}");
    }
    assert!(!stdout.contains("TYPE_VEHICLE"), "{stdout}");
    assert!(
        stdout.contains("2 files, 2 records, 2 scenarios: 1 pairs scored, 1 skipped"),
        "{stdout}"
    );
    // 637f… makes the reference's test mode crash; it is skipped with the reason.
    assert!(stderr.contains("637f20cafde22ff8"), "{stderr}");
    assert!(
        stderr.contains("test mode needs 2 tracks_to_predict"),
        "{stderr}"
    );
    // No progress bar when stderr is not a terminal: only the skip line.
    assert_eq!(stderr.lines().count(), 1, "{stderr}");

    let out = jam(&[os(&ee519), os(&f637), os("--json")]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let report: EvalReport = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(report.counts.pairs_scored, 1);
    assert_eq!(report.counts.skipped, 1);
    assert_eq!(report.counts.input_errors, 0);
    assert_eq!(report.metrics.scenarios, 1);
    let [skipped] = &report.skipped[..] else {
        panic!("{:?}", report.skipped)
    };
    assert_eq!(skipped.scenario_id.as_deref(), Some("637f20cafde22ff8"));
    assert_eq!(skipped.stage, SkipStage::Scenario);
    assert_eq!(skipped.record, Some(0));
    assert!(skipped.error.contains("test mode"), "{}", skipped.error);
    // The metrics schema is `jam metrics --json`'s.
    let value: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(value["breakdown"]["TYPE_PEDESTRIAN_5"]["min_ade"].is_f64());
    assert!(value["avg"]["soft_map"].is_f64());
    assert_eq!(value["skipped"][0]["pair"], serde_json::Value::Null);
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn jobs_do_not_change_the_report() {
    let Some([ee519, f637]) = shared_scenarios() else {
        return;
    };
    // Five records, three of them scorable, shared out among the workers.
    let files = [&ee519, &f637, &ee519, &ee519, &f637];
    let run = |jobs: &str| {
        let mut args: Vec<&std::ffi::OsStr> = files.iter().map(|p| os(*p)).collect();
        args.extend([os("--json"), os("--jobs"), os(jobs)]);
        let out = jam(&args);
        assert!(out.status.success(), "jobs {jobs}: {}", text(&out.stderr));
        out.stdout
    };
    let one = run("1");
    let report: EvalReport = serde_json::from_slice(&one).unwrap();
    assert_eq!(report.counts.pairs_scored, 3);
    assert_eq!(report.counts.skipped, 2);
    assert_eq!(report.skipped[1].file, f637.display().to_string());
    assert_eq!(text(&one), text(&run("2")));
    assert_eq!(text(&one), text(&run("3")));
}

fn flat(t: &Tensor) -> Vec<f32> {
    t.flatten_all().unwrap().to_vec1::<f32>().unwrap()
}

/// The numbers `jam eval` reports for the interest pair of `ee519cf571686d19` are what the
/// metrics give for the *reference model's* outputs for that pair (the golden batch row), fed
/// through the same path: JointModes in the scene's pose, every track of the scenario.
///
/// Tolerance: our network matches the reference's positions to ≤ 1e-4 m (the golden tests'
/// bound; ~1e-5 measured), and rotating into the global frame keeps distances, so minADE and
/// minFDE may differ by that much. Miss and overlap rates and (soft) mAP are counts of
/// thresholded events: a 1e-5 m change does not flip them here, so they must be equal.
#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn eval_numbers_match_the_metrics_of_the_reference_outputs() {
    let (Some(tf), Some(weights), Some(golden)) = (
        fixture("womd/womd_scenario_input.tfrecord"),
        fixture("golden/jam_paper.safetensors"),
        fixture("golden/womd_ee519cf571686d19.safetensors"),
    ) else {
        return;
    };
    let row = common::golden_pairs(&golden)
        .iter()
        .position(|p| p == INTEREST_PAIR)
        .expect("the interest pair is in the golden batch");
    let g = load_tensors(&golden);
    let input = jam::sources::womd::read_scenarios(&tf)
        .unwrap()
        .next()
        .unwrap()
        .unwrap();
    let pairs = scenario_pairs(&input, PairMode::Test).unwrap();
    let [pair] = &pairs[..] else {
        panic!("one test pair expected")
    };
    assert_eq!(pair.name, INTEREST_PAIR);
    let scene = pair.scene.as_ref().unwrap();
    // The test-mode scene is the golden row's input (the reference writes the same arrays; the
    // builder's velocities may differ from them in the last bit).
    let golden_ego = flat(&g["ego_state"].i(row).unwrap());
    let d = scene
        .ego_state()
        .iter()
        .zip(&golden_ego)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0f32, f32::max);
    assert!(d <= 1e-5, "ego_state differs from the golden row by {d:e}");
    let raw = RawOutputs {
        marginal_interactions: flat(&g["out.marginal_interactions"].i(row).unwrap()),
        marginal_scores: flat(&g["out.marginal_scores"].i(row).unwrap()),
        joint_interactions: flat(&g["out.joint_interactions"].i(row).unwrap()),
        joint_scores: flat(&g["out.joint_scores"].i(row).unwrap()),
        marginal_modes: 64,
        joint_modes: 6,
        future_len: 80,
    };
    let reference = JointModes::from_raw(scene, raw);
    let config = MotionMetricsConfig::default();
    let scenario =
        EvalScenario::from_joint_modes(&reference, eval_tracks(&input).unwrap(), &config).unwrap();
    assert_eq!(scenario.predicted_ids, [2694, 625]);
    assert_eq!(scenario.tracks.len(), 257);
    let mut acc = MetricsAccumulator::new(config).unwrap();
    acc.add(&scenario).unwrap();
    let expected = acc.finish();

    let out = jam(&[os("--json"), os("--weights"), os(&weights), os(&tf)]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let ours: EvalReport = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(ours.counts.pairs_scored, 1);
    assert!(ours.skipped.is_empty());
    let names = |r: &jam::metrics::MetricsReport| r.breakdown.keys().cloned().collect::<Vec<_>>();
    assert_eq!(names(&ours.metrics), names(&expected));
    assert_eq!(expected.breakdown.len(), 3);
    let mut worst = 0.0f64;
    for (bucket, e) in &expected.breakdown {
        let o = &ours.metrics.breakdown[bucket];
        println!(
            "{bucket}: ours {o:?}\n{:>w$}  reference {e:?}",
            "",
            w = bucket.len()
        );
        assert!(e.min_ade > 0.1, "a non-trivial error to compare: {e:?}");
        for (what, a, b) in [
            ("min_ade", o.min_ade, e.min_ade),
            ("min_fde", o.min_fde, e.min_fde),
        ] {
            let d = (a - b).abs();
            worst = worst.max(d);
            assert!(
                d <= 1e-4,
                "{bucket} {what}: ours {a}, reference {b} (|d| = {d:e})"
            );
        }
        assert_eq!(o.miss_rate, e.miss_rate, "{bucket} miss_rate");
        assert_eq!(o.overlap_rate, e.overlap_rate, "{bucket} overlap_rate");
        assert_eq!(o.map, e.map, "{bucket} mAP");
        assert_eq!(o.soft_map, e.soft_map, "{bucket} soft mAP");
    }
    println!("worst |minADE/minFDE difference|: {worst:.3e} m");
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn missing_and_corrupt_files_are_clear_errors() {
    let tmp = tempfile::tempdir().unwrap();
    let missing = tmp.path().join("no_such.tfrecord");
    let out = jam(&[os(&missing)]);
    let stderr = text(&out.stderr);
    assert!(!out.status.success());
    assert!(
        stderr.contains("no_such.tfrecord") && stderr.contains("No such file"),
        "{stderr}"
    );
    assert!(out.stdout.is_empty());

    // Garbage: the first record's length checksum does not match.
    let garbage = tmp.path().join("garbage.tfrecord");
    std::fs::write(&garbage, b"this is not a TFRecord file at all").unwrap();
    let out = jam(&[os(&garbage)]);
    let stderr = text(&out.stderr);
    assert!(!out.status.success());
    assert!(stderr.contains("garbage.tfrecord"), "{stderr}");
    assert!(stderr.contains("checksum mismatch"), "{stderr}");
    assert!(stderr.contains("nothing could be scored"), "{stderr}");

    // A truncated copy of a real file, after a good one: the good one is scored, the broken one
    // is reported, and the command fails.
    let Some(tf) = fixture("womd/womd_scenario_input.tfrecord") else {
        return;
    };
    let bytes = std::fs::read(&tf).unwrap();
    let truncated = tmp.path().join("truncated.tfrecord");
    std::fs::write(&truncated, &bytes[..bytes.len() / 2]).unwrap();
    let out = jam(&[os(&tf), os(&truncated), os("--json")]);
    let stderr = text(&out.stderr);
    assert!(!out.status.success());
    assert!(stderr.contains("truncated.tfrecord") && stderr.contains("truncated data"));
    assert!(stderr.contains("could not be read"), "{stderr}");
    let report: EvalReport = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(report.counts.pairs_scored, 1);
    assert_eq!(report.counts.input_errors, 1);
    assert_eq!(report.skipped[0].stage, SkipStage::Read);

    // A bad metrics configuration.
    let config = tmp.path().join("config.json");
    std::fs::write(&config, r#"{"max_predictions": 0}"#).unwrap();
    let out = jam(&[os(&tf), os("--config"), os(&config)]);
    assert!(!out.status.success());
    assert!(text(&out.stderr).contains("max_predictions"));
}

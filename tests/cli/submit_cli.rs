//! `jam submit` on the shared WOMD scenarios: the interactive-style scenario is submitted with
//! the 16 selected steps in the global frame as `jam predict` writes them, the archive is the
//! same for any number of workers, `--check` reads it back, and the scenarios that cannot be
//! submitted are reported with their reasons.

use crate::common;

use common::{fixture, os, text};
use jam::sinks::predictions::PredictionFile;
use jam::sinks::submit::archive::{ArchiveMember, read_archive};
use jam::sinks::submit::proto::{MotionChallengeSubmission, PredictionKind, SubmissionType};
use jam::sinks::submit::{format_parameter_count, parameter_count};
use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::Output;

fn jam(args: &[&OsStr]) -> Output {
    common::run_bin(env!("CARGO_BIN_EXE_jam"), args)
}

/// `jam submit FILES --out OUT` with the required metadata and `extra`.
fn submit(files: &[&Path], out: &Path, extra: &[&str]) -> Output {
    let mut args: Vec<&OsStr> = vec![os("submit")];
    args.extend(files.iter().map(|f| f.as_os_str()));
    args.extend([os("--out"), os(out)]);
    args.extend([os("--account-name"), os("me@example.com")]);
    args.extend([os("--method-name"), os("JAM-rs test")]);
    args.extend(extra.iter().map(os));
    jam(&args)
}

fn members(path: &Path) -> Vec<ArchiveMember> {
    let mut out = Vec::new();
    let mut each = |m| {
        out.push(m);
        Ok(())
    };
    read_archive(path, &mut each, &mut |n| panic!("unexpected entry {n}")).unwrap();
    out
}

/// The three shared scenario files: (interactive-style, ee519, 637f).
fn shared() -> Option<(PathBuf, PathBuf, PathBuf)> {
    Some((
        fixture("womd/womd_interactive_style.tfrecord")?,
        fixture("womd/womd_scenario_input.tfrecord")?,
        fixture("womd/motion_data_one_scenario.tfrecord")?,
    ))
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn the_interactive_scenario_is_submitted_as_jam_predict_predicts_it() {
    let Some((interactive, _, _)) = shared() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("submission.tar.gz");
    let run = submit(
        &[&interactive],
        &out,
        &[
            "--authors",
            "A B,C D",
            "--public-model-names",
            "none-1,none-2",
        ],
    );
    let stdout = text(&run.stdout);
    assert!(run.status.success(), "{stdout}\n{}", text(&run.stderr));
    assert!(stdout.contains("result: valid"), "{stdout}");

    let predicted = dir.path().join("predict.json");
    let raw = dir.path().join("raw.safetensors");
    let p = jam(&[
        os("predict"),
        os("--scenario"),
        os(&interactive),
        os("--test-mode"),
        os("--out"),
        os(&predicted),
        os("--raw-out"),
        os(&raw),
    ]);
    assert!(p.status.success(), "{}", text(&p.stderr));
    let file: PredictionFile = serde_json::from_slice(&std::fs::read(&predicted).unwrap()).unwrap();
    let [pair] = &file.predictions[..] else {
        panic!("one pair expected: {:?}", file.errors)
    };

    let read = members(&out);
    let [member] = &read[..] else {
        panic!("one member expected")
    };
    assert_eq!(member.name, "submission_00000.bin");
    let s = &member.submission;
    // Metadata: every required field set, the parameter count from the weights.
    assert_eq!(
        s.submission_type,
        Some(SubmissionType::InteractionPrediction as i32)
    );
    assert_eq!(s.account_name.as_deref(), Some("me@example.com"));
    assert_eq!(s.unique_method_name.as_deref(), Some("JAM-rs test"));
    assert_eq!(s.authors, ["A B", "C D"]);
    assert_eq!(s.public_model_names, ["none-1", "none-2"]);
    assert_eq!(s.uses_lidar_data, Some(false));
    assert_eq!(s.uses_camera_data, Some(false));
    assert_eq!(s.uses_public_model_pretraining, Some(false));
    // The default weights are the shipped trained model (2 encoder layers): 9,043,330
    // parameters as PyTorch counts them (`training/train.py`'s config.json).
    assert_eq!(s.num_model_parameters.as_deref(), Some("9.04M"));
    assert_eq!(s.affiliation, None);

    let [entry] = &s.scenario_predictions[..] else {
        panic!("one scenario entry expected")
    };
    assert_eq!(entry.scenario_id.as_deref(), Some("ee519cf571686d19"));
    let Some(PredictionKind::JointPrediction(joint)) = &entry.prediction_set else {
        panic!("a joint prediction expected")
    };
    assert_eq!(joint.joint_trajectories.len(), 6);
    // The test pair is (234, 18): agent 0 is track 2694, agent 1 track 625.
    assert_eq!(pair.track_ids, Some([2694, 625]));
    let pose = pair.pose.expect("the scene pose");
    let raw = candle_core::safetensors::load(&raw, &candle_core::Device::Cpu).unwrap();
    let joint_raw = raw["joint_interactions"]
        .flatten_all()
        .unwrap()
        .to_vec1::<f32>()
        .unwrap();
    assert_eq!(joint_raw.len(), 2 * 6 * 80 * 4);
    let mut worst = 0.0f64;
    for (j, mode) in joint.joint_trajectories.iter().enumerate() {
        // Network order: entry mode j is the prediction's mode with index j.
        let record = pair.modes.iter().find(|m| m.index == j).unwrap();
        assert_eq!(mode.confidence, Some(record.probability), "mode {j}");
        assert_eq!(mode.trajectories.len(), 2);
        for (a, object) in mode.trajectories.iter().enumerate() {
            assert_eq!(object.object_id.map(i64::from), record.agents[a].track_id);
            let t = object.trajectory.as_ref().unwrap();
            assert_eq!(t.center_x.len(), 16);
            assert_eq!(t.center_y.len(), 16);
            for i in 0..16 {
                // Scenario step 15 + 5i is future step 4 + 5i of `jam predict`'s 80.
                let step = 5 * i + 4;
                assert_eq!(t.center_x[i], record.agents[a].x[step] as f32, "mode {j}");
                assert_eq!(t.center_y[i], record.agents[a].y[step] as f32, "mode {j}");
                // And, independently, from the raw network output (scene frame, network
                // order) and agent 0's pose: global = pose + R(heading) · scene, in f64.
                let off = ((a * 6 + j) * 80 + step) * 4;
                let (sx, sy) = (joint_raw[off] as f64, joint_raw[off + 1] as f64);
                let (s, c) = pose.heading.sin_cos();
                let gx = pose.x + c * sx - s * sy;
                let gy = pose.y + s * sx + c * sy;
                worst = worst
                    .max((t.center_x[i] as f64 - gx).abs())
                    .max((t.center_y[i] as f64 - gy).abs());
            }
        }
    }
    // f32 rounding of coordinates of a few thousand metres: half an ulp is 2.4e-4 m.
    assert!(worst <= 5e-4, "global frame differs by {worst} m");
    // The confidences are a softmax over the modes.
    let total: f32 = joint
        .joint_trajectories
        .iter()
        .map(|m| m.confidence.unwrap())
        .sum();
    assert!((total - 1.0).abs() < 1e-5, "{total}");

    // --check reads it back, with and without the scenarios.
    let check = jam(&[os("submit"), os("--check"), os(&out)]);
    let summary = text(&check.stdout);
    assert!(check.status.success(), "{summary}");
    for line in [
        "scenarios: 1 (1 valid, 0 invalid)",
        "modes: 6 modes: 1",
        "num_model_parameters: 9.04M",
        "account_name: me@example.com",
        "result: valid",
    ] {
        assert!(summary.contains(line), "{line} missing:\n{summary}");
    }
    let check = jam(&[os("submit"), os("--check"), os(&out), os(&interactive)]);
    let summary = text(&check.stdout);
    assert!(check.status.success(), "{summary}");
    assert!(
        summary.contains("ids equal to the scenario's tracks_to_predict: 1 of 1 checked"),
        "{summary}"
    );
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn the_archive_is_the_same_for_every_number_of_workers() {
    let Some((interactive, ee519, f637)) = shared() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let files = [&*ee519, &*interactive, &*f637];
    let run = |jobs: &str| {
        let out = dir.path().join(format!("jobs{jobs}.tar.gz"));
        let r = submit(&files, &out, &["--allow-missing", "--jobs", jobs]);
        assert!(r.status.success(), "jobs {jobs}: {}", text(&r.stderr));
        (std::fs::read(&out).unwrap(), text(&r.stderr))
    };
    let (one, stderr) = run("1");
    let (three, stderr3) = run("3");
    assert_eq!(one, three);
    assert_eq!(stderr, stderr3, "the same reports in the same order");
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn scenarios_that_cannot_be_submitted_are_reported_with_their_reason() {
    let Some((interactive, ee519, f637)) = shared() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s.tar.gz");
    // ee519… lists 4 tracks to predict: its test pair is not what the challenge asks for.
    let r = submit(&[&ee519], &out, &[]);
    let stderr = text(&r.stderr);
    assert!(!r.status.success());
    assert!(
        stderr.contains("ee519cf571686d19 (validate)")
            && stderr.contains("not the scenario's tracks_to_predict [625, 2694, 2677, 635]"),
        "{stderr}"
    );
    assert!(stderr.contains("nothing to submit"), "{stderr}");
    assert!(!out.exists());
    // 637f… has no test-style pair (the reference's test mode crashes on it).
    let r = submit(&[&f637], &out, &[]);
    let stderr = text(&r.stderr);
    assert!(!r.status.success());
    assert!(
        stderr.contains("637f20cafde22ff8 (pair)") && stderr.contains("test mode needs 2"),
        "{stderr}"
    );
    // With a good one: nothing is written unless --allow-missing.
    let all = [&*interactive, &*ee519, &*f637];
    let r = submit(&all, &out, &[]);
    let stderr = text(&r.stderr);
    assert!(!r.status.success());
    assert!(
        stderr.contains("2 of 3 records cannot be submitted") && stderr.contains("--allow-missing"),
        "{stderr}"
    );
    assert!(!out.exists());
    assert!(!dir.path().join("s.tar.gz.partial").exists());
    let r = submit(&all, &out, &["--allow-missing"]);
    assert!(r.status.success(), "{}", text(&r.stderr));
    assert!(text(&r.stdout).contains("1 scenarios in 1 member(s), 2 not submitted"));
    assert_eq!(members(&out)[0].submission.scenario_predictions.len(), 1);
    // --check with 637f… among the scenarios: it has no entry.
    let check = jam(&[
        os("submit"),
        os("--check"),
        os(&out),
        os(&interactive),
        os(&f637),
    ]);
    assert!(!check.status.success());
    assert!(text(&check.stdout).contains("scenarios without an entry: 1\n  637f20cafde22ff8"));
    assert!(text(&check.stderr).contains("1 of the given scenarios have no entry"));
    // Missing metadata is refused before anything is predicted.
    let r = jam(&[os("submit"), os(&interactive), os("--out"), os(&out)]);
    let stderr = text(&r.stderr);
    assert!(!r.status.success());
    assert!(
        stderr.contains("account_name is not set") && stderr.contains("unique_method_name"),
        "{stderr}"
    );
}

#[test]
fn check_refuses_a_broken_or_invalid_archive() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.tar.gz");
    std::fs::write(&bad, b"not an archive").unwrap();
    let r = jam(&[os("submit"), os("--check"), os(&bad)]);
    assert!(!r.status.success());
    assert!(
        text(&r.stderr).contains("bad.tar.gz"),
        "{}",
        text(&r.stderr)
    );

    // An archive of the reference script's metadata: 'N/A' parameters, no entries' problems.
    let mut writer = jam::sinks::submit::archive::ArchiveWriter::create(
        &bad,
        &MotionChallengeSubmission {
            submission_type: Some(2),
            account_name: Some("xxx@email.com".into()),
            unique_method_name: Some("method name".into()),
            uses_lidar_data: Some(false),
            uses_camera_data: Some(false),
            uses_public_model_pretraining: Some(false),
            num_model_parameters: Some("N/A".into()),
            ..Default::default()
        },
        1 << 20,
    )
    .unwrap();
    writer
        .push(&jam::sinks::submit::proto::ChallengeScenarioPredictions {
            scenario_id: Some("x".into()),
            prediction_set: None,
        })
        .unwrap();
    writer.finish().unwrap();
    let r = jam(&[os("submit"), os("--check"), os(&bad)]);
    let stdout = text(&r.stdout);
    assert!(!r.status.success());
    assert!(stdout.contains("num_model_parameters `N/A`"), "{stdout}");
    assert!(
        stdout.contains("x: the entry has no predictions"),
        "{stdout}"
    );
    assert!(stdout.contains("result: INVALID"), "{stdout}");
}

/// The number of parameters computed from the weights is the golden README's 12,202,370 (the
/// reference model's `sum(p.numel() for p in model.parameters())`), for the safetensors, the
/// checkpoint (whose 4 integer buffers are not parameters) and the shipped f16 weights.
#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn the_parameter_count_is_the_reference_models() {
    let (Some(safetensors), Some(checkpoint)) = (
        fixture("golden/jam_paper.safetensors"),
        fixture("golden/jam_paper_ckpt.pth"),
    ) else {
        return;
    };
    let shipped =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("weights/jam_paper_f16.safetensors");
    for path in [safetensors, checkpoint, shipped] {
        let p = jam::Predictor::load(&path, &candle_core::Device::Cpu).unwrap();
        assert_eq!(parameter_count(&p), 12_202_370, "{}", path.display());
    }
    assert_eq!(format_parameter_count(12_202_370), "12.2M");
}

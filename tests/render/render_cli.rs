//! `jam render` end to end: scene files and WOMD scenarios in, pictures out.

use crate::common;
use crate::render_support;

use std::path::PathBuf;
use std::process::Command;

fn temp_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("jam_render_cli_{tag}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn jam() -> Command {
    Command::new(env!("CARGO_BIN_EXE_jam"))
}

#[test]
fn no_predict_writes_one_picture_per_scene() {
    let dir = temp_dir("ok");
    let json = dir.join("pair.json");
    let scene = render_support::scene(true, true, false);
    std::fs::write(&json, scene.to_json().unwrap()).unwrap();
    let out = dir.join("pictures");
    let output = jam()
        .args([
            "render",
            "--no-predict",
            "--format",
            "both",
            "--width",
            "320",
        ])
        .arg("--scene")
        .arg(&json)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let stdout = String::from_utf8_lossy(&output.stdout);
    for extension in ["png", "svg"] {
        let file = out.join(format!("pair.{extension}"));
        assert!(
            file.exists(),
            "{} missing; stdout: {stdout}",
            file.display()
        );
        assert!(stdout.contains(&file.display().to_string()), "{stdout}");
    }
    let png = std::fs::read(out.join("pair.png")).unwrap();
    let reader = png::Decoder::new(std::io::Cursor::new(&png[..]))
        .read_info()
        .unwrap();
    assert_eq!((reader.info().width, reader.info().height), (320, 800));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_inputs_fail_with_a_message() {
    let dir = temp_dir("bad");
    // Both --weights and --no-predict; --test-mode without --scenario.
    for args in [
        &[
            "--weights",
            "w.safetensors",
            "--no-predict",
            "--scene",
            "x.json",
        ][..],
        &["--test-mode", "--no-predict", "--scene", "x.json"][..],
    ] {
        let output = jam()
            .arg("render")
            .args(args)
            .arg("--out")
            .arg(&dir)
            .output()
            .unwrap();
        assert!(!output.status.success(), "{args:?}");
    }
    // Weights that are not there.
    let output = jam()
        .args(["render", "--weights"])
        .arg(dir.join("missing.safetensors"))
        .args(["--scene", "x.json", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(!output.status.success());
    assert!(String::from_utf8_lossy(&output.stderr).contains("missing.safetensors"));
    // A missing scene file.
    let output = jam()
        .args(["render", "--no-predict", "--scene"])
        .arg(dir.join("missing.json"))
        .arg("--out")
        .arg(&dir)
        .output()
        .unwrap();
    assert!(!output.status.success());
    assert!(String::from_utf8_lossy(&output.stderr).contains("missing.json"));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The `.png` files in `dir`, sorted.
fn pictures(dir: &std::path::Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// The pairs `jam preprocess` writes for the fixture scenario: the reference's file stems.
fn reference_pairs() -> Option<Vec<String>> {
    let dir = common::fixture("womd/reference")?;
    let mut stems: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "npz"))
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    stems.sort();
    Some(stems)
}

fn png_size(path: &std::path::Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    let reader = png::Decoder::new(std::io::Cursor::new(&bytes[..]))
        .read_info()
        .unwrap();
    (reader.info().width, reader.info().height)
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn scenario_writes_one_picture_per_pair_with_and_without_prediction() {
    let (Some(scenario), Some(pairs)) = (
        common::fixture("womd/womd_scenario_input.tfrecord"),
        reference_pairs(),
    ) else {
        return;
    };
    let expected: Vec<String> = pairs.iter().map(|p| format!("{p}.png")).collect();
    // --no-predict, then the default weights.
    for (tag, extra) in [("bare", &["--no-predict"][..]), ("predicted", &[][..])] {
        let dir = temp_dir(tag);
        let output = jam()
            .args(["render", "--scenario"])
            .arg(&scenario)
            .args(extra)
            .arg("--out")
            .arg(&dir)
            .output()
            .unwrap();
        assert!(
            output.status.success(),
            "{tag}: {}",
            String::from_utf8_lossy(&output.stderr)
        );
        assert_eq!(pictures(&dir), expected, "{tag}");
        let stdout = String::from_utf8_lossy(&output.stdout);
        assert_eq!(stdout.lines().count(), expected.len(), "{tag}: {stdout}");
        for name in &expected {
            assert_eq!(png_size(&dir.join(name)), (800, 800), "{tag}: {name}");
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn a_scenario_that_fails_is_reported_and_the_others_are_drawn() {
    let (Some(good), Some(bad)) = (
        common::fixture("womd/womd_scenario_input.tfrecord"),
        common::fixture("womd/motion_data_one_scenario.tfrecord"),
    ) else {
        return;
    };
    let dir = temp_dir("test_mode");
    let json = dir.join("pair.json");
    std::fs::write(
        &json,
        render_support::scene(true, true, false).to_json().unwrap(),
    )
    .unwrap();
    let out = dir.join("pictures");
    // Test mode: one pair for the first scenario; the second has none (three agents to
    // predict, the first a pedestrian). A scene file alongside is still drawn from its own map.
    let output = jam()
        .args(["render", "--test-mode", "--no-predict", "--scenario"])
        .arg(&bad)
        .arg(&good)
        .arg("--scene")
        .arg(&json)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success(), "{stderr}");
    assert!(
        stderr.contains("637f20cafde22ff8") && stderr.contains("test mode"),
        "{stderr}"
    );
    assert_eq!(
        pictures(&out),
        ["ee519cf571686d19_234_18_interest.png", "pair.png"]
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

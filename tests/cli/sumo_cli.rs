//! `jam replay`, `jam map` and `jam render`'s argument rules on the SUMO files under
//! `tests/data/sumo/`.

use std::process::Command;

const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/sumo");

fn jam() -> Command {
    Command::new(env!("CARGO_BIN_EXE_jam"))
}

#[test]
fn jam_replay_on_a_sumo_network_with_its_fcd_and_signals() {
    // Frames 0..=20 (0.1 s apart): predictions from frame 10 on, every agent seen at all 11
    // steps paired with its nearest such agent (car0, bike0 and ped0 are there from 0 s).
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("replay.jsonl");
    let output = jam()
        .arg("replay")
        .arg("--sumo-net")
        .arg(format!("{DATA}/jam.net.xml"))
        .arg("--fcd")
        .arg(format!("{DATA}/fcd.xml"))
        .arg("--tls")
        .arg(format!("{DATA}/tls.xml"))
        .arg("--sumo-types")
        .arg(format!("{DATA}/types.add.xml"))
        .arg(format!("{DATA}/bikes.trips.xml"))
        .args(["--last-step", "20", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "{stderr}");
    assert!(!stderr.contains("warning"), "{stderr}");
    let lines: Vec<serde_json::Value> = std::fs::read_to_string(&out)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 11);
    for l in &lines {
        let pairs = l["pairs"].as_array().unwrap();
        assert!(pairs.len() >= 2, "{l}");
        for p in pairs {
            assert_eq!(p["fallback"], serde_json::Value::Null);
            assert_eq!(p["modes"].as_array().unwrap().len(), 6);
        }
    }
}

#[test]
fn jam_replay_without_the_types_warns_and_still_runs() {
    // Without --sumo-types the FCD's `car` and `bike_bicycle` types are undefined: passenger
    // cars, with a warning naming each.
    let output = jam()
        .arg("replay")
        .arg("--sumo-net")
        .arg(format!("{DATA}/jam.net.xml"))
        .arg("--fcd")
        .arg(format!("{DATA}/fcd.xml"))
        .args(["--last-step", "10"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "{stderr}");
    assert!(
        stderr.contains("vehicle type `car` is not defined"),
        "{stderr}"
    );
    assert!(
        stderr.contains("vehicle type `bike_bicycle` is not defined"),
        "{stderr}"
    );
}

#[test]
fn jam_map_summarises_a_sumo_network() {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("map.json");
    let output = jam()
        .arg("map")
        .arg(format!("{DATA}/jam.net.xml"))
        .arg("--out")
        .arg(&json)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success(), "{stdout}");
    assert!(
        stdout.contains("lanes: 50 (6 bike lane, 4 freeway, 40 surface street"),
        "{stdout}"
    );
    assert!(stdout.contains("crosswalks: 4"), "{stdout}");
    assert!(
        stdout.contains("traffic lights: 1 (controlling 14 lanes)"),
        "{stdout}"
    );
    let scenario: jam::scene::ScenarioInput =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(scenario.scenario_id, "jam");
    assert_eq!(scenario.lanes.len(), 50);
}

#[test]
fn bad_sumo_inputs_fail_with_a_named_error() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.net.xml");
    std::fs::write(&bad, "<osm/>").unwrap();
    let output = jam()
        .arg("replay")
        .arg("--sumo-net")
        .arg(&bad)
        .arg("--fcd")
        .arg(format!("{DATA}/fcd.xml"))
        .output()
        .unwrap();
    assert!(!output.status.success());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("not a SUMO network"), "{stderr}");
    // --fcd needs --sumo-net, --sumo-net needs --fcd.
    let output = jam()
        .arg("replay")
        .arg("--sumo-net")
        .arg(format!("{DATA}/jam.net.xml"))
        .output()
        .unwrap();
    assert!(!output.status.success());
    assert!(String::from_utf8_lossy(&output.stderr).contains("--fcd"));
}

#[test]
fn jam_render_draws_the_pairs_of_a_sumo_scene() {
    // At 9 s (the yellow phase) the agents that departed by 8 s have 11 steps of history.
    let dir = tempfile::tempdir().unwrap();
    let output = jam()
        .args(["render", "--no-predict", "--sumo-net"])
        .arg(format!("{DATA}/jam.net.xml"))
        .arg("--fcd")
        .arg(format!("{DATA}/fcd.xml"))
        .arg("--tls")
        .arg(format!("{DATA}/tls.xml"))
        .arg("--sumo-types")
        .arg(format!("{DATA}/types.add.xml"))
        .arg(format!("{DATA}/bikes.trips.xml"))
        .args(["--at-ms", "9000", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let pngs: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with("jam_9000ms_") && n.ends_with(".png"))
        .collect();
    assert!(pngs.len() >= 3, "{pngs:?}");
    // Too early for 11 steps of history: a named error.
    let early = jam()
        .args(["render", "--no-predict", "--sumo-net"])
        .arg(format!("{DATA}/jam.net.xml"))
        .arg("--fcd")
        .arg(format!("{DATA}/fcd.xml"))
        .args(["--at-ms", "500", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(!early.status.success());
    assert!(String::from_utf8_lossy(&early.stderr).contains("11 steps"));
}

/// `jam sumo-scenarios` on the test network and FCD (with the cars' and bicycles' types),
/// writing `out`, with `extra` arguments.
fn sumo_scenarios(extra: &[&str], out: &std::path::Path) -> std::process::Output {
    jam()
        .arg("sumo-scenarios")
        .arg("--sumo-net")
        .arg(format!("{DATA}/jam.net.xml"))
        .arg("--fcd")
        .arg(format!("{DATA}/fcd.xml"))
        .arg("--sumo-types")
        .arg(format!("{DATA}/types.add.xml"))
        .arg(format!("{DATA}/bikes.trips.xml"))
        .args(extra)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

/// The scenario ids of a written TFRecord, in file order.
fn scenario_ids(path: &std::path::Path) -> Vec<String> {
    jam::sources::womd::read_scenarios(path)
        .unwrap()
        .map(|s| s.unwrap().scenario_id)
        .collect()
}

#[test]
fn jam_sumo_scenarios_writes_scenarios_that_jam_predict_reads() {
    // The 15 s FCD with 5 s strides: windows from 0 s and 5 s (a third, from 10 s, would end
    // after the last frame at 14.9 s); each has a pair valid at all 91 steps.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("jam.tfrecord");
    let output = sumo_scenarios(&["--tls", &format!("{DATA}/tls.xml")], &out);
    let stdout = String::from_utf8_lossy(&output.stdout);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "{stderr}");
    assert!(
        stdout.contains("2 scenarios written, 0 windows skipped"),
        "{stdout}"
    );
    let ids = scenario_ids(&out);
    assert_eq!(ids, ["jam_0", "jam_5000"]);
    let json = dir.path().join("modes.json");
    let output = jam()
        .args(["predict", "--test-mode", "--scenario"])
        .arg(&out)
        .arg("--out")
        .arg(&json)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "{stderr}");
    let modes: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let predictions = modes["predictions"].as_array().unwrap();
    assert_eq!(predictions.len(), 2);
    for (p, id) in predictions.iter().zip(&ids) {
        assert_eq!(p["scenario_id"], id.as_str());
        assert_eq!(p["modes"].as_array().unwrap().len(), 6);
    }
}

#[test]
fn named_sumo_scenarios_and_their_constant_velocity_baseline() {
    // --name gives one simulation's scenarios their own ids; jam eval scores the baseline on
    // them without reading any weights.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run7.tfrecord");
    let output = sumo_scenarios(&["--name", "run7"], &out);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let ids = scenario_ids(&out);
    assert_eq!(ids, ["run7_0", "run7_5000"]);
    let output = jam()
        .args([
            "eval",
            "--json",
            "--baseline",
            "constant-velocity",
            "--weights",
        ])
        .arg(dir.path().join("no such weights.safetensors"))
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "{stderr}");
    let report: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    assert_eq!(report["counts"]["pairs_scored"], 2, "{report}");
}

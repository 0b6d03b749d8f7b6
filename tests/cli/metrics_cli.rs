//! `jam metrics` on the example case and on a broken one.

use std::path::PathBuf;
use std::process::Command;

fn example() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples/metrics_case.json")
}

fn jam(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_jam"))
        .args(args)
        .output()
        .expect("run jam")
}

#[test]
fn json_report_of_the_example() {
    let input = example();
    let out = jam(&["metrics", "--input", input.to_str().unwrap(), "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let breakdown = report["breakdown"].as_object().unwrap();
    // Scenario 1 is two vehicles, scenario 2 a vehicle and a pedestrian (pedestrian bucket).
    let mut names: Vec<&str> = breakdown.keys().map(String::as_str).collect();
    names.sort();
    assert_eq!(
        names,
        [
            "TYPE_PEDESTRIAN_15",
            "TYPE_PEDESTRIAN_5",
            "TYPE_PEDESTRIAN_9",
            "TYPE_VEHICLE_15",
            "TYPE_VEHICLE_5",
            "TYPE_VEHICLE_9"
        ]
    );
    let get = |bucket: &str, metric: &str| breakdown[bucket][metric].as_f64().unwrap();
    // Scenario 1 ("example-following"): lead 101 at x = 20 + (t − 10), follower 102 at
    // x = 0.8·(t − 10), a parked car 103 at (60, −3.5).
    // At 3 s (t = 40) mode 0 is exact for both (the follower's swerve starts after t = 50).
    assert_eq!(get("TYPE_VEHICLE_5", "min_fde"), 0.0);
    assert_eq!(get("TYPE_VEHICLE_5", "miss_rate"), 0.0);
    // At 5 s (t = 60) mode 0's follower is at y = −3.5·(60 − 50)/35 = −1: FDE (0 + 1)/2 = 0.5
    // (mode 1: lead 0.1·50 = 5 m short → 2.5; mode 2 further off).
    assert!((get("TYPE_VEHICLE_9", "min_fde") - 0.5).abs() < 1e-6);
    assert_eq!(get("TYPE_VEHICLE_9", "overlap_rate"), 0.0);
    // At 8 s mode 0 (the most confident) puts the follower on the parked car at t = 85...
    assert_eq!(get("TYPE_VEHICLE_15", "overlap_rate"), 1.0);
    // ... and every mode misses: mode 0's follower is 3.5 m lateral against
    // 3.0·(0.5 + 0.5·(8 − 1.4)/9.6) ≈ 2.53; mode 1's lead 8 m longitudinal against
    // 6.0·(0.5 + 0.5·(10 − 1.4)/9.6) ≈ 5.69; mode 2's lead 32 m.
    assert_eq!(get("TYPE_VEHICLE_15", "miss_rate"), 1.0);
    for key in [
        "min_ade",
        "min_fde",
        "miss_rate",
        "overlap_rate",
        "map",
        "soft_map",
    ] {
        assert!(report["avg"][key].is_f64(), "avg.{key}");
    }
}

#[test]
fn table_of_the_example() {
    let input = example();
    let out = jam(&["metrics", "--input", input.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    for row in [
        "TYPE_VEHICLE_5 (3 s)",
        "TYPE_PEDESTRIAN_15 (8 s)",
        "Vehicle (Avg)",
        "All (Avg)",
    ] {
        assert!(text.contains(row), "no row {row:?} in\n{text}");
    }
}

#[test]
fn an_inconsistent_case_fails_with_a_message() {
    let mut case: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(example()).unwrap()).unwrap();
    case["scenarios"][0]["predicted_ids"] = serde_json::json!([101, 999]);
    let path = std::env::temp_dir().join(format!("jam_metrics_bad_{}.json", std::process::id()));
    std::fs::write(&path, case.to_string()).unwrap();
    let out = jam(&["metrics", "--input", path.to_str().unwrap()]);
    let _ = std::fs::remove_file(&path);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("example-following") && err.contains("999"),
        "{err}"
    );
}

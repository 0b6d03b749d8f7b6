//! Sharded `jam eval` and `jam eval-merge` on the shared WOMD scenarios: every partition of the
//! files, and record shards of one list, merge into the single run's JSON bit for bit; stats
//! files of another configuration, another jam version, or cut short are refused.

use crate::common;

use common::{fixture, os, text};
use std::collections::HashMap;
use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::Output;

fn jam(args: &[&OsStr]) -> Output {
    common::run_bin(env!("CARGO_BIN_EXE_jam"), args)
}

/// `jam eval FILES --json` (plus `extra`), which must succeed; its stdout.
fn eval(files: &[&Path], extra: &[&OsStr]) -> String {
    let mut args: Vec<&OsStr> = vec![os("eval")];
    args.extend(files.iter().map(|f| f.as_os_str()));
    args.push(os("--json"));
    args.extend(extra);
    let out = jam(&args);
    assert!(out.status.success(), "{args:?}: {}", text(&out.stderr));
    text(&out.stdout)
}

/// `jam eval FILES --stats-out OUT` (plus `extra`).
fn shard(files: &[&Path], out: &Path, extra: &[&str]) {
    let mut args: Vec<&OsStr> = vec![os("--stats-out"), os(out)];
    args.extend(extra.iter().map(os));
    eval(files, &args);
}

fn merge(stats: &[&Path], json: bool) -> Output {
    let mut args: Vec<&OsStr> = vec![os("eval-merge")];
    args.extend(stats.iter().map(|s| s.as_os_str()));
    if json {
        args.push(os("--json"));
    }
    jam(&args)
}

fn merged_json(stats: &[&Path]) -> String {
    let out = merge(stats, true);
    assert!(out.status.success(), "{stats:?}: {}", text(&out.stderr));
    text(&out.stdout)
}

/// The set partitions of `0..n`, each block in increasing order, blocks by their first element.
fn partitions(n: usize) -> Vec<Vec<Vec<usize>>> {
    if n == 0 {
        return vec![Vec::new()];
    }
    let mut out = Vec::new();
    for p in partitions(n - 1) {
        for i in 0..p.len() {
            let mut q = p.clone();
            q[i].push(n - 1);
            out.push(q);
        }
        let mut q = p;
        q.push(vec![n - 1]);
        out.push(q);
    }
    out
}

/// The shared scenario files: ee519…, 637f…, the interactive-style ee519….
fn shared_files() -> Option<[PathBuf; 3]> {
    Some([
        fixture("womd/womd_scenario_input.tfrecord")?,
        fixture("womd/motion_data_one_scenario.tfrecord")?,
        fixture("womd/womd_interactive_style.tfrecord")?,
    ])
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn every_partition_of_the_files_merges_into_the_single_run() {
    let Some([a, b, c]) = shared_files() else {
        return;
    };
    let files = [a.as_path(), b.as_path(), c.as_path()];
    let single = eval(&files, &[]);
    // Two scored (ee519… in both forms), 637f… skipped: something to merge on each side.
    assert!(single.contains("\"pairs_scored\": 2") && single.contains("\"skipped\": 1"));
    let dir = tempfile::tempdir().unwrap();
    let mut runs: HashMap<Vec<usize>, PathBuf> = HashMap::new();
    let all = partitions(files.len());
    assert_eq!(all.len(), 5, "Bell number B3");
    for partition in &all {
        let mut stats = Vec::new();
        for block in partition {
            let path = runs.entry(block.clone()).or_insert_with(|| {
                let name: Vec<String> = block.iter().map(|i| i.to_string()).collect();
                let path = dir.path().join(format!("block-{}.json", name.join("")));
                let block_files: Vec<&Path> = block.iter().map(|&i| files[i]).collect();
                shard(&block_files, &path, &[]);
                path
            });
            stats.push(path.clone());
        }
        let stats: Vec<&Path> = stats.iter().map(|p| p.as_path()).collect();
        assert_eq!(merged_json(&stats), single, "partition {partition:?}");
    }
    // The table too.
    let table = merge(&[&runs[&vec![0, 1, 2]]], false);
    let out = jam(&[os("eval"), os(files[0]), os(files[1]), os(files[2])]);
    assert_eq!(text(&table.stdout), text(&out.stdout));
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn record_shards_merge_into_the_single_run() {
    let Some([a, b, c]) = shared_files() else {
        return;
    };
    let files = [
        a.as_path(),
        b.as_path(),
        c.as_path(),
        a.as_path(),
        b.as_path(),
    ];
    let single = eval(&files, &[]);
    let dir = tempfile::tempdir().unwrap();
    for n in [2usize, 3, 5] {
        let stats: Vec<PathBuf> = (0..n)
            .map(|i| {
                let path = dir.path().join(format!("shard-{i}-of-{n}.json"));
                shard(
                    &files,
                    &path,
                    &["--shard", &format!("{i}/{n}"), "--jobs", "2"],
                );
                path
            })
            .collect();
        let mut stats: Vec<&Path> = stats.iter().map(|p| p.as_path()).collect();
        assert_eq!(merged_json(&stats), single, "{n} shards");
        stats.reverse();
        assert_eq!(merged_json(&stats), single, "{n} shards, reversed");
        // An incomplete set is refused.
        let out = merge(&stats[1..], true);
        assert!(!out.status.success());
        assert!(
            text(&out.stderr).contains("missing"),
            "{}",
            text(&out.stderr)
        );
    }
    let out = jam(&[os("eval"), os(files[0]), os("--shard"), os("2/2")]);
    assert!(!out.status.success());
    assert!(
        text(&out.stderr).contains("0 ≤ I < N"),
        "{}",
        text(&out.stderr)
    );
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn foreign_truncated_and_mismatched_stats_are_refused() {
    let Some(a) = fixture("womd/womd_scenario_input.tfrecord") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let good = dir.path().join("good.json");
    shard(&[&a], &good, &[]);
    // Another metrics configuration.
    let config = dir.path().join("config.json");
    std::fs::write(&config, r#"{"speed_lower_bound": 1.5}"#).unwrap();
    let other = dir.path().join("other-config.json");
    shard(&[&a], &other, &["--config", config.to_str().unwrap()]);
    let out = merge(&[&good, &other], true);
    let stderr = text(&out.stderr);
    assert!(!out.status.success());
    assert!(
        stderr.contains("the metrics configurations differ")
            && stderr.contains("good.json")
            && stderr.contains("other-config.json"),
        "{stderr}"
    );
    // The same weights under another name are the same model, so this is the same shard twice
    // (`good` ran on the default, the shipped trained weights).
    let copy = dir.path().join("copy.safetensors");
    let shipped =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("weights/jam_sumo_f16.safetensors");
    std::fs::copy(&shipped, &copy).unwrap();
    let same_weights = dir.path().join("same-weights.json");
    shard(&[&a], &same_weights, &["--weights", copy.to_str().unwrap()]);
    let out = merge(&[&good, &same_weights], true);
    assert!(!out.status.success());
    assert!(
        text(&out.stderr).contains("are the same shard (0/1"),
        "{}",
        text(&out.stderr)
    );
    // Other weights (the golden f32 weights of the paper configuration).
    if let Some(f32_weights) = fixture("golden/jam_paper.safetensors") {
        let other_weights = dir.path().join("other-weights.json");
        shard(
            &[&a],
            &other_weights,
            &["--weights", f32_weights.to_str().unwrap()],
        );
        let out = merge(&[&good, &other_weights], true);
        assert!(!out.status.success());
        assert!(
            text(&out.stderr).contains("the weights differ"),
            "{}",
            text(&out.stderr)
        );
    }
    let text_good = std::fs::read_to_string(&good).unwrap();
    // Another jam version.
    let version = format!("\"jam_version\":\"{}\"", env!("CARGO_PKG_VERSION"));
    assert!(text_good.contains(&version));
    let old = dir.path().join("old.json");
    std::fs::write(
        &old,
        text_good.replace(&version, "\"jam_version\":\"0.0.9\""),
    )
    .unwrap();
    let out = merge(&[&good, &old], true);
    let stderr = text(&out.stderr);
    assert!(!out.status.success());
    assert!(
        stderr.contains("old.json") && stderr.contains("written by jam 0.0.9"),
        "{stderr}"
    );
    // Truncated.
    let cut = dir.path().join("cut.json");
    std::fs::write(&cut, &text_good[..text_good.len() * 2 / 3]).unwrap();
    let out = merge(&[&cut], true);
    let stderr = text(&out.stderr);
    assert!(!out.status.success());
    assert!(
        stderr.contains("cut.json") && stderr.contains("truncated"),
        "{stderr}"
    );
    // Not a stats file at all.
    let out = merge(&[&config], true);
    assert!(!out.status.success());
    assert!(text(&out.stderr).contains("not a jam eval statistics file"));
}

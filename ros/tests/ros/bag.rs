//! `jam-ros bag`: bags written by rosbags and by the `mcap` package (uncompressed, lz4, zstd
//! chunks) replayed, the output read back by both; the same bag twice gives the same bytes;
//! hostile bags are errors or warnings, never a panic.
//!
//! Expected values come from the writers' own reports (`make_bag.py`: what it wrote), from the
//! independent readers (`read_bag.py`) and from definitions (81 poses at 0.1 s, confidences
//! summing to 1, one answer per input stamp).

use super::node::{frames, messages};
use super::oracle;
use jam::ErrorKind;
use jam_ros::bag::{BagReader, BagRecord, BagWriter, ROS2_PROFILE};
use jam_ros::msg::{
    Message, Odometry, PredictedObjects, SceneUpdate, TrackedObjects, ros2msg_schema,
};
use serde_json::Value;
use std::collections::{BTreeMap, BTreeSet};
use std::io::Cursor;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const TRACKED: &str = "/perception/object_recognition/tracking/objects";
const ODOMETRY: &str = "/localization/kinematic_state";
const OUTPUT: &str = "/perception/object_recognition/objects";
const SCENE: &str = "/jam/scene";

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn tracks() -> PathBuf {
    root().join("tests/data/lanelet2/interaction_test_vehicle_tracks_000.csv")
}

/// `jam-ros bag IN --lanelet2 <test map> --origin 0,0 --out OUT` and `extra`.
fn jam_ros_bag(input: &Path, out: &Path, extra: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_jam-ros"))
        .arg("bag")
        .arg(input)
        .arg("--lanelet2")
        .arg(root().join("tests/data/lanelet2/interaction_test_map.osm"))
        .args(["--origin", "0,0", "--out"])
        .arg(out)
        .args(extra)
        .output()
        .expect("jam-ros runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Runs `jam-ros bag` and asserts it succeeded.
fn replay(input: &Path, out: &Path, extra: &[&str]) -> String {
    let o = jam_ros_bag(input, out, extra);
    assert!(o.status.success(), "jam-ros bag failed:\n{}", stderr(&o));
    stderr(&o)
}

/// A bag of the test tracks by `writer` (car 1 the ego) in `dir`: make_bag.py's report.
fn make_bag(dir: &Path, writer: &str, extra: &[&str]) -> Value {
    let tracks = tracks();
    let mut args = vec![
        writer,
        tracks.to_str().expect("UTF-8 path"),
        "1",
        dir.to_str().expect("UTF-8 path"),
    ];
    args.extend(extra);
    serde_json::from_str(&oracle::run_text("make_bag.py", &args, b"")).expect("report")
}

/// read_bag.py's view of `path`.
fn read_bag(path: &Path, mcap_only: bool) -> Value {
    let mut args = vec![path.to_str().expect("UTF-8 path")];
    if mcap_only {
        args.push("--mcap-only");
    }
    serde_json::from_str(&oracle::run_text("read_bag.py", &args, b"")).expect("reading")
}

fn u64_of(v: &Value) -> u64 {
    v.as_u64().expect("an integer")
}

/// The output bag `out` of replaying the bag of `report`, checked against the input as the
/// mcap package reads it, against what the writer wrote, and as rosbags reads it.
fn check_replay(report: &Value, out: &Path) {
    let input = read_bag(Path::new(report["mcap"].as_str().unwrap()), true);
    let output = read_bag(out, false);
    let tracked = report["tracked"].as_array().unwrap();
    let log_times: Vec<u64> = tracked.iter().map(|t| u64_of(&t["log_time"])).collect();
    let odometry_times: Vec<u64> = report["odometry_log_times"]
        .as_array()
        .unwrap()
        .iter()
        .map(u64_of)
        .collect();

    // Every input channel and message, unchanged, under the same ids.
    assert_eq!(output["mcap"]["profile"], "ros2");
    let in_channels = input["mcap"]["channels"].as_object().unwrap();
    let out_channels = output["mcap"]["channels"].as_object().unwrap();
    for (id, c) in in_channels {
        assert_eq!(out_channels.get(id), Some(c), "input channel {id}");
    }
    // And two more: the predictions, then the scene.
    let added: Vec<&Value> = out_channels
        .iter()
        .filter(|(id, _)| !in_channels.contains_key(*id))
        .map(|(_, c)| c)
        .collect();
    assert_eq!(added.len(), 2, "two channels added");
    let predicted = added[0];
    assert_eq!(predicted["topic"], OUTPUT);
    assert_eq!(predicted["message_encoding"], "cdr");
    assert_eq!(
        predicted["schema"]["name"],
        "autoware_perception_msgs/msg/PredictedObjects"
    );
    assert_eq!(predicted["schema"]["encoding"], "ros2msg");
    let mut times: Vec<(u64, u64)> = predicted["messages"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| (u64_of(&m[0]), u64_of(&m[1])))
        .collect();
    times.sort();
    let expected: Vec<(u64, u64)> = log_times.iter().map(|&t| (t, t)).collect();
    assert_eq!(times, expected, "one prediction per input, at its log time");

    // rosbags: every message of every topic deserializes; the predictions, one per stamp.
    let counts = &output["rosbags"]["counts"];
    for (topic, n) in report["topics"].as_object().unwrap() {
        assert_eq!(&counts[topic], n, "{topic}");
    }
    assert_eq!(u64_of(&counts[OUTPUT]), tracked.len() as u64);
    let answers = output["rosbags"]["predicted"].as_array().unwrap();
    assert_eq!(answers.len(), tracked.len());
    let mut network = 0;
    for (a, t) in answers.iter().zip(tracked) {
        assert_eq!(a["log_time"], t["log_time"]);
        assert_eq!(a["stamp"], t["stamp"]);
        assert_eq!(a["frame_id"], "map");
        let uuids: Vec<&Value> = a["objects"]
            .as_array()
            .unwrap()
            .iter()
            .map(|o| &o["uuid"])
            .collect();
        let expected: Vec<&Value> = t["uuids"].as_array().unwrap().iter().collect();
        assert_eq!(uuids, expected, "objects at {}", t["log_time"]);
        for o in a["objects"].as_array().unwrap() {
            let paths = o["paths"].as_array().unwrap();
            assert!(
                !paths.is_empty(),
                "an object without a path at {}",
                a["log_time"]
            );
            let mut sum = 0.0;
            for p in paths {
                assert_eq!(p["poses"], 81, "8 s at 0.1 s and the start");
                assert_eq!(p["time_step"], serde_json::json!([0, 100_000_000]));
                sum += p["confidence"].as_f64().unwrap();
            }
            if paths.len() == 1 {
                assert_eq!(paths[0]["confidence"], 1.0, "a constant-velocity path");
            } else {
                network += 1;
                assert!((sum - 1.0).abs() < 1e-3, "modes' confidences sum to {sum}");
            }
        }
    }
    assert!(network > 0, "the network predicted some object");

    // The scene: one update per input, at its log time, whole and in frame `map`; rosbags
    // deserializes every one with the types of the bag's own schema.
    let scene = added[1];
    assert_eq!(scene["topic"], SCENE);
    assert_eq!(scene["message_encoding"], "cdr");
    assert_eq!(scene["schema"]["name"], "foxglove_msgs/msg/SceneUpdate");
    assert_eq!(scene["schema"]["encoding"], "ros2msg");
    let mut scene_times: Vec<(u64, u64)> = scene["messages"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| (u64_of(&m[0]), u64_of(&m[1])))
        .collect();
    scene_times.sort();
    assert_eq!(
        scene_times, expected,
        "one scene update per input, at its log time"
    );
    assert_eq!(u64_of(&counts[SCENE]), tracked.len() as u64);
    let updates = output["rosbags"]["scene"].as_array().unwrap();
    assert_eq!(updates.len(), tracked.len(), "every update deserializes");
    let mut previous: BTreeSet<String> = BTreeSet::new();
    for ((update, t), a) in updates.iter().zip(tracked).zip(answers) {
        let log_time = u64_of(&t["log_time"]);
        assert_eq!(update["log_time"], t["log_time"]);
        assert_eq!(update["topic"], SCENE);
        let objects: BTreeSet<String> = t["uuids"]
            .as_array()
            .unwrap()
            .iter()
            .map(|u| format!("object/{}", u.as_str().unwrap()))
            .collect();
        let mut expected: BTreeSet<String> = objects.clone();
        expected.insert("map".into());
        // The odometry comes first at equal log times: the ego is there from its first one.
        if odometry_times.iter().any(|&o| o <= log_time) {
            expected.insert("ego".into());
        }
        let entities = update["entities"].as_array().unwrap();
        let ids: BTreeSet<String> = entities
            .iter()
            .map(|e| e["id"].as_str().unwrap().to_string())
            .collect();
        assert_eq!(ids, expected, "entities at {log_time}");
        assert_eq!(ids.len(), entities.len(), "each entity once");
        for e in entities {
            assert_eq!(e["frame_id"], "map");
            assert_eq!(e["lifetime"], serde_json::json!([0, 0]));
            assert_eq!(e["timestamp"], t["stamp"]);
            assert_eq!(e["frame_locked"], false);
            let id = e["id"].as_str().unwrap();
            let counts = &e["counts"];
            for kind in [
                "arrows",
                "spheres",
                "cylinders",
                "triangles",
                "texts",
                "models",
            ] {
                assert_eq!(counts[kind], 0, "{id}: no {kind}");
            }
            for line_type in e["line_types"].as_array().unwrap() {
                assert_eq!(line_type, 0, "{id}: line strips");
            }
            if id == "map" {
                assert_eq!(counts["cubes"], 0);
                assert!(
                    u64_of(&counts["lines"]) > 0,
                    "lanes near the agents at {log_time}"
                );
            } else {
                assert_eq!(counts["cubes"], 1, "{id}'s box");
            }
            if id == "ego" {
                assert_eq!(counts["lines"], 0);
            }
            if let Some(uuid) = id.strip_prefix("object/") {
                let o = a["objects"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .find(|o| o["uuid"] == uuid)
                    .unwrap();
                assert_eq!(
                    counts["lines"],
                    o["paths"].as_array().unwrap().len(),
                    "{id}: a line per path"
                );
                for n in e["line_points"].as_array().unwrap() {
                    assert_eq!(n, 81);
                }
                // Mode k in jam's colour of mode k (for the object's agent of its pair), a
                // constant-velocity path in jam's fallback grey.
                let source = e["metadata"]["paths"].as_str().unwrap();
                let confidences: Vec<f64> = o["paths"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|p| p["confidence"].as_f64().unwrap())
                    .collect();
                let best = confidences.iter().copied().fold(0.0, f64::max);
                for (k, colour) in e["line_colors"].as_array().unwrap().iter().enumerate() {
                    // Opacity by confidence against the most confident, 0.25 to 1 (a
                    // constant-velocity path's confidence is 1: opaque).
                    let alpha = 0.25 + 0.75 * confidences[k] / best;
                    let found = colour[3].as_f64().unwrap();
                    assert!(
                        (found - alpha).abs() < 1e-6,
                        "{id} path {k}: opacity {found}"
                    );
                    let rgb = if let Some(agent) = source
                        .strip_prefix("network: ")
                        .and_then(|s| s.rsplit_once("agent "))
                        .map(|(_, a)| a.parse::<usize>().unwrap())
                    {
                        let c = jam::sinks::render::mode_colour(k, agent);
                        [c.0, c.1, c.2]
                    } else {
                        assert!(source.starts_with("constant velocity"), "{source}");
                        let c = jam::sinks::render::motion::FALLBACK;
                        [c.0, c.1, c.2]
                    };
                    for (i, v) in rgb.iter().enumerate() {
                        let found = colour[i].as_f64().unwrap();
                        assert!(
                            (found - f64::from(*v) / 255.0).abs() < 1e-5,
                            "{id} path {k}"
                        );
                    }
                }
            }
        }
        let deletions: BTreeSet<String> = update["deletions"]
            .as_array()
            .unwrap()
            .iter()
            .map(|d| {
                assert_eq!(d[0], 0, "MATCHING_ID");
                assert_eq!(d[2], t["stamp"]);
                d[1].as_str().unwrap().to_string()
            })
            .collect();
        let gone: BTreeSet<String> = previous.difference(&objects).cloned().collect();
        assert_eq!(deletions, gone, "deletions at {log_time}");
        previous = objects;
    }
}

#[test]
#[cfg_attr(
    not(jam_ros_oracles),
    ignore = "needs Python with rosbags, mcap and cyclonedds (JAM_ROS_PYTHON)"
)]
fn bags_by_rosbags_and_mcap_replay_and_read_back() {
    // rosbags' writer (uncompressed chunks), the mcap package's (uncompressed, lz4, zstd
    // chunks of 4 KiB); with lz4 the tracked car leaves early, so its entity is deleted.
    for (writer, extra) in [
        ("rosbags", &[][..]),
        ("mcap-none", &[][..]),
        ("mcap-lz4", &["--leave-ms", "9000"][..]),
        ("mcap-zstd", &[][..]),
    ] {
        let dir = tempfile::tempdir().unwrap();
        let report = make_bag(dir.path(), writer, extra);
        let input = PathBuf::from(report["mcap"].as_str().unwrap());
        let (out, html) = (dir.path().join("out.mcap"), dir.path().join("replay.html"));
        let listing = || -> BTreeSet<String> {
            std::fs::read_dir(dir.path())
                .unwrap()
                .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
                .collect()
        };
        let before = listing();
        let log = replay(&input, &out, &["--html", html.to_str().unwrap()]);
        assert!(log.contains("100 cycles"), "{writer}: {log}");
        let written: Vec<String> = listing().difference(&before).cloned().collect();
        assert_eq!(
            written,
            ["out.mcap", "replay.html"],
            "{writer}: one bag, one viewer"
        );
        check_replay(&report, &out);
        let page = std::fs::read_to_string(&html).unwrap();
        assert!(page.contains("<html"), "{writer}: the viewer");
    }
}

#[test]
#[cfg_attr(
    not(jam_ros_oracles),
    ignore = "needs Python with rosbags, mcap and cyclonedds (JAM_ROS_PYTHON)"
)]
fn the_same_bag_gives_the_same_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let report = make_bag(dir.path(), "rosbags", &[]);
    let input = PathBuf::from(report["mcap"].as_str().unwrap());
    let run = |n: usize| {
        let (out, html) = (
            dir.path().join(format!("out{n}.mcap")),
            dir.path().join(format!("html{n}.html")),
        );
        replay(&input, &out, &["--html", html.to_str().unwrap()]);
        [&out, &html].map(|f| std::fs::read(f).unwrap())
    };
    let (first, second) = (run(1), run(2));
    for (what, (a, b)) in ["bag (its scene included)", "viewer"]
        .iter()
        .zip(first.iter().zip(&second))
    {
        assert!(a == b, "the {what} differs between two runs");
    }
}

#[test]
#[cfg_attr(
    not(jam_ros_oracles),
    ignore = "needs Python with rosbags, mcap and cyclonedds (JAM_ROS_PYTHON)"
)]
fn a_bag_out_of_log_time_order_gives_the_same_answers() {
    // The same messages, written in order and shuffled: the node sees them in log-time order
    // either way, so every prediction and scene update is the same.
    let dir = tempfile::tempdir().unwrap();
    let answers = |name: &str, extra: &[&str]| {
        let sub = dir.path().join(name);
        std::fs::create_dir(&sub).unwrap();
        let report = make_bag(&sub, "mcap-none", extra);
        let input = PathBuf::from(report["mcap"].as_str().unwrap());
        let out = sub.join("out.mcap");
        replay(&input, &out, &[]);
        let r = read_bag(&out, true);
        let mut m: BTreeMap<String, Vec<Value>> = BTreeMap::new();
        for c in r["mcap"]["channels"].as_object().unwrap().values() {
            let mut messages = c["messages"].as_array().unwrap().clone();
            messages.sort_by_key(|m| u64_of(&m[0]));
            m.insert(c["topic"].as_str().unwrap().into(), messages);
        }
        m
    };
    let sorted = answers("sorted", &[]);
    let shuffled = answers("shuffled", &["--shuffle"]);
    assert_eq!(sorted[OUTPUT].len(), 100);
    assert_eq!(sorted[SCENE].len(), 100);
    assert_eq!(sorted[OUTPUT], shuffled[OUTPUT], "the predictions");
    assert_eq!(sorted[SCENE], shuffled[SCENE], "the scene");
}

// ---- Hostile bags (no oracle: bags made here, broken here).

/// A rosbag2-like bag of the first `n` frames of the test tracks (car 1 the ego), in memory:
/// zstd chunks (jam-ros's writer) or, with `uncompressed`, the `mcap` crate's writer without
/// compression. `tracked` replaces the CDR of tracked-objects message `i` when it gives
/// `Some`.
fn bag_bytes(
    n: usize,
    uncompressed: bool,
    tracked: impl Fn(usize, Vec<u8>) -> Vec<u8>,
) -> (Vec<u8>, Vec<u64>) {
    let frames = frames();
    let mut records = Vec::new();
    let mut log_times = Vec::new();
    for (i, frame) in frames.iter().take(n).enumerate() {
        let (t, o) = messages(frame, frame.time, Some(1));
        let log_time = 1_700_000_000_000_000_000 + (frame.time * 1e9).round() as u64;
        log_times.push(log_time);
        if let Some(o) = o {
            records.push((2u16, log_time, o.to_cdr()));
        }
        records.push((1u16, log_time, tracked(i, t.to_cdr())));
    }
    // Channel 1 − 1 the tracked objects, 2 − 1 the odometry (the index into `channels`).
    let schemas = [(TrackedObjects::NAME, TRACKED), (Odometry::NAME, ODOMETRY)];
    let bytes = if uncompressed {
        let mut w = mcap::WriteOptions::new()
            .profile("ros2")
            .compression(None)
            .chunk_size(Some(2048))
            .create(Cursor::new(Vec::new()))
            .unwrap();
        let mut channels = Vec::new();
        for (name, topic) in schemas {
            let text = ros2msg_schema(name).unwrap();
            let s = w.add_schema(name, "ros2msg", text.as_bytes()).unwrap();
            channels.push(w.add_channel(s, topic, "cdr", &BTreeMap::new()).unwrap());
        }
        for (id, t, data) in &records {
            let header = mcap::records::MessageHeader {
                channel_id: channels[*id as usize - 1],
                sequence: 0,
                log_time: *t,
                publish_time: *t,
            };
            w.write_to_known_channel(&header, data).unwrap();
        }
        w.finish().unwrap();
        w.into_inner().into_inner()
    } else {
        let mut w = BagWriter::new(Cursor::new(Vec::new()), "test.mcap", ROS2_PROFILE).unwrap();
        let mut channels = Vec::new();
        for (name, topic) in schemas {
            let text = ros2msg_schema(name).unwrap();
            let s = w.new_schema(name, "ros2msg", text.as_bytes()).unwrap();
            channels.push(w.new_channel(s, topic, "cdr", &BTreeMap::new()).unwrap());
        }
        for (id, t, data) in &records {
            w.write(channels[*id as usize - 1], 0, *t, *t, data)
                .unwrap();
        }
        w.finish().unwrap().into_inner()
    };
    (bytes, log_times)
}

/// Reads every record of `bytes`: `Ok(messages)` or the error that ended it.
fn read_all(bytes: &[u8]) -> jam::Result<usize> {
    let mut messages = 0;
    for record in BagReader::new(bytes, "hostile.mcap") {
        if let BagRecord::Message(_) = record? {
            messages += 1;
        }
    }
    Ok(messages)
}

/// `read_all` of `bytes` is a format error (or a limit's, for a length past the limit), whose
/// message contains `what` (if given).
fn assert_format_error(bytes: &[u8], case: &str, what: Option<&str>) {
    match read_all(bytes) {
        Ok(n) => panic!("{case}: read {n} messages, no error"),
        Err(e) => {
            assert!(
                matches!(e.kind(), ErrorKind::Format | ErrorKind::Limit),
                "{case}: {e}"
            );
            if let Some(what) = what {
                assert!(e.to_string().contains(what), "{case}: {e}");
            }
        }
    }
}

#[test]
fn truncated_bags_are_format_errors() {
    for uncompressed in [false, true] {
        let (bytes, _) = bag_bytes(30, uncompressed, |_, d| d);
        assert_eq!(read_all(&bytes).unwrap(), 30 + 30);
        // Every length in the first 600 bytes (magic, header, the first chunk's header and
        // records), then every 37th, and the last 64.
        let cuts = (0..600)
            .chain((600..bytes.len()).step_by(37))
            .chain(bytes.len() - 64..bytes.len());
        for n in cuts {
            assert_format_error(
                &bytes[..n],
                &format!("cut at {n} of {}, uncompressed {uncompressed}", bytes.len()),
                None,
            );
        }
    }
}

/// The offset of the first record with opcode `op` after the magic, walking the file's
/// top-level records.
fn first_record(bytes: &[u8], op: u8) -> usize {
    let mut at = 8;
    while at + 9 <= bytes.len() {
        if bytes[at] == op {
            return at;
        }
        let len = u64::from_le_bytes(bytes[at + 1..at + 9].try_into().unwrap());
        at += 9 + len as usize;
    }
    panic!("no record {op:#x}");
}

fn put_u64(bytes: &mut [u8], at: usize, v: u64) {
    bytes[at..at + 8].copy_from_slice(&v.to_le_bytes());
}

#[test]
fn lying_lengths_are_format_errors() {
    const CHUNK: u8 = 0x06;
    for uncompressed in [false, true] {
        let (bytes, _) = bag_bytes(30, uncompressed, |_, d| d);
        let chunk = first_record(&bytes, CHUNK);
        let record_len = u64::from_le_bytes(bytes[chunk + 1..chunk + 9].try_into().unwrap());
        // The chunk's fields: start, end, uncompressed size, CRC, compression, compressed size.
        let body = chunk + 9;
        let uncompressed_size = body + 16;
        let compression_len =
            u32::from_le_bytes(bytes[body + 28..body + 32].try_into().unwrap()) as usize;
        let compressed_size = body + 32 + compression_len;
        let records = compressed_size + 8;
        let size = u64::from_le_bytes(bytes[compressed_size..records].try_into().unwrap());
        let lies: Vec<(&str, usize, u64)> = vec![
            ("chunk record length huge", chunk + 1, u64::MAX / 2),
            (
                "chunk record length past the file",
                chunk + 1,
                record_len + 100_000,
            ),
            ("chunk record length short", chunk + 1, 20),
            ("compressed size huge", compressed_size, 1 << 40),
            (
                "compressed size past the record",
                compressed_size,
                size + 64,
            ),
            ("compressed size short", compressed_size, size / 2),
            ("uncompressed size huge", uncompressed_size, 1 << 40),
            ("uncompressed size short", uncompressed_size, 10),
        ];
        for (case, at, value) in lies {
            let mut b = bytes.clone();
            put_u64(&mut b, at, value);
            assert_format_error(&b, &format!("{case}, uncompressed {uncompressed}"), None);
        }
        if uncompressed {
            // The chunk's first record (a schema) claiming 1 TiB, the CRC made to match.
            let mut b = bytes.clone();
            put_u64(&mut b, records + 1, 1 << 40);
            let crc = crc32fast::hash(&b[records..records + size as usize]);
            b[body + 24..body + 28].copy_from_slice(&crc.to_le_bytes());
            assert_format_error(
                &b,
                "a record in a chunk claiming 1 TiB",
                Some("claims 1099511627776 bytes"),
            );
        }
    }
}

/// A record: opcode, body.
type Record = (u8, Vec<u8>);

/// An MCAP file of `records` between a header and a footer, no chunks.
fn hand_made(records: &[Record]) -> Vec<u8> {
    let string = |s: &str| [&(s.len() as u32).to_le_bytes()[..], s.as_bytes()].concat();
    let record =
        |op: u8, body: &[u8]| [&[op][..], &(body.len() as u64).to_le_bytes(), body].concat();
    let magic = b"\x89MCAP0\r\n";
    let mut out = magic.to_vec();
    out.extend(record(0x01, &[string("ros2"), string("test")].concat()));
    for (op, body) in records {
        out.extend(record(*op, body));
    }
    out.extend(record(0x0F, &0u32.to_le_bytes())); // data end
    out.extend(record(0x02, &[0u8; 20])); // footer: no summary
    out.extend(magic);
    out
}

fn schema_body(id: u16, name: &str, data_len: u32, data: &[u8]) -> Vec<u8> {
    let string = |s: &str| [&(s.len() as u32).to_le_bytes()[..], s.as_bytes()].concat();
    [
        &id.to_le_bytes()[..],
        &string(name),
        &string("ros2msg"),
        &data_len.to_le_bytes(),
        data,
    ]
    .concat()
}

fn channel_body(id: u16, schema: u16, topic: &str) -> Vec<u8> {
    let string = |s: &str| [&(s.len() as u32).to_le_bytes()[..], s.as_bytes()].concat();
    [
        &id.to_le_bytes()[..],
        &schema.to_le_bytes(),
        &string(topic),
        &string("cdr"),
        &0u32.to_le_bytes(),
    ]
    .concat()
}

fn message_body(channel: u16, data: &[u8]) -> Vec<u8> {
    [
        &channel.to_le_bytes()[..],
        &0u32.to_le_bytes(),
        &5u64.to_le_bytes(),
        &5u64.to_le_bytes(),
        data,
    ]
    .concat()
}

#[test]
fn records_that_lie_or_refer_to_nothing_are_format_errors() {
    let good = hand_made(&[
        (
            0x03,
            schema_body(1, "std_msgs/msg/String", 12, b"string data\n"),
        ),
        (0x04, channel_body(1, 1, "/a")),
        (0x05, message_body(1, &[0, 1, 0, 0, 1, 0, 0, 0, 0])),
    ]);
    assert_eq!(read_all(&good).unwrap(), 1);
    let cases: Vec<(&str, Vec<Record>, &str)> = vec![
        (
            "a schema's data longer than its record",
            vec![(0x03, schema_body(1, "x/msg/Y", 4096, b"abc"))],
            "schema data",
        ),
        (
            "a schema name longer than its record",
            vec![(
                0x03,
                [&1u16.to_le_bytes()[..], &u32::MAX.to_le_bytes()].concat(),
            )],
            "schema name",
        ),
        (
            "schema id 0",
            vec![(0x03, schema_body(0, "x/msg/Y", 0, b""))],
            "id 0",
        ),
        (
            "a schema id again with other content",
            vec![
                (0x03, schema_body(1, "x/msg/Y", 0, b"")),
                (0x03, schema_body(1, "x/msg/Z", 0, b"")),
            ],
            "other content",
        ),
        (
            "a channel of an unknown schema",
            vec![(0x04, channel_body(1, 7, "/a"))],
            "schema 7",
        ),
        (
            "a message of an unknown channel",
            vec![(0x05, message_body(9, b""))],
            "channel 9",
        ),
        (
            "a message shorter than its header",
            vec![
                (0x03, schema_body(1, "x/msg/Y", 0, b"")),
                (0x04, channel_body(1, 1, "/a")),
                (0x05, vec![1, 0, 0]),
            ],
            "message",
        ),
    ];
    for (case, records, what) in cases {
        assert_format_error(&hand_made(&records), case, Some(what));
    }
    assert_format_error(b"", "an empty file", None);
    assert_format_error(
        b"\x89MCAP0\r\nnot a record",
        "garbage after the magic",
        None,
    );
    assert_format_error(&good[8..], "no magic", None);
}

fn write_file(dir: &Path, name: &str, bytes: &[u8]) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    path
}

#[test]
fn jam_ros_bag_reports_a_broken_bag_and_leaves_no_output() {
    let dir = tempfile::tempdir().unwrap();
    let (bytes, _) = bag_bytes(30, false, |_, d| d);
    for (name, cut) in [("half", bytes.len() / 2), ("footer", bytes.len() - 3)] {
        let input = write_file(dir.path(), &format!("{name}.mcap"), &bytes[..cut]);
        let out = dir.path().join("out.mcap");
        let o = jam_ros_bag(&input, &out, &[]);
        assert_eq!(o.status.code(), Some(1), "{name}: {}", stderr(&o));
        let log = stderr(&o);
        assert!(
            log.starts_with("error: ") && log.contains(&*input.to_string_lossy()),
            "{log}"
        );
        assert!(!out.exists(), "{name}: output left behind");
    }
}

#[test]
fn messages_that_do_not_decode_are_warnings_naming_them() {
    // Message 5: bytes that are no CDR; message 9: a valid header, then an object count of
    // 2^31 − 1 (a sequence claiming far more than the message holds).
    let (bytes, log_times) = bag_bytes(20, true, |i, d| match i {
        5 => vec![0x00, 0x01, 0x00, 0x00, 0xde, 0xad],
        9 => {
            let t = TrackedObjects::from_cdr(&d).unwrap();
            let mut header_only = TrackedObjects {
                header: t.header,
                objects: Vec::new(),
            }
            .to_cdr();
            let n = header_only.len();
            header_only[n - 4..].copy_from_slice(&0x7fff_ffffu32.to_le_bytes());
            header_only
        }
        _ => d,
    });
    let dir = tempfile::tempdir().unwrap();
    let input = write_file(dir.path(), "in.mcap", &bytes);
    let out = dir.path().join("out.mcap");
    let log = replay(&input, &out, &[]);
    for i in [5, 9] {
        let named = format!(
            "{TRACKED}: the message logged at {} ns does not decode",
            log_times[i]
        );
        assert!(log.contains(&named), "warning for message {i}:\n{log}");
    }
    assert!(log.contains("2 that did not decode"), "{log}");
    // Every other input is answered at its log time; the broken ones are still copied.
    let mut answered = Vec::new();
    let mut copied = 0;
    for record in BagReader::open(&out).unwrap() {
        if let BagRecord::Message(m) = record.unwrap() {
            if m.channel.topic == OUTPUT {
                PredictedObjects::from_cdr(&m.data).unwrap();
                answered.push(m.log_time);
            } else if m.channel.topic == TRACKED {
                copied += 1;
            }
        }
    }
    let expected: Vec<u64> = log_times
        .iter()
        .enumerate()
        .filter(|(i, _)| *i != 5 && *i != 9)
        .map(|(_, t)| *t)
        .collect();
    assert_eq!(answered, expected);
    assert_eq!(copied, 20);
}

#[test]
fn a_replayed_bag_replayed_again_has_one_prediction_and_one_scene_per_input() {
    // The first output holds predictions and a scene; replaying it replaces both (they are
    // left out and written anew), so the second output has one of each per input again.
    let (bytes, log_times) = bag_bytes(10, false, |_, d| d);
    let dir = tempfile::tempdir().unwrap();
    let input = write_file(dir.path(), "in.mcap", &bytes);
    let (first, second) = (
        dir.path().join("first.mcap"),
        dir.path().join("second.mcap"),
    );
    replay(&input, &first, &[]);
    let log = replay(&first, &second, &[]);
    assert!(log.contains("20 replaced"), "{log}");
    let mut times: BTreeMap<String, Vec<u64>> = BTreeMap::new();
    let mut channels = BTreeSet::new();
    for record in BagReader::open(&second).unwrap() {
        if let BagRecord::Message(m) = record.unwrap() {
            channels.insert((m.channel.topic.clone(), m.channel.id));
            if m.channel.topic == SCENE {
                SceneUpdate::from_cdr(&m.data).unwrap();
            }
            times
                .entry(m.channel.topic.clone())
                .or_default()
                .push(m.log_time);
        }
    }
    assert_eq!(times[OUTPUT], log_times);
    assert_eq!(times[SCENE], log_times);
    assert_eq!(channels.len(), 4, "{channels:?}");
}

#[test]
fn a_tracked_topic_of_another_type_or_none_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.mcap");
    let string = |name| {
        hand_made(&[
            (0x03, schema_body(1, name, 12, b"string data\n")),
            (0x04, channel_body(1, 1, TRACKED)),
        ])
    };
    let wrong = write_file(dir.path(), "wrong.mcap", &string("std_msgs/msg/String"));
    let o = jam_ros_bag(&wrong, &out, &[]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("has type `std_msgs/msg/String`, not `autoware_perception_msgs"),
        "{}",
        stderr(&o)
    );
    let none = write_file(
        dir.path(),
        "none.mcap",
        &hand_made(&[
            (
                0x03,
                schema_body(1, "std_msgs/msg/String", 12, b"string data\n"),
            ),
            (0x04, channel_body(1, 1, "/other")),
        ]),
    );
    let o = jam_ros_bag(&none, &out, &[]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("no channel on the tracked-objects topic")
            && stderr(&o).contains("/other"),
        "{}",
        stderr(&o)
    );
    assert!(!out.exists());
}

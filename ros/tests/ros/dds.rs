//! The live node against an independent DDS implementation: `jam-ros node --localhost` and a
//! Python Cyclone DDS peer (`tests/oracle/dds_peer.py`, loopback only) that plays the tracker
//! and localization at 10 Hz from the shipped INTERACTION track file (car 1 the ego, car 2 and
//! a synthetic object of every other classification tracked).
//!
//! Two runs, K = 1 (ended by `--max-cycles`) and K = 4 (ended by SIGTERM, with a burst at the
//! end), both with the hostile inputs after the normal frames. Every answer is checked
//! against the input it answers and, for the normal frames, against a `jam::session::Session`
//! fed the same frames, built here from what the peer sent by ROS conventions: yaw from the
//! quaternion, the twist rotated from the object's frame into the map frame.
//!
//! Only 127.0.0.1 is used: the node with `--localhost`, the peer configured for the loopback
//! interface without multicast.

use super::oracle;
use jam::session::{
    AroundPolicy, Frame, Object, PairOutcome, Session, SessionOptions, constant_velocity,
};
use jam::sources::lanelet2::{GeoOrigin, Lanelet2Map};
use jam_ros::node::NodeOptions;
use serde_json::Value;
use std::collections::{BTreeMap, HashMap};
use std::io::{BufRead, BufReader};
use std::path::PathBuf;
use std::process::{Child, Command, ExitStatus, Stdio};
use std::sync::mpsc;
use std::sync::{Arc, Mutex, OnceLock};
use std::time::{Duration, Instant};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn map_path() -> PathBuf {
    root().join("tests/data/lanelet2/interaction_test_map.osm")
}

fn tracks_path() -> PathBuf {
    root().join("tests/data/lanelet2/interaction_test_vehicle_tracks_000.csv")
}

fn weights_path() -> PathBuf {
    root().join("weights/jam_paper_f16.safetensors")
}

/// The hostile inputs the peer sends after the normal frames (`--hostile`).
const HOSTILE: [&str; 4] = [
    "duplicate_uuid",
    "nan_pose",
    "zero_quaternion",
    "stamp_backwards",
];

/// A child process killed when dropped (a failing test leaves nothing running).
struct Reaped(Child);

impl Drop for Reaped {
    fn drop(&mut self) {
        if self.0.try_wait().ok().flatten().is_none() {
            let _ = self.0.kill();
            let _ = self.0.wait();
        }
    }
}

/// Waits for `child` at most `limit`.
fn wait_for(child: &mut Child, limit: Duration) -> Result<ExitStatus, String> {
    let end = Instant::now() + limit;
    loop {
        match child.try_wait() {
            Ok(Some(status)) => return Ok(status),
            Ok(None) if Instant::now() < end => std::thread::sleep(Duration::from_millis(50)),
            Ok(None) => return Err(format!("still running after {limit:?}")),
            Err(e) => return Err(e.to_string()),
        }
    }
}

/// One live run: what the peer sent and received, and the node's stderr.
struct LiveRun {
    k: usize,
    sent: Vec<Value>,
    received: Vec<Value>,
    stderr: Vec<String>,
    exit: ExitStatus,
    /// Interfaces other than `lo` that joined the DDS multicast group 239.255.0.1 while the
    /// node and the peer ran (`/proc/net/igmp`; empty where that file is absent).
    multicast_off_loopback: Vec<String>,
}

/// The interfaces other than `lo` that are in multicast group 239.255.0.1 now.
fn dds_multicast_off_loopback() -> Vec<String> {
    let Ok(text) = std::fs::read_to_string("/proc/net/igmp") else {
        return Vec::new();
    };
    let mut device = String::new();
    let mut out = Vec::new();
    for line in text.lines().skip(1) {
        if !line.starts_with(char::is_whitespace) {
            // "<index>\t<device> : <count> <querier>"
            device = line
                .split_whitespace()
                .nth(1)
                .unwrap_or_default()
                .to_string();
        } else if line.split_whitespace().next() == Some("0100FFEF") && device != "lo" {
            out.push(device.clone());
        }
    }
    out
}

/// The two runs, made once for all the tests (one after the other: they share the CPUs).
fn runs() -> &'static Result<[LiveRun; 2], String> {
    static RUNS: OnceLock<Result<[LiveRun; 2], String>> = OnceLock::new();
    RUNS.get_or_init(|| {
        let k1 = live(1, false)?;
        let k4 = live(4, true)?;
        Ok([k1, k4])
    })
}

fn run_of(k: usize) -> &'static LiveRun {
    match runs() {
        Ok(runs) => runs.iter().find(|r| r.k == k).expect("a run per K"),
        Err(e) => panic!("the live runs failed: {e}"),
    }
}

/// Normal frames of the track file: one per timestamp where the ego (car 1) is.
fn normal_frame_count() -> usize {
    let text = std::fs::read_to_string(tracks_path()).expect("the track file");
    text.lines().skip(1).filter(|l| l.starts_with("1,")).count()
}

/// A domain id unlikely to meet another test's (10..=229).
fn domain(k: usize) -> u16 {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.subsec_nanos())
        .unwrap_or(0);
    (10 + (std::process::id() as usize + nanos as usize + 37 * k) % 220) as u16
}

/// Starts the node, waits for "ready", runs the peer, ends the node (`--max-cycles` or, with
/// `signal_end`, SIGTERM and a burst before it).
fn live(k: usize, signal_end: bool) -> Result<LiveRun, String> {
    let domain = domain(k);
    let cycles = normal_frame_count() + HOSTILE.len();
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_jam-ros"));
    cmd.arg("node")
        .arg("--lanelet2")
        .arg(map_path())
        .args(["--origin", "0,0", "--localhost", "--deadline-ms", "10000"])
        .args(["--domain", &domain.to_string(), "--k", &k.to_string()])
        .args(["--report-every", "2"])
        // the weights the expected predictions are made with
        .arg("--weights")
        .arg(weights_path())
        .env_remove("ROS_DOMAIN_ID")
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    if !signal_end {
        cmd.args(["--max-cycles", &cycles.to_string()]);
    }
    let mut node = Reaped(cmd.spawn().map_err(|e| format!("starting jam-ros: {e}"))?);
    let stderr = node.0.stderr.take().ok_or("no stderr")?;
    let lines = Arc::new(Mutex::new(Vec::<String>::new()));
    let (ready_tx, ready_rx) = mpsc::channel();
    let reader = {
        let lines = lines.clone();
        std::thread::spawn(move || {
            for line in BufReader::new(stderr).lines().map_while(|l| l.ok()) {
                if line == "ready" {
                    let _ = ready_tx.send(());
                }
                lines.lock().expect("lines").push(line);
            }
        })
    };
    let all = |lines: &Arc<Mutex<Vec<String>>>| lines.lock().expect("lines").join("\n");
    if ready_rx.recv_timeout(Duration::from_secs(300)).is_err() {
        return Err(format!(
            "K = {k}: the node never said ready:\n{}",
            all(&lines)
        ));
    }

    let dir = tempfile::tempdir().map_err(|e| e.to_string())?;
    let out = dir.path().join("peer.json");
    let mut peer = oracle::python();
    peer.arg(oracle::script("dds_peer.py"))
        .args(["--domain", &domain.to_string()])
        .arg("--tracks")
        .arg(tracks_path())
        .arg("--out")
        .arg(&out)
        .arg("--hostile")
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    if signal_end {
        peer.arg("--burst");
    }
    let mut peer = Reaped(
        peer.spawn()
            .map_err(|e| format!("starting the peer: {e}"))?,
    );
    // Both participants are up once the peer has had a moment.
    std::thread::sleep(Duration::from_secs(3));
    let mut multicast_off_loopback = dds_multicast_off_loopback();
    let status = wait_for(&mut peer.0, Duration::from_secs(900))
        .map_err(|e| format!("K = {k}: the peer: {e}\nnode:\n{}", all(&lines)))?;
    multicast_off_loopback.extend(dds_multicast_off_loopback());
    let peer_err = peer
        .0
        .stderr
        .take()
        .map(|mut s| {
            let mut text = String::new();
            let _ = std::io::Read::read_to_string(&mut s, &mut text);
            text
        })
        .unwrap_or_default();
    if !status.success() {
        return Err(format!(
            "K = {k}: the peer failed ({status}):\n{peer_err}\nnode:\n{}",
            all(&lines)
        ));
    }
    if signal_end {
        let pid = node.0.id().to_string();
        let kill = Command::new("kill").args(["-s", "TERM", &pid]).status();
        if !kill.is_ok_and(|s| s.success()) {
            return Err(format!("K = {k}: kill -s TERM {pid} failed"));
        }
    }
    let exit = wait_for(&mut node.0, Duration::from_secs(60))
        .map_err(|e| format!("K = {k}: the node did not end: {e}\n{}", all(&lines)))?;
    let _ = reader.join();
    let json: Value = serde_json::from_str(
        &std::fs::read_to_string(&out).map_err(|e| format!("the peer's output: {e}"))?,
    )
    .map_err(|e| format!("the peer's JSON: {e}"))?;
    let list = |key: &str| json[key].as_array().cloned().unwrap_or_default();
    let stderr = lines.lock().expect("lines").clone();
    Ok(LiveRun {
        k,
        sent: list("sent"),
        received: list("received"),
        stderr,
        exit,
        multicast_off_loopback,
    })
}

// --- JSON access --------------------------------------------------------------------------

/// A number of the peer's JSON (non-finite floats are strings there).
fn num(v: &Value) -> f64 {
    match v {
        Value::Number(n) => n.as_f64().expect("a number"),
        Value::String(s) if s == "nan" => f64::NAN,
        Value::String(s) if s == "inf" => f64::INFINITY,
        Value::String(s) if s == "-inf" => f64::NEG_INFINITY,
        other => panic!("not a number: {other}"),
    }
}

fn stamp(header: &Value) -> (i64, u64) {
    let s = &header["stamp"];
    (
        s["sec"].as_i64().expect("sec"),
        s["nanosec"].as_u64().expect("nanosec"),
    )
}

fn seconds((sec, nanosec): (i64, u64)) -> f64 {
    sec as f64 + nanosec as f64 * 1e-9
}

/// An object's UUID, in hex.
fn uuid(object: &Value) -> String {
    object["object_id"]["uuid"]
        .as_array()
        .expect("uuid")
        .iter()
        .map(|b| format!("{:02x}", b.as_u64().expect("byte")))
        .collect()
}

fn point(v: &Value) -> [f64; 3] {
    [num(&v["x"]), num(&v["y"]), num(&v["z"])]
}

/// Yaw of a quaternion (ROS: the rotation about z; tf2's `getYaw` away from gimbal lock,
/// `atan2(2(xy + wz), w² + x² − y² − z²)`).
fn yaw(q: &Value) -> f64 {
    let (x, y, z, w) = (num(&q["x"]), num(&q["y"]), num(&q["z"]), num(&q["w"]));
    (2.0 * (x * y + w * z)).atan2(w * w + x * x - y * y - z * z)
}

/// A body-frame (child frame) velocity rotated into the map frame by `yaw`.
fn to_map(v: [f64; 3], yaw: f64) -> (f32, f32) {
    let (s, c) = yaw.sin_cos();
    ((c * v[0] - s * v[1]) as f32, (s * v[0] + c * v[1]) as f32)
}

/// WOMD type of an Autoware classification: its most probable label (the first of equals),
/// as Waymo labels them (a motorcycle is a vehicle, a bicycle a cyclist); 0 (unset) without
/// one.
fn womd_type(object: &Value) -> i32 {
    let mut best: Option<(f64, u64)> = None;
    for c in object["classification"].as_array().expect("classification") {
        let (p, label) = (num(&c["probability"]), c["label"].as_u64().expect("label"));
        if best.is_none_or(|(q, _)| p > q) {
            best = Some((p, label));
        }
    }
    match best.map(|(_, label)| label) {
        None => 0,
        Some(1..=5) => 1, // car, truck, bus, trailer, motorcycle: vehicle
        Some(7) => 2,     // pedestrian
        Some(6) => 3,     // bicycle: cyclist
        Some(_) => 4,     // unknown, animal, hazard, over / under drivable: other
    }
}

/// Length and width of an Autoware shape: a bounding box's dimensions x and y, a cylinder's
/// diameter twice, a polygon's footprint extents (in the object's frame).
fn box_of(shape: &Value) -> (f32, f32) {
    let d = point(&shape["dimensions"]);
    let footprint = shape["footprint"]["points"].as_array().expect("footprint");
    match shape["type"].as_u64().expect("shape type") {
        1 => (d[0] as f32, d[0] as f32),
        2 if !footprint.is_empty() => {
            let xs: Vec<f32> = footprint.iter().map(|p| num(&p["x"]) as f32).collect();
            let ys: Vec<f32> = footprint.iter().map(|p| num(&p["y"]) as f32).collect();
            let extent = |v: &[f32]| {
                v.iter().copied().fold(f32::MIN, f32::max)
                    - v.iter().copied().fold(f32::MAX, f32::min)
            };
            (extent(&xs), extent(&ys))
        }
        _ => (d[0] as f32, d[1] as f32),
    }
}

// --- the session's own prediction of the same frames --------------------------------------

/// One expected path: confidence and 80 (x, y, heading).
type Path80 = (f32, Vec<(f32, f32, f32)>);

/// Per normal stamp, per UUID: the expected paths.
type Expected = HashMap<(i64, u64), HashMap<String, Vec<Path80>>>;

/// The expected paths, from a session fed the same frames, and the session's pair fallbacks
/// counted by reason.
fn expected(run: &LiveRun) -> (Expected, BTreeMap<String, usize>) {
    let l2 =
        Lanelet2Map::read(map_path(), Some(GeoOrigin { lat: 0.0, lon: 0.0 })).expect("the map");
    let index = Arc::new(Session::index_map(&l2.map, "interaction_test_map").expect("index"));
    let predictor = Arc::new(
        jam::Predictor::load(weights_path().as_path(), &candle_core::Device::Cpu)
            .expect("the weights"),
    );
    let mut session =
        Session::with_index(predictor, index, SessionOptions::default()).expect("a session");
    let ego_box = NodeOptions::default().ego_box;
    let policy = AroundPolicy {
        k: run.k,
        ..AroundPolicy::default()
    };
    let mut ids: HashMap<String, i64> = HashMap::new();
    let mut out = HashMap::new();
    let mut fallbacks = BTreeMap::<String, usize>::new();
    const EGO: i64 = 0;
    for s in run.sent.iter().filter(|s| s["kind"] == "normal") {
        let odometry = &s["odometry"];
        let tracked = &s["tracked"];
        let key = stamp(&tracked["header"]);
        let pose = &odometry["pose"]["pose"];
        let p = point(&pose["position"]);
        let h = yaw(&pose["orientation"]);
        let (vx, vy) = to_map(point(&odometry["twist"]["twist"]["linear"]), h);
        let ego = Object {
            id: EGO,
            object_type: 1,
            x: p[0],
            y: p[1],
            z: p[2],
            heading: h as f32,
            vx,
            vy,
            length: ego_box[0],
            width: ego_box[1],
            height: ego_box[2],
        };
        let mut objects = Vec::new();
        let mut uuids = Vec::new();
        for o in tracked["objects"].as_array().expect("objects") {
            let u = uuid(o);
            let next = ids.len() as i64 + 1;
            let id = *ids.entry(u.clone()).or_insert(next);
            let kin = &o["kinematics"];
            let pose = &kin["pose_with_covariance"]["pose"];
            let p = point(&pose["position"]);
            let h = yaw(&pose["orientation"]);
            let (vx, vy) = to_map(point(&kin["twist_with_covariance"]["twist"]["linear"]), h);
            let height = num(&o["shape"]["dimensions"]["z"]) as f32;
            let (length, width) = box_of(&o["shape"]);
            objects.push(Object {
                id,
                object_type: womd_type(o),
                x: p[0],
                y: p[1],
                z: p[2],
                heading: h as f32,
                vx,
                vy,
                length,
                width,
                height,
            });
            uuids.push((u, id));
        }
        // The ego after the tracked objects (the order only breaks distance ties).
        objects.push(ego);
        let frame = Frame {
            time: seconds(key),
            objects: objects.clone(),
            signals: Vec::new(),
        };
        session
            .observe(&frame)
            .expect("the session takes the frame");
        let prediction = session
            .predict_around(EGO, &policy)
            .expect("the session predicts");
        let mut per_id: HashMap<i64, Vec<Path80>> = HashMap::new();
        for pair in &prediction.pairs {
            if let Some(reason) = pair.fallback() {
                let reason = reason.to_string();
                // Counted by reason, the scene's name left out.
                let kind = reason
                    .split(": ")
                    .filter(|part| !part.starts_with("session_"))
                    .collect::<Vec<_>>()
                    .join(": ");
                *fallbacks.entry(kind).or_default() += 1;
            }
            let other = pair.track_ids[1];
            let paths = match &pair.outcome {
                PairOutcome::Predicted(modes) => modes
                    .modes
                    .iter()
                    .map(|m| {
                        let global = m.agents[1].global.as_ref().expect("map-frame modes");
                        (
                            m.probability,
                            global.iter().map(|t| (t.x, t.y, t.heading)).collect(),
                        )
                    })
                    .collect(),
                PairOutcome::Fallback { agents, .. } => {
                    vec![(
                        1.0,
                        agents[1].iter().map(|t| (t.x, t.y, t.heading)).collect(),
                    )]
                }
            };
            per_id.insert(other, paths);
        }
        let mut by_uuid = HashMap::new();
        for (u, id) in uuids {
            let paths = per_id.remove(&id).unwrap_or_else(|| {
                let o = objects.iter().find(|o| o.id == id).expect("the object");
                let cv = constant_velocity(&o.state(), 0.0, 80);
                vec![(1.0, cv.iter().map(|t| (t.x, t.y, t.heading)).collect())]
            });
            by_uuid.insert(u, paths);
        }
        out.insert(key, by_uuid);
    }
    (out, fallbacks)
}

fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(std::f64::consts::TAU);
    d.min(std::f64::consts::TAU - d)
}

/// How many inputs the peer sent with stamp `key`.
fn sent_with(run: &LiveRun, key: (i64, u64)) -> usize {
    run.sent
        .iter()
        .filter(|s| stamp(&s["tracked"]["header"]) == key)
        .count()
}

/// The received messages by stamp, in the order received.
fn answers(run: &LiveRun) -> BTreeMap<(i64, u64), Vec<&Value>> {
    let mut by = BTreeMap::<_, Vec<&Value>>::new();
    for r in &run.received {
        by.entry(stamp(&r["message"]["header"]))
            .or_default()
            .push(&r["message"]);
    }
    by
}

/// The shape checks every answer passes: frame `map`, every input object in the input's
/// order with its UUID, paths of 1 + 80 poses 0.1 s apart, confidences as documented (the
/// network's modes sum to 1, most probable first; a single path has confidence 1). An object
/// whose position is not finite has no path; every other has one to six.
fn check_answer(input: &Value, answer: &Value, what: &str) {
    assert_eq!(answer["header"]["frame_id"], "map", "{what}: frame");
    let inputs = input["objects"].as_array().expect("objects");
    let outputs = answer["objects"].as_array().expect("objects");
    let ids = |v: &[Value]| v.iter().map(uuid).collect::<Vec<_>>();
    assert_eq!(
        ids(outputs),
        ids(inputs),
        "{what}: the objects (by UUID, in order)"
    );
    for (i, (o, input)) in outputs.iter().zip(inputs).enumerate() {
        let what = format!("{what}, object {i}");
        let paths = o["kinematics"]["predicted_paths"]
            .as_array()
            .expect("paths");
        let at = point(&input["kinematics"]["pose_with_covariance"]["pose"]["position"]);
        if at.iter().all(|v| v.is_finite()) {
            assert!(
                (1..=6).contains(&paths.len()),
                "{what}: {} paths",
                paths.len()
            );
        } else {
            assert!(
                paths.is_empty(),
                "{what}: paths for a position that is not finite"
            );
        }
        let conf: Vec<f64> = paths.iter().map(|p| num(&p["confidence"])).collect();
        if paths.len() == 1 {
            assert!(
                (conf[0] - 1.0).abs() < 1e-3,
                "{what}: one path's confidence {}",
                conf[0]
            );
        } else if paths.len() > 1 {
            let sum: f64 = conf.iter().sum();
            assert!((sum - 1.0).abs() < 1e-3, "{what}: confidences sum to {sum}");
            assert!(
                conf.windows(2).all(|w| w[0] >= w[1]),
                "{what}: confidences not most probable first: {conf:?}"
            );
        }
        for p in paths {
            assert_eq!(
                p["path"].as_array().expect("path").len(),
                81,
                "{what}: path length"
            );
            assert_eq!(p["time_step"]["sec"], 0, "{what}: time step");
            assert_eq!(p["time_step"]["nanosec"], 100_000_000, "{what}: time step");
        }
    }
}

/// Every normal input answered once with its stamp, as the session predicts.
fn check_normal(run: &LiveRun) {
    assert!(
        run.exit.success(),
        "K = {}: the node exited {}",
        run.k,
        run.exit
    );
    let answers = answers(run);
    let (expected, fallbacks) = expected(run);
    let normal: Vec<&Value> = run.sent.iter().filter(|s| s["kind"] == "normal").collect();
    assert_eq!(
        normal.len(),
        normal_frame_count(),
        "K = {}: frames sent",
        run.k
    );
    let (mut network, mut fallback) = (0, 0);
    for s in normal {
        let tracked = &s["tracked"];
        let key = stamp(&tracked["header"]);
        let what = format!("K = {}, stamp {}.{:09}", run.k, key.0, key.1);
        let got = answers.get(&key).map(Vec::as_slice).unwrap_or_default();
        // The stamp going backwards repeats a normal stamp; that answer comes later.
        assert_eq!(got.len(), sent_with(run, key), "{what}: answers");
        let answer = got[0];
        check_answer(tracked, answer, &what);
        let want = &expected[&key];
        let inputs: HashMap<String, &Value> = tracked["objects"]
            .as_array()
            .expect("objects")
            .iter()
            .map(|o| (uuid(o), o))
            .collect();
        for o in answer["objects"].as_array().expect("objects") {
            let u = uuid(o);
            let what = format!("{what}, object {u}");
            let paths = o["kinematics"]["predicted_paths"]
                .as_array()
                .expect("paths");
            let want = &want[&u];
            assert_eq!(paths.len(), want.len(), "{what}: paths");
            if want.len() > 1 {
                network += 1;
            } else {
                fallback += 1;
            }
            let now = point(&inputs[&u]["kinematics"]["pose_with_covariance"]["pose"]["position"]);
            for (i, (p, (confidence, points))) in paths.iter().zip(want).enumerate() {
                assert!(
                    (num(&p["confidence"]) - *confidence as f64).abs() < 1e-6,
                    "{what}: path {i}: confidence {} != {confidence}",
                    p["confidence"]
                );
                let poses = p["path"].as_array().expect("path");
                let first = point(&poses[0]["position"]);
                assert_eq!(
                    (first[0] as f32, first[1] as f32),
                    (now[0] as f32, now[1] as f32),
                    "{what}: path {i} starts where the object is"
                );
                for (j, (pose, &(x, y, h))) in poses[1..].iter().zip(points).enumerate() {
                    let at = point(&pose["position"]);
                    assert_eq!(
                        (at[0] as f32, at[1] as f32),
                        (x, y),
                        "{what}: path {i}, point {j}"
                    );
                    let heading = yaw(&pose["orientation"]);
                    assert!(
                        angle_diff(heading, h as f64) < 1e-5,
                        "{what}: path {i}, point {j}: heading {heading} != {h}"
                    );
                }
            }
        }
    }
    eprintln!(
        "K = {}: {} answers checked; {network} objects predicted by the network, {fallback} by \
         constant velocity; the session's pair fallbacks: {fallbacks:?}",
        run.k,
        answers.len()
    );
}

/// p50 and p99 (ms) of peer publish → peer receipt over the normal frames.
fn latencies(run: &LiveRun) -> (f64, f64, usize) {
    let mut receipt = HashMap::new();
    for r in &run.received {
        receipt
            .entry(stamp(&r["message"]["header"]))
            .or_insert(num(&r["t_receive"]));
    }
    let mut ms: Vec<f64> = run
        .sent
        .iter()
        .filter(|s| s["kind"] == "normal")
        .filter_map(|s| {
            let t = receipt.get(&stamp(&s["tracked"]["header"]))?;
            Some((t - num(&s["t_publish"])) * 1e3)
        })
        .collect();
    ms.sort_by(f64::total_cmp);
    let at = |p: f64| ms[((p / 100.0) * (ms.len() - 1) as f64).round() as usize];
    (at(50.0), at(99.0), ms.len())
}

/// A hostile input: answered once with its stamp, the shape checks, and a warning on the
/// node's stderr prefixed by that stamp.
fn check_hostile(kind: &str) {
    for k in [1, 4] {
        let run = run_of(k);
        let sent: Vec<&Value> = run.sent.iter().filter(|s| s["kind"] == kind).collect();
        assert_eq!(sent.len(), 1, "K = {k}: {kind} sent");
        let tracked = &sent[0]["tracked"];
        let key = stamp(&tracked["header"]);
        let what = format!("K = {k}, {kind}");
        let answers = answers(run);
        let got = answers.get(&key).map(Vec::as_slice).unwrap_or_default();
        // The stamp going backwards repeats an earlier stamp: answered once more, last.
        assert_eq!(got.len(), sent_with(run, key), "{what}: answers");
        check_answer(tracked, got[got.len() - 1], &what);
        let prefix = format!("warning: stamp {}.{:09}", key.0, key.1);
        assert!(
            run.stderr.iter().any(|l| l.starts_with(&prefix)),
            "{what}: no warning `{prefix}…` on the node's stderr:\n{}",
            run.stderr.join("\n")
        );
    }
}

#[test]
#[cfg_attr(
    not(jam_ros_oracles),
    ignore = "needs Python with rosbags, mcap and cyclonedds (JAM_ROS_PYTHON)"
)]
fn live_k1_answers_every_frame_as_the_session_predicts() {
    check_normal(run_of(1));
}

#[test]
#[cfg_attr(
    not(jam_ros_oracles),
    ignore = "needs Python with rosbags, mcap and cyclonedds (JAM_ROS_PYTHON)"
)]
fn live_k4_answers_every_frame_as_the_session_predicts() {
    check_normal(run_of(4));
}

#[test]
#[cfg_attr(
    not(jam_ros_oracles),
    ignore = "needs Python with rosbags, mcap and cyclonedds (JAM_ROS_PYTHON)"
)]
fn live_latency_end_to_end() {
    for k in [1, 4] {
        let (p50, p99, n) = latencies(run_of(k));
        println!(
            "jam-ros live (Cyclone DDS peer, loopback): K = {k}: end-to-end latency (peer publish \
             -> peer receipt) p50 {p50:.2} ms, p99 {p99:.2} ms over {n} frames"
        );
    }
}

#[test]
#[cfg_attr(
    not(jam_ros_oracles),
    ignore = "needs Python with rosbags, mcap and cyclonedds (JAM_ROS_PYTHON)"
)]
fn live_hostile_duplicate_uuid() {
    check_hostile("duplicate_uuid");
}

#[test]
#[cfg_attr(
    not(jam_ros_oracles),
    ignore = "needs Python with rosbags, mcap and cyclonedds (JAM_ROS_PYTHON)"
)]
fn live_hostile_nan_pose() {
    check_hostile("nan_pose");
}

#[test]
#[cfg_attr(
    not(jam_ros_oracles),
    ignore = "needs Python with rosbags, mcap and cyclonedds (JAM_ROS_PYTHON)"
)]
fn live_hostile_zero_quaternion() {
    check_hostile("zero_quaternion");
}

#[test]
#[cfg_attr(
    not(jam_ros_oracles),
    ignore = "needs Python with rosbags, mcap and cyclonedds (JAM_ROS_PYTHON)"
)]
fn live_hostile_stamp_backwards() {
    check_hostile("stamp_backwards");
}

/// The library's node on DDS against a rustdds peer in this process (no Python): a message
/// that does not decode on each topic (counted, skipped), then three frames, each answered
/// once with its stamp and its object, every odometry message taken.
#[test]
fn dds_node_answers_a_rustdds_peer() {
    use jam_ros::dds::{CdrAdapter, CdrBytes, DdsNode, DdsOptions, autoware_qos};
    use jam_ros::msg::{
        Header, Message, ObjectClassification, Odometry, Point, PredictedObjects, Quaternion, Time,
        TrackedObject, TrackedObjects, Uuid, Vector3, dds_topic, dds_type,
    };
    use jam_ros::node::Node;
    use rustdds::{
        DataWriterStatus, DomainParticipantBuilder, ReadCondition, StatusEvented, TopicKind,
    };
    use std::net::{IpAddr, Ipv4Addr};
    use std::sync::atomic::AtomicBool;

    let l2 = Lanelet2Map::read(map_path(), Some(GeoOrigin { lat: 0.0, lon: 0.0 })).expect("map");
    let index = Arc::new(Session::index_map(&l2.map, "interaction_test_map").expect("index"));
    let predictor = Arc::new(
        jam::Predictor::load(weights_path().as_path(), &candle_core::Device::Cpu)
            .expect("the weights"),
    );
    let options = NodeOptions {
        k: 1,
        deadline: None,
        ..NodeOptions::default()
    };
    let node = Node::new(predictor, index, options).expect("a node");
    let domain = 230 - (std::process::id() % 8) as u16;
    let dds = DdsNode::new(DdsOptions {
        domain,
        localhost: true,
        report_every: None,
        max_cycles: Some(3),
        ..DdsOptions::default()
    })
    .expect("the node joins the domain");
    let stop = Arc::new(AtomicBool::new(false));
    let running = {
        let stop = stop.clone();
        std::thread::spawn(move || dds.run(node, stop))
    };

    let peer = DomainParticipantBuilder::new(domain)
        .with_only_networks([IpAddr::V4(Ipv4Addr::LOCALHOST)])
        .same_host_loopback(true)
        .build()
        .expect("the peer joins the domain");
    let qos = autoware_qos();
    let topic = |ros: &str, ty: &str| {
        peer.create_topic(dds_topic(ros), dds_type(ty), &qos, TopicKind::NoKey)
            .expect("topic")
    };
    let publisher = peer.create_publisher(&qos).expect("publisher");
    let subscriber = peer.create_subscriber(&qos).expect("subscriber");
    let odometry_writer = publisher
        .create_datawriter_no_key::<CdrBytes, CdrAdapter>(
            &topic(jam_ros::dds::ODOMETRY_TOPIC, Odometry::NAME),
            None,
        )
        .expect("writer");
    let tracked_writer = publisher
        .create_datawriter_no_key::<CdrBytes, CdrAdapter>(
            &topic(jam_ros::dds::TRACKED_TOPIC, TrackedObjects::NAME),
            None,
        )
        .expect("writer");
    let mut reader = subscriber
        .create_datareader_no_key::<CdrBytes, CdrAdapter>(
            &topic(jam_ros::dds::OUTPUT_TOPIC, PredictedObjects::NAME),
            None,
        )
        .expect("reader");
    // Discovery: both writers matched with the node's readers.
    let matched = |status: Option<DataWriterStatus>| matches!(status, Some(DataWriterStatus::PublicationMatched { current, .. }) if current.count() > 0);
    let (mut odometry_matched, mut tracked_matched) = (false, false);
    let end = Instant::now() + Duration::from_secs(30);
    while !(odometry_matched && tracked_matched) {
        assert!(
            Instant::now() < end,
            "the node's readers were not discovered"
        );
        odometry_matched |= matched(odometry_writer.try_recv_status());
        tracked_matched |= matched(tracked_writer.try_recv_status());
        std::thread::sleep(Duration::from_millis(10));
    }
    // The node's writer meets our reader in the same exchange; give it a moment.
    std::thread::sleep(Duration::from_secs(1));

    // Bytes that are no message, on both topics: warnings, then the node goes on.
    let garbage = CdrBytes(vec![0, 1, 0, 0, 1, 2, 3]);
    odometry_writer
        .write(garbage.clone(), None)
        .expect("garbage written");
    tracked_writer
        .write(garbage, None)
        .expect("garbage written");
    std::thread::sleep(Duration::from_millis(300));

    let stamps: Vec<Time> = (1..=3)
        .map(|i| Time {
            sec: 20,
            nanosec: i * 100_000_000,
        })
        .collect();
    for (i, stamp) in stamps.iter().enumerate() {
        let header = Header {
            stamp: *stamp,
            frame_id: "map".into(),
        };
        let x = 10.0 + i as f64;
        let mut odometry = Odometry {
            header: header.clone(),
            child_frame_id: "base_link".into(),
            ..Odometry::default()
        };
        odometry.pose.pose.position = Point { x, y: 2.5, z: 0.0 };
        odometry.twist.twist.linear.x = 10.0;
        let mut car = TrackedObject {
            object_id: Uuid { uuid: [7; 16] },
            existence_probability: 1.0,
            classification: vec![ObjectClassification {
                label: ObjectClassification::CAR,
                probability: 1.0,
            }],
            ..TrackedObject::default()
        };
        car.kinematics.pose_with_covariance.pose.position = Point {
            x: 60.0 - x,
            y: 5.5,
            z: 0.0,
        };
        car.kinematics.pose_with_covariance.pose.orientation = Quaternion {
            x: 0.0,
            y: 0.0,
            z: 1.0,
            w: 0.0,
        };
        car.kinematics.twist_with_covariance.twist.linear.x = 10.0;
        car.shape.dimensions = Vector3 {
            x: 4.0,
            y: 1.8,
            z: 1.6,
        };
        let tracked = TrackedObjects {
            header,
            objects: vec![car],
        };
        odometry_writer
            .write(CdrBytes(odometry.to_cdr()), None)
            .expect("odometry written");
        tracked_writer
            .write(CdrBytes(tracked.to_cdr()), None)
            .expect("tracked written");
        // Answered before the next frame.
        let end = Instant::now() + Duration::from_secs(30);
        loop {
            let got: Vec<PredictedObjects> = reader
                .take(16, ReadCondition::any())
                .expect("take")
                .into_iter()
                .map(|s| PredictedObjects::from_cdr(&s.into_value().0).expect("decodes"))
                .collect();
            if let Some(answer) = got.iter().find(|a| a.header.stamp == *stamp) {
                assert_eq!(got.len(), 1, "one answer per input");
                assert_eq!(answer.header.frame_id, "map");
                assert_eq!(answer.objects.len(), 1, "the car is answered");
                assert_eq!(answer.objects[0].object_id, Uuid { uuid: [7; 16] });
                break;
            }
            assert!(got.is_empty(), "an answer for another stamp: {got:?}");
            assert!(Instant::now() < end, "no answer for stamp {stamp:?}");
            std::thread::sleep(Duration::from_millis(5));
        }
    }
    let report = running
        .join()
        .expect("the node thread")
        .expect("the node ran");
    assert_eq!(report.stats.cycles(), 3);
    assert_eq!(report.odometry, 3);
    assert_eq!(report.superseded, 0);
    assert_eq!(report.undecodable, 2);
}

/// Neither the node (`--localhost`) nor the peer joins the DDS multicast group on any
/// interface but `lo`.
#[test]
#[cfg_attr(
    not(jam_ros_oracles),
    ignore = "needs Python with rosbags, mcap and cyclonedds (JAM_ROS_PYTHON)"
)]
fn live_stays_on_loopback() {
    for k in [1, 4] {
        let run = run_of(k);
        assert!(
            run.multicast_off_loopback.is_empty(),
            "K = {k}: 239.255.0.1 joined on {:?}",
            run.multicast_off_loopback
        );
    }
}

/// A burst of five inputs while a cycle runs: the newest is answered, none twice, in order;
/// SIGTERM then ends the node cleanly with a summary.
#[test]
#[cfg_attr(
    not(jam_ros_oracles),
    ignore = "needs Python with rosbags, mcap and cyclonedds (JAM_ROS_PYTHON)"
)]
fn live_burst_answers_the_newest_and_sigterm_ends_cleanly() {
    let run = run_of(4);
    let burst: Vec<(i64, u64)> = run
        .sent
        .iter()
        .filter(|s| s["kind"] == "burst")
        .map(|s| stamp(&s["tracked"]["header"]))
        .collect();
    assert_eq!(burst.len(), 5);
    let answered: Vec<(i64, u64)> = run
        .received
        .iter()
        .map(|r| stamp(&r["message"]["header"]))
        .filter(|s| burst.contains(s))
        .collect();
    assert_eq!(
        answered.last(),
        burst.last(),
        "the newest input is answered last"
    );
    assert!(
        answered.windows(2).all(|w| w[0] < w[1]),
        "burst answers in order, none twice: {answered:?}"
    );
    assert!(run.exit.success(), "SIGTERM: the node exited {}", run.exit);
    assert!(
        run.stderr
            .iter()
            .any(|l| l.starts_with("jam-ros: ") && l.contains(" cycles; latency p50")),
        "no final summary on stderr:\n{}",
        run.stderr.join("\n")
    );
    // K = 1 ended by --max-cycles after the normal and hostile frames.
    let k1 = run_of(1);
    assert!(
        k1.exit.success(),
        "--max-cycles: the node exited {}",
        k1.exit
    );
}

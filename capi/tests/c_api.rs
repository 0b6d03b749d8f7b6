//! The C API from the other side: C and C++ programs (in `tests/c`) compiled with the system's
//! compilers against `libjam.a` / `libjam.so`, and run: against the reference model's outputs,
//! with misuse, from many threads, under AddressSanitizer and valgrind.

mod common;

use candle_core::{Device, Tensor};
use common::{Link, build_c, build_cxx, fixture, require_tool, run, shipped};
use jam_core::scene::input::ScenarioInput;
use std::collections::HashMap;
use std::ffi::OsStr;
use std::fmt::Write as _;
use std::path::Path;

/// The shipped test weights (present on a fresh clone).
fn shipped_weights() -> std::path::PathBuf {
    shipped("weights/jam_paper_f16.safetensors")
}

/// The shipped example scene.
fn shipped_scene() -> std::path::PathBuf {
    shipped("examples/intersection.json")
}

fn os(p: &Path) -> &OsStr {
    p.as_os_str()
}

fn load_tensors(path: &Path) -> HashMap<String, Tensor> {
    candle_core::safetensors::load(path, &Device::Cpu)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn flat(t: &Tensor) -> Vec<f32> {
    t.flatten_all().unwrap().to_vec1::<f32>().unwrap()
}

/// Appends `golden NAME N values` (or `input ...`) records: floats in their shortest
/// round-trip form.
fn write_floats(out: &mut String, record: &str, name: &str, values: &[f32]) {
    write!(out, "{record} {name} {}", values.len()).unwrap();
    for v in values {
        write!(out, " {v}").unwrap();
    }
    out.push('\n');
}

fn write_points(out: &mut String, points: &[jam_core::scene::input::MapPoint]) {
    for p in points {
        write!(out, " {} {} {}", p.x, p.y, p.z).unwrap();
    }
}

/// The scenario as the plain-number file `tests/c/support.c` reads (its format is described
/// there): every track with all its states, the map, the current signal states.
fn scenario_text(input: &ScenarioInput) -> String {
    let mut out = String::new();
    writeln!(out, "id {}", input.scenario_id).unwrap();
    for t in &input.tracks {
        writeln!(
            out,
            "track {} {} {} {}",
            t.id,
            t.object_type,
            t.states.len(),
            input.current_time_index
        )
        .unwrap();
        for s in &t.states {
            writeln!(
                out,
                "{} {} {} {} {} {} {} {} {} {}",
                s.x,
                s.y,
                s.z,
                s.heading,
                s.vx,
                s.vy,
                s.length,
                s.width,
                s.height,
                u8::from(s.valid)
            )
            .unwrap();
        }
    }
    for l in &input.lanes {
        write!(
            out,
            "lane {} {} {} {} {} {} {} {} {} {} {}",
            l.id,
            l.lane_type,
            // The C API takes m/s; WOMD stores mph (converted by the reference's 2.237).
            l.speed_limit_mph / 2.237,
            u8::from(l.interpolating),
            l.polyline.len(),
            l.entry_lanes.len(),
            l.exit_lanes.len(),
            l.left_boundaries.len(),
            l.right_boundaries.len(),
            l.left_neighbors.len(),
            l.right_neighbors.len()
        )
        .unwrap();
        write_points(&mut out, &l.polyline);
        for id in l.entry_lanes.iter().chain(&l.exit_lanes) {
            write!(out, " {id}").unwrap();
        }
        for b in l.left_boundaries.iter().chain(&l.right_boundaries) {
            write!(
                out,
                " {} {} {} {}",
                b.lane_start_index, b.lane_end_index, b.boundary_feature_id, b.boundary_type
            )
            .unwrap();
        }
        for n in l.left_neighbors.iter().chain(&l.right_neighbors) {
            write!(
                out,
                " {} {} {} {} {}",
                n.feature_id,
                n.self_start_index,
                n.self_end_index,
                n.neighbor_start_index,
                n.neighbor_end_index
            )
            .unwrap();
        }
        out.push('\n');
    }
    for r in &input.road_lines {
        write!(
            out,
            "road_line {} {} {}",
            r.id,
            r.line_type,
            r.polyline.len()
        )
        .unwrap();
        write_points(&mut out, &r.polyline);
        out.push('\n');
    }
    for r in &input.road_edges {
        write!(
            out,
            "road_edge {} {} {}",
            r.id,
            r.edge_type,
            r.polyline.len()
        )
        .unwrap();
        write_points(&mut out, &r.polyline);
        out.push('\n');
    }
    for c in &input.crosswalks {
        write!(out, "crosswalk {} {}", c.id, c.polygon.len()).unwrap();
        write_points(&mut out, &c.polygon);
        out.push('\n');
    }
    for s in &input.stop_signs {
        write!(out, "stop_sign {}", s.id).unwrap();
        write_points(&mut out, std::slice::from_ref(&s.position));
        write!(out, " {}", s.lanes.len()).unwrap();
        for l in &s.lanes {
            write!(out, " {l}").unwrap();
        }
        out.push('\n');
    }
    let current = input.traffic_signals.get(input.current_time_index);
    for s in current.into_iter().flatten() {
        writeln!(
            out,
            "signal {} {} {} {} {}",
            s.lane, s.state, s.stop_point.x, s.stop_point.y, s.stop_point.z
        )
        .unwrap();
    }
    out
}

/// The reference outputs the C programs compare with.
fn golden_text(out: &mut String, g: &HashMap<String, Tensor>) {
    for name in [
        "joint_interactions",
        "joint_scores",
        "joint_probs",
        "marginal_interactions",
        "marginal_scores",
    ] {
        write_floats(out, "golden", name, &flat(&g[&format!("out.{name}")]));
    }
}

/// A golden file's pairs as track ids: its `source_files` are the reference's
/// `<scenario>_<a>_<b>_<label>.npz`, with `a`, `b` indices into the scenario's tracks.
fn golden_pairs(path: &Path, input: &ScenarioInput) -> Vec<(i64, i64)> {
    let bytes = std::fs::read(path).unwrap();
    let (_, header) = safetensors::SafeTensors::read_metadata(&bytes).unwrap();
    let meta = header.metadata().as_ref().expect("golden metadata");
    let files: Vec<String> = serde_json::from_str(&meta["source_files"]).unwrap();
    files
        .iter()
        .map(|f| {
            let stem = f.trim_end_matches(".npz");
            let parts: Vec<&str> = stem.rsplitn(4, '_').collect();
            let index = |s: &str| -> usize { s.parse().expect("track index") };
            let (a, b) = (index(parts[2]), index(parts[1]));
            (input.tracks[a].id, input.tracks[b].id)
        })
        .collect()
}

/// The shared WOMD scenario's pairs, built through the scenario API from the decoded tracks
/// and map, against the reference model's outputs (`tests/c/golden.c`).
#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn c_golden_womd_scenario() {
    let (Some(tf), Some(w), Some(ckpt), Some(g)) = (
        fixture("womd/womd_scenario_input.tfrecord"),
        fixture("golden/jam_paper.safetensors"),
        fixture("golden/jam_paper_ckpt.pth"),
        fixture("golden/womd_ee519cf571686d19.safetensors"),
    ) else {
        return;
    };
    let input = jam_core::sources::womd::read_scenarios(&tf)
        .unwrap()
        .next()
        .unwrap()
        .unwrap();
    let mut text = scenario_text(&input);
    for (a, b) in golden_pairs(&g, &input) {
        writeln!(text, "pair {a} {b}").unwrap();
    }
    golden_text(&mut text, &load_tensors(&g));
    text.push_str("end\n");
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("scenario.txt");
    std::fs::write(&file, text).unwrap();
    let exe = build_c("golden", &["golden.c"], Link::Static, &[], dir.path());
    run(&exe, &[os(&w), os(&ckpt), os(&file)], &[], &[]);
}

/// The raw-tensor entry point against the reference's outputs for the shipped weights
/// (`tests/data/shipped_f16.safetensors`, from the shared fixtures' `golden/`: 7 rows, no
/// poses, so results in the scene frame). Runs on a fresh clone.
#[test]
fn c_golden_tensors_shipped_weights() {
    let g = load_tensors(&shipped("tests/data/shipped_f16.safetensors"));
    let mut text = String::new();
    for name in [
        "ego_state",
        "neighbors_state",
        "map_lanes",
        "map_crosswalks",
    ] {
        write_floats(&mut text, "input", name, &flat(&g[name]));
    }
    golden_text(&mut text, &g);
    text.push_str("end\n");
    assert_eq!(g["ego_state"].dim(0).unwrap(), 7, "the fixture's 7 rows");
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("tensors.txt");
    std::fs::write(&file, text).unwrap();
    let exe = build_c("golden", &["golden.c"], Link::Static, &[], dir.path());
    run(
        &exe,
        &[OsStr::new("--tensors"), os(&shipped_weights()), os(&file)],
        &[],
        &[],
    );
}

/// NULL pointers, unknown ids, bad weights, short histories and arrays, non-finite numbers:
/// statuses and messages, nothing written, nothing crashed (`tests/c/misuse.c`); the shipped
/// weights and scene.
#[test]
fn c_misuse() {
    let dir = tempfile::tempdir().unwrap();
    let exe = build_c("misuse", &["misuse.c"], Link::Static, &[], dir.path());
    run(
        &exe,
        &[os(&shipped_weights()), os(&shipped_scene()), os(dir.path())],
        &[],
        &[],
    );
}

/// The C status of each error kind: the table of the README ("Errors"), written out here
/// independently of `capi/src/status.rs`.
fn status_of_kind(kind: &str) -> &'static str {
    match kind {
        "input" => "JAM_ERROR_INVALID_INPUT",
        "format" => "JAM_ERROR_FORMAT",
        "weights" => "JAM_ERROR_WEIGHTS",
        "limit" => "JAM_ERROR_LIMIT",
        "io" => "JAM_ERROR_IO",
        "inference" => "JAM_ERROR_INFERENCE",
        "internal" => "JAM_ERROR_INTERNAL",
        other => panic!("unknown kind {other}"),
    }
}

/// The bad inputs the Rust library's and the Python package's tests feed their front ends too
/// (`tests/data/error_cases.json`): through `jam_predictor_load` and `jam_predict_scene_file`,
/// each fails with its kind's status (`tests/c/error_kinds.c`).
#[test]
fn c_error_kinds_agree_with_the_library() {
    let root = common::workspace_root();
    let text = std::fs::read_to_string(root.join("tests/data/error_cases.json")).unwrap();
    let cases: serde_json::Value = serde_json::from_str(&text).unwrap();
    let mut args: Vec<std::ffi::OsString> = vec![shipped_weights().into_os_string()];
    for group in ["weights", "pairs"] {
        for case in cases[group].as_array().unwrap() {
            args.push(group.into());
            args.push(root.join(case["path"].as_str().unwrap()).into_os_string());
            args.push(status_of_kind(case["kind"].as_str().unwrap()).into());
        }
    }
    assert_eq!(args.len(), 1 + 3 * 11);
    let dir = tempfile::tempdir().unwrap();
    let exe = build_c(
        "error_kinds",
        &["error_kinds.c"],
        Link::Static,
        &[],
        dir.path(),
    );
    let args: Vec<&OsStr> = args.iter().map(|a| a.as_os_str()).collect();
    run(&exe, &args, &[], &[]);
}

/// Eight threads share one predictor and one scenario (`tests/c/threads.c`), linked against
/// the shared library.
#[test]
fn c_threads_shared_library() {
    let dir = tempfile::tempdir().unwrap();
    let exe = build_c(
        "threads",
        &["threads.c"],
        Link::Shared,
        &["-pthread"],
        dir.path(),
    );
    run(
        &exe,
        &[os(&shipped_weights()), OsStr::new("8"), OsStr::new("4")],
        &[],
        &[],
    );
}

/// The misuse and threads programs under AddressSanitizer (with leak detection), linked
/// against the static library. One of the slow checks: not in the default `cargo test`,
/// `.ci/run` always runs it (`cargo test --release -p jam-capi --test c_api -- --ignored`).
#[test]
#[ignore = "slow check (AddressSanitizer): run by .ci/run, or cargo test --release -p jam-capi --test c_api -- --ignored"]
fn c_address_sanitizer() {
    let dir = tempfile::tempdir().unwrap();
    let flags = ["-fsanitize=address", "-fno-omit-frame-pointer", "-pthread"];
    let misuse = build_c(
        "misuse-asan",
        &["misuse.c"],
        Link::Static,
        &flags,
        dir.path(),
    );
    let threads = build_c(
        "threads-asan",
        &["threads.c"],
        Link::Static,
        &flags,
        dir.path(),
    );
    let env = [(
        "ASAN_OPTIONS",
        "detect_leaks=1:abort_on_error=0:exitcode=23",
    )];
    run(
        &misuse,
        &[os(&shipped_weights()), os(&shipped_scene()), os(dir.path())],
        &[],
        &env,
    );
    run(
        &threads,
        &[os(&shipped_weights()), OsStr::new("4"), OsStr::new("2")],
        &[],
        &env,
    );
}

/// The misuse program under valgrind's memcheck: no errors, no leaks (definite, indirect or
/// possible; `valgrind.supp` exempts only the thread-local storage of the worker threads that
/// are still running at exit). A prediction takes about two minutes under valgrind (its CPU
/// emulation is over 1000 times slower than this code natively), so the program runs in its
/// `quick` mode: every misuse, one successful prediction. The threaded program runs under
/// AddressSanitizer instead. One of the slow checks: not in the default `cargo test`,
/// `.ci/run` always runs it (`cargo test --release -p jam-capi --test c_api -- --ignored`),
/// where a missing valgrind fails it.
#[test]
#[ignore = "slow check (valgrind): run by .ci/run, or cargo test --release -p jam-capi --test c_api -- --ignored"]
fn c_valgrind() {
    require_tool("valgrind", "the valgrind run of the C tests");
    let dir = tempfile::tempdir().unwrap();
    let misuse = build_c("misuse", &["misuse.c"], Link::Static, &[], dir.path());
    let suppressions = format!(
        "--suppressions={}",
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/valgrind.supp")
            .display()
    );
    let valgrind = [
        "valgrind",
        "--quiet",
        "--error-exitcode=99",
        "--leak-check=full",
        "--show-leak-kinds=definite,indirect,possible",
        "--errors-for-leak-kinds=definite,indirect,possible",
        &suppressions,
    ];
    run(
        &misuse,
        &[
            os(&shipped_weights()),
            os(&shipped_scene()),
            os(dir.path()),
            OsStr::new("quick"),
        ],
        &valgrind,
        &[("RAYON_NUM_THREADS", "2")],
    );
}

/// The C++17 wrapper `jam.hpp` (`tests/c/wrapper.cpp`).
#[test]
fn cxx_wrapper() {
    let dir = tempfile::tempdir().unwrap();
    let exe = build_cxx("wrapper", "wrapper.cpp", Link::Static, dir.path());
    run(
        &exe,
        &[
            os(&shipped_weights()),
            os(&shipped_scene()),
            os(&interaction_data("interaction_test_map.osm")),
            os(&interaction_data("interaction_test_vehicle_tracks_000.csv")),
        ],
        &[],
        &[],
    );
}

// ---- The session API (`tests/c/session.c`, `tests/c/session.cpp`).

/// Appends a `FramePrediction` of the Rust `Session` as `session.c`'s reader expects it
/// (`tests/c/support.c`): per pair the ids, then the pose (f64 bits), the modes' probabilities
/// (f32 bits) and indices and the four raw arrays (f32 bits), or the fallback's reason code
/// and points (x, y, heading, speed as f32 bits).
fn write_expected(
    out: &mut String,
    section: &str,
    prediction: &jam_core::session::FramePrediction,
) {
    use jam_core::session::{FallbackReason, PairOutcome};
    writeln!(out, "{section} {}", prediction.pairs.len()).unwrap();
    for p in &prediction.pairs {
        let [a, b] = p.track_ids;
        match &p.outcome {
            PairOutcome::Predicted(m) => {
                let pose = m.pose.expect("a session scene has a pose");
                write!(
                    out,
                    "pair {a} {b} 1 {} {} {} {}",
                    pose.x.to_bits(),
                    pose.y.to_bits(),
                    pose.heading.to_bits(),
                    m.modes.len()
                )
                .unwrap();
                for mode in &m.modes {
                    write!(out, " {} {}", mode.probability.to_bits(), mode.index).unwrap();
                }
                for array in [
                    &m.raw.marginal_interactions,
                    &m.raw.marginal_scores,
                    &m.raw.joint_interactions,
                    &m.raw.joint_scores,
                ] {
                    write!(out, " {}", array.len()).unwrap();
                    for v in array.iter() {
                        write!(out, " {}", v.to_bits()).unwrap();
                    }
                }
            }
            PairOutcome::Fallback { reason, agents } => {
                let code = match reason {
                    FallbackReason::Deadline => 1,
                    FallbackReason::ShortHistory { .. } => 2,
                    FallbackReason::NoCurrentState { .. } => 3,
                    FallbackReason::Scene { .. } => 4,
                    FallbackReason::Inference { .. } => 5,
                };
                write!(out, "pair {a} {b} 0 {code} {}", agents[0].len()).unwrap();
                for q in agents.iter().flatten() {
                    write!(
                        out,
                        " {} {} {} {}",
                        q.x.to_bits(),
                        q.y.to_bits(),
                        q.heading.to_bits(),
                        q.speed.to_bits()
                    )
                    .unwrap();
                }
            }
        }
        out.push('\n');
    }
}

/// Appends `frames` as `session.c`'s reader expects them (`tests/c/support.c`): per frame its
/// time and counts, then one line per object and per signal. Every value in its shortest
/// round-trip form as a double: the float32 ones convert back exactly.
fn write_frames(text: &mut String, frames: &[jam_core::scene::Frame]) {
    for f in frames {
        writeln!(
            text,
            "frame {} {} {}",
            f.time,
            f.objects.len(),
            f.signals.len()
        )
        .unwrap();
        for o in &f.objects {
            writeln!(
                text,
                "{} {} {} {} {} {} {} {} {} {} {}",
                o.id,
                o.object_type,
                o.x,
                o.y,
                o.z,
                f64::from(o.heading),
                f64::from(o.vx),
                f64::from(o.vy),
                f64::from(o.length),
                f64::from(o.width),
                f64::from(o.height)
            )
            .unwrap();
        }
        for s in &f.signals {
            let p = &s.stop_point;
            writeln!(text, "{} {} {} {} {}", s.lane, s.state, p.x, p.y, p.z).unwrap();
        }
    }
}

/// The shared WOMD scenario as a tracker would report it (`jam::session::scenario_frames`:
/// the objects valid at each step in track order, at 0.1·step s), steps 0..=10, and what the
/// Rust `Session` (shipped weights, default options, the scenario's map) predicts at step 10:
/// the scenario's buildable training pairs (at most 8: one batch), the pairs around the
/// first agent to predict, and the pairs under a zero deadline. Returns the file's text.
fn session_text(input: &ScenarioInput) -> String {
    use jam_core::scene::{AgentPair, HdMap, PairMode, SceneBuilder};
    use jam_core::session::{AroundPolicy, Session, SessionOptions, scenario_frames};
    let predictor = std::sync::Arc::new(
        jam_core::Predictor::load(shipped_weights(), &Device::Cpu).expect("shipped weights"),
    );
    let frames = scenario_frames(input);
    let mut text = String::new();
    write_frames(&mut text, &frames[..=10]);
    let builder = SceneBuilder::new(input).unwrap();
    let mut pairs: Vec<(i64, i64)> = builder
        .pairs(PairMode::Training)
        .unwrap()
        .into_iter()
        .filter(|p| {
            let pair = AgentPair {
                agents: p.agents,
                interest: false,
            };
            builder.build(pair, PairMode::Test).is_ok()
        })
        .map(|p| (input.tracks[p.agents[0]].id, input.tracks[p.agents[1]].id))
        .collect();
    pairs.truncate(8);
    assert!(!pairs.is_empty(), "no buildable pair");
    write!(text, "pairs {}", pairs.len()).unwrap();
    for (a, b) in &pairs {
        write!(text, " {a} {b}").unwrap();
    }
    let ego = input.tracks[input.tracks_to_predict[0]].id;
    writeln!(text, "\nego {ego}").unwrap();

    let map = HdMap::from_scenario(input);
    let mut session = Session::new(predictor, &map, SessionOptions::default()).unwrap();
    for f in &frames[..=10] {
        session.observe(f).unwrap();
    }
    let out = session.predict(&pairs).unwrap();
    assert!(
        out.pairs.iter().all(|p| p.fallback().is_none()),
        "the Rust session fell back"
    );
    write_expected(&mut text, "expect_pairs", &out);
    let around = session
        .predict_around(ego, &AroundPolicy::default())
        .unwrap();
    assert!(!around.pairs.is_empty(), "no pair around the ego");
    write_expected(&mut text, "expect_around", &around);
    session.set_deadline(Some(std::time::Duration::ZERO));
    write_expected(
        &mut text,
        "expect_deadline",
        &session.predict(&pairs).unwrap(),
    );
    text.push_str("end\n");
    text
}

/// The session files of the shared WOMD scenario in `dir`: the frames and the Rust
/// `Session`'s results (`session.txt`) and the map as `ScenarioInput` JSON (`map.json`, the
/// form `jam map` writes). Returns (tfrecord, map.json, session.txt).
fn womd_session_files(
    dir: &Path,
) -> Option<(std::path::PathBuf, std::path::PathBuf, std::path::PathBuf)> {
    let tf = fixture("womd/womd_scenario_input.tfrecord")?;
    let input = jam_core::sources::womd::read_scenarios(&tf)
        .unwrap()
        .next()
        .unwrap()
        .unwrap();
    let json = dir.join("map.json");
    let map = jam_core::scene::HdMap::from_scenario(&input).into_scenario(&input.scenario_id);
    std::fs::write(&json, serde_json::to_string(&map).unwrap()).unwrap();
    let file = dir.join("session.txt");
    std::fs::write(&file, session_text(&input)).unwrap();
    Some((tf, json, file))
}

/// A replay of the shared WOMD scenario through `jam_session_*` (maps from the `.tfrecord` and
/// from `ScenarioInput` JSON) against the Rust `Session`, bit for bit, at step 10: the pairs,
/// the pairs around an ego, a zero deadline, the pairs again without it.
#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn c_session_womd_replay() {
    let dir = tempfile::tempdir().unwrap();
    let Some((tf, json, file)) = womd_session_files(dir.path()) else {
        return;
    };
    let exe = build_c("session", &["session.c"], Link::Static, &[], dir.path());
    run(
        &exe,
        &[
            OsStr::new("womd"),
            os(&shipped_weights()),
            os(&tf),
            os(&json),
            os(&file),
        ],
        &[],
        &[],
    );
}

/// The session on the demo scenario's `JamScenario` map against `jam_predict_batch`, fallback
/// reasons and points, and misuse (`tests/c/session.c demo`).
#[test]
fn c_session_demo_and_misuse() {
    let dir = tempfile::tempdir().unwrap();
    let exe = build_c("session", &["session.c"], Link::Static, &[], dir.path());
    run(
        &exe,
        &[OsStr::new("demo"), os(&shipped_weights())],
        &[],
        &[],
    );
}

/// The same under AddressSanitizer (with leak detection). One of the slow checks: not in the
/// default `cargo test`, `.ci/run` always runs it.
#[test]
#[ignore = "slow check (AddressSanitizer): run by .ci/run, or cargo test --release -p jam-capi --test c_api -- --ignored"]
fn c_session_demo_under_address_sanitizer() {
    let dir = tempfile::tempdir().unwrap();
    let flags = ["-fsanitize=address", "-fno-omit-frame-pointer"];
    let asan = build_c(
        "session-asan",
        &["session.c"],
        Link::Static,
        &flags,
        dir.path(),
    );
    run(
        &asan,
        &[OsStr::new("demo"), os(&shipped_weights())],
        &[],
        &[(
            "ASAN_OPTIONS",
            "detect_leaks=1:abort_on_error=0:exitcode=23",
        )],
    );
}

/// The same WOMD replay through the C++ wrapper's `jam::Session` (`tests/c/session.cpp`).
#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn cxx_session_womd_replay() {
    let dir = tempfile::tempdir().unwrap();
    let Some((tf, _json, file)) = womd_session_files(dir.path()) else {
        return;
    };
    let exe = build_cxx("session-cxx", "session.cpp", Link::Static, dir.path());
    run(
        &exe,
        &[os(&shipped_weights()), os(&tf), os(&file)],
        &[],
        &[],
    );
}

// ---- INTERACTION tracks on a Lanelet2 map (`tests/c/session.c interaction`).

/// The INTERACTION test data of the repository.
fn interaction_data(file: &str) -> std::path::PathBuf {
    shipped(&format!("tests/data/lanelet2/{file}"))
}

/// The frames of an INTERACTION vehicle track file as its columns define them, parsed here
/// without the library: one frame per `timestamp_ms` (time = ms / 1000), its rows in file
/// order, every `agent_type` in the test file a car (`JAM_OBJECT_VEHICLE`), the heading
/// `psi_rad`, the box `length` × `width` with the library's documented vehicle height 1.5 m,
/// z = 0.
fn csv_frames(text: &str) -> Vec<jam_core::scene::Frame> {
    use jam_core::scene::{Frame, Object};
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(
        header,
        [
            "track_id",
            "frame_id",
            "timestamp_ms",
            "agent_type",
            "x",
            "y",
            "vx",
            "vy",
            "psi_rad",
            "length",
            "width"
        ]
    );
    let mut frames: std::collections::BTreeMap<i64, Vec<Object>> = Default::default();
    for line in lines {
        let c: Vec<&str> = line.split(',').collect();
        assert_eq!(c[3], "car", "{line}");
        let f = |i: usize| c[i].parse::<f64>().unwrap();
        frames
            .entry(c[2].parse().unwrap())
            .or_default()
            .push(Object {
                id: c[0].parse().unwrap(),
                object_type: 1,
                x: f(4),
                y: f(5),
                z: 0.0,
                heading: f(8) as f32,
                vx: f(6) as f32,
                vy: f(7) as f32,
                length: f(9) as f32,
                width: f(10) as f32,
                height: 1.5,
            });
    }
    frames
        .into_iter()
        .map(|(ms, objects)| Frame {
            time: ms as f64 / 1000.0,
            objects,
            signals: Vec::new(),
        })
        .collect()
}

/// The session file of the INTERACTION test recording: its frames 0..=40 (car 2 appears at
/// frame 30), the pair (1, 2) and ego 1, and what the Rust `Session` on the test map (origin
/// (0, 0)) predicts at frame 40 from the frames `read_tracks` gives. Returns (text, number of
/// frames in the file).
fn interaction_session_text() -> (String, usize) {
    use jam_core::session::{AroundPolicy, Session, SessionOptions};
    use jam_core::sources::lanelet2::GeoOrigin;
    use jam_core::sources::map::{MapFile, MapOptions};
    let csv = interaction_data("interaction_test_vehicle_tracks_000.csv");
    let by_hand = csv_frames(&std::fs::read_to_string(&csv).unwrap());
    let frames = jam_core::sources::interaction::read_tracks(&[&csv]).unwrap();
    assert_eq!(frames, by_hand, "read_tracks against the CSV's columns");
    let last = 40;
    assert_eq!(frames[30].objects.len(), 2, "car 2 appears at frame 30");
    let mut text = String::new();
    write_frames(&mut text, &frames[..=last]);
    writeln!(text, "pairs 1 1 2\nego 1").unwrap();

    let options = MapOptions {
        origin: Some(GeoOrigin { lat: 0.0, lon: 0.0 }),
    };
    let map = MapFile::read(interaction_data("interaction_test_map.osm"), &options).unwrap();
    let predictor = std::sync::Arc::new(
        jam_core::Predictor::load(shipped_weights(), &Device::Cpu).expect("shipped weights"),
    );
    let mut session = Session::new(predictor, map.hd_map(), SessionOptions::default()).unwrap();
    for f in &frames[..=last] {
        session.observe(f).unwrap();
    }
    let out = session.predict(&[(1, 2)]).unwrap();
    assert!(
        out.pairs.iter().all(|p| p.fallback().is_none()),
        "the Rust session fell back"
    );
    write_expected(&mut text, "expect_pairs", &out);
    let around = session.predict_around(1, &AroundPolicy::default()).unwrap();
    assert_eq!(around.pairs.len(), 1, "car 2 is the only partner");
    write_expected(&mut text, "expect_around", &around);
    session.set_deadline(Some(std::time::Duration::ZERO));
    write_expected(
        &mut text,
        "expect_deadline",
        &session.predict(&[(1, 2)]).unwrap(),
    );
    text.push_str("end\n");
    (text, frames.len())
}

/// A session on the INTERACTION test map (a Lanelet2 map in lat/lon: origin (0, 0)) fed the
/// INTERACTION test tracks through `jam_tracks_*`, against the Rust `Session` bit for bit;
/// the frames against the CSV's rows; the map's warnings; misuse of the tracks functions.
#[test]
fn c_session_interaction_tracks_on_a_lanelet2_map() {
    let dir = tempfile::tempdir().unwrap();
    let (text, frame_count) = interaction_session_text();
    let file = dir.path().join("session.txt");
    std::fs::write(&file, text).unwrap();
    let exe = build_c("session", &["session.c"], Link::Static, &[], dir.path());
    run(
        &exe,
        &[
            OsStr::new("interaction"),
            os(&shipped_weights()),
            os(&interaction_data("interaction_test_map.osm")),
            os(&interaction_data("interaction_test_vehicle_tracks_000.csv")),
            os(&file),
            OsStr::new(&frame_count.to_string()),
            os(&shipped_scene()),
        ],
        &[],
        &[],
    );
}

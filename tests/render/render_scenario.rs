//! `RenderInput::from_scenario` on the real WOMD scenarios: what a scenario pair turns into,
//! and its pictures (PNG size, the target agents' colours at their box centres, the SVG's map
//! marks). Expected values come from the scenario itself (through `Pose::to_scene`), from the
//! pair's own scene arrays, or from the definitions (`MAP_RADIUS`, the style colours).
//! Set `JAM_RENDER_KEEP_DIR` to keep the PNGs for a look.

use crate::common;
use crate::render_support;

use render_support::texts;

use glam::Vec2;
use jam::scene::input::{ScenarioInput, Track, TrackState};
use jam::scene::scenario_pairs;
use jam::scene::{FUTURE, PairMode, Pose};
use jam::sinks::render::{
    self, AGENT_0, AGENT_1, AgentRole, CROSSWALK, FeatureKind, MAP_RADIUS, RenderInput,
    RenderOptions, RoadEdgeKind, RoadLineKind, STOP_SIGN, SignalState, signal_colour,
};
use jam::{Predictor, Scene};
use plotters::style::RGBColor;

const EE519: &str = "womd/womd_scenario_input.tfrecord";
const F637: &str = "womd/motion_data_one_scenario.tfrecord";

/// The one scenario of fixture `rel`, or `None` when the fixture is absent.
fn scenario(rel: &str) -> Option<ScenarioInput> {
    let path = common::fixture(rel)?;
    let mut scenarios = jam::sources::womd::read_scenarios(&path).unwrap();
    Some(scenarios.next().expect("one scenario").unwrap())
}

/// Every training-mode pair of `scenario`, as `jam preprocess` writes them.
fn scenes(scenario: &ScenarioInput) -> Vec<(String, Scene)> {
    scenario_pairs(scenario, PairMode::Training)
        .unwrap()
        .into_iter()
        .map(|p| {
            let scene = p.scene.unwrap_or_else(|e| panic!("{}: {e}", p.name));
            (p.name, scene)
        })
        .collect()
}

fn to_scene(pose: &Pose, x: f64, y: f64) -> Vec2 {
    let (x, y) = pose.to_scene(x, y);
    Vec2::new(x as f32, y as f32)
}

fn track(scenario: &ScenarioInput, id: i64) -> &Track {
    scenario.tracks.iter().find(|t| t.id == id).unwrap()
}

fn current(scenario: &ScenarioInput, track: &Track) -> Option<TrackState> {
    track
        .states
        .get(scenario.current_time_index)
        .copied()
        .filter(|s| s.valid)
}

/// The scene-frame positions of the pair at the current step, straight from the scenario.
fn targets(scenario: &ScenarioInput, scene: &Scene) -> [Vec2; 2] {
    let pose = scene.meta.pose.unwrap();
    scene.meta.track_ids.unwrap().map(|id| {
        let s = current(scenario, track(scenario, id)).unwrap();
        to_scene(&pose, s.x, s.y)
    })
}

fn near(p: Vec2, focus: Vec2) -> bool {
    p.distance(focus) <= MAP_RADIUS
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn agents_and_ground_truth_come_from_the_scenario() {
    let Some(scenario) = scenario(EE519) else {
        return;
    };
    for (name, scene) in scenes(&scenario) {
        let input = RenderInput::from_scenario(&scenario, &scene, None).unwrap();
        let own = RenderInput::from_scene(&scene, None);
        let pose = scene.meta.pose.unwrap();
        let ids = scene.meta.track_ids.unwrap();
        let [at0, at1] = targets(&scenario, &scene);
        let focus = (at0 + at1) / 2.0;

        // The pair first, in order, then the others.
        assert_eq!(input.agents[0].role, AgentRole::Target0, "{name}");
        assert_eq!(input.agents[1].role, AgentRole::Target1, "{name}");
        assert!(input.agents[2..].iter().all(|a| a.role == AgentRole::Other));
        // Agent 0 defines the scene frame: at the origin, facing +x.
        let a0 = &input.agents[0];
        assert!(a0.position.length() < 1e-3, "{name}: {:?}", a0.position);
        assert!(a0.heading.sin().abs() < 1e-5 && a0.heading.cos() > 0.0);
        // Agent 1 where the pair's own arrays put it.
        let own1 = own.target(AgentRole::Target1).unwrap();
        assert!(input.agents[1].position.distance(own1) < 1e-3, "{name}");
        assert!(input.agents[1].position.distance(at1) < 1e-3, "{name}");

        // Every track valid at the current step near the pair, besides the pair itself.
        let others = scenario
            .tracks
            .iter()
            .filter(|t| !ids.contains(&t.id))
            .filter_map(|t| current(&scenario, t))
            .filter(|s| near(to_scene(&pose, s.x, s.y), focus))
            .count();
        assert_eq!(input.agents.len() - 2, others, "{name}");
        // The model's 32 neighbours are among them, at the same places.
        for n in own.agents.iter().filter(|a| a.role == AgentRole::Other) {
            assert!(
                input.agents[2..]
                    .iter()
                    .any(|a| a.position.distance(n.position) < 1e-3),
                "{name}: neighbour at {:?} missing",
                n.position
            );
        }
        // Histories: the valid steps up to the current one.
        let history = track(&scenario, ids[0]).states[..=scenario.current_time_index]
            .iter()
            .filter(|s| s.valid)
            .count();
        assert_eq!(a0.history.len(), history, "{name}");

        // The ground truth: the targets' valid future, as the pair's own ground truth has it.
        let gt = scene.meta.ground_truth.as_ref().unwrap();
        for a in 0..2 {
            let expected: Vec<Vec2> = (0..FUTURE)
                .filter(|&t| gt.valid[a * FUTURE + t])
                .map(|t| {
                    let s = &gt.states[(a * FUTURE + t) * 5..];
                    Vec2::new(s[0], s[1])
                })
                .collect();
            let ours = &input.ground_truth[a];
            assert_eq!(ours.len(), expected.len(), "{name}: agent {a}");
            for (p, q) in ours.iter().zip(&expected) {
                assert!(p.distance(*q) < 1e-3, "{name}: agent {a}: {p:?} vs {q:?}");
            }
        }
        assert!(input.modes.is_empty());
        assert_eq!(input.title.as_deref(), Some(name.as_str()));
    }
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn the_map_is_the_scenarios_around_the_pair() {
    let (Some(ee519), Some(f637)) = (scenario(EE519), scenario(F637)) else {
        return;
    };
    // Medians occur in the second fixture only; signal states are tested below.
    assert!(f637.road_edges.iter().any(|e| e.edge_type == 2));
    let pairs = scenes(&ee519)
        .into_iter()
        .take(2)
        .map(|p| (&ee519, p))
        .chain(scenes(&f637).into_iter().take(2).map(|p| (&f637, p)));
    for (scenario, (name, scene)) in pairs {
        let scenario: &ScenarioInput = scenario;
        let input = RenderInput::from_scenario(scenario, &scene, None).unwrap();
        let pose = scene.meta.pose.unwrap();
        let [at0, at1] = targets(scenario, &scene);
        let focus = (at0 + at1) / 2.0;
        let any_near = |points: &[jam::scene::input::MapPoint]| {
            points
                .iter()
                .any(|p| near(to_scene(&pose, p.x, p.y), focus))
        };
        let count = |pick: &dyn Fn(FeatureKind) -> bool| {
            input.map.features.iter().filter(|f| pick(f.kind)).count()
        };

        let crosswalks = scenario
            .crosswalks
            .iter()
            .filter(|c| c.polygon.len() >= 3 && any_near(&c.polygon))
            .count();
        assert!(crosswalks > 0);
        assert_eq!(
            count(&|k| k == FeatureKind::Crosswalk),
            crosswalks,
            "{name}"
        );
        let lanes = scenario
            .lanes
            .iter()
            .filter(|l| l.polyline.len() >= 2 && any_near(&l.polyline))
            .count();
        assert_eq!(count(&|k| k == FeatureKind::LaneCentre), lanes, "{name}");
        for edge_type in 0..=2 {
            let kind = RoadEdgeKind::from_womd(edge_type);
            let edges = scenario
                .road_edges
                .iter()
                .filter(|e| e.edge_type == edge_type)
                .filter(|e| e.polyline.len() >= 2 && any_near(&e.polyline))
                .count();
            assert_eq!(
                count(&|k| k == FeatureKind::RoadEdge(kind)),
                edges,
                "{name}: road edges of type {edge_type}"
            );
        }
        for line_type in 0..=8 {
            let kind = RoadLineKind::from_womd(line_type);
            let lines = scenario
                .road_lines
                .iter()
                .filter(|l| l.line_type == line_type)
                .filter(|l| l.polyline.len() >= 2 && any_near(&l.polyline))
                .count();
            assert_eq!(
                count(&|k| k == FeatureKind::RoadLine(kind)),
                lines,
                "{name}: road lines of type {line_type}"
            );
        }
        let stop_signs: Vec<Vec2> = scenario
            .stop_signs
            .iter()
            .map(|s| to_scene(&pose, s.position.x, s.position.y))
            .filter(|&p| near(p, focus))
            .collect();
        assert!(!stop_signs.is_empty());
        assert_eq!(input.map.stop_signs, stop_signs, "{name}");
        let t = scenario.current_time_index;
        if scenario.traffic_signals.get(t).is_none_or(Vec::is_empty) {
            assert!(input.map.signals.is_empty(), "{name}");
        }

        // The lanes the model sees lie on the scenario's lane centre lines.
        let centre_points: Vec<Vec2> = input
            .map
            .features
            .iter()
            .filter(|f| f.kind == FeatureKind::LaneCentre)
            .flat_map(|f| f.points.iter().copied())
            .collect();
        let own = RenderInput::from_scene(&scene, None);
        for f in own
            .map
            .features
            .iter()
            .filter(|f| f.kind == FeatureKind::LaneCentre)
        {
            for p in &f.points {
                let d = centre_points
                    .iter()
                    .map(|q| q.distance(*p))
                    .fold(f32::INFINITY, f32::min);
                assert!(d < 1e-2, "{name}: scene lane point {p:?} is {d} m off");
            }
        }
    }
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn signal_states_are_the_current_steps() {
    let Some(scenario) = scenario(F637) else {
        return;
    };
    let signals = &scenario.traffic_signals[scenario.current_time_index];
    assert!(!signals.is_empty(), "the fixture has signal states");
    for (name, scene) in scenes(&scenario) {
        let input = RenderInput::from_scenario(&scenario, &scene, None).unwrap();
        let pose = scene.meta.pose.unwrap();
        let [at0, at1] = targets(&scenario, &scene);
        let focus = (at0 + at1) / 2.0;
        let expected: Vec<(Vec2, SignalState)> = signals
            .iter()
            .map(|s| {
                let at = to_scene(&pose, s.stop_point.x, s.stop_point.y);
                (at, SignalState::from_womd(s.state))
            })
            .filter(|(p, _)| near(*p, focus))
            .collect();
        let ours: Vec<(Vec2, SignalState)> = input
            .map
            .signals
            .iter()
            .map(|s| (s.position, s.state))
            .collect();
        assert!(!ours.is_empty());
        assert_eq!(ours, expected, "{name}");
    }
}

fn decode(bytes: &[u8]) -> (u32, u32, Vec<u8>) {
    let mut reader = png::Decoder::new(std::io::Cursor::new(bytes))
        .read_info()
        .unwrap();
    let mut rgb = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut rgb).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    (info.width, info.height, rgb)
}

/// The pixel of scene point `p` in a picture centred on `centre` (fixed scale, +y up).
fn pixel_of(p: Vec2, centre: Vec2, options: &RenderOptions) -> (usize, usize) {
    let d = (p - centre) * options.pixels_per_metre;
    (
        (options.width as f32 / 2.0 + d.x).round() as usize,
        (options.height as f32 / 2.0 - d.y).round() as usize,
    )
}

fn rgb_at(rgb: &[u8], width: u32, (x, y): (usize, usize)) -> (u8, u8, u8) {
    let i = (y * width as usize + x) * 3;
    (rgb[i], rgb[i + 1], rgb[i + 2])
}

fn rgb(c: RGBColor) -> (u8, u8, u8) {
    (c.0, c.1, c.2)
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn predicted_pairs_render_to_png_with_the_pair_in_its_colours() {
    let Some(scenario) = scenario(EE519) else {
        return;
    };
    let weights = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/weights/jam_paper_f16.safetensors"
    );
    let predictor = Predictor::load(weights, &candle_core::Device::Cpu).unwrap();
    let pairs = scenes(&scenario);
    let batch: Vec<Scene> = pairs.iter().map(|(_, s)| s.clone()).collect();
    let predictions = predictor.predict_batch(&batch).unwrap();
    let keep = std::env::var_os("JAM_RENDER_KEEP_DIR").map(std::path::PathBuf::from);
    let sizes = [(800, 800), (640, 480)];
    for (i, ((name, scene), modes)) in pairs.iter().zip(&predictions).enumerate() {
        let input = RenderInput::from_scenario(&scenario, scene, Some(modes)).unwrap();
        assert_eq!(input.modes.len(), modes.modes.len());
        let (width, height) = sizes[i % sizes.len()];
        let options = RenderOptions {
            width,
            height,
            ..RenderOptions::default()
        };
        let png = render::render_png(&input, &options).unwrap();
        let (w, h, data) = decode(&png);
        assert_eq!((w, h), (width, height), "{name}");
        let [at0, at1] = targets(&scenario, scene);
        let centre = (at0 + at1) / 2.0;
        for (at, colour, who) in [(at0, AGENT_0, "agent 0"), (at1, AGENT_1, "agent 1")] {
            let px = pixel_of(at, centre, &options);
            assert_eq!(
                rgb_at(&data, w, px),
                rgb(colour),
                "{name}: {who}'s box centre at {px:?}"
            );
        }
        if let Some(dir) = &keep {
            std::fs::create_dir_all(dir).unwrap();
            std::fs::write(dir.join(format!("{name}.png")), &png).unwrap();
        }
    }
}

fn hex(c: RGBColor) -> String {
    format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2)
}

/// The SVG elements named `tag` filled with colour `c` at opacity `opacity`.
fn filled(doc: &roxmltree::Document, tag: &str, c: RGBColor, opacity: Option<&str>) -> usize {
    doc.descendants()
        .filter(|n| n.has_tag_name(tag) && n.attribute("fill") == Some(hex(c).as_str()))
        .filter(|n| opacity.is_none_or(|o| n.attribute("opacity") == Some(o)))
        .count()
}

/// A picture wide enough to show everything within [`MAP_RADIUS`] of the pair, without the
/// legend (whose swatches repeat the marks).
fn wide() -> RenderOptions {
    let side = 1000;
    RenderOptions {
        width: side,
        height: side,
        pixels_per_metre: side as f32 / (2.0 * MAP_RADIUS + 100.0),
        legend: false,
        ..RenderOptions::default()
    }
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn svg_parses_and_has_the_crosswalks_stop_signs_and_signals() {
    let (Some(ee519), Some(f637)) = (scenario(EE519), scenario(F637)) else {
        return;
    };
    for scenario in [&ee519, &f637] {
        let t = scenario.current_time_index;
        for (name, scene) in scenes(scenario).into_iter().take(2) {
            let pose = scene.meta.pose.unwrap();
            let [at0, at1] = targets(scenario, &scene);
            let focus = (at0 + at1) / 2.0;
            let near_pair = |x: f64, y: f64| near(to_scene(&pose, x, y), focus);
            let input = RenderInput::from_scenario(scenario, &scene, None).unwrap();
            let svg = render::render_svg(&input, &wide()).unwrap();
            let doc = roxmltree::Document::parse(&svg).expect("well-formed SVG");
            assert_eq!(doc.root_element().tag_name().name(), "svg");

            // One translucent polygon per crosswalk near the pair.
            let crosswalks = scenario
                .crosswalks
                .iter()
                .filter(|c| c.polygon.len() >= 3 && c.polygon.iter().any(|p| near_pair(p.x, p.y)))
                .count();
            assert!(crosswalks > 0, "{name}");
            assert_eq!(
                filled(&doc, "polygon", CROSSWALK, Some("0.18")),
                crosswalks,
                "{name}: crosswalks"
            );
            // One red octagon per stop sign.
            let stop_signs = scenario
                .stop_signs
                .iter()
                .filter(|s| near_pair(s.position.x, s.position.y))
                .count();
            assert!(stop_signs > 0, "{name}");
            assert_eq!(
                filled(&doc, "polygon", STOP_SIGN, Some("1")),
                stop_signs,
                "{name}: stop signs"
            );
            // One mark per signal state, in the state's colour (a disc, or a triangle for an
            // arrow).
            let signals = scenario.traffic_signals.get(t).cloned().unwrap_or_default();
            let states: Vec<SignalState> = signals
                .iter()
                .filter(|s| near_pair(s.stop_point.x, s.stop_point.y))
                .map(|s| SignalState::from_womd(s.state))
                .collect();
            let mut colours: Vec<RGBColor> = states.iter().map(|&s| signal_colour(s)).collect();
            colours.sort_by_key(|c| (c.0, c.1, c.2));
            colours.dedup();
            for c in colours {
                let expected = states.iter().filter(|&&s| signal_colour(s) == c).count();
                let marks =
                    filled(&doc, "circle", c, Some("1")) + filled(&doc, "polygon", c, Some("1"));
                assert_eq!(marks, expected, "{name}: signal marks of colour {}", hex(c));
            }
            if scenario.scenario_id == f637.scenario_id {
                assert!(!states.is_empty(), "{name}: the fixture has signal states");
            }

            // The default picture's legend names the pair, and the marks it shows: those well
            // inside the picture (the half-width less a margin) surely, none beyond it plus one.
            let options = RenderOptions::default();
            let svg = render::render_svg(&input, &options).unwrap();
            let doc = roxmltree::Document::parse(&svg).expect("well-formed SVG");
            let texts = texts(&doc);
            for row in [name.as_str(), "agent 0", "agent 1", "ground truth"] {
                assert!(
                    texts.iter().any(|t| t == row),
                    "{name}: {row:?} in {texts:?}"
                );
            }
            let half = options.width as f32 / 2.0 / options.pixels_per_metre;
            let within = |x: f64, y: f64, m: f32| {
                let d = to_scene(&pose, x, y) - focus;
                d.x.abs() < half + m && d.y.abs() < half + m
            };
            let rows = [
                (
                    "stop sign",
                    scenario
                        .stop_signs
                        .iter()
                        .map(|s| (s.position.x, s.position.y))
                        .collect::<Vec<_>>(),
                ),
                (
                    "light: stop/caution/go",
                    signals
                        .iter()
                        .map(|s| (s.stop_point.x, s.stop_point.y))
                        .collect(),
                ),
            ];
            for (row, at) in rows {
                let listed = texts.iter().any(|t| t == row);
                if at.iter().any(|&(x, y)| within(x, y, -2.0)) {
                    assert!(listed, "{name}: {row:?} in {texts:?}");
                }
                if !at.iter().any(|&(x, y)| within(x, y, 2.0)) {
                    assert!(!listed, "{name}: {row:?} not in {texts:?}");
                }
            }
        }
    }
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn scenes_that_do_not_belong_to_the_scenario_are_errors() {
    let (Some(ee519), Some(f637)) = (scenario(EE519), scenario(F637)) else {
        return;
    };
    let (_, scene) = scenes(&ee519).remove(0);
    let invalid = |scene: &Scene, scenario: &ScenarioInput| -> String {
        match RenderInput::from_scenario(scenario, scene, None) {
            Err(e @ jam::Error::Invalid(_)) => e.to_string(),
            other => panic!("expected an invalid-input error, got {other:?}"),
        }
    };

    let mut no_pose = scene.clone();
    no_pose.meta.pose = None;
    assert!(invalid(&no_pose, &ee519).contains("no pose"));

    let mut no_ids = scene.clone();
    no_ids.meta.track_ids = None;
    assert!(invalid(&no_ids, &ee519).contains("no track ids"));

    let mut unknown = scene.clone();
    unknown.meta.track_ids = Some([-1, -2]);
    let message = invalid(&unknown, &ee519);
    assert!(
        message.contains("-1") && message.contains(&ee519.scenario_id),
        "{message}"
    );

    // A pair of one scenario against another.
    let message = invalid(&scene, &f637);
    assert!(
        message.contains(&f637.scenario_id) && message.contains(&ee519.scenario_id),
        "{message}"
    );

    // A scene with no metadata at all (a hand-made JSON scene).
    let json = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/intersection.json");
    let mut bare = Scene::from_json(json).unwrap();
    bare.meta = Default::default();
    assert!(invalid(&bare, &ee519).contains("no pose"));
}

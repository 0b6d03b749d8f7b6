//! Animations (`jam::sinks::render::motion`): GIFs read back with the `gif` crate's decoder (frames
//! composited here), the HTML viewer's file checked as text and run in headless Chromium
//! (screenshots at URL fragments, and a harness script that drives the slider, the toggles,
//! play and hover). Pixels are checked where the test's own transform puts the points:
//! `x_px = w / 2 + (x − cx) · ppm`, `y_px = h / 2 − (y − cy) · ppm`.

use crate::common;
use crate::render_support;

use jam::scene::HdMap;
use jam::session::{Frame, Object};
use jam::sinks::render::motion::{
    self, AnimationOptions, PredictionSource, ReplayBuilder, ReplayMode, ReplayPrediction, Timeline,
};
use jam::sinks::render::{AGENT_0, AGENT_1, RenderOptions, Vec2, mode_colour};
use plotters::style::RGBColor;

type Rgb = [u8; 3];

fn rgb(c: RGBColor) -> Rgb {
    [c.0, c.1, c.2]
}

/// The test's transform: scene-frame metres → pixel (column, row).
fn to_px(o: &RenderOptions, centre: Vec2, p: Vec2) -> (i64, i64) {
    let x = o.width as f32 / 2.0 + (p.x - centre.x) * o.pixels_per_metre;
    let y = o.height as f32 / 2.0 - (p.y - centre.y) * o.pixels_per_metre;
    (x.round() as i64, y.round() as i64)
}

/// A decoded GIF: size, and per frame its delay (cs) and the composited RGB canvas.
struct Decoded {
    width: usize,
    height: usize,
    frames: Vec<(u16, Vec<u8>)>,
}

impl Decoded {
    fn at(&self, f: usize, (x, y): (i64, i64)) -> Rgb {
        assert!(x >= 0 && y >= 0 && (x as usize) < self.width && (y as usize) < self.height);
        let i = (y as usize * self.width + x as usize) * 3;
        let c = &self.frames[f].1;
        [c[i], c[i + 1], c[i + 2]]
    }

    fn count(&self, f: usize, colour: Rgb) -> usize {
        self.frames[f]
            .1
            .chunks_exact(3)
            .filter(|p| **p == colour)
            .count()
    }
}

/// Decodes `bytes` with the `gif` crate and composites each frame over the previous one
/// (disposal "keep"; transparent pixels leave the canvas as it was).
fn decode(bytes: &[u8]) -> Decoded {
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::Indexed);
    let mut decoder = options.read_info(bytes).expect("a GIF");
    let (width, height) = (decoder.width() as usize, decoder.height() as usize);
    let global = decoder.global_palette().map(<[u8]>::to_vec);
    let mut canvas = vec![0u8; width * height * 3];
    let mut frames = Vec::new();
    while let Some(frame) = decoder.read_next_frame().expect("a frame") {
        assert!(
            matches!(
                frame.dispose,
                gif::DisposalMethod::Keep | gif::DisposalMethod::Any
            ),
            "disposal {:?}",
            frame.dispose
        );
        let palette = frame
            .palette
            .clone()
            .or_else(|| global.clone())
            .expect("a palette");
        let (fw, fl, ft) = (
            frame.width as usize,
            frame.left as usize,
            frame.top as usize,
        );
        for (i, &index) in frame.buffer.iter().enumerate() {
            if Some(index) == frame.transparent {
                continue;
            }
            let (x, y) = (fl + i % fw, ft + i / fw);
            let o = (y * width + x) * 3;
            let p = usize::from(index) * 3;
            canvas[o..o + 3].copy_from_slice(&palette[p..p + 3]);
        }
        frames.push((frame.delay, canvas.clone()));
    }
    Decoded {
        width,
        height,
        frames,
    }
}

fn options(width: u32, height: u32, centre: Option<Vec2>, legend: bool) -> AnimationOptions {
    AnimationOptions {
        picture: RenderOptions {
            width,
            height,
            centre,
            legend,
            ..RenderOptions::default()
        },
        ..AnimationOptions::default()
    }
}

/// The hand-built scene (agent 0 driving +x at 10 m/s to the origin, agent 1 at (10, 8)) and
/// its synthetic prediction, as a timeline of 11 history + 80 future frames.
fn synthetic() -> (jam::Scene, jam::JointModes, Timeline) {
    let mut scene = render_support::scene(true, true, true);
    scene.meta.track_ids = Some([101, 202]);
    let modes = render_support::prediction(&scene);
    let timeline = Timeline::from_scene(&scene, Some(&modes));
    (scene, modes, timeline)
}

#[test]
fn gif_frame_count_size_and_delays_follow_the_options() {
    let (_, _, timeline) = synthetic();
    for (fps, delay) in [(20.0, 5), (4.0, 25)] {
        let mut o = options(240, 160, None, true);
        o.fps = fps;
        let gif = decode(&motion::render_gif(&timeline, &o).unwrap());
        assert_eq!((gif.width, gif.height), (240, 160));
        assert_eq!(gif.frames.len(), 91, "11 history + 80 future steps");
        assert!(gif.frames.iter().all(|(d, _)| *d == delay), "fps {fps}");
    }
}

#[test]
fn gif_bytes_do_not_depend_on_the_thread_count() {
    let (_, _, timeline) = synthetic();
    let o = options(300, 200, None, true);
    let on = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| motion::render_gif(&timeline, &o).unwrap())
    };
    let one = on(1);
    assert_eq!(one, on(3));
    assert_eq!(one, on(8));
}

#[test]
fn gif_agent_pixels_move_where_the_transform_puts_them() {
    let (_, _, timeline) = synthetic();
    let centre = Vec2::ZERO;
    let o = options(400, 400, Some(centre), false);
    let gif = decode(&motion::render_gif(&timeline, &o).unwrap());
    let blue = rgb(AGENT_0);
    // Agent 0 is at x = −(10 − t) m at history step t (1 m per 0.1 s).
    for t in [0usize, 4, 10] {
        let here = to_px(&o.picture, centre, Vec2::new(-(10.0 - t as f32), 0.0));
        assert_eq!(gif.at(t, here), blue, "agent 0 at step {t}");
    }
    let start = to_px(&o.picture, centre, Vec2::new(-10.0, 0.0));
    let now = to_px(&o.picture, centre, Vec2::ZERO);
    assert_ne!(
        gif.at(10, start),
        blue,
        "agent 0 has left its first position"
    );
    assert_ne!(gif.at(0, now), blue, "agent 0 is not yet at the origin");
    // Agent 1 at its current position at the current step.
    let one = to_px(&o.picture, centre, Vec2::new(10.0, 8.0));
    assert_eq!(gif.at(10, one), rgb(AGENT_1));
}

#[test]
fn gif_mode_colours_appear_only_where_their_modes_are_drawn() {
    let (_, modes, timeline) = synthetic();
    let mut o = options(800, 800, None, true);
    o.modes = Some(vec![0, 2]);
    let centre = timeline.focus;
    let gif = decode(&motion::render_gif(&timeline, &o).unwrap());
    let colours = |rank: usize| [rgb(mode_colour(rank, 0)), rgb(mode_colour(rank, 1))];
    // History frames: no prediction yet, no mode colour anywhere.
    for f in [0, 5, 9] {
        for rank in 0..6 {
            for c in colours(rank) {
                assert_eq!(gif.count(f, c), 0, "frame {f}, mode {rank}");
            }
        }
    }
    // Frame 80 is 70 steps after the prediction (issued at frame 10): each shown mode's marker
    // is at its step 70 (index 69).
    let head = |rank: usize, a: usize| {
        let p = modes.modes[rank].agents[a].scene[69];
        to_px(&o.picture, centre, Vec2::new(p.x, p.y))
    };
    for rank in [0, 2] {
        for a in 0..2 {
            assert_eq!(
                gif.at(80, head(rank, a)),
                colours(rank)[a],
                "mode {rank} agent {a}"
            );
        }
    }
    for rank in [1, 3, 4, 5] {
        for a in 0..2 {
            assert_ne!(gif.at(80, head(rank, a)), colours(rank)[a]);
            assert_eq!(
                gif.count(80, colours(rank)[a]),
                0,
                "mode {rank} is not shown"
            );
        }
    }
    // The marker moves with the frames.
    assert_ne!(gif.at(40, head(0, 0)), colours(0)[0]);
}

fn object(id: i64, x: f64, y: f64, vx: f32) -> Object {
    Object {
        id,
        object_type: 1,
        x,
        y,
        vx,
        heading: 0.0,
        length: 4.5,
        width: 2.0,
        height: 1.5,
        ..Object::default()
    }
}

/// 20 frames at 10 Hz: tracks 1 and 2 drive +x at 10 and 5 m/s, track 3 parks; a network
/// prediction for (1, 2) at frame 0 (two modes, veering left and right) and a fallback at
/// frame 10.
fn replay() -> Result<Timeline, jam::Error> {
    let mut builder = ReplayBuilder::new(HdMap::default(), Some("replay".into()));
    let straight = |x0: f64, v: f64, dy: f64| -> Vec<[f64; 2]> {
        (1..=80)
            .map(|s| [x0 + v * 0.1 * s as f64, 100.0 + dy * s as f64])
            .collect()
    };
    for f in 0..20 {
        let t = f as f64 * 0.1;
        let (x1, x2) = (1000.0 + 10.0 * t, 1000.0 + 5.0 * t);
        let frame = Frame {
            time: 50.0 + t,
            objects: vec![
                object(1, x1, 100.0, 10.0),
                object(2, x2, 110.0, 5.0),
                object(3, 990.0, 90.0, 0.0),
            ],
            signals: Vec::new(),
        };
        let predictions = match f {
            0 => vec![ReplayPrediction {
                track_ids: [1, 2],
                modes: vec![
                    ReplayMode {
                        probability: 0.7,
                        trajectories: [straight(x1, 10.0, 0.5), straight(x2, 5.0, 0.1)],
                    },
                    ReplayMode {
                        probability: 0.3,
                        trajectories: [straight(x1, 10.0, -0.5), straight(x2, 5.0, 0.1)],
                    },
                ],
                fallback: None,
            }],
            10 => vec![ReplayPrediction::fallback(
                [1, 2],
                [straight(x1, 10.0, 0.0), straight(x2, 5.0, 0.1)],
                "the scene could not be built",
            )],
            _ => Vec::new(),
        };
        builder.push(&frame, predictions)?;
    }
    builder.finish()
}

#[test]
fn a_replay_shows_each_frames_prediction_from_that_frame() {
    let timeline = replay().unwrap();
    assert_eq!(timeline.frames.len(), 20);
    assert_eq!(timeline.tracks.len(), 3);
    let roles: Vec<_> = timeline.tracks.iter().map(|t| (t.id, t.role)).collect();
    use jam::sinks::render::AgentRole::*;
    assert_eq!(
        roles,
        [(Some(1), Target0), (Some(2), Target1), (Some(3), Other)]
    );
    // The picture frame: map axes, origin at the first predicted pair's midpoint.
    let origin = (1000.0 + 1000.0) / 2.0;
    let p1 = timeline.tracks[0].states[5].unwrap().position;
    assert!(
        (p1 - Vec2::new((1005.0 - origin) as f32, -5.0)).length() < 1e-4,
        "{p1}"
    );
    assert_eq!(timeline.predictions.len(), 2);
    for (f, frame) in timeline.frames.iter().enumerate() {
        let shown: Vec<(usize, usize)> = frame
            .predictions
            .iter()
            .map(|s| (s.prediction, s.elapsed))
            .collect();
        let expected = if f < 10 { (0, f) } else { (1, f - 10) };
        assert_eq!(shown, [expected], "frame {f}");
    }
    assert_eq!(timeline.predictions[0].source, PredictionSource::Network);
    assert_eq!(
        timeline.predictions[1].source,
        PredictionSource::Fallback("the scene could not be built".into())
    );
    // The ground truth is what was observed after: 19 later frames of track 1.
    let gt = &timeline.predictions[0].ground_truth[0];
    assert_eq!(gt.len(), 19);
    assert!((gt[0] - Vec2::new(1.0, -5.0)).length() < 1e-4, "{}", gt[0]);

    // Drawn: the network's mode 0 marker at frame 5, then the grey fallback, no mode colour.
    let o = options(400, 400, None, true);
    let gif = decode(&motion::render_gif(&timeline, &o).unwrap());
    assert_eq!(gif.frames.len(), 20);
    let centre = timeline.focus;
    let p = timeline.predictions[0].modes[0].trajectories[0][4];
    assert_eq!(
        gif.at(5, to_px(&o.picture, centre, p)),
        rgb(mode_colour(0, 0))
    );
    let grey = rgb(motion::FALLBACK);
    assert_eq!(gif.count(5, grey), 0);
    assert!(gif.count(12, grey) > 50, "the fallback is drawn");
    for rank in 0..2 {
        assert_eq!(gif.count(12, rgb(mode_colour(rank, 0))), 0);
    }
}

/// The RGB pixels of a PNG (8-bit RGB, as `render_frame_png` writes it).
fn png_pixels(bytes: &[u8]) -> (u32, u32, Vec<u8>) {
    let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut reader = decoder.read_info().expect("a PNG");
    let mut buffer = vec![0; reader.output_buffer_size().expect("a size")];
    let info = reader.next_frame(&mut buffer).expect("a frame");
    assert_eq!(info.color_type, png::ColorType::Rgb);
    buffer.truncate(info.buffer_size());
    (info.width, info.height, buffer)
}

#[test]
fn a_frame_as_a_still_is_that_frame_of_the_animation() {
    let timeline = replay().unwrap();
    let o = options(400, 400, None, true);
    let gif = decode(&motion::render_gif(&timeline, &o).unwrap());
    let (w, h, frame5) = png_pixels(&motion::render_frame_png(&timeline, &o, 5).unwrap());
    assert_eq!((w, h), (400, 400));
    let at = |rgb: &[u8], (x, y): (i64, i64)| {
        let i = (y as usize * w as usize + x as usize) * 3;
        [rgb[i], rgb[i + 1], rgb[i + 2]]
    };
    // Mode 0's marker where the GIF's frame 5 has it (opaque: the same colour in both).
    let p = timeline.predictions[0].modes[0].trajectories[0][4];
    let marker = to_px(&o.picture, timeline.focus, p);
    assert_eq!(at(&frame5, marker), rgb(mode_colour(0, 0)));
    assert_eq!(at(&frame5, marker), gif.at(5, marker));
    // Further along mode 0, the path is at full opacity at issue (frame 0) and lighter once
    // the agent is on its way (frame 5: the part ahead; a blend the GIF's palette rounds, the
    // PNG keeps).
    let (_, _, frame0) = png_pixels(&motion::render_frame_png(&timeline, &o, 0).unwrap());
    let ahead = to_px(
        &o.picture,
        timeline.focus,
        timeline.predictions[0].modes[0].trajectories[0][19],
    );
    assert_eq!(at(&frame0, ahead), rgb(mode_colour(0, 0)));
    assert_ne!(at(&frame5, ahead), rgb(mode_colour(0, 0)));
    // The SVG of frame 12 names the fallback's reason in its legend; frame 5's does not.
    let reason = "the scene could not be built";
    let svg12 = motion::render_frame_svg(&timeline, &o, 12).unwrap();
    assert!(svg12.trim_start().starts_with("<svg") && svg12.contains(reason));
    assert!(
        !motion::render_frame_svg(&timeline, &o, 5)
            .unwrap()
            .contains(reason)
    );
    // A frame that does not exist, and bad picture options, are errors.
    let e = motion::render_frame_png(&timeline, &o, 20).unwrap_err();
    assert!(e.to_string().contains("20 frame(s)"), "{e}");
    assert!(motion::render_frame_svg(&timeline, &options(0, 10, None, true), 0).is_err());
}

#[test]
fn bad_replays_and_options_are_errors() {
    let mut builder = ReplayBuilder::new(HdMap::default(), None);
    let frame = |time: f64, objects: Vec<Object>| Frame {
        time,
        objects,
        signals: Vec::new(),
    };
    assert!(ReplayBuilder::new(HdMap::default(), None).finish().is_err());
    builder
        .push(&frame(1.0, vec![object(1, 0.0, 0.0, 0.0)]), Vec::new())
        .unwrap();
    let errors = [
        builder.push(&frame(1.0, vec![]), Vec::new()),
        builder.push(&frame(f64::NAN, vec![]), Vec::new()),
        builder.push(
            &frame(
                2.0,
                vec![object(1, 0.0, 0.0, 0.0), object(1, 1.0, 0.0, 0.0)],
            ),
            Vec::new(),
        ),
        builder.push(
            &frame(2.0, vec![object(1, f64::INFINITY, 0.0, 0.0)]),
            Vec::new(),
        ),
        builder.push(
            &frame(2.0, vec![object(1, 0.0, 0.0, 0.0)]),
            vec![ReplayPrediction::fallback([1, 9], [vec![], vec![]], "x")],
        ),
        builder.push(
            &frame(
                2.0,
                vec![object(1, 0.0, 0.0, 0.0), object(2, 0.0, 0.0, 0.0)],
            ),
            vec![ReplayPrediction::fallback(
                [1, 2],
                [vec![[f64::NAN, 0.0]], vec![]],
                "x",
            )],
        ),
    ];
    for (i, e) in errors.into_iter().enumerate() {
        let e = e.expect_err(&format!("case {i}"));
        assert!(e.to_string().contains("replay frame 1"), "{e}");
    }
    let timeline = builder.finish().unwrap();

    let (_, _, synthetic) = synthetic();
    for o in [
        AnimationOptions {
            fps: 0.0,
            ..AnimationOptions::default()
        },
        AnimationOptions {
            fps: f32::NAN,
            ..AnimationOptions::default()
        },
        options(0, 100, None, true),
        options(100_000, 100, None, true),
    ] {
        assert!(motion::render_gif(&synthetic, &o).is_err(), "{o:?}");
        assert!(motion::render_html(&synthetic, &o).is_err(), "{o:?}");
    }
    // 5000 × 5000 px is a valid still but over the animation limit.
    let e = motion::render_gif(&synthetic, &options(5000, 5000, None, true)).unwrap_err();
    assert!(e.to_string().contains("MAX_ANIMATION_PIXELS"), "{e}");
    // A timeline whose parts do not refer to each other consistently.
    let mut broken = timeline.clone();
    broken.frames[0].predictions.push(motion::ShownPrediction {
        prediction: 3,
        elapsed: 0,
    });
    assert!(motion::render_gif(&broken, &AnimationOptions::default()).is_err());
    let mut broken = timeline;
    broken.tracks[0].states.pop();
    assert!(motion::render_html(&broken, &AnimationOptions::default()).is_err());
}

/// The viewer's inline data, parsed as JSON.
fn inline_data(html: &str) -> serde_json::Value {
    let start = r#"<script type="application/json" id="jam-data">"#;
    let from = html.find(start).expect("the data element") + start.len();
    let to = from + html[from..].find("</script>").expect("its end");
    serde_json::from_str(&html[from..to]).expect("valid JSON")
}

#[test]
fn html_is_one_self_contained_file() {
    let (_, _, timeline) = synthetic();
    let mut timeline = timeline;
    timeline.title = Some("</script><b>x</b>".into());
    let html = motion::render_html(&timeline, &AnimationOptions::default()).unwrap();
    // Nothing to fetch: no links, no external scripts, images or styles; the only URL is
    // the SVG namespace.
    for needle in ["<link", "src=", "url(", "@import", "<iframe", "<img"] {
        assert!(!html.contains(needle), "{needle}");
    }
    let urls = html.matches("http").count();
    assert_eq!(urls, html.matches("http://www.w3.org/2000/svg").count());
    assert_eq!(
        html.matches("</script>").count(),
        2,
        "the title cannot close a script"
    );
    let data = inline_data(&html);
    assert_eq!(data["times"].as_array().unwrap().len(), 91);
    assert_eq!(data["tracks"].as_array().unwrap().len(), 3);
    let modes = data["predictions"][0]["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 6);
    assert_eq!(data["title"], "</script><b>x</b>");
    // Agent 0's position at step 4, to the centimetre.
    let s = &data["tracks"][0]["s"][4];
    assert_eq!((s[0].as_f64(), s[1].as_f64()), (Some(-6.0), Some(0.0)));
}

#[test]
fn render_cli_writes_gif_and_html() {
    let dir = std::env::temp_dir().join(format!("jam_render_motion_cli_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let json = dir.join("pair.json");
    std::fs::write(
        &json,
        render_support::scene(true, true, false).to_json().unwrap(),
    )
    .unwrap();
    for (format, extra) in [("gif", ["--fps", "5"]), ("html", ["--modes", "0,2"])] {
        let out = dir.join(format);
        let output = common::run_bin(
            env!("CARGO_BIN_EXE_jam"),
            &[
                common::os("render"),
                common::os("--no-predict"),
                common::os("--format"),
                common::os(format),
                common::os(extra[0]),
                common::os(extra[1]),
                common::os("--scene"),
                common::os(&json),
                common::os("--out"),
                common::os(&out),
            ],
        );
        assert!(output.status.success(), "{}", common::text(&output.stderr));
        let file = out.join(format!("pair.{format}"));
        assert!(common::text(&output.stdout).contains(&file.display().to_string()));
        let bytes = std::fs::read(&file).unwrap();
        if format == "gif" {
            let gif = decode(&bytes);
            assert_eq!(gif.frames.len(), 91);
            assert!(gif.frames.iter().all(|(d, _)| *d == 20));
        } else {
            let data = inline_data(&String::from_utf8(bytes).unwrap());
            assert_eq!(
                data["modes_on"],
                serde_json::json!([]),
                "no prediction, no modes"
            );
        }
    }
    // The library's `save` picks the format by extension.
    let (_, _, timeline) = synthetic();
    let o = options(120, 90, None, true);
    motion::save(&timeline, &o, dir.join("a.gif")).unwrap();
    assert_eq!(
        decode(&std::fs::read(dir.join("a.gif")).unwrap())
            .frames
            .len(),
        91
    );
    motion::save(&timeline, &o, dir.join("a.HTML")).unwrap();
    let html = std::fs::read_to_string(dir.join("a.HTML")).unwrap();
    assert_eq!(inline_data(&html)["width"], 120);
    assert!(motion::save(&timeline, &o, dir.join("a.png")).is_err());
    let _ = std::fs::remove_dir_all(&dir);
}

// ---- WOMD --------------------------------------------------------------------------------

/// The test-style pair of the shared WOMD scenario, predicted with the shipped weights.
fn womd() -> (
    jam::scene::ScenarioInput,
    jam::Scene,
    jam::JointModes,
    Timeline,
) {
    let path = common::fixture("womd/womd_scenario_input.tfrecord").unwrap();
    let scenario = jam::sources::womd::read_scenarios(&path)
        .unwrap()
        .next()
        .unwrap()
        .unwrap();
    let pair = jam::scene::scenario_pairs(&scenario, jam::scene::PairMode::Test)
        .unwrap()
        .remove(0);
    let scene = pair.scene.unwrap();
    let weights = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/weights/jam_paper_f16.safetensors"
    );
    let predictor = jam::Predictor::load(weights, &candle_core::Device::Cpu).unwrap();
    let modes = predictor.predict(&scene).unwrap();
    let timeline = Timeline::from_scenario(&scenario, &scene, Some(&modes)).unwrap();
    (scenario, scene, modes, timeline)
}

/// Target `a`'s logged position at step `t` in the scene frame, by the test's own rotation.
fn logged(scenario: &jam::scene::ScenarioInput, scene: &jam::Scene, a: usize, t: usize) -> Vec2 {
    let id = scene.meta.track_ids.unwrap()[a];
    let pose = scene.meta.pose.unwrap();
    let s = &scenario.tracks.iter().find(|k| k.id == id).unwrap().states[t];
    assert!(s.valid);
    let (dx, dy) = (s.x - pose.x, s.y - pose.y);
    let (sin, cos) = pose.heading.sin_cos();
    Vec2::new((cos * dx + sin * dy) as f32, (-sin * dx + cos * dy) as f32)
}

/// The target agent that moves further from step 0 to step 80.
fn mover(scenario: &jam::scene::ScenarioInput, scene: &jam::Scene) -> usize {
    let moved = |a| logged(scenario, scene, a, 0).distance(logged(scenario, scene, a, 80));
    let a = if moved(0) >= moved(1) { 0 } else { 1 };
    assert!(moved(a) > 5.0, "the fixture's pair moves");
    a
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn womd_gif_at_800_px_size_speed_and_motion() {
    let (scenario, scene, modes, timeline) = womd();
    assert_eq!(timeline.frames.len(), 91);
    let o = AnimationOptions::default();
    let start = std::time::Instant::now();
    let bytes = motion::render_gif(&timeline, &o).unwrap();
    let gif_s = start.elapsed().as_secs_f64();
    let start = std::time::Instant::now();
    let html = motion::render_html(&timeline, &o).unwrap();
    let html_s = start.elapsed().as_secs_f64();
    println!(
        "WOMD pair at 800 × 800: GIF {} bytes in {gif_s:.2} s, HTML {} bytes in {html_s:.3} s",
        bytes.len(),
        html.len()
    );
    assert!(bytes.len() <= 6 << 20, "GIF {} bytes", bytes.len());
    assert!(html.len() <= 2 << 20, "HTML {} bytes", html.len());

    let gif = decode(&bytes);
    assert_eq!(gif.frames.len(), 91);
    let centre = timeline.focus;
    let a = mover(&scenario, &scene);
    let colour = rgb([AGENT_0, AGENT_1][a]);
    let at = |t| to_px(&o.picture, centre, logged(&scenario, &scene, a, t));
    assert_eq!(gif.at(0, at(0)), colour);
    assert_eq!(gif.at(80, at(80)), colour);
    assert_ne!(gif.at(80, at(0)), colour, "the agent moved");
    assert_ne!(gif.at(0, at(80)), colour);
    // Mode 0 is drawn on top of the others: its marker at step 70 shows its colour.
    for b in 0..2 {
        let p = modes.modes[0].agents[b].scene[69];
        let head = to_px(&o.picture, centre, Vec2::new(p.x, p.y));
        let c = rgb(mode_colour(0, b));
        let near =
            (-2..=2).any(|dx| (-2..=2).any(|dy| gif.at(80, (head.0 + dx, head.1 + dy)) == c));
        assert!(near, "mode 0 agent {b} at {head:?}");
    }
}

// ---- Chromium ----------------------------------------------------------------------------

/// Runs headless Chromium on `url` with networking off (every host resolves to nothing) and
/// `args`, for at most two minutes; returns stdout and stderr.
fn chromium(url: &str, args: &[&str]) -> (String, String) {
    let profile = tempfile::tempdir().unwrap();
    // Under coreutils' `timeout`, so that a browser that hangs fails the test instead.
    let output = std::process::Command::new("timeout")
        .args([
            "120",
            "chromium",
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--hide-scrollbars",
            "--force-device-scale-factor=1",
            "--host-resolver-rules=MAP * ~NOTFOUND",
            "--enable-logging=stderr",
            "--v=0",
        ])
        .arg(format!("--user-data-dir={}", profile.path().display()))
        .args(args)
        .arg(url)
        .output()
        .expect("run chromium");
    assert!(output.status.success(), "{}", common::text(&output.stderr));
    (common::text(&output.stdout), common::text(&output.stderr))
}

/// The console messages in Chromium's log (there must be none).
fn console_lines(stderr: &str) -> Vec<&str> {
    stderr.lines().filter(|l| l.contains(":CONSOLE")).collect()
}

/// The harness: error capture first in the page, then, after the viewer, a script that
/// drives the slider, a mode toggle, hover and play, and writes what it saw into the page.
const HARNESS_HEAD: &str = r##"<script>window.__errors = [];
addEventListener("error", (e) => __errors.push(String(e.message)));
const __err = console.error; console.error = (...a) => { __errors.push(a.join(" ")); __err(...a); };</script>"##;
const HARNESS_TAIL: &str = r##"<script>
(function () {
  const out = {};
  const slider = document.getElementById("jam-time");
  const drawn = () => Array.from(new Set(Array.from(document.querySelectorAll("#jam-frame .jam-mode"), (g) => Number(g.dataset.mode)))).sort();
  slider.value = "35";
  slider.dispatchEvent(new Event("input", { bubbles: true }));
  out.hash = location.hash;
  out.clock = document.getElementById("jam-clock").textContent;
  out.drawn = drawn();
  const box = document.querySelector("#jam-frame .jam-agent[data-track='0'] polygon:nth-of-type(2)").getBBox();
  out.agent0 = [box.x + box.width / 2, box.y + box.height / 2];
  document.querySelector("#jam-modes input[data-mode='2']").click();
  out.hashOff = location.hash;
  out.drawnOff = drawn();
  out.checked = Array.from(document.querySelectorAll("#jam-modes input"), (i) => i.checked);
  const agent = document.querySelector("#jam-frame .jam-agent[data-track='0'] polygon");
  agent.dispatchEvent(new PointerEvent("pointermove", { bubbles: true, clientX: 5, clientY: 5 }));
  const tip = document.getElementById("jam-tip");
  out.tip = tip.hidden ? null : tip.textContent;
  // Zoom in at the picture's centre (one wheel notch), pan 50 px right, reset.
  const svg = document.getElementById("jam-svg");
  const r = svg.getBoundingClientRect();
  const [cx, cy] = [r.left + r.width / 2, r.top + r.height / 2];
  const v = window.jamViewer.view;
  svg.dispatchEvent(new WheelEvent("wheel", { deltaY: -100, clientX: cx, clientY: cy, bubbles: true, cancelable: true }));
  out.zoomed = [v.k, v.cx, v.cy];
  svg.dispatchEvent(new PointerEvent("pointerdown", { clientX: 100, clientY: 100, bubbles: true }));
  svg.dispatchEvent(new PointerEvent("pointermove", { clientX: 150, clientY: 100, bubbles: true }));
  svg.dispatchEvent(new PointerEvent("pointerup", { clientX: 150, clientY: 100, bubbles: true }));
  out.panned = [v.k, v.cx, v.cy];
  out.scale = document.querySelector("#jam-scale text").textContent;
  svg.dispatchEvent(new MouseEvent("dblclick", { bubbles: true }));
  out.reset = [v.k, v.cx, v.cy];
  location.hash = "#t=80&modes=1";
  setTimeout(() => {
    out.hashChanged = [slider.value, drawn()];
    document.getElementById("jam-play").click();
    setTimeout(() => {
      out.played = Number(slider.value);
      out.resources = performance.getEntriesByType("resource").map((e) => e.name);
      out.errors = window.__errors;
      const pre = document.createElement("pre");
      pre.id = "harness";
      pre.textContent = JSON.stringify(out);
      document.body.appendChild(pre);
    }, 450);
  }, 50);
})();
</script>"##;

fn unescape(text: &str) -> String {
    text.replace("&quot;", "\"")
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&amp;", "&")
}

#[test]
#[cfg_attr(
    not(jam_tool_chromium),
    ignore = "needs Chromium on PATH (`apt-get install chromium`)"
)]
fn html_viewer_runs_in_chromium_driven_by_script() {
    let (_, _, timeline) = synthetic();
    let o = AnimationOptions::default();
    let html = motion::render_html(&timeline, &o).unwrap();
    let dir = tempfile::tempdir().unwrap();
    // The page as written loads without a console message.
    let plain = dir.path().join("viewer.html");
    std::fs::write(&plain, &html).unwrap();
    let (dom, stderr) = chromium(&format!("file://{}", plain.display()), &["--dump-dom"]);
    assert!(
        console_lines(&stderr).is_empty(),
        "{:?}",
        console_lines(&stderr)
    );
    assert!(dom.contains("id=\"jam-svg\""), "the viewer built its page");

    let harnessed = html
        .replacen("<head>", &format!("<head>{HARNESS_HEAD}"), 1)
        .replacen("</body>", &format!("{HARNESS_TAIL}</body>"), 1);
    let page = dir.path().join("harness.html");
    std::fs::write(&page, harnessed).unwrap();
    let (dom, stderr) = chromium(
        &format!("file://{}", page.display()),
        &["--dump-dom", "--virtual-time-budget=3000"],
    );
    assert!(
        console_lines(&stderr).is_empty(),
        "{:?}",
        console_lines(&stderr)
    );
    let start = dom.find("<pre id=\"harness\">").expect("the harness ran") + 18;
    let end = start + dom[start..].find("</pre>").unwrap();
    let out: serde_json::Value = serde_json::from_str(&unescape(&dom[start..end])).unwrap();
    println!("{out}");
    assert_eq!(out["errors"], serde_json::json!([]));
    assert_eq!(out["resources"], serde_json::json!([]), "nothing fetched");
    // The slider moved to frame 35 (3.5 s), 25 steps into the prediction.
    assert_eq!(out["hash"], "#t=35&modes=0,1,2,3,4,5");
    assert!(
        out["clock"].as_str().unwrap().starts_with("t = 3.5 s"),
        "{}",
        out["clock"]
    );
    assert_eq!(out["drawn"], serde_json::json!([0, 1, 2, 3, 4, 5]));
    // Agent 0 (last seen at the origin at 1.0 s) where the transform puts the origin.
    let centre = timeline.focus;
    let (x, y) = to_px(&o.picture, centre, Vec2::ZERO);
    let got = [
        out["agent0"][0].as_f64().unwrap(),
        out["agent0"][1].as_f64().unwrap(),
    ];
    assert!(
        (got[0] - x as f64).abs() < 1.0 && (got[1] - y as f64).abs() < 1.0,
        "{got:?} vs {x}, {y}"
    );
    // Toggling mode 2 off: gone from the drawing and the fragment.
    assert_eq!(out["hashOff"], "#t=35&modes=0,1,3,4,5");
    assert_eq!(out["drawnOff"], serde_json::json!([0, 1, 3, 4, 5]));
    assert_eq!(
        out["checked"],
        serde_json::json!([true, true, false, true, true, true])
    );
    // Hover names the track, its type and speed (10 m/s in its history).
    let tip = out["tip"].as_str().expect("a tooltip");
    assert!(tip.starts_with("track 101 · vehicle · 10.0 m/s"), "{tip}");
    // Zoom keeps the point under the cursor; a drag moves the view by the drag over the scale.
    let num = |v: &serde_json::Value| v.as_f64().unwrap();
    let (k0, c) = (
        f64::from(o.picture.pixels_per_metre),
        [f64::from(centre.x), f64::from(centre.y)],
    );
    let zoomed: Vec<f64> = out["zoomed"].as_array().unwrap().iter().map(num).collect();
    assert!((zoomed[0] - k0 * 1.15).abs() < 1e-9, "{zoomed:?}");
    assert!((zoomed[1] - c[0]).abs() < 1e-6 && (zoomed[2] - c[1]).abs() < 1e-6);
    let panned: Vec<f64> = out["panned"].as_array().unwrap().iter().map(num).collect();
    assert!(
        (panned[1] - (c[0] - 50.0 / zoomed[0])).abs() < 1e-6,
        "{panned:?}"
    );
    assert!((panned[2] - c[1]).abs() < 1e-6);
    // The scale bar: the largest round length up to 120 px at 5.75 px/m.
    assert_eq!(out["scale"], "20 m");
    let reset: Vec<f64> = out["reset"].as_array().unwrap().iter().map(num).collect();
    assert!((reset[0] - k0).abs() < 1e-9 && (reset[1] - c[0]).abs() < 1e-6);
    // A new fragment is a new view.
    assert_eq!(out["hashChanged"], serde_json::json!(["80", [1]]));
    // Play advanced the frames (about 4 in 450 ms at 10 fps), wrapping after the last.
    let played = out["played"].as_u64().unwrap();
    assert!((83..=86).contains(&played), "{played}");
}

/// An RGB screenshot (PNG) of `url` at the window size `(w, h)`.
fn screenshot(url: &str, w: u32, h: u32) -> (usize, Vec<u8>) {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("shot.png");
    let (_, stderr) = chromium(
        url,
        &[
            &format!("--screenshot={}", file.display()),
            &format!("--window-size={w},{h}"),
        ],
    );
    assert!(
        console_lines(&stderr).is_empty(),
        "{:?}",
        console_lines(&stderr)
    );
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&file).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    let channels = info.color_type.samples();
    assert!(channels >= 3);
    let rgb: Vec<u8> = buf[..info.buffer_size()]
        .chunks_exact(channels)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect();
    (info.width as usize, rgb)
}

fn close(a: Rgb, b: Rgb, tolerance: i32) -> bool {
    (0..3).all(|k| (i32::from(a[k]) - i32::from(b[k])).abs() <= tolerance)
}

#[test]
#[cfg_attr(
    not(all(jam_fixtures, jam_tool_chromium)),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES) and Chromium on PATH"
)]
fn html_screenshots_at_two_fragments_show_motion_and_toggled_modes() {
    let (scenario, scene, modes, timeline) = womd();
    let o = AnimationOptions::default();
    let html = motion::render_html(&timeline, &o).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let page = dir.path().join("womd.html");
    std::fs::write(&page, html).unwrap();
    let url = |fragment: &str| format!("file://{}#{fragment}", page.display());
    let (w, h) = (o.picture.width + 300, o.picture.height + 60);
    let shot = |fragment: &str| screenshot(&url(fragment), w, h);
    let pixel = |s: &(usize, Vec<u8>), (x, y): (i64, i64)| -> Rgb {
        let i = (y as usize * s.0 + x as usize) * 3;
        [s.1[i], s.1[i + 1], s.1[i + 2]]
    };
    let all = "modes=0,1,2,3,4,5";
    let at0 = shot(&format!("t=0&{all}"));
    let at80 = shot(&format!("t=80&{all}"));
    let at80_off = shot("t=80&modes=1,2,3,4,5");

    let centre = timeline.focus;
    let a = mover(&scenario, &scene);
    let colour = rgb([AGENT_0, AGENT_1][a]);
    let at = |t| to_px(&o.picture, centre, logged(&scenario, &scene, a, t));
    assert!(
        close(pixel(&at0, at(0)), colour, 12),
        "{:?}",
        pixel(&at0, at(0))
    );
    assert!(close(pixel(&at80, at(80)), colour, 12));
    assert!(!close(pixel(&at80, at(0)), colour, 40), "the agent moved");
    assert!(!close(pixel(&at0, at(80)), colour, 40));

    // Mode 0's markers at step 70: in its colour when it is on, absent when it is off, and
    // no mode at t = 0 (before the prediction).
    for b in 0..2 {
        let p = modes.modes[0].agents[b].scene[69];
        let head = to_px(&o.picture, centre, Vec2::new(p.x, p.y));
        let c = rgb(mode_colour(0, b));
        let near = |s: &(usize, Vec<u8>)| {
            (-2..=2).any(|dx| (-2..=2).any(|dy| close(pixel(s, (head.0 + dx, head.1 + dy)), c, 12)))
        };
        assert!(near(&at80), "mode 0 agent {b} is drawn at {head:?}");
        assert!(!near(&at80_off), "mode 0 agent {b} is toggled off");
        assert!(!near(&at0), "no prediction at t = 0");
    }
}

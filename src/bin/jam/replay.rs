//! `jam replay`: recorded scenarios fed through a `Session` one frame at a time, as a stack
//! would, predicting at every step from the 11th on: WOMD scenarios, a Lanelet2 map with
//! INTERACTION track files, or a SUMO network with its floating-car data.

use jam::scene::{HdMap, PairMode, ScenarioInput, SceneBuilder};
use jam::session::{AroundPolicy, Frame, Session, SessionOptions, scenario_frames};
use jam::sinks::replay::FrameRecord;
use jam::{Error, Predictor, Result};
use std::io::Write;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Arguments of `jam replay`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// WOMD Scenario TFRecord files.
    #[arg(required_unless_present_any = ["lanelet2", "sumo_net"], conflicts_with_all = ["lanelet2", "sumo_net"])]
    pub scenarios: Vec<PathBuf>,
    /// A Lanelet2 map (OSM XML) to replay the --tracks on, instead of WOMD scenarios.
    #[arg(long, requires = "tracks")]
    pub lanelet2: Option<PathBuf>,
    /// With --lanelet2: the map's origin LAT,LON for nodes without local_x/local_y.
    #[arg(long, requires = "lanelet2", value_parser = crate::map::parse_origin)]
    pub origin: Option<jam::sources::lanelet2::GeoOrigin>,
    /// With --lanelet2: INTERACTION track files (vehicle and/or pedestrian format).
    #[arg(long, num_args = 1.., requires = "lanelet2")]
    pub tracks: Vec<PathBuf>,
    /// A SUMO network (.net.xml) to replay the --fcd on, instead of WOMD scenarios.
    #[arg(long, requires = "fcd", conflicts_with = "lanelet2")]
    pub sumo_net: Option<PathBuf>,
    /// With --sumo-net: SUMO's floating-car data (`sumo --fcd-output`, 0.1 s steps).
    #[arg(long, requires = "sumo_net")]
    pub fcd: Option<PathBuf>,
    /// With --sumo-net: SUMO's traffic-light states (the `SaveTLSStates` or
    /// `SaveTLSSwitchStates` output) for the frames' signals; default: the network's
    /// fixed-time programs.
    #[arg(long, requires = "sumo_net")]
    pub tls: Option<PathBuf>,
    /// With --sumo-net: route or additional files whose vTypes give the FCD types' classes and
    /// sizes (SUMO's built-in types need none).
    #[arg(long, num_args = 1.., requires = "sumo_net")]
    pub sumo_types: Vec<PathBuf>,
    /// Weights (safetensors or reference .pth); default: the shipped weights, trained on
    /// simulated traffic (weights/README.md).
    #[arg(long, default_value = super::predict::DEFAULT_WEIGHTS)]
    pub weights: PathBuf,
    /// The dense layers' arithmetic: f32 (default, exact), or the faster int8 or bf16 where the
    /// CPU has AVX-512 VNNI / BF16 (which layers took it is printed at load).
    #[arg(long, default_value = "f32", value_parser = str::parse::<jam::Precision>)]
    pub precision: jam::Precision,
    /// Predict the scenario's test-style pair (as `jam predict --test-mode`) instead of its
    /// training-style pairs.
    #[arg(long, conflicts_with_all = ["around", "lanelet2", "sumo_net"])]
    pub test_mode: bool,
    /// Predict the ego (--ego) with its K most relevant agents, picked by the session.
    #[arg(long, value_name = "K")]
    pub around: Option<usize>,
    /// The ego's track id for --around; default: the scenario's first track to predict (with
    /// --lanelet2 or --sumo-net: the first track of the first frame).
    #[arg(long, requires = "around")]
    pub ego: Option<i64>,
    /// Time budget per frame (ms) for the predictions; pairs that would not fit fall back.
    #[arg(long)]
    pub deadline_ms: Option<f64>,
    /// Most pairs per network batch.
    #[arg(long, default_value_t = 8)]
    pub max_batch: usize,
    /// Write one JSON line per predicted frame here; default: none (the summary only).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Draw the replay — each frame's predictions as seen from that frame, fallbacks dashed
    /// grey — as the self-contained HTML viewer (one file per scenario: `<stem>_<scenario>` when
    /// there are several).
    #[arg(long)]
    pub html: Option<PathBuf>,
    /// The same as an animated GIF.
    #[arg(long)]
    pub gif: Option<PathBuf>,
    /// Stop after this step of each scenario (default: its last).
    #[arg(long, value_name = "STEP")]
    pub last_step: Option<usize>,
    /// Replay on the scenario's map tiled N times (a city-sized map made of offset copies
    /// with renumbered ids; the agents stay on the first copy): the map-size benchmark.
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub tile_map: usize,
}

/// Which pairs each frame predicts.
enum PairRule {
    /// The same pairs (track ids) every frame; a pair whose agent is gone is left out.
    Fixed(Vec<(i64, i64)>),
    /// The ego and its K most relevant agents, chosen by the session.
    Around { ego: Option<i64>, k: usize },
    /// Every agent observed at all 11 steps with its nearest such agent (as `jam predict
    /// --lanelet2`).
    FullHistory,
}

/// One recorded scenario to replay.
struct Source {
    id: String,
    map: HdMap,
    frames: Vec<Frame>,
    rule: PairRule,
}

/// Per-frame latencies (ms) and counts of one run.
#[derive(Default)]
struct Tally {
    total: Vec<f64>,
    host: Vec<f64>,
    network: Vec<f64>,
    index: Vec<f64>,
    frames: u64,
    predicted: u64,
    fallbacks: u64,
    left_out: u64,
    errors: u64,
}

fn percentile(v: &[f64], p: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let rank = ((p / 100.0) * (s.len() - 1) as f64).round() as usize;
    s[rank.min(s.len() - 1)]
}

fn summary(name: &str, v: &[f64]) -> String {
    format!(
        "{name}: p50 {:.2} ms, p99 {:.2} ms, max {:.2} ms",
        percentile(v, 50.0),
        percentile(v, 99.0),
        v.iter().copied().fold(f64::NAN, f64::max)
    )
}

/// The pairs (track ids) of a WOMD scenario in `mode`, in `jam predict`'s order (by the
/// reference's file name).
fn scenario_pairs(input: &ScenarioInput, mode: PairMode) -> Result<Vec<(i64, i64)>> {
    let builder = SceneBuilder::new(input)?;
    let mut pairs = builder.pairs(mode)?;
    pairs.sort_by_key(|p| p.file_stem(&input.scenario_id));
    Ok(pairs
        .into_iter()
        .map(|p| (input.tracks[p.agents[0]].id, input.tracks[p.agents[1]].id))
        .collect())
}

/// The sources of the run: every scenario of the WOMD files, the Lanelet2 map with its
/// tracks, or the SUMO network with its FCD.
fn sources(args: &Args) -> Result<Vec<Result<Source>>> {
    let around = args.around.map(|k| PairRule::Around { ego: args.ego, k });
    if let (Some(net), Some(fcd)) = (&args.sumo_net, &args.fcd) {
        let sumo = crate::map::load_sumo(net)?;
        let frames = crate::map::sumo_frames(&sumo, fcd, args.tls.as_deref(), &args.sumo_types)?;
        return Ok(vec![Ok(Source {
            id: crate::map::sumo_stem(net),
            map: sumo.map,
            frames,
            rule: around.unwrap_or(PairRule::FullHistory),
        })]);
    }
    if let Some(path) = &args.lanelet2 {
        let l2 = crate::map::load(path, args.origin)?;
        let frames = jam::sources::interaction::read_tracks(&args.tracks)?;
        let id = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "map".into());
        return Ok(vec![Ok(Source {
            id,
            map: l2.map,
            frames,
            rule: around.unwrap_or(PairRule::FullHistory),
        })]);
    }
    let mode = if args.test_mode {
        PairMode::Test
    } else {
        PairMode::Training
    };
    let mut out = Vec::new();
    for path in &args.scenarios {
        for scenario in jam::sources::womd::read_scenarios(path)? {
            out.push(scenario.and_then(|input| {
                for w in input.warnings() {
                    eprintln!("warning: {w}");
                }
                let rule = match args.around {
                    Some(k) => PairRule::Around {
                        ego: args.ego.or_else(|| {
                            let first = input.tracks_to_predict.first()?;
                            input.tracks.get(*first).map(|t| t.id)
                        }),
                        k,
                    },
                    None => PairRule::Fixed(scenario_pairs(&input, mode)?),
                };
                Ok(Source {
                    id: input.scenario_id.clone(),
                    map: HdMap::from_scenario(&input),
                    frames: scenario_frames(&input),
                    rule,
                })
            }));
        }
    }
    Ok(out)
}

/// `path`, or `<stem>_<id>.<ext>` beside it when the run has several scenarios.
#[cfg(feature = "render")]
fn output_path(path: &std::path::Path, id: &str, several: bool) -> PathBuf {
    if !several {
        return path.to_path_buf();
    }
    let stem = path
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("replay");
    let ext = path.extension().and_then(|s| s.to_str()).unwrap_or("");
    path.with_file_name(format!("{stem}_{id}.{ext}"))
}

/// Replays one source, writing its lines to `out` and its pictures.
fn replay(
    args: &Args,
    predictor: &Arc<Predictor>,
    source: Source,
    several: bool,
    out: &mut Option<std::io::BufWriter<std::fs::File>>,
    tally: &mut Tally,
    bar: &indicatif::ProgressBar,
) -> Result<()> {
    let Source {
        id,
        map,
        frames,
        rule,
    } = source;
    let map = if args.tile_map > 1 {
        map.tiled(args.tile_map)
    } else {
        map
    };
    let options = SessionOptions {
        name: id.clone(),
        deadline: args
            .deadline_ms
            .map(|ms| Duration::from_secs_f64(ms.max(0.0) / 1e3)),
        max_batch: args.max_batch,
        ..SessionOptions::default()
    };
    let t = Instant::now();
    let index = Session::index_map(&map, &id)?;
    tally.index.push(t.elapsed().as_secs_f64() * 1e3);
    let mut session = Session::with_index(predictor.clone(), Arc::new(index), options)?;
    if args.deadline_ms.is_some() {
        session.warm_up()?;
    }
    let mut pictures = Pictures::new(args, &map, &id)?;
    let ego = match &rule {
        PairRule::Around { ego, .. } => {
            ego.or_else(|| frames.first()?.objects.first().map(|o| o.id))
        }
        _ => None,
    };
    let last = args.last_step.unwrap_or(usize::MAX);
    for (step, frame) in frames.iter().enumerate().take_while(|(s, _)| *s <= last) {
        bar.set_message(format!("{id}, frame {step}"));
        let t = Instant::now();
        session.observe(frame)?;
        let observe_ms = t.elapsed().as_secs_f64() * 1e3;
        if step < 10 {
            pictures.push(frame, &[])?;
            continue;
        }
        let prediction = match &rule {
            PairRule::Fixed(pairs) => {
                // A pair whose agent left the scene (dropped after 1 s unobserved) is left out.
                let held: Vec<(i64, i64)> = pairs
                    .iter()
                    .copied()
                    .filter(|&(a, b)| session.holds(a) && session.holds(b))
                    .collect();
                tally.left_out += (pairs.len() - held.len()) as u64;
                session.predict(&held)
            }
            PairRule::Around { k, .. } => match ego {
                Some(ego) => session.predict_around(
                    ego,
                    &AroundPolicy {
                        k: *k,
                        ..AroundPolicy::default()
                    },
                ),
                None => Err(Error::Invalid(format!(
                    "{id}: no ego for --around (give --ego)"
                ))),
            },
            PairRule::FullHistory => {
                let pairs = session.full_history_pairs();
                session.predict(&pairs)
            }
        };
        let prediction = match prediction {
            Ok(p) => p,
            Err(e) => {
                eprintln!("error: {id}, frame {step}: {e}");
                tally.errors += 1;
                pictures.push(frame, &[])?;
                continue;
            }
        };
        pictures.push(frame, &prediction.pairs)?;
        let record = FrameRecord::new(&id, &prediction, observe_ms);
        tally.total.push(record.latency_ms.total);
        tally
            .host
            .push(record.latency_ms.observe + record.latency_ms.scenes);
        tally.network.push(record.latency_ms.network);
        for p in &record.pairs {
            if p.fallback.is_some() {
                tally.fallbacks += 1;
            } else {
                tally.predicted += 1;
            }
        }
        if let (Some(w), Some(path)) = (out.as_mut(), &args.out) {
            let line = serde_json::to_string(&record)?;
            writeln!(w, "{line}").map_err(|e| Error::io(path, e))?;
        }
        tally.frames += 1;
    }
    pictures.finish(args, &id, several)
}

/// The replay's pictures (`--html`, `--gif`): each frame's predictions as seen from that
/// frame. Without the `render` feature there are none, and asking for them is an error.
struct Pictures {
    #[cfg(feature = "render")]
    builder: Option<jam::sinks::render::motion::ReplayBuilder>,
}

#[cfg(feature = "render")]
impl Pictures {
    fn new(args: &Args, map: &HdMap, id: &str) -> Result<Self> {
        let drawing = args.html.is_some() || args.gif.is_some();
        Ok(Pictures {
            builder: drawing.then(|| {
                jam::sinks::render::motion::ReplayBuilder::new(map.clone(), Some(id.into()))
            }),
        })
    }

    /// Adds `frame` with its predicted `pairs`. A pair that cannot be placed in the frame
    /// (`no_current_state`) is left out of its picture; its line in `--out` says what
    /// happened.
    fn push(&mut self, frame: &Frame, pairs: &[jam::session::PairResult]) -> Result<()> {
        if let Some(b) = self.builder.as_mut() {
            let (shown, _) = jam::sinks::render::motion::ReplayPrediction::of_frame(frame, pairs)?;
            b.push(frame, shown)?;
        }
        Ok(())
    }

    fn finish(self, args: &Args, id: &str, several: bool) -> Result<()> {
        let Some(b) = self.builder else {
            return Ok(());
        };
        let timeline = b.finish()?;
        let options = jam::sinks::render::motion::AnimationOptions::default();
        for path in [&args.html, &args.gif].into_iter().flatten() {
            let file = output_path(path, id, several);
            jam::sinks::render::motion::save(&timeline, &options, &file)?;
            eprintln!("replay of {id}: {}", file.display());
        }
        Ok(())
    }
}

#[cfg(not(feature = "render"))]
impl Pictures {
    fn new(args: &Args, _: &HdMap, _: &str) -> Result<Self> {
        match args.html.is_some() || args.gif.is_some() {
            true => Err(Error::Invalid(
                "--html and --gif need jam built with the `render` feature".into(),
            )),
            false => Ok(Pictures {}),
        }
    }

    fn push(&mut self, _: &Frame, _: &[jam::session::PairResult]) -> Result<()> {
        Ok(())
    }

    fn finish(self, _: &Args, _: &str, _: bool) -> Result<()> {
        Ok(())
    }
}

/// Runs `jam replay`.
pub fn run(args: Args) -> Result<()> {
    if args.tile_map == 0 {
        return Err(Error::Invalid("--tile-map must be at least 1".into()));
    }
    let predictor = Arc::new(crate::predict::load_predictor(
        &args.weights,
        args.precision,
    )?);
    let mut out = match &args.out {
        Some(path) => Some(std::io::BufWriter::new(
            std::fs::File::create(path).map_err(|e| Error::io(path, e))?,
        )),
        None => None,
    };
    let sources = sources(&args)?;
    let several = sources.len() > 1;
    let mut tally = Tally::default();
    let bar = super::eval::spinner();
    for source in sources {
        match source {
            Ok(source) => replay(
                &args, &predictor, source, several, &mut out, &mut tally, &bar,
            )?,
            Err(e) => {
                eprintln!("error: {e}");
                tally.errors += 1;
            }
        }
    }
    bar.finish_and_clear();
    if let (Some(w), Some(path)) = (out.as_mut(), &args.out) {
        w.flush().map_err(|e| Error::io(path, e))?;
        eprintln!("{} frames: {}", tally.frames, path.display());
    }
    let tiles = if args.tile_map > 1 {
        format!(" ({} tiles)", args.tile_map)
    } else {
        String::new()
    };
    let errors = if tally.errors > 0 {
        format!(", {} errors", tally.errors)
    } else {
        String::new()
    };
    eprintln!(
        "{} frames, {} pairs predicted, {} fallbacks, {} left out (an agent gone for over 1 s){errors}",
        tally.frames, tally.predicted, tally.fallbacks, tally.left_out
    );
    eprintln!("{}", summary(&format!("map index{tiles}"), &tally.index));
    eprintln!("{}", summary("frame (observe + predict)", &tally.total));
    eprintln!("{}", summary("  observe + scenes", &tally.host));
    eprintln!("{}", summary("  network", &tally.network));
    if tally.frames == 0 {
        return Err(Error::Invalid("no frame was predicted".into()));
    }
    Ok(())
}

#[cfg(test)]
#[cfg(feature = "render")]
mod tests {
    use super::*;
    use jam::session::{
        FallbackReason, FramePrediction, Object, PairOutcome, PairResult, PredictTiming,
    };
    use jam::sinks::render::motion::{ReplayBuilder, ReplayPrediction};

    /// A pair whose agent is held but not in the frame (`no_current_state`) has nowhere to be
    /// drawn: the picture leaves it out, keeps the others, and the frame is still accepted
    /// (the replay does not abort on it).
    #[test]
    fn a_pair_with_an_agent_outside_the_frame_is_left_out_of_the_picture() {
        let object = |id| Object {
            id,
            object_type: 1,
            length: 4.0,
            width: 2.0,
            height: 1.5,
            ..Object::default()
        };
        let frame = Frame {
            time: 0.0,
            objects: vec![object(1), object(2)],
            ..Frame::default()
        };
        let still = jam::TrajectoryPoint {
            x: 0.0,
            y: 0.0,
            std_x: 0.0,
            std_y: 0.0,
            heading: 0.0,
            speed: 0.0,
        };
        let fallback = |ids: [i64; 2], reason| PairResult {
            track_ids: ids,
            outcome: PairOutcome::Fallback {
                reason,
                agents: [vec![still; 80], vec![still; 80]],
            },
        };
        let prediction = FramePrediction {
            time: 0.0,
            step: 0,
            pairs: vec![
                fallback([1, 3], FallbackReason::NoCurrentState { track_id: 3 }),
                fallback([1, 2], FallbackReason::Deadline),
            ],
            timing: PredictTiming::default(),
        };
        let (drawn, left_out) = ReplayPrediction::of_frame(&frame, &prediction.pairs).unwrap();
        assert_eq!(drawn.len(), 1);
        assert_eq!(drawn[0].track_ids, [1, 2]);
        assert_eq!(left_out.len(), 1);
        assert_eq!((left_out[0].0.track_ids, left_out[0].1), ([1, 3], 3));
        let mut builder = ReplayBuilder::new(HdMap::default(), None);
        builder.push(&frame, drawn).unwrap();
    }
}

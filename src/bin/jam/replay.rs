//! `jam replay`: WOMD scenarios fed through a `Session` one frame at a time, as a stack would,
//! predicting at every step from the 11th on.

use jam::scene::{HdMap, PairMode, ScenarioInput, SceneBuilder};
use jam::session::{AroundPolicy, FrameRecord, Session, SessionOptions, scenario_frames};
use jam::{Error, Predictor, Result};
use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Arguments of `jam replay`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// WOMD Scenario TFRecord files.
    #[arg(required = true)]
    pub scenarios: Vec<PathBuf>,
    /// Weights (safetensors or reference .pth); default: the shipped test weights.
    #[arg(long, default_value = super::predict::DEFAULT_WEIGHTS)]
    pub weights: PathBuf,
    /// Predict the scenario's test-style pair (as `jam predict --test-mode`) instead of its
    /// training-style pairs.
    #[arg(long, conflicts_with = "around")]
    pub test_mode: bool,
    /// Predict the ego (--ego) with its K most relevant agents, picked by the session.
    #[arg(long, value_name = "K")]
    pub around: Option<usize>,
    /// The ego's track id for --around; default: the scenario's first track to predict.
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
    /// Stop after this step of each scenario (default: its last).
    #[arg(long, value_name = "STEP")]
    pub last_step: Option<usize>,
    /// Replay on the scenario's map tiled N times (a city-sized map made of offset copies
    /// with renumbered ids; the agents stay on the first copy): the map-size benchmark.
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub tile_map: usize,
}

/// Per-frame latencies (ms) of one run.
#[derive(Default)]
struct Latencies {
    total: Vec<f64>,
    host: Vec<f64>,
    network: Vec<f64>,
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

/// The pairs (track ids) to predict at every frame, unless the session picks them.
fn fixed_pairs(input: &ScenarioInput, mode: PairMode) -> Result<Vec<(i64, i64)>> {
    let builder = SceneBuilder::new(input)?;
    let mut pairs = builder.pairs(mode)?;
    // `jam predict`'s order: by the reference's file name.
    pairs.sort_by_key(|p| p.file_stem(&input.scenario_id));
    Ok(pairs
        .into_iter()
        .map(|p| (input.tracks[p.agents[0]].id, input.tracks[p.agents[1]].id))
        .collect())
}

/// Runs `jam replay`.
pub fn run(args: Args) -> Result<()> {
    if args.tile_map == 0 {
        return Err(Error::Invalid("--tile-map must be at least 1".into()));
    }
    let predictor = Arc::new(Predictor::load(&args.weights, &candle_core::Device::Cpu)?);
    let mut out = match &args.out {
        Some(path) => Some(std::io::BufWriter::new(
            std::fs::File::create(path).map_err(|e| Error::io(path, e))?,
        )),
        None => None,
    };
    let mut lat = Latencies::default();
    let mut index_times = Vec::new();
    let (mut frames_written, mut fallbacks, mut predicted, mut failed) = (0u64, 0u64, 0u64, 0u64);
    let mut left_out = 0u64;
    let bar = super::eval::spinner();
    for path in &args.scenarios {
        for scenario in jam::womd::read_scenarios(path)? {
            let input = match scenario {
                Ok(s) => s,
                Err(e) => {
                    eprintln!("error: {}: {e}", path.display());
                    failed += 1;
                    continue;
                }
            };
            for w in input.warnings() {
                eprintln!("warning: {w}");
            }
            let id = input.scenario_id.clone();
            let pairs = if args.around.is_some() {
                None
            } else {
                let mode = if args.test_mode {
                    PairMode::Test
                } else {
                    PairMode::Training
                };
                match fixed_pairs(&input, mode) {
                    Ok(p) => Some(p),
                    Err(e) => {
                        eprintln!("error: scenario {id}: {e}");
                        failed += 1;
                        continue;
                    }
                }
            };
            let ego = args.ego.or_else(|| {
                input
                    .tracks_to_predict
                    .first()
                    .and_then(|&i| input.tracks.get(i))
                    .map(|t| t.id)
            });
            let map = HdMap::from_scenario(&input);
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
            index_times.push(t.elapsed().as_secs_f64() * 1e3);
            let mut session = Session::with_index(predictor.clone(), Arc::new(index), options)?;
            if args.deadline_ms.is_some() {
                session.warm_up()?;
            }
            let frames = scenario_frames(&input);
            let last = args.last_step.unwrap_or(usize::MAX);
            for (step, frame) in frames.iter().enumerate().take_while(|(s, _)| *s <= last) {
                bar.set_message(format!("scenario {id}, step {step}"));
                let t = Instant::now();
                session.observe(frame)?;
                let observe_ms = t.elapsed().as_secs_f64() * 1e3;
                if step < 10 {
                    continue;
                }
                let prediction = match (&pairs, args.around, ego) {
                    (Some(p), _, _) => {
                        // A pair whose agent left the scene (dropped after 1 s unobserved)
                        // is left out of the frame.
                        let held: Vec<(i64, i64)> = p
                            .iter()
                            .copied()
                            .filter(|&(a, b)| session.holds(a) && session.holds(b))
                            .collect();
                        left_out += (p.len() - held.len()) as u64;
                        session.predict(&held)
                    }
                    (None, Some(k), Some(ego)) => {
                        let policy = AroundPolicy {
                            k,
                            ..AroundPolicy::default()
                        };
                        session.predict_around(ego, &policy)
                    }
                    _ => Err(Error::Invalid(format!(
                        "scenario {id}: no ego for --around (give --ego)"
                    ))),
                };
                let prediction = match prediction {
                    Ok(p) => p,
                    Err(e) => {
                        eprintln!("error: scenario {id}, step {step}: {e}");
                        failed += 1;
                        continue;
                    }
                };
                let record = FrameRecord::new(&id, &prediction, observe_ms);
                lat.total.push(record.latency_ms.total);
                lat.host
                    .push(record.latency_ms.observe + record.latency_ms.scenes);
                lat.network.push(record.latency_ms.network);
                for p in &record.pairs {
                    if p.fallback.is_some() {
                        fallbacks += 1;
                    } else {
                        predicted += 1;
                    }
                }
                if let Some(out) = out.as_mut() {
                    let line = serde_json::to_string(&record)?;
                    let target = args.out.as_deref().unwrap_or(std::path::Path::new("-"));
                    writeln!(out, "{line}").map_err(|e| Error::io(target, e))?;
                }
                frames_written += 1;
            }
        }
    }
    bar.finish_and_clear();
    if let (Some(out), Some(path)) = (out.as_mut(), &args.out) {
        out.flush().map_err(|e| Error::io(path, e))?;
        eprintln!("{frames_written} frames: {}", path.display());
    }
    let tiles = if args.tile_map > 1 {
        format!(" ({} tiles)", args.tile_map)
    } else {
        String::new()
    };
    let mut report = std::io::stderr();
    let lines = [
        format!(
            "{frames_written} frames, {predicted} pairs predicted, {fallbacks} fallbacks, \
             {left_out} left out (an agent gone for over 1 s){}",
            if failed > 0 {
                format!(", {failed} errors")
            } else {
                String::new()
            }
        ),
        summary(&format!("map index{tiles}"), &index_times),
        summary("frame (observe + predict)", &lat.total),
        summary("  observe + scenes", &lat.host),
        summary("  network", &lat.network),
    ];
    for line in lines {
        let _ = writeln!(report, "{line}");
    }
    if std::io::stderr().is_terminal() {
        let _ = report.flush();
    }
    if frames_written == 0 {
        return Err(Error::Invalid("no frame was predicted".into()));
    }
    Ok(())
}

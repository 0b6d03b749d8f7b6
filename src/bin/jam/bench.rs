//! `jam bench`: forward-pass latency on one input, per stage, with the peak RSS — the jam side
//! of a side-by-side harness (which reads `median_ms` from the
//! `--json` line).

use crate::predict::PAPER_TEST_WEIGHTS;
use jam::model::{Inputs, Jam, Stage};
use jam::scene::PairMode;
use jam::{
    Error, Kernels, Precision, Predictor, PredictorOptions, Result, Scene, SceneArrays, SceneMeta,
};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// The example scene used when `--input` is not given.
const DEFAULT_INPUT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/intersection.json");

/// Forward passes run before timing starts.
const WARMUP: usize = 3;

/// Arguments of `jam bench`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Weights (safetensors or reference .pth); default: the shipped untrained
    /// weights of the paper configuration.
    #[arg(long, default_value = PAPER_TEST_WEIGHTS)]
    pub weights: PathBuf,
    /// The input: a `.safetensors` with the reference input names (`ego_state`,
    /// `neighbors_state`, `map_lanes`, `map_crosswalks`), a scene `.json` or `.npz`, or a WOMD
    /// scenario `.tfrecord` (its test-style pairs); default: the shipped example scene.
    #[arg(long, default_value = DEFAULT_INPUT)]
    pub input: PathBuf,
    /// Batch size: the input's rows are repeated (cycled) up to this many.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=4096))]
    pub batch: u32,
    /// Threads for the whole process (the rayon pool every kernel runs on); default: the
    /// `RAYON_NUM_THREADS` environment variable, else one per core.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1024))]
    pub threads: Option<u32>,
    /// Timed forward passes (after 3 warm-up ones).
    #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    pub iters: u32,
    /// Plain candle ops everywhere (device-neutral) instead of the fast CPU kernels.
    #[arg(long)]
    pub candle_only: bool,
    /// The dense layers' arithmetic: f32 (exact), int8 or bf16 (opt-in, faster, where the CPU
    /// has AVX-512 VNNI / BF16).
    #[arg(long, default_value = "f32", value_parser = str::parse::<jam::Precision>)]
    pub precision: Precision,
    /// Print the result as one JSON line (last line of the output).
    #[arg(long)]
    pub json: bool,
    /// Also write the exact batch it times to this `.safetensors` file (f32, the reference
    /// input names), with jam's outputs on it (`out.marginal_interactions`,
    /// `out.marginal_scores`, `out.joint_interactions`, `out.joint_scores`), so that other
    /// engines can be timed and checked on the same tensors.
    #[arg(long, value_name = "FILE")]
    pub save_inputs: Option<PathBuf>,
}

/// Runs `jam bench`.
pub fn run(args: Args) -> Result<()> {
    if let Some(threads) = args.threads {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads as usize)
            .build_global()
            .map_err(|e| Error::Invalid(format!("--threads {threads}: {e}")))?;
    }
    let options = PredictorOptions {
        kernels: if args.candle_only {
            Kernels::CandleOnly
        } else {
            Kernels::Auto
        },
        precision: args.precision,
        ..PredictorOptions::default()
    };
    let predictor = Predictor::load_with(&args.weights, &options)?;
    if args.precision != Precision::F32 {
        eprintln!("precision {}", predictor.precision_summary());
    }
    let jam = predictor.model();
    let inputs = load_inputs(&args.input, args.batch as usize)?;
    if let Some(path) = &args.save_inputs {
        save_inputs(jam, &inputs, path)?;
    }
    let inputs = inputs.to_dtype(jam.dtype())?;

    for _ in 0..WARMUP {
        timed_forward(jam, &inputs)?;
    }
    let runs = (0..args.iters)
        .map(|_| timed_forward(jam, &inputs))
        .collect::<Result<Vec<_>>>()?;

    let ms = |d: Duration| d.as_secs_f64() * 1e3;
    let mut totals: Vec<f64> = runs.iter().map(|r| ms(r.total)).collect();
    let stages: Vec<(&'static str, f64)> = Stage::ALL
        .iter()
        .enumerate()
        .map(|(i, s)| {
            (
                s.name(),
                median(runs.iter().map(|r| ms(r.stages[i])).collect()),
            )
        })
        .collect();
    totals.sort_by(f64::total_cmp);
    let report = Report {
        engine: format!("jam {}", env!("CARGO_PKG_VERSION")),
        precision: args.precision,
        batch: args.batch,
        threads: rayon::current_num_threads(),
        iters: args.iters,
        median_ms: median(totals.clone()),
        min_ms: totals[0],
        max_ms: totals[totals.len() - 1],
        stages,
        peak_rss_mb: peak_rss_mb(),
    };
    print_table(&report, &args);
    if args.json {
        println!("{}", serde_json::to_string(&report)?);
    }
    Ok(())
}

/// One timed forward pass: the total and each stage's share.
struct Timing {
    total: Duration,
    stages: [Duration; 4],
}

fn timed_forward(jam: &Jam, inputs: &Inputs) -> Result<Timing> {
    let start = Instant::now();
    let mut last = start;
    let mut stages = [Duration::ZERO; 4];
    let mut lap = |stage: Stage| {
        let now = Instant::now();
        if let Some(i) = Stage::ALL.iter().position(|s| *s == stage) {
            stages[i] = now - last;
        }
        last = now;
    };
    std::hint::black_box(jam.infer_with(inputs, &mut lap)?);
    Ok(Timing {
        total: start.elapsed(),
        stages,
    })
}

/// The `--json` line (and the table's content).
#[derive(serde::Serialize)]
struct Report {
    engine: String,
    precision: Precision,
    batch: u32,
    threads: usize,
    iters: u32,
    median_ms: f64,
    min_ms: f64,
    max_ms: f64,
    /// Per-stage medians, in stage order, as a JSON object.
    #[serde(serialize_with = "in_order")]
    stages: Vec<(&'static str, f64)>,
    peak_rss_mb: Option<f64>,
}

fn in_order<S: serde::Serializer>(stages: &[(&'static str, f64)], s: S) -> Result<S::Ok, S::Error> {
    s.collect_map(stages.iter().copied())
}

fn print_table(r: &Report, args: &Args) {
    println!(
        "jam bench: {} on {}, batch {}, {} thread(s), {} iterations, {}{}",
        args.weights.display(),
        args.input.display(),
        r.batch,
        r.threads,
        r.iters,
        args.precision,
        if args.candle_only {
            " (candle ops only)"
        } else {
            ""
        }
    );
    println!(
        "  forward  median {:8.2} ms   min {:8.2} ms   max {:8.2} ms",
        r.median_ms, r.min_ms, r.max_ms
    );
    for (name, v) in &r.stages {
        println!("  {name:20} median {v:8.2} ms");
    }
    match r.peak_rss_mb {
        Some(mb) => println!("  peak RSS {mb:.1} MB"),
        None => println!("  peak RSS unknown (no /proc/self/status)"),
    }
}

/// The median of `v` (the mean of the middle two for an even count).
fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    match n {
        0 => f64::NAN,
        _ if n % 2 == 1 => v[n / 2],
        _ => 0.5 * (v[n / 2 - 1] + v[n / 2]),
    }
}

/// Writes `inputs` (f32) and jam's outputs on them to `path` (see [`Args::save_inputs`]).
fn save_inputs(jam: &Jam, inputs: &Inputs, path: &Path) -> Result<()> {
    let outputs = jam.infer(&inputs.to_dtype(jam.dtype())?)?;
    let f32 = |t: &candle_core::Tensor| t.to_dtype(candle_core::DType::F32);
    let tensors: std::collections::HashMap<String, candle_core::Tensor> = [
        ("ego_state", f32(&inputs.ego_state)?),
        ("neighbors_state", f32(&inputs.neighbors_state)?),
        ("map_lanes", f32(&inputs.map_lanes)?),
        ("map_crosswalks", f32(&inputs.map_crosswalks)?),
        (
            "out.marginal_interactions",
            f32(outputs.marginal_interactions())?,
        ),
        ("out.marginal_scores", f32(outputs.marginal_scores())?),
        ("out.joint_interactions", f32(outputs.joint_interactions())?),
        ("out.joint_scores", f32(outputs.joint_scores())?),
    ]
    .into_iter()
    .map(|(name, t)| (name.to_string(), t))
    .collect();
    candle_core::safetensors::save(&tensors, path)
        .map_err(|e| Error::io(path, std::io::Error::other(e.to_string())))
}

/// The process's peak resident set (`VmHWM`), in MB, where the OS reports it.
fn peak_rss_mb() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024.0)
}

/// The network inputs of `path`, its rows cycled up to `batch`.
fn load_inputs(path: &Path, batch: usize) -> Result<Inputs> {
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
    match ext {
        "safetensors" => tensor_inputs(path, batch),
        "json" => scene_inputs(vec![Scene::from_json(path)?], batch),
        "npz" => scene_inputs(vec![Scene::from_npz(path)?], batch),
        "tfrecord" => {
            let mut scenes = Vec::new();
            for scenario in jam::sources::womd::read_scenarios(path)? {
                for pair in jam::scene::scenario_pairs(&scenario?, PairMode::Test)? {
                    scenes.push(pair.scene?);
                }
            }
            scene_inputs(scenes, batch)
        }
        _ => Err(Error::format(
            path,
            "--input takes a .safetensors, a scene .json or .npz, or a scenario .tfrecord",
        )),
    }
}

fn scene_inputs(scenes: Vec<Scene>, batch: usize) -> Result<Inputs> {
    if scenes.is_empty() {
        return Err(Error::Invalid("the input holds no scene".into()));
    }
    let rows: Vec<Scene> = scenes.iter().cycle().take(batch).cloned().collect();
    jam::predictor::batch::inputs(&rows, &candle_core::Device::Cpu)
}

/// The rows of a safetensors file with the reference input names, each validated as a
/// [`Scene`] (shapes, finite values, categories), cycled up to `batch`.
fn tensor_inputs(path: &Path, batch: usize) -> Result<Inputs> {
    let tensors = candle_core::safetensors::load(path, &candle_core::Device::Cpu)
        .map_err(|e| Error::format(path, format!("not a readable safetensors file: {e}")))?;
    let rows = |name: &str| -> Result<Vec<Vec<f32>>> {
        let t = tensors
            .get(name)
            .ok_or_else(|| Error::format(path, format!("no tensor `{name}`")))?;
        let t = t.to_dtype(candle_core::DType::F32)?;
        (0..t.dim(0)?)
            .map(|i| Ok(t.get(i)?.flatten_all()?.to_vec1::<f32>()?))
            .collect()
    };
    let (ego, neighbors) = (rows("ego_state")?, rows("neighbors_state")?);
    let (lanes, crosswalks) = (rows("map_lanes")?, rows("map_crosswalks")?);
    let n = ego.len();
    if [neighbors.len(), lanes.len(), crosswalks.len()] != [n; 3] {
        return Err(Error::format(
            path,
            "the four inputs have different row counts",
        ));
    }
    let scenes = (0..n)
        .map(|i| {
            Scene::new(
                SceneArrays {
                    ego_state: ego[i].clone(),
                    neighbors_state: neighbors[i].clone(),
                    map_lanes: lanes[i].clone(),
                    map_crosswalks: crosswalks[i].clone(),
                },
                SceneMeta::default(),
            )
        })
        .collect::<Result<Vec<_>>>()?;
    scene_inputs(scenes, batch)
}

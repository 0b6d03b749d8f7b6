//! `jam predict`: scenario TFRecords or reference `.npz` pair files → joint modes.

use jam::scene::{PairMode, scenario_pairs};
use jam::sinks::predictions::{PairFailure, PairPrediction, PredictionFile, write_raw_outputs};
use jam::{Error, JointModes, Predictor, Result, Scene};
use std::path::PathBuf;

/// The weights used when `--weights` is not given: the shipped weights trained on simulated
/// traffic (`weights/README.md`).
pub const DEFAULT_WEIGHTS: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/weights/jam_sumo_f16.safetensors"
);

/// The shipped untrained weights of the paper configuration, `jam bench`'s default: the speed
/// figures are for the paper's network.
pub const PAPER_TEST_WEIGHTS: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/weights/jam_paper_f16.safetensors"
);

/// Scenes predicted per network call.
const BATCH: usize = 8;

/// Arguments of `jam predict`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// WOMD Scenario TFRecord: predict every pair `jam preprocess` would write.
    #[arg(long, conflicts_with_all = ["npz", "lanelet2"], required_unless_present_any = ["npz", "lanelet2"])]
    pub scenario: Option<PathBuf>,
    /// Reference-preprocessed pair files.
    #[arg(long, num_args = 1.., conflicts_with = "lanelet2")]
    pub npz: Vec<PathBuf>,
    /// A Lanelet2 map (.osm): predict, on it, the agents of the INTERACTION track files
    /// `--tracks` at `--at-ms` (each agent with 11 steps of history, paired with its nearest
    /// such agent).
    #[arg(long, requires_all = ["tracks", "at_ms"])]
    pub lanelet2: Option<PathBuf>,
    /// With --lanelet2: the map's origin LAT,LON for nodes without local_x/local_y.
    #[arg(long, requires = "lanelet2", value_parser = crate::map::parse_origin)]
    pub origin: Option<jam::sources::lanelet2::GeoOrigin>,
    /// With --lanelet2: INTERACTION track files (vehicle and/or pedestrian format).
    #[arg(long, num_args = 1.., requires = "lanelet2")]
    pub tracks: Vec<PathBuf>,
    /// With --lanelet2: the current time (the tracks' timestamp_ms).
    #[arg(long, requires = "lanelet2", allow_negative_numbers = true)]
    pub at_ms: Option<i64>,
    /// Weights (safetensors or reference .pth); default: the shipped weights, trained on
    /// simulated traffic (weights/README.md).
    #[arg(long, default_value = DEFAULT_WEIGHTS)]
    pub weights: PathBuf,
    /// The dense layers' arithmetic: f32 (default, exact), or the faster int8 or bf16 where the
    /// CPU has AVX-512 VNNI / BF16 (which layers took it is printed at load).
    #[arg(long, default_value = "f32", value_parser = str::parse::<jam::Precision>)]
    pub precision: jam::Precision,
    /// With --scenario: the test-style pair only.
    #[arg(long)]
    pub test_mode: bool,
    /// Write the joint modes (global frame) as JSON here; default: print them to stdout.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Write the raw decoder tensors (reference names, one batch row per pair) here.
    #[arg(long)]
    pub raw_out: Option<PathBuf>,
}

/// Predicts `scenes` in batches, appending to `done` or `file.errors`.
fn predict_all(
    predictor: &Predictor,
    scenes: Vec<(String, Scene)>,
    done: &mut Vec<(String, Scene, JointModes)>,
    file: &mut PredictionFile,
) {
    for chunk in scenes.chunks(BATCH) {
        let batch: Vec<Scene> = chunk.iter().map(|(_, s)| s.clone()).collect();
        match predictor.predict_batch(&batch) {
            Ok(modes) => {
                for ((name, scene), m) in chunk.iter().zip(modes) {
                    done.push((name.clone(), scene.clone(), m));
                }
            }
            Err(e) => file
                .errors
                .extend(chunk.iter().map(|(name, _)| PairFailure {
                    pair: name.clone(),
                    error: e.to_string(),
                })),
        }
    }
}

/// The scenes of `jam predict --lanelet2`: the scenario at `--at-ms` on the map, one scene per
/// pair of [`jam::sources::interaction::full_history_pairs`] (named `<map>_<t>ms_<id a>_<id b>`).
fn lanelet2_scenes(
    args: &Args,
    map: &std::path::Path,
    file: &mut PredictionFile,
) -> Result<Vec<(String, Scene)>> {
    use jam::scene::{AgentPair, SceneBuilder};
    let at_ms = args.at_ms.unwrap_or_default();
    let (scenario, pairs) =
        crate::map::lanelet2_scenario_at(map, args.origin, &args.tracks, at_ms)?;
    let id = scenario.scenario_id.clone();
    let builder = SceneBuilder::new(&scenario)?;
    let mut scenes = Vec::new();
    for [a, b] in pairs {
        let (ta, tb) = (scenario.tracks[a].id, scenario.tracks[b].id);
        let name = format!("{id}_{ta}_{tb}");
        let pair = AgentPair {
            agents: [a, b],
            interest: false,
        };
        match builder.scene(pair, PairMode::Test) {
            Ok(s) => scenes.push((name, s)),
            Err(e) => file.errors.push(PairFailure {
                pair: name,
                error: e.to_string(),
            }),
        }
    }
    Ok(scenes)
}

/// Runs `jam predict`.
pub fn run(args: Args) -> Result<()> {
    let predictor = crate::predict::load_predictor(&args.weights, args.precision)?;
    let mut file = PredictionFile::default();
    let mut done = Vec::new();
    if let Some(path) = &args.scenario {
        let mode = if args.test_mode {
            PairMode::Test
        } else {
            PairMode::Training
        };
        for scenario in jam::sources::womd::read_scenarios(path)? {
            let pairs = scenario.and_then(|s| {
                file.warnings.extend(s.warnings());
                scenario_pairs(&s, mode)
            });
            let pairs = match pairs {
                Ok(p) => p,
                Err(e) => {
                    file.errors.push(PairFailure {
                        pair: path.display().to_string(),
                        error: e.to_string(),
                    });
                    continue;
                }
            };
            let mut scenes = Vec::new();
            for pair in pairs {
                match pair.scene {
                    Ok(s) => scenes.push((pair.name, s)),
                    Err(e) => file.errors.push(PairFailure {
                        pair: pair.name,
                        error: e.to_string(),
                    }),
                }
            }
            predict_all(&predictor, scenes, &mut done, &mut file);
        }
        done.sort_by(|a, b| a.0.cmp(&b.0));
    } else if let Some(map) = &args.lanelet2 {
        let scenes = lanelet2_scenes(&args, map, &mut file)?;
        predict_all(&predictor, scenes, &mut done, &mut file);
    } else {
        let mut scenes = Vec::new();
        for path in &args.npz {
            let name = path
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| path.display().to_string());
            match Scene::from_npz(path) {
                Ok(s) => scenes.push((name, s)),
                Err(e) => file.errors.push(PairFailure {
                    pair: name,
                    error: e.to_string(),
                }),
            }
        }
        predict_all(&predictor, scenes, &mut done, &mut file);
    }
    file.predictions = done
        .iter()
        .map(|(name, scene, modes)| PairPrediction::new(name, scene, modes))
        .collect();
    if let Some(raw) = &args.raw_out {
        let rows: Vec<(String, JointModes)> = done
            .iter()
            .map(|(n, _, m)| (n.clone(), m.clone()))
            .collect();
        write_raw_outputs(raw, &rows)?;
        eprintln!("raw outputs of {} pairs: {}", rows.len(), raw.display());
    }
    let json = serde_json::to_string(&file)?;
    match &args.out {
        Some(out) => {
            std::fs::write(out, json).map_err(|e| Error::io(out, e))?;
            eprintln!(
                "joint modes of {} pairs: {}",
                file.predictions.len(),
                out.display()
            );
        }
        None => println!("{json}"),
    }
    for warning in &file.warnings {
        eprintln!("warning: {warning}");
    }
    for failure in &file.errors {
        eprintln!("error: {}: {}", failure.pair, failure.error);
    }
    if !file.errors.is_empty() {
        return Err(Error::Invalid(format!(
            "{} pair(s) or scenario(s) could not be predicted; {} were",
            file.errors.len(),
            file.predictions.len()
        )));
    }
    Ok(())
}

/// The predictor of `weights` on the CPU with its dense layers in `precision`; for a reduced
/// precision, which layers took it goes to stderr once.
pub fn load_predictor(weights: &std::path::Path, precision: jam::Precision) -> Result<Predictor> {
    let options = jam::PredictorOptions {
        precision,
        ..jam::PredictorOptions::default()
    };
    let predictor = Predictor::load_with(weights, &options)?;
    if precision != jam::Precision::F32 {
        eprintln!("precision {}", predictor.precision_summary());
    }
    Ok(predictor)
}

//! What both commands start from: the Lanelet2 map, the weights and the node's options.

use jam::session::Session;
use jam::sources::lanelet2::{GeoOrigin, Lanelet2Map};
use jam::{Predictor, Result};
use jam_ros::node::{Node, NodeOptions};
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;

/// The shipped weights trained on simulated traffic, relative to the workspace root (as
/// `jam`'s default).
const DEFAULT_WEIGHTS: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../weights/jam_sumo_f16.safetensors"
);

/// The map, the weights and the pairs: the arguments both commands take.
#[derive(clap::Args, Debug)]
pub struct StageArgs {
    /// The Lanelet2 map (.osm; Autoware's `lanelet2_map.osm`) the node predicts on.
    #[arg(long)]
    pub lanelet2: PathBuf,
    /// The map's origin LAT,LON for nodes without local_x/local_y (Lanelet2's
    /// `UtmProjector(Origin(lat, lon))`).
    #[arg(long, value_parser = parse_origin)]
    pub origin: Option<GeoOrigin>,
    /// Weights (safetensors or reference .pth); default: the shipped weights, trained on
    /// simulated traffic (weights/README.md).
    #[arg(long, default_value = DEFAULT_WEIGHTS)]
    pub weights: PathBuf,
    /// The dense layers' arithmetic: f32 (default, exact), or the faster int8 or bf16 where the
    /// CPU has AVX-512 VNNI / BF16 (more partners fit the cycle's deadline).
    #[arg(long, default_value = "f32", value_parser = str::parse::<jam::Precision>)]
    pub precision: jam::Precision,
    /// Partners predicted jointly with the ego per cycle.
    #[arg(long, default_value_t = NodeOptions::default().k)]
    pub k: usize,
}

/// `--origin LAT,LON`.
fn parse_origin(text: &str) -> std::result::Result<GeoOrigin, String> {
    GeoOrigin::parse(text).map_err(|e| e.to_string())
}

/// The map (its warnings printed on stderr) and a node on it with the weights, predicting
/// within `deadline`.
pub fn node(args: &StageArgs, deadline: Option<Duration>) -> Result<(Lanelet2Map, Node)> {
    let l2 = Lanelet2Map::read(&args.lanelet2, args.origin)?;
    for w in &l2.warnings {
        eprintln!("warning: {}: {w}", args.lanelet2.display());
    }
    let name = args
        .lanelet2
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "map".into());
    let index = Arc::new(Session::index_map(&l2.map, &name)?);
    let options = jam::PredictorOptions {
        precision: args.precision,
        ..jam::PredictorOptions::default()
    };
    let predictor = Arc::new(Predictor::load(&args.weights, options)?);
    if args.precision != jam::Precision::F32 {
        eprintln!("precision {}", predictor.precision_summary());
    }
    let options = NodeOptions {
        k: args.k,
        deadline,
        ..NodeOptions::default()
    };
    let node = Node::new(predictor, index, options)?;
    Ok((l2, node))
}

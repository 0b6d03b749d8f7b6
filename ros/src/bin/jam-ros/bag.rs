//! `jam-ros bag`: a rosbag2 MCAP file replayed through the prediction stage, written back as
//! one bag with its predictions and a Foxglove scene (and, on request, jam's HTML viewer).

use jam::map::lanelet2::{GeoOrigin, Lanelet2Map};
use jam::render::motion::{self, AnimationOptions};
use jam::session::Session;
use jam::{Predictor, Result};
use jam_ros::bag::{self, ReplayOptions};
use jam_ros::node::{Node, NodeOptions};
use std::path::PathBuf;
use std::sync::Arc;

/// The shipped weights, relative to the workspace root (as `jam`'s default).
const DEFAULT_WEIGHTS: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../weights/jam_paper_f16.safetensors"
);

/// Warnings printed in full; the rest are counted.
const PRINTED_WARNINGS: usize = 20;

/// Arguments of `jam-ros bag`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The rosbag2 MCAP file to replay.
    pub input: PathBuf,
    /// The Lanelet2 map (OSM XML) the bag was recorded on.
    #[arg(long)]
    pub lanelet2: PathBuf,
    /// The map's origin LAT,LON for nodes without local_x/local_y.
    #[arg(long, value_parser = parse_origin)]
    pub origin: Option<GeoOrigin>,
    /// The output bag (MCAP): every input message, the predictions, and the Foxglove scene
    /// (lanes, boxes, predicted paths as foxglove_msgs/msg/SceneUpdate) that Foxglove's 3D
    /// panel shows as it is.
    #[arg(long)]
    pub out: PathBuf,
    /// Also write jam's HTML replay viewer of the cycles here.
    #[arg(long)]
    pub html: Option<PathBuf>,
    /// Weights (safetensors or reference .pth); default: the shipped weights.
    #[arg(long, default_value = DEFAULT_WEIGHTS)]
    pub weights: PathBuf,
    /// The ego's partners predicted jointly with it.
    #[arg(long, default_value_t = NodeOptions::default().k)]
    pub k: usize,
    /// The tracked objects' topic.
    #[arg(long, default_value = bag::TRACKED_TOPIC)]
    pub tracked_topic: String,
    /// The ego's odometry topic.
    #[arg(long, default_value = bag::ODOMETRY_TOPIC)]
    pub odometry_topic: String,
    /// The predictions' topic in the output.
    #[arg(long, default_value = bag::OUTPUT_TOPIC)]
    pub output_topic: String,
    /// The Foxglove scene's topic in the output.
    #[arg(long, default_value = bag::SCENE_TOPIC)]
    pub scene_topic: String,
}

fn parse_origin(text: &str) -> std::result::Result<GeoOrigin, String> {
    GeoOrigin::parse(text).map_err(|e| e.to_string())
}

fn print_warnings(what: &str, warnings: &[String], total: u64) {
    for w in warnings.iter().take(PRINTED_WARNINGS) {
        eprintln!("warning: {w}");
    }
    if total > PRINTED_WARNINGS as u64 {
        eprintln!(
            "({} more warnings of the {what})",
            total - PRINTED_WARNINGS as u64
        );
    }
}

/// Runs `jam-ros bag`.
pub fn run(args: Args) -> Result<()> {
    let l2 = Lanelet2Map::read(&args.lanelet2, args.origin)?;
    print_warnings("map", &l2.warnings, l2.warnings.len() as u64);
    let name = args
        .lanelet2
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "map".into());
    let index = Session::index_map(&l2.map, &name)?;
    let predictor = Arc::new(Predictor::load(&args.weights, &candle_core::Device::Cpu)?);
    let node_options = NodeOptions {
        k: args.k,
        deadline: None,
        ..NodeOptions::default()
    };
    let mut node = Node::new(predictor, Arc::new(index), node_options)?;
    let title = args
        .input
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "bag".into());
    let options = ReplayOptions {
        tracked_topic: args.tracked_topic,
        odometry_topic: args.odometry_topic,
        output_topic: args.output_topic,
        scene_topic: args.scene_topic,
        timeline: args.html.is_some().then_some(title),
    };
    let summary = bag::replay(&args.input, &args.out, &mut node, &l2.map, &options)?;
    print_warnings("replay", &summary.warnings, summary.warning_count);
    eprintln!(
        "{} messages read: {} copied, {} replaced (on {} and {}), {} metadata records and \
         attachments left out; {} odometry messages, {} that did not decode",
        summary.messages,
        summary.copied,
        summary.replaced,
        options.output_topic,
        options.scene_topic,
        summary.records_left_out,
        summary.odometry,
        summary.undecodable
    );
    eprintln!("{}", summary.stats.summary());
    eprintln!("{}", args.out.display());
    if let (Some(path), Some(timeline)) = (&args.html, &summary.timeline) {
        motion::save(timeline, &AnimationOptions::default(), path)?;
        eprintln!("{}", path.display());
    }
    Ok(())
}

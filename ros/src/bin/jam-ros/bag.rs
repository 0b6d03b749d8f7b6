//! `jam-ros bag`: a rosbag2 MCAP file replayed through the prediction stage, written back as
//! one bag with its predictions and a Foxglove scene (and, on request, jam's HTML viewer).

use crate::stage::{self, StageArgs};
use jam::Result;
use jam::sinks::render::motion::{self, AnimationOptions};
use jam_ros::bag::{self, ReplayOptions};
use std::path::PathBuf;

/// Warnings printed in full; the rest are counted.
const PRINTED_WARNINGS: usize = 20;

/// Arguments of `jam-ros bag`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The rosbag2 MCAP file to replay.
    pub input: PathBuf,
    /// The map the bag was recorded on, the weights, the partners.
    #[command(flatten)]
    pub stage: StageArgs,
    /// The output bag (MCAP): every input message, the predictions, and the Foxglove scene
    /// (lanes, boxes, predicted paths as foxglove_msgs/msg/SceneUpdate) that Foxglove's 3D
    /// panel shows as it is.
    #[arg(long)]
    pub out: PathBuf,
    /// Also write jam's HTML replay viewer of the cycles here.
    #[arg(long)]
    pub html: Option<PathBuf>,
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
    // No deadline: a replay predicts every pair.
    let (l2, mut node) = stage::node(&args.stage, None)?;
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

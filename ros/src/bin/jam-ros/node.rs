//! `jam-ros node`: the prediction stage live on DDS.

use crate::stage::{self, StageArgs};
use jam::{Error, Result};
use jam_ros::dds::{self, DdsNode, DdsOptions};
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

/// The highest DDS domain whose RTPS ports fit in 16 bits (ROS 2's limit too).
const MAX_DOMAIN: u16 = 232;

/// Arguments of `jam-ros node`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The map, the weights, the partners.
    #[command(flatten)]
    pub stage: StageArgs,
    /// The DDS domain (0..=232); default: $ROS_DOMAIN_ID, else 0.
    #[arg(long)]
    pub domain: Option<u16>,
    /// Keep all DDS traffic on 127.0.0.1: multicast and advertised locators on 127.0.0.1
    /// only, discovery of same-host peers by unicast to 127.0.0.1.
    #[arg(long)]
    pub localhost: bool,
    /// The network's time budget per cycle (ms); pairs that would not fit fall back to
    /// constant velocity.
    #[arg(long, default_value_t = 80)]
    pub deadline_ms: u64,
    /// The tracked objects' topic (autoware_perception_msgs/msg/TrackedObjects).
    #[arg(long, default_value = dds::TRACKED_TOPIC)]
    pub tracked_topic: String,
    /// The ego's odometry topic (nav_msgs/msg/Odometry).
    #[arg(long, default_value = dds::ODOMETRY_TOPIC)]
    pub odometry_topic: String,
    /// The predictions' topic (autoware_perception_msgs/msg/PredictedObjects).
    #[arg(long, default_value = dds::OUTPUT_TOPIC)]
    pub output_topic: String,
    /// Print the latency and fallback summary on stderr every this many seconds (0: only
    /// at the end).
    #[arg(long, default_value_t = 10.0)]
    pub report_every: f64,
    /// Exit after this many answered cycles (for tests).
    #[arg(long)]
    pub max_cycles: Option<usize>,
}

/// The domain: `--domain`, else `$ROS_DOMAIN_ID`, else 0; at most [`MAX_DOMAIN`].
fn domain(arg: Option<u16>) -> Result<u16> {
    let domain = match arg {
        Some(d) => d,
        None => match std::env::var("ROS_DOMAIN_ID") {
            Ok(text) if !text.trim().is_empty() => text.trim().parse().map_err(|_| {
                Error::Invalid(format!("ROS_DOMAIN_ID `{text}` is not a domain number"))
            })?,
            _ => 0,
        },
    };
    if domain > MAX_DOMAIN {
        return Err(Error::Invalid(format!(
            "DDS domain {domain} is over {MAX_DOMAIN} (its RTPS ports would not fit)"
        )));
    }
    Ok(domain)
}

/// Runs `jam-ros node`.
pub fn run(args: Args) -> Result<()> {
    if !(args.report_every.is_finite() && args.report_every >= 0.0) {
        return Err(Error::Invalid(format!(
            "--report-every {} is not a number of seconds >= 0",
            args.report_every
        )));
    }
    let options = DdsOptions {
        domain: domain(args.domain)?,
        localhost: args.localhost,
        tracked_topic: args.tracked_topic,
        odometry_topic: args.odometry_topic,
        output_topic: args.output_topic,
        report_every: (args.report_every > 0.0).then(|| Duration::from_secs_f64(args.report_every)),
        max_cycles: args.max_cycles,
    };

    // SIGINT / SIGTERM end the loop cleanly; a second one ends the process at once.
    let stop = Arc::new(AtomicBool::new(false));
    for signal in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        let registered = signal_hook::flag::register_conditional_shutdown(signal, 1, stop.clone())
            .and_then(|_| signal_hook::flag::register(signal, stop.clone()));
        if let Err(e) = registered {
            return Err(Error::Internal(format!(
                "installing the handler of signal {signal}: {e}"
            )));
        }
    }

    let deadline = Duration::from_millis(args.deadline_ms);
    let (_, mut node) = stage::node(&args.stage, Some(deadline))?;
    // One synthetic pair through the network: the first cycle's deadline has a cost estimate,
    // and the first forward pass's allocations are paid before any input.
    let took = node.warm_up()?;
    eprintln!("jam-ros: warm-up pair {:.1} ms", took.as_secs_f64() * 1e3);

    let dds = DdsNode::new(options)?;
    let o = dds.options();
    eprintln!(
        "jam-ros: domain {}{}: {} + {} -> {}",
        o.domain,
        if o.localhost { " (127.0.0.1 only)" } else { "" },
        o.tracked_topic,
        o.odometry_topic,
        o.output_topic
    );
    eprintln!("ready");
    dds.run(node, stop)?;
    Ok(())
}

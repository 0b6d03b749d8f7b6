//! `jam sumo-scenarios`: a SUMO network with its floating-car data → a TFRecord file of WOMD
//! `Scenario`s (9.1 s windows, each with its interacting pair), for every other command.

use jam::Result;
use jam::sinks::womd::ScenarioWriter;
use jam::sources::sumo::scenarios::{CutOptions, cut_window, window_starts};
use std::path::PathBuf;

/// Arguments of `jam sumo-scenarios`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The SUMO network (.net.xml).
    #[arg(long)]
    pub sumo_net: PathBuf,
    /// SUMO's floating-car data (`sumo --fcd-output`, 0.1 s steps).
    #[arg(long)]
    pub fcd: PathBuf,
    /// SUMO's traffic-light states (the `SaveTLSStates` or `SaveTLSSwitchStates` output);
    /// default: the network's fixed-time programs.
    #[arg(long)]
    pub tls: Option<PathBuf>,
    /// Route or additional files whose vTypes give the FCD types' classes and sizes (SUMO's
    /// built-in types need none).
    #[arg(long, num_args = 1..)]
    pub sumo_types: Vec<PathBuf>,
    /// Seconds between the starts of consecutive 9.1 s windows.
    #[arg(long, default_value_t = 5.0)]
    pub stride_s: f64,
    /// The scenarios' name: their ids are `<name>_<window start in ms>` (default: the
    /// network file's stem). Give each simulation of one network its own.
    #[arg(long)]
    pub name: Option<String>,
    /// The TFRecord file of `waymo.open_dataset.Scenario` protos to write.
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs `jam sumo-scenarios`.
pub fn run(args: Args) -> Result<()> {
    let net = crate::map::load_sumo(&args.sumo_net)?;
    let frames = crate::map::sumo_frames(&net, &args.fcd, args.tls.as_deref(), &args.sumo_types)?;
    let name = args
        .name
        .clone()
        .unwrap_or_else(|| crate::map::sumo_stem(&args.sumo_net));
    let starts = window_starts(
        &frames,
        &CutOptions {
            stride_s: args.stride_s,
        },
    )?;
    let mut out = ScenarioWriter::create(&args.out)?;
    let mut skipped = 0;
    for start in starts {
        match cut_window(&net, &frames, start, &name) {
            Some(s) => out.write(&s.input, &s.meta)?,
            None => skipped += 1,
        }
    }
    let written = out.written();
    out.finish()?;
    println!(
        "{}: {written} scenarios written, {skipped} windows skipped (no pair of agents valid \
         at all 91 steps)",
        args.out.display()
    );
    Ok(())
}

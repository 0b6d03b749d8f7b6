//! Predicts the joint futures of one scene and prints them.
//!
//! ```text
//! cargo run --release --example predict_scene                  # the shipped intersection
//! cargo run --release --example predict_scene -- --weights my.safetensors --scene my_scene.json
//! ```
//!
//! `--scene` takes a scene JSON (schema in `jam::sources::scene_file`) or a reference `.npz` pair file;
//! `--weights` a safetensors file or a reference `.pth` checkpoint. A picture of the scene and
//! its joint modes goes to `--picture` (default `predict_scene.png`).

use clap::Parser;
use jam::{Predictor, Scene};
use std::path::PathBuf;
use std::time::Instant;

#[derive(Parser)]
#[command(about = "Predict one scene's joint modes with JAM")]
struct Args {
    /// Weights (safetensors or .pth). Default: the shipped weights, trained on simulated
    /// traffic (weights/README.md).
    #[arg(long, default_value = concat!(env!("CARGO_MANIFEST_DIR"), "/weights/jam_sumo_f16.safetensors"))]
    weights: PathBuf,
    /// Scene (.json or reference .npz). Default: the shipped intersection.
    #[arg(long, default_value = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/intersection.json"))]
    scene: PathBuf,
    /// Where to write the picture of the prediction (.png or .svg).
    #[arg(long, default_value = "predict_scene.png")]
    picture: PathBuf,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = Args::parse();
    let device = candle_core::Device::Cpu;
    let predictor = Predictor::load(&args.weights, &device)?;
    let scene = match args.scene.extension().and_then(|e| e.to_str()) {
        Some("npz") => Scene::from_npz(&args.scene)?,
        _ => Scene::from_json(&args.scene)?,
    };
    // The first call warms up allocations; time the second.
    predictor.predict(&scene)?;
    let start = Instant::now();
    let modes = predictor.predict(&scene)?;
    let elapsed = start.elapsed();

    println!(
        "scene: {}",
        scene.meta.name.as_deref().unwrap_or("(unnamed)")
    );
    println!("weights: {}", args.weights.display());
    println!(
        "{} joint modes, most probable first (scene frame, metres):",
        modes.modes.len()
    );
    println!(
        "{:>4} {:>6}  {:8} {:^18}  {:^18}  {:^18}",
        "mode", "prob", "", "x, y @ 3 s", "x, y @ 5 s", "x, y @ 8 s"
    );
    for (rank, mode) in modes.modes.iter().enumerate() {
        for (a, agent) in mode.agents.iter().enumerate() {
            let at = |s: f32| match agent.at_seconds(s) {
                Some(p) => format!("({:7.2}, {:7.2})", p.x, p.y),
                None => format!("{:^18}", "-"),
            };
            let head = if a == 0 {
                format!("{:>4} {:>6.3}", rank + 1, mode.probability)
            } else {
                format!("{:>4} {:>6}", "", "")
            };
            println!("{head}  agent {a}: {}  {}  {}", at(3.0), at(5.0), at(8.0));
        }
    }
    println!("prediction took {:.1} ms", elapsed.as_secs_f64() * 1e3);

    let picture = jam::sinks::render::RenderInput::from_scene(&scene, Some(&modes));
    jam::sinks::render::save(
        &picture,
        &jam::sinks::render::RenderOptions::default(),
        &args.picture,
    )?;
    println!(
        "picture of the scene and its joint modes: {}",
        args.picture.display()
    );
    Ok(())
}

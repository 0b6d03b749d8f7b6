//! `jam render`: pictures of scenes and their predictions, one per agent pair.

use candle_core::Device;
use clap::ValueEnum;
use jam::render::{self, RenderInput, RenderOptions};
use jam::{Error, Predictor, Scene};
use std::path::{Path, PathBuf};

/// Draw scenes (map, agents, joint modes) as PNG and/or SVG pictures.
#[derive(clap::Args, Debug)]
#[command(group = clap::ArgGroup::new("input").required(true).multiple(true))]
pub struct Args {
    /// Scene JSON files (as written by `Scene::to_json`).
    #[arg(long, num_args = 1.., group = "input")]
    scene: Vec<PathBuf>,
    /// Agent-pair `.npz` files written by the reference preprocessing.
    #[arg(long, num_args = 1.., group = "input")]
    npz: Vec<PathBuf>,
    /// Model weights (`.safetensors`, or a reference `.pth` checkpoint) to predict with.
    #[arg(
        long,
        required_unless_present = "no_predict",
        conflicts_with = "no_predict"
    )]
    weights: Option<PathBuf>,
    /// Draw the scenes alone, without a prediction.
    #[arg(long)]
    no_predict: bool,
    /// Folder for the pictures (created if missing); each is named after its scene.
    #[arg(long)]
    out: PathBuf,
    /// Picture format.
    #[arg(long, value_enum, default_value_t = Format::Png)]
    format: Format,
    /// Picture width (px).
    #[arg(long, default_value_t = 800)]
    width: u32,
    /// Picture height (px).
    #[arg(long, default_value_t = 800)]
    height: u32,
    /// Scale (px per metre).
    #[arg(long, default_value_t = 5.0)]
    pixels_per_metre: f32,
    /// Leave out the legend and the scale bar.
    #[arg(long)]
    no_legend: bool,
}

/// Which pictures to write.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum Format {
    /// PNG only.
    Png,
    /// SVG only.
    Svg,
    /// Both.
    Both,
}

impl Format {
    fn extensions(self) -> &'static [&'static str] {
        match self {
            Format::Png => &["png"],
            Format::Svg => &["svg"],
            Format::Both => &["png", "svg"],
        }
    }
}

/// Reads every scene, predicts it unless `--no-predict`, and writes its pictures to `--out`.
pub fn run(args: Args) -> jam::Result<()> {
    let predictor = match &args.weights {
        Some(weights) if !args.no_predict => Some(Predictor::load(weights, &Device::Cpu)?),
        _ => None,
    };
    let options = RenderOptions {
        width: args.width,
        height: args.height,
        pixels_per_metre: args.pixels_per_metre,
        legend: !args.no_legend,
        ..RenderOptions::default()
    };
    std::fs::create_dir_all(&args.out).map_err(|e| Error::io(&args.out, e))?;

    let sources = args
        .scene
        .iter()
        .map(|p| (p, Source::Json))
        .chain(args.npz.iter().map(|p| (p, Source::Npz)));
    for (path, source) in sources {
        let scene = source.read(path)?;
        let prediction = match &predictor {
            Some(p) => Some(p.predict(&scene)?),
            None => None,
        };
        let picture = RenderInput::from_scene(&scene, prediction.as_ref());
        let stem = picture_stem(&scene, path);
        for extension in args.format.extensions() {
            let file = args.out.join(format!("{stem}.{extension}"));
            render::save(&picture, &options, &file)?;
            println!("{}", file.display());
        }
    }
    Ok(())
}

#[derive(Clone, Copy)]
enum Source {
    Json,
    Npz,
}

impl Source {
    fn read(self, path: &Path) -> jam::Result<Scene> {
        match self {
            Source::Json => Scene::from_json(path),
            Source::Npz => Scene::from_npz(path),
        }
    }
}

/// The scene's name, else the input file's stem, made safe as a file name.
fn picture_stem(scene: &Scene, path: &Path) -> String {
    let name = scene.meta.name.clone().unwrap_or_else(|| {
        path.file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "scene".into())
    });
    let safe: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "-_.".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect();
    if safe.is_empty() {
        "scene".into()
    } else {
        safe
    }
}

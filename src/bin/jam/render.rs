//! `jam render`: pictures of scenes and their predictions, one per agent pair: stills (PNG,
//! SVG) or animations over the pair's time (GIF, interactive HTML).
//!
//! Every input is drawn on its own: a scenario, pair or file that fails is reported on stderr
//! with its reason, the others are still drawn, and the command fails at the end.

use crate::predict::DEFAULT_WEIGHTS;
use candle_core::Device;
use clap::ValueEnum;
use jam::scene::scenario_pairs;
use jam::scene::{PairMode, ScenarioInput};
use jam::sinks::render::motion::{self, AnimationOptions, Timeline};
use jam::sinks::render::{self, RenderInput, RenderOptions};
use jam::{Error, Predictor, Result, Scene};
use std::path::{Path, PathBuf};

/// Draw scenes (map, agents, joint modes) as PNG and/or SVG pictures, or animate them (GIF,
/// self-contained interactive HTML).
#[derive(clap::Args, Debug)]
#[command(group = clap::ArgGroup::new("input").required(true).multiple(true))]
pub struct Args {
    /// WOMD Scenario TFRecords: one picture per pair `jam preprocess` would write, named
    /// after the pair, with the scenario's whole map and every agent.
    #[arg(long, num_args = 1.., group = "input")]
    scenario: Vec<PathBuf>,
    /// With --scenario: the test-style pair only.
    #[arg(long, requires = "scenario")]
    test_mode: bool,
    /// Scene JSON files (as written by `Scene::to_json`); the map is the scene's own lanes.
    #[arg(long, num_args = 1.., group = "input")]
    scene: Vec<PathBuf>,
    /// Agent-pair `.npz` files written by the reference preprocessing; the map is the pair's
    /// own lanes.
    #[arg(long, num_args = 1.., group = "input")]
    npz: Vec<PathBuf>,
    /// A Lanelet2 map (.osm): one picture per pair `jam predict --lanelet2` predicts, with the
    /// converted map, on the tracks of `--tracks` at `--at-ms`.
    #[arg(long, group = "input", requires_all = ["tracks", "at_ms"])]
    lanelet2: Option<PathBuf>,
    /// With --lanelet2: the map's origin LAT,LON for nodes without local_x/local_y.
    #[arg(long, requires = "lanelet2", value_parser = crate::map::parse_origin)]
    origin: Option<jam::sources::lanelet2::GeoOrigin>,
    /// With --lanelet2: INTERACTION track files (vehicle and/or pedestrian format).
    #[arg(long, num_args = 1.., requires = "lanelet2")]
    tracks: Vec<PathBuf>,
    /// With --lanelet2 or --sumo-net: the current time (the tracks' timestamp_ms; SUMO's
    /// time × 1000).
    #[arg(long, allow_negative_numbers = true)]
    at_ms: Option<i64>,
    /// A SUMO network (.net.xml): one picture per pair `jam predict --lanelet2` would
    /// predict, with the converted network, on the floating-car data `--fcd` at `--at-ms`.
    #[arg(long, group = "input", requires_all = ["fcd", "at_ms"])]
    sumo_net: Option<PathBuf>,
    /// With --sumo-net: SUMO's floating-car data (`sumo --fcd-output`, 0.1 s steps).
    #[arg(long, requires = "sumo_net")]
    fcd: Option<PathBuf>,
    /// With --sumo-net: SUMO's traffic-light states (`SaveTLSStates` or
    /// `SaveTLSSwitchStates` output); default: the network's fixed-time programs.
    #[arg(long, requires = "sumo_net")]
    tls: Option<PathBuf>,
    /// With --sumo-net: route or additional files whose vTypes give the FCD types' classes and
    /// sizes.
    #[arg(long, num_args = 1.., requires = "sumo_net")]
    sumo_types: Vec<PathBuf>,
    /// Model weights (`.safetensors`, or a reference `.pth` checkpoint) to predict with;
    /// default: the shipped weights, trained on simulated traffic.
    #[arg(long, default_value = DEFAULT_WEIGHTS, conflicts_with = "no_predict")]
    weights: PathBuf,
    /// Draw the scenes alone, without a prediction.
    #[arg(long)]
    no_predict: bool,
    /// Folder for the pictures (created if missing); each is named after its pair or scene.
    #[arg(long)]
    out: PathBuf,
    /// Picture format: stills (png, svg, both) or animations over the pair's time at 10 Hz
    /// (gif; html: a self-contained interactive viewer).
    #[arg(long, value_enum, default_value_t = Format::Png)]
    format: Format,
    /// Animations: frames per second (10 plays 10 Hz frames in real time).
    #[arg(long, default_value_t = 10.0)]
    fps: f32,
    /// Animations: the mode ranks shown (0 = most probable), e.g. `--modes 0,1,2`; default all.
    /// In HTML, the modes toggled on at first.
    #[arg(long, value_delimiter = ',', num_args = 1..)]
    modes: Option<Vec<usize>>,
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
    /// An animated GIF.
    Gif,
    /// A self-contained interactive HTML viewer.
    Html,
}

impl Format {
    fn extensions(self) -> &'static [&'static str] {
        match self {
            Format::Png => &["png"],
            Format::Svg => &["svg"],
            Format::Both => &["png", "svg"],
            Format::Gif => &["gif"],
            Format::Html => &["html"],
        }
    }

    fn is_animation(self) -> bool {
        matches!(self, Format::Gif | Format::Html)
    }
}

/// What one run needs to draw a picture: the predictor (unless `--no-predict`), the options,
/// the output folder and format, and the tally of pictures and failures.
struct Painter {
    predictor: Option<Predictor>,
    options: AnimationOptions,
    out: PathBuf,
    format: Format,
    drawn: usize,
    failed: usize,
}

impl Painter {
    /// The prediction of `scene`, or none under `--no-predict`.
    fn predict(&self, scene: &Scene) -> Result<Option<jam::JointModes>> {
        self.predictor
            .as_ref()
            .map(|p| p.predict(scene))
            .transpose()
    }

    /// Writes `picture` in every requested format as `<stem>.<extension>`, printing each path.
    fn write(&mut self, picture: &RenderInput, stem: &str) -> Result<()> {
        for extension in self.format.extensions() {
            let file = self.out.join(format!("{}.{extension}", safe_stem(stem)));
            render::save(picture, &self.options.picture, &file)?;
            println!("{}", file.display());
        }
        self.drawn += 1;
        Ok(())
    }

    /// Writes the animation of `timeline` as `<stem>.gif` or `<stem>.html`, printing the path.
    fn write_animation(&mut self, timeline: &Timeline, stem: &str) -> Result<()> {
        let bytes = match self.format {
            Format::Gif => motion::render_gif(timeline, &self.options)?,
            _ => motion::render_html(timeline, &self.options)?.into_bytes(),
        };
        for extension in self.format.extensions() {
            let file = self.out.join(format!("{}.{extension}", safe_stem(stem)));
            std::fs::write(&file, &bytes).map_err(|e| Error::io(&file, e))?;
            println!("{}", file.display());
        }
        self.drawn += 1;
        Ok(())
    }

    /// Reports a failure of `what` (none when the error names it already) on stderr.
    fn fail(&mut self, what: Option<&str>, error: &Error) {
        match what {
            Some(what) => eprintln!("error: {what}: {error}"),
            None => eprintln!("error: {error}"),
        }
        self.failed += 1;
    }

    /// One picture per pair of every scenario in the TFRecord `path`.
    fn scenario_file(&mut self, path: &Path, mode: PairMode) {
        let scenarios = match jam::sources::womd::read_scenarios(path) {
            Ok(s) => s,
            Err(e) => return self.fail(None, &e),
        };
        for scenario in scenarios {
            match scenario {
                Ok(scenario) => {
                    for warning in scenario.warnings() {
                        eprintln!("warning: {warning}");
                    }
                    self.scenario(&scenario, mode)
                }
                Err(e) => self.fail(None, &e),
            }
        }
    }

    /// One picture per pair of `scenario`, as [`scenario_pairs`] gives them.
    fn scenario(&mut self, scenario: &ScenarioInput, mode: PairMode) {
        let pairs = match scenario_pairs(scenario, mode) {
            Ok(p) => p,
            Err(e) => return self.fail(None, &e),
        };
        for pair in pairs {
            let result = pair.scene.and_then(|scene| {
                let prediction = self.predict(&scene)?;
                if self.format.is_animation() {
                    let timeline = Timeline::from_scenario(scenario, &scene, prediction.as_ref())?;
                    return self.write_animation(&timeline, &pair.name);
                }
                let picture = RenderInput::from_scenario(scenario, &scene, prediction.as_ref())?;
                self.write(&picture, &pair.name)
            });
            if let Err(e) = result {
                self.fail(Some(&pair.name), &e);
            }
        }
    }

    /// One picture per pair of the Lanelet2 map `path` with the tracks at `at_ms`.
    fn lanelet2(
        &mut self,
        path: &Path,
        origin: Option<jam::sources::lanelet2::GeoOrigin>,
        tracks: &[PathBuf],
        at_ms: i64,
    ) {
        let result = crate::map::lanelet2_scenario_at(path, origin, tracks, at_ms);
        self.pairs_at(path, result);
    }

    /// One picture per pair of the SUMO network `net` with the FCD at `at_ms`.
    fn sumo(&mut self, args: &Args, net: &Path, fcd: &Path) {
        let at_ms = args.at_ms.unwrap_or_default();
        let result =
            crate::map::sumo_scenario_at(net, fcd, args.tls.as_deref(), &args.sumo_types, at_ms);
        self.pairs_at(net, result);
    }

    /// One picture per pair of a scenario made from a map and tracks at a time.
    fn pairs_at(&mut self, path: &Path, result: Result<(ScenarioInput, Vec<[usize; 2]>)>) {
        use jam::scene::AgentPair;
        let (scenario, pairs) = match result {
            Ok(r) => r,
            Err(e) => return self.fail(Some(&path.display().to_string()), &e),
        };
        let builder = match jam::scene::SceneBuilder::new(&scenario) {
            Ok(b) => b,
            Err(e) => return self.fail(None, &e),
        };
        for [a, b] in pairs {
            let name = format!(
                "{}_{}_{}",
                scenario.scenario_id, scenario.tracks[a].id, scenario.tracks[b].id
            );
            let pair = AgentPair {
                agents: [a, b],
                interest: false,
            };
            let result = builder.scene(pair, PairMode::Test).and_then(|scene| {
                let prediction = self.predict(&scene)?;
                let picture = RenderInput::from_scenario(&scenario, &scene, prediction.as_ref())?;
                self.write(&picture, &name)
            });
            if let Err(e) = result {
                self.fail(Some(&name), &e);
            }
        }
    }

    /// The picture of one scene file, with the scene's own map.
    fn scene_file(&mut self, path: &Path, source: Source) {
        let result = source.read(path).and_then(|scene| {
            let prediction = self.predict(&scene)?;
            let stem = picture_stem(&scene, path);
            if self.format.is_animation() {
                let timeline = Timeline::from_scene(&scene, prediction.as_ref());
                return self.write_animation(&timeline, &stem);
            }
            let picture = RenderInput::from_scene(&scene, prediction.as_ref());
            self.write(&picture, &stem)
        });
        if let Err(e) = result {
            self.fail(Some(&path.display().to_string()), &e);
        }
    }
}

/// Draws every scenario pair and scene file (predicted unless `--no-predict`) to `--out`.
pub fn run(args: Args) -> Result<()> {
    let predictor = if args.no_predict {
        None
    } else {
        Some(Predictor::load(&args.weights, &Device::Cpu)?)
    };
    let options = AnimationOptions {
        picture: RenderOptions {
            width: args.width,
            height: args.height,
            pixels_per_metre: args.pixels_per_metre,
            legend: !args.no_legend,
            ..RenderOptions::default()
        },
        fps: args.fps,
        modes: args.modes.clone(),
    };
    std::fs::create_dir_all(&args.out).map_err(|e| Error::io(&args.out, e))?;
    let mut painter = Painter {
        predictor,
        options,
        out: args.out.clone(),
        format: args.format,
        drawn: 0,
        failed: 0,
    };

    let mode = if args.test_mode {
        PairMode::Test
    } else {
        PairMode::Training
    };
    for path in &args.scenario {
        painter.scenario_file(path, mode);
    }
    if let Some(path) = &args.lanelet2 {
        painter.lanelet2(
            path,
            args.origin,
            &args.tracks,
            args.at_ms.unwrap_or_default(),
        );
    }
    if let (Some(net), Some(fcd)) = (&args.sumo_net, &args.fcd) {
        painter.sumo(&args, net, fcd);
    }
    for path in &args.scene {
        painter.scene_file(path, Source::Json);
    }
    for path in &args.npz {
        painter.scene_file(path, Source::Npz);
    }
    if painter.failed > 0 {
        return Err(Error::Invalid(format!(
            "{} scenario(s), pair(s) or file(s) could not be drawn (see above); {} were drawn",
            painter.failed, painter.drawn
        )));
    }
    Ok(())
}

#[derive(Clone, Copy)]
enum Source {
    Json,
    Npz,
}

impl Source {
    fn read(self, path: &Path) -> Result<Scene> {
        match self {
            Source::Json => Scene::from_json(path),
            Source::Npz => Scene::from_npz(path),
        }
    }
}

/// The scene's name, else the input file's stem.
fn picture_stem(scene: &Scene, path: &Path) -> String {
    scene.meta.name.clone().unwrap_or_else(|| {
        path.file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default()
    })
}

/// `name` made safe as a file name: characters other than ASCII letters, digits and `-_.`
/// become `_`; an empty name becomes `scene`.
fn safe_stem(name: &str) -> String {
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

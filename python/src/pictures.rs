//! The pictures of `jam.render` and of the Jupyter displays of `jam.womd.Scenario`,
//! `jam.Prediction` and `jam.SessionPrediction`: stills (PNG, SVG) and animations (GIF, the
//! self-contained HTML viewer) of a scenario's pair, of a predicted scene or of a session
//! frame, in the format asked for.

use crate::errors::{IntoPy, invalid};
use jam::scene::{PairMode, ScenarioInput};
use jam::sinks::render::motion::{self, AnimationOptions, Timeline};
use jam::sinks::render::{RenderInput, RenderOptions, render_png, render_svg};
use jam::{Error, JointModes, Scene};
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The picture formats.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(crate) enum Format {
    Png,
    Svg,
    Gif,
    Html,
}

impl Format {
    fn parse(format: &str) -> Option<Format> {
        match format.to_ascii_lowercase().as_str() {
            "png" => Some(Format::Png),
            "svg" => Some(Format::Svg),
            "gif" => Some(Format::Gif),
            "html" => Some(Format::Html),
            _ => None,
        }
    }

    /// `format`, or an `InvalidInputError` listing the formats.
    pub(crate) fn read(py: Python<'_>, format: &str) -> PyResult<Format> {
        Format::parse(format).ok_or_else(|| {
            invalid(
                py,
                format!("format must be \"png\", \"svg\", \"gif\" or \"html\", not {format:?}"),
            )
        })
    }
}

/// The drawing options of `render`'s keyword arguments.
pub(crate) fn animation_options(
    width: u32,
    height: u32,
    pixels_per_metre: f32,
    fps: f32,
    modes: Option<Vec<usize>>,
    legend: bool,
) -> AnimationOptions {
    AnimationOptions {
        picture: RenderOptions {
            width,
            height,
            pixels_per_metre,
            legend,
            ..RenderOptions::default()
        },
        fps,
        modes,
    }
}

/// `scene` with its prediction `modes` (when given) in `format`, on the scene's own map:
/// the still of `RenderInput::from_scene` or the animation of `Timeline::from_scene`. `title`
/// replaces the scene's own (its name) when given.
pub(crate) fn scene_picture(
    scene: &Scene,
    modes: Option<&JointModes>,
    title: Option<String>,
    format: Format,
    options: &AnimationOptions,
) -> jam::Result<Vec<u8>> {
    match format {
        Format::Png | Format::Svg => {
            let mut still = RenderInput::from_scene(scene, modes);
            if title.is_some() {
                still.title = title;
            }
            if format == Format::Png {
                render_png(&still, &options.picture)
            } else {
                Ok(render_svg(&still, &options.picture)?.into_bytes())
            }
        }
        Format::Gif | Format::Html => {
            let mut timeline = Timeline::from_scene(scene, modes);
            if title.is_some() {
                timeline.title = title;
            }
            timeline_picture(&timeline, format, options)
        }
    }
}

/// `timeline` in `format`: the animation (GIF, HTML viewer), or its first frame as a still
/// (PNG, SVG).
pub(crate) fn timeline_picture(
    timeline: &Timeline,
    format: Format,
    options: &AnimationOptions,
) -> jam::Result<Vec<u8>> {
    match format {
        Format::Png => motion::render_frame_png(timeline, options, 0),
        Format::Svg => Ok(motion::render_frame_svg(timeline, options, 0)?.into_bytes()),
        Format::Gif => motion::render_gif(timeline, options),
        Format::Html => Ok(motion::render_html(timeline, options)?.into_bytes()),
    }
}

/// `bytes` written to `path` (then None), or as Python bytes.
pub(crate) fn deliver(
    py: Python<'_>,
    bytes: &[u8],
    path: Option<PathBuf>,
) -> PyResult<Option<Py<PyBytes>>> {
    match path {
        Some(path) => {
            write(&path, bytes).py(py)?;
            Ok(None)
        }
        None => Ok(Some(PyBytes::new(py, bytes).unbind())),
    }
}

/// What is drawn: a scenario's pair, or a scene file (`.json`, reference `.npz`).
pub(crate) enum Source {
    Scenario {
        input: Arc<ScenarioInput>,
        pair: usize,
        mode: PairMode,
    },
    File(PathBuf),
}

/// Draws `source` in `format`, predicted by `predictor` when given.
pub(crate) fn draw(
    source: &Source,
    format: Format,
    predictor: Option<&jam::Predictor>,
    options: &AnimationOptions,
) -> jam::Result<Vec<u8>> {
    let predict = |scene: &Scene| predictor.map(|p| p.predict(scene)).transpose();
    match source {
        Source::Scenario { input, pair, mode } => {
            let pairs = jam::scene::scenario_pairs(input, *mode)?;
            let count = pairs.len();
            let chosen = pairs.into_iter().nth(*pair).ok_or_else(|| {
                Error::Invalid(format!(
                    "scenario {} has {count} pair(s) in this mode; there is no pair {pair}",
                    input.scenario_id
                ))
            })?;
            let scene = chosen.scene?;
            let modes = predict(&scene)?;
            match format {
                Format::Png | Format::Svg => {
                    let still = RenderInput::from_scenario(input, &scene, modes.as_ref())?;
                    if format == Format::Png {
                        render_png(&still, &options.picture)
                    } else {
                        Ok(render_svg(&still, &options.picture)?.into_bytes())
                    }
                }
                Format::Gif | Format::Html => {
                    let timeline = Timeline::from_scenario(input, &scene, modes.as_ref())?;
                    timeline_picture(&timeline, format, options)
                }
            }
        }
        Source::File(path) => {
            let scene = match path.extension().and_then(|e| e.to_str()) {
                Some(e) if e.eq_ignore_ascii_case("npz") => Scene::from_npz(path)?,
                _ => Scene::from_json(path)?,
            };
            let modes = predict(&scene)?;
            scene_picture(&scene, modes.as_ref(), None, format, options)
        }
    }
}

fn write(path: &Path, bytes: &[u8]) -> jam::Result<()> {
    std::fs::write(path, bytes).map_err(|e| Error::io(path, e))
}

/// The scenario's first test-style pair, without a prediction, in `format`.
pub(crate) fn scenario_display(
    py: Python<'_>,
    input: Arc<ScenarioInput>,
    format: &str,
) -> PyResult<Vec<u8>> {
    let format = Format::parse(format).unwrap_or(Format::Png);
    let source = Source::Scenario {
        input,
        pair: 0,
        mode: PairMode::Test,
    };
    let options = AnimationOptions::default();
    py.detach(|| draw(&source, format, None, &options)).py(py)
}

/// `html` (a whole document) as an `<iframe srcdoc>`, so that a notebook runs its script in a
/// frame of its own.
pub(crate) fn iframe(html: &str, width: u32, height: u32) -> String {
    let escaped = html.replace('&', "&amp;").replace('"', "&quot;");
    format!(
        "<iframe srcdoc=\"{escaped}\" width=\"{}\" height=\"{}\" style=\"border:0\" \
         sandbox=\"allow-scripts\"></iframe>",
        width + 290,
        height + 60
    )
}

/// [`iframe`] with `caption` (plain text) above it when there is one.
pub(crate) fn captioned_iframe(
    caption: Option<&str>,
    html: &str,
    width: u32,
    height: u32,
) -> String {
    let frame = iframe(html, width, height);
    match caption {
        None => frame,
        Some(text) => {
            let text = text
                .replace('&', "&amp;")
                .replace('<', "&lt;")
                .replace('>', "&gt;");
            format!("<div style=\"font:13px sans-serif;margin:4px 0\">{text}</div>{frame}")
        }
    }
}

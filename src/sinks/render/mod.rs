//! Pictures of a scene and its prediction, as SVG or PNG.
//!
//! The flow: a source fills a [`RenderInput`] (the drawing model, all in the scene frame) —
//! [`RenderInput::from_scene`] from a [`crate::Scene`]'s own arrays (the map crop the model
//! sees), [`RenderInput::from_scenario`] from the scenario the scene was built from (its whole
//! map and every agent), each with an optional [`crate::JointModes`] — and [`render_svg`],
//! [`render_png`] or [`save`] draw it with plotters at a fixed metre scale, centred on the
//! predicted pair.
//!
//! ```no_run
//! use jam::sinks::render::{self, RenderInput, RenderOptions};
//! let scene = jam::Scene::from_json("examples/intersection.json")?;
//! let picture = RenderInput::from_scene(&scene, None);
//! render::save(&picture, &RenderOptions::default(), "scene.png")?;
//! # Ok::<(), jam::Error>(())
//! ```
//!
//! What is drawn, back to front: crosswalks, lane centre lines, road lines (yellow or grey,
//! dashed when broken), road edges (medians' brown-grey), stop signs, traffic-light states; the other agents (grey
//! boxes and histories); the ground truth (dashed); the joint modes, one hue per mode, agent 1
//! in a darker shade of agent 0's hue, opacity following the mode's probability; the two
//! target agents (agent 0 blue, agent 1 red, with a white halo) with their histories; a legend
//! with the mode probabilities (in a corner clear of the pair) and a scale bar. Features wholly outside the picture are skipped, so a
//! source may hand over a whole scenario's map.

mod draw;
mod font;
mod from_scenario;
mod from_scene;
mod input;
pub mod motion;
mod style;

pub use from_scenario::MAP_RADIUS;
/// The point type of the drawing model (re-exported so that sources need no `glam` of their own).
pub use glam::Vec2;
pub use input::{
    AgentKind, AgentRole, FeatureKind, MapFeature, MapLayer, RenderAgent, RenderInput, RenderMode,
    RoadEdgeKind, RoadLineKind, SignalMark, SignalState,
};
pub use style::{
    AGENT_0, AGENT_1, AGENT_OTHER, CROSSWALK, MODE_PALETTE, RenderOptions, STOP_SIGN, mode_colour,
    signal_colour,
};

use crate::error::{Error, Result};
use plotters::prelude::{BitMapBackend, IntoDrawingArea, SVGBackend};
use std::path::Path;

/// The largest picture side accepted (px).
pub const MAX_SIDE: u32 = 16_384;

fn check(options: &RenderOptions) -> Result<()> {
    let side_ok = |s: u32| (1..=MAX_SIDE).contains(&s);
    if !side_ok(options.width) || !side_ok(options.height) {
        return Err(Error::Invalid(format!(
            "picture size {} × {} px: each side must be 1..={MAX_SIDE}",
            options.width, options.height
        )));
    }
    let ppm = options.pixels_per_metre;
    if !(ppm.is_finite() && ppm > 0.0) {
        return Err(Error::Invalid(format!(
            "pixels per metre must be positive and finite, not {ppm}"
        )));
    }
    if let Some(c) = options.centre
        && !c.is_finite()
    {
        return Err(Error::Invalid(format!("view centre is not finite: {c}")));
    }
    Ok(())
}

/// The picture as an SVG document.
pub fn render_svg(input: &RenderInput, options: &RenderOptions) -> Result<String> {
    check(options)?;
    font::register()?;
    let mut svg = String::new();
    {
        let area =
            SVGBackend::with_string(&mut svg, (options.width, options.height)).into_drawing_area();
        draw::draw(&area, input, options)?;
    }
    Ok(svg)
}

/// The picture as a PNG file's bytes (8-bit RGB).
pub fn render_png(input: &RenderInput, options: &RenderOptions) -> Result<Vec<u8>> {
    check(options)?;
    font::register()?;
    let (w, h) = (options.width, options.height);
    let mut rgb = vec![0u8; w as usize * h as usize * 3];
    {
        let area = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        draw::draw(&area, input, options)?;
    }
    encode_png(&rgb, w, h)
}

fn encode_png(rgb: &[u8], width: u32, height: u32) -> Result<Vec<u8>> {
    let png_error = |e: png::EncodingError| Error::Render(format!("PNG encoding: {e}"));
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, width, height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().map_err(png_error)?;
    writer.write_image_data(rgb).map_err(png_error)?;
    writer.finish().map_err(png_error)?;
    Ok(bytes)
}

/// Writes the picture to `path`, as SVG or PNG by its extension (`.svg`, `.png`).
pub fn save(input: &RenderInput, options: &RenderOptions, path: impl AsRef<Path>) -> Result<()> {
    let path = path.as_ref();
    let extension = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let bytes = match extension.as_deref() {
        Some("svg") => render_svg(input, options)?.into_bytes(),
        Some("png") => render_png(input, options)?,
        _ => {
            return Err(Error::Invalid(format!(
                "{}: picture files must end in .svg or .png",
                path.display()
            )));
        }
    };
    std::fs::write(path, bytes).map_err(|e| Error::io(path, e))
}

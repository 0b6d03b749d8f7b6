//! [`render_frame_png`], [`render_frame_svg`]: one frame of a [`Timeline`] as a still picture,
//! drawn as the GIF draws that frame (the same map, agents, predictions as seen from that
//! frame, legend), without the GIF's palette.

use super::{AnimationOptions, Timeline, draw};
use crate::error::{Error, Result};
use crate::sinks::render::{check, draw::render_error, encode_png, font};
use plotters::coord::Shift;
use plotters::prelude::{BitMapBackend, DrawingArea, DrawingBackend, IntoDrawingArea, SVGBackend};

/// Checks the picture options (not the animation's frame rate or area limit: one frame is a
/// still), the timeline, and that it has frame `frame`.
fn checked(timeline: &Timeline, options: &AnimationOptions, frame: usize) -> Result<()> {
    check(&options.picture)?;
    timeline.validate()?;
    let n = timeline.frames.len();
    if frame >= n {
        return Err(Error::Invalid(format!(
            "frame {frame}: the timeline has {n} frame(s)"
        )));
    }
    font::register()
}

fn draw_still<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    timeline: &Timeline,
    options: &AnimationOptions,
    frame: usize,
) -> Result<()> {
    let view = draw::view(timeline, options);
    draw::draw_base(area, &view, timeline)?;
    draw::draw_frame(area, &view, timeline, frame, options)?;
    area.present().map_err(render_error)
}

/// Frame `frame` of `timeline` as a PNG file's bytes (8-bit RGB): what the animation shows at
/// that frame, at the options' size, scale and centre, with the legend when asked for.
///
/// ```no_run
/// use jam::sinks::render::motion::{self, AnimationOptions, Timeline};
/// let scene = jam::Scene::from_json("examples/intersection.json")?;
/// let timeline = Timeline::from_scene(&scene, None);
/// let png = motion::render_frame_png(&timeline, &AnimationOptions::default(), 10)?;
/// # Ok::<(), jam::Error>(())
/// ```
pub fn render_frame_png(
    timeline: &Timeline,
    options: &AnimationOptions,
    frame: usize,
) -> Result<Vec<u8>> {
    checked(timeline, options, frame)?;
    let (w, h) = (options.picture.width, options.picture.height);
    let mut rgb = vec![0u8; w as usize * h as usize * 3];
    {
        let area = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        draw_still(&area, timeline, options, frame)?;
    }
    encode_png(&rgb, w, h)
}

/// Frame `frame` of `timeline` as an SVG document (see [`render_frame_png`]).
pub fn render_frame_svg(
    timeline: &Timeline,
    options: &AnimationOptions,
    frame: usize,
) -> Result<String> {
    checked(timeline, options, frame)?;
    let mut svg = String::new();
    {
        let size = (options.picture.width, options.picture.height);
        let area = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        draw_still(&area, timeline, options, frame)?;
    }
    Ok(svg)
}

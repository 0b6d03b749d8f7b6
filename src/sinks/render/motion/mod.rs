//! Motion: a [`Timeline`] of frames at 10 Hz, drawn as an animated GIF ([`render_gif`]) or as a
//! self-contained interactive HTML viewer ([`render_html`]); one of its frames as a still
//! ([`render_frame_png`], [`render_frame_svg`]).
//!
//! The drawing model: a timeline holds the static map once, every track's state per frame, the
//! signal states per frame, and the predictions, each issued at one frame and shown in the
//! frames that refer to it ([`ShownPrediction`]), *as seen from that frame*: `elapsed` steps of
//! it have passed, so the modes unroll (the part already run is drawn bold, a marker at where
//! the mode puts the agent now, the rest lighter). A prediction is the network's joint modes or
//! a constant-velocity *fallback* with its reason, drawn dashed grey.
//!
//! Three sources fill it:
//! * [`Timeline::from_scenario`]: a WOMD scenario, a pair and its [`crate::JointModes`]: the
//!   history plays up to the current step, then the modes unroll while the other agents and the
//!   signals move with their logged states; the ground truth is dashed where known.
//! * [`Timeline::from_scene`]: a [`crate::Scene`] alone (only its 1.1 s of history is logged;
//!   afterwards every agent stays, faded, where it was last seen while the modes unroll).
//! * [`ReplayBuilder`]: frame by frame, what a stack observed ([`crate::session::Frame`]) and
//!   what it predicted then ([`ReplayPrediction`]).
//!
//! Every coordinate is in metres in one picture frame (a scene frame, or the map's axes
//! shifted to the replay's start for a replay), +y up; pixels follow
//! [`super::RenderOptions`]: `x_px = width / 2 + (x − centre.x) · ppm`, `y_px = height / 2 −
//! (y − centre.y) · ppm`, the centre being [`Timeline::focus`] unless the options name one.
//!
//! ```no_run
//! use jam::sinks::render::motion::{self, AnimationOptions, Timeline};
//! let scene = jam::Scene::from_json("examples/intersection.json")?;
//! let predictor = jam::Predictor::load("weights/jam_paper_f16.safetensors", &candle_core::Device::Cpu)?;
//! let modes = predictor.predict(&scene)?;
//! let timeline = Timeline::from_scene(&scene, Some(&modes));
//! let options = AnimationOptions::default();
//! let gif: Vec<u8> = motion::render_gif(&timeline, &options)?;
//! motion::save(&timeline, &options, "scene.html")?; // or .gif
//! # Ok::<(), jam::Error>(())
//! ```

mod draw;
mod gif;
mod html;
mod replay;
mod scenario;
mod still;

pub use draw::FALLBACK;
pub use gif::render_gif;
pub use html::render_html;
pub use replay::{ReplayBuilder, ReplayMode, ReplayPrediction, Unplaced};
pub use still::{render_frame_png, render_frame_svg};

use super::input::{AgentKind, AgentRole, MapLayer, RenderMode, SignalMark};
use super::style::RenderOptions;
use crate::error::{Error, Result};
use glam::Vec2;
use std::path::Path;

/// Writes the animation of `timeline` to `path`, as a GIF or the HTML viewer by its extension
/// (`.gif`, `.html` or `.htm`).
pub fn save(timeline: &Timeline, options: &AnimationOptions, path: impl AsRef<Path>) -> Result<()> {
    let path = path.as_ref();
    let extension = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let bytes = match extension.as_deref() {
        Some("gif") => render_gif(timeline, options)?,
        Some("html" | "htm") => render_html(timeline, options)?.into_bytes(),
        _ => {
            return Err(Error::Invalid(format!(
                "{}: animation files must end in .gif or .html",
                path.display()
            )));
        }
    };
    std::fs::write(path, bytes).map_err(|e| Error::io(path, e))
}

pub use crate::scene::STEP_SECONDS;

/// A sequence of frames to animate.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Timeline {
    /// A title for the legend (e.g. the pair's name).
    pub title: Option<String>,
    /// The static map; its `signals` are not used (each frame has its own).
    pub map: MapLayer,
    /// The frames, in time order.
    pub frames: Vec<TimelineFrame>,
    /// Every agent, with its state in each frame.
    pub tracks: Vec<TimelineTrack>,
    /// Every prediction, referred to by the frames that show it.
    pub predictions: Vec<TimelinePrediction>,
    /// The point the view centres on by default (the predicted pair at its issue time).
    pub focus: Vec2,
}

/// One instant.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TimelineFrame {
    /// Time (s; for a scenario the scenario time, step × 0.1 s).
    pub time: f64,
    /// Traffic-light states now.
    pub signals: Vec<SignalMark>,
    /// The predictions this frame shows.
    pub predictions: Vec<ShownPrediction>,
}

/// A prediction as one frame shows it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ShownPrediction {
    /// Its index in [`Timeline::predictions`].
    pub prediction: usize,
    /// How many of its steps have passed at this frame (0: it was issued now).
    pub elapsed: usize,
}

/// One agent over the timeline.
#[derive(Clone, Debug, PartialEq)]
pub struct TimelineTrack {
    /// Its track id, when known (a scene's neighbours have none).
    pub id: Option<i64>,
    /// What it is.
    pub kind: AgentKind,
    /// Its part in the prediction (target agents are drawn in their colours, on top).
    pub role: AgentRole,
    /// Its state in each frame (`states[i]` for `frames[i]`; `None`: not there).
    pub states: Vec<Option<AgentPose>>,
}

/// An agent's state in one frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AgentPose {
    /// Box centre (m).
    pub position: Vec2,
    /// Heading (rad, counter-clockwise from +x).
    pub heading: f32,
    /// Box length (m).
    pub length: f32,
    /// Box width (m).
    pub width: f32,
    /// Speed (m/s).
    pub speed: f32,
    /// Whether it was observed in this frame; `false`: drawn faded where it was last seen.
    pub observed: bool,
}

/// Where a prediction came from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum PredictionSource {
    /// The network's joint modes.
    Network,
    /// A constant-velocity fallback, with the reason the network was not used.
    Fallback(String),
}

/// One prediction for one pair, issued at one frame.
#[derive(Clone, Debug, PartialEq)]
pub struct TimelinePrediction {
    /// The indices in [`Timeline::tracks`] of the pair's two agents.
    pub tracks: [usize; 2],
    /// The frame it was issued at (an index into [`Timeline::frames`]).
    pub issued: usize,
    /// Where the two agents were when it was issued (the paths start there).
    pub origin: [Vec2; 2],
    /// Network output or fallback.
    pub source: PredictionSource,
    /// The modes, most probable first; each trajectory's first point is 0.1 s after issue.
    pub modes: Vec<RenderMode>,
    /// The pair's logged future after issue, where known (drawn dashed).
    pub ground_truth: [Vec<Vec2>; 2],
}

/// How an animation is drawn.
#[derive(Clone, Debug, PartialEq)]
pub struct AnimationOptions {
    /// Frame size, scale, centre and legend, as for a still picture.
    pub picture: RenderOptions,
    /// Frames per second (10: real time for 10 Hz frames). A GIF's delay is a whole number of
    /// centiseconds: `round(100 / fps)`, at least 2.
    pub fps: f32,
    /// The mode ranks shown (0 = most probable); `None`: all. In the HTML viewer this is the
    /// initial set of the per-mode toggles.
    pub modes: Option<Vec<usize>>,
}

impl Default for AnimationOptions {
    /// 800 × 800 px at 5 px/m, 10 frames per second, all modes.
    fn default() -> Self {
        AnimationOptions {
            picture: RenderOptions::default(),
            fps: 10.0,
            modes: None,
        }
    }
}

/// [`crate::limits::MAX_ANIMATION_FRAMES`] exceeded by `value` frames of `input`.
pub(crate) fn too_many_frames(input: &str, value: usize) -> Error {
    Error::Limit {
        name: "MAX_ANIMATION_FRAMES",
        what: "the number of frames".into(),
        input: input.into(),
        value: value as u64,
        limit: crate::limits::MAX_ANIMATION_FRAMES,
    }
}

impl AnimationOptions {
    /// The GIF frame delay (cs).
    pub fn delay_centiseconds(&self) -> u16 {
        (100.0 / self.fps).round().clamp(2.0, 6000.0) as u16
    }

    /// Whether mode `rank` is shown.
    pub fn shows_mode(&self, rank: usize) -> bool {
        self.modes.as_ref().is_none_or(|m| m.contains(&rank))
    }

    fn check(&self) -> Result<()> {
        super::check(&self.picture)?;
        let pixels = u64::from(self.picture.width) * u64::from(self.picture.height);
        if pixels > crate::limits::MAX_ANIMATION_PIXELS {
            return Err(Error::Limit {
                name: "MAX_ANIMATION_PIXELS",
                what: "the frame's area (px)".into(),
                input: format!(
                    "an animation of {} × {} px",
                    self.picture.width, self.picture.height
                ),
                value: pixels,
                limit: crate::limits::MAX_ANIMATION_PIXELS,
            });
        }
        if !(self.fps.is_finite() && (0.02..=50.0).contains(&self.fps)) {
            return Err(Error::Invalid(format!(
                "frame rate {} fps: must be between 0.02 and 50",
                self.fps
            )));
        }
        Ok(())
    }
}

impl Timeline {
    /// Checks that the frames, tracks and predictions refer to each other consistently and
    /// that every coordinate is finite.
    pub fn validate(&self) -> Result<()> {
        let n = self.frames.len();
        if n == 0 {
            return Err(Error::Invalid("the timeline has no frames".into()));
        }
        if n as u64 > crate::limits::MAX_ANIMATION_FRAMES {
            return Err(too_many_frames("the timeline", n));
        }
        if !self.focus.is_finite() {
            return Err(Error::Invalid(format!(
                "timeline focus is not finite: {}",
                self.focus
            )));
        }
        if let Some(f) = self.frames.iter().position(|f| !f.time.is_finite()) {
            return Err(Error::Invalid(format!(
                "timeline frame {f}: time is not finite"
            )));
        }
        for (i, pair) in self.frames.windows(2).enumerate() {
            if pair[1].time.partial_cmp(&pair[0].time) != Some(std::cmp::Ordering::Greater) {
                return Err(Error::Invalid(format!(
                    "timeline frame {}: time {} does not come after {}",
                    i + 1,
                    pair[1].time,
                    pair[0].time
                )));
            }
        }
        for (t, track) in self.tracks.iter().enumerate() {
            if track.states.len() != n {
                return Err(Error::Invalid(format!(
                    "timeline track {t}: {} states for {n} frames",
                    track.states.len()
                )));
            }
            let finite = |s: &AgentPose| {
                s.position.is_finite()
                    && [s.heading, s.length, s.width, s.speed]
                        .iter()
                        .all(|v| v.is_finite())
            };
            if let Some(f) = track
                .states
                .iter()
                .position(|s| s.as_ref().is_some_and(|s| !finite(s)))
            {
                return Err(Error::Invalid(format!(
                    "timeline track {t}: a non-finite state in frame {f}"
                )));
            }
        }
        for (p, prediction) in self.predictions.iter().enumerate() {
            if prediction.tracks.iter().any(|&t| t >= self.tracks.len()) || prediction.issued >= n {
                return Err(Error::Invalid(format!(
                    "timeline prediction {p} names a track or frame that does not exist"
                )));
            }
            let points = prediction
                .modes
                .iter()
                .flat_map(|m| m.trajectories.iter().flatten())
                .chain(prediction.ground_truth.iter().flatten())
                .chain(prediction.origin.iter());
            if points.clone().any(|q| !q.is_finite())
                || prediction.modes.iter().any(|m| !m.probability.is_finite())
            {
                return Err(Error::Invalid(format!(
                    "timeline prediction {p}: a non-finite point or probability"
                )));
            }
        }
        for (f, frame) in self.frames.iter().enumerate() {
            if frame
                .predictions
                .iter()
                .any(|s| s.prediction >= self.predictions.len())
            {
                return Err(Error::Invalid(format!(
                    "timeline frame {f} shows a prediction that does not exist"
                )));
            }
        }
        Ok(())
    }

    /// The view centre for `options`: theirs, else [`Timeline::focus`].
    pub fn centre(&self, options: &RenderOptions) -> Vec2 {
        options.centre.unwrap_or(self.focus)
    }
}

//! [`render_html`]: a [`Timeline`] as one self-contained HTML file: the viewer's script and
//! style (`src/sinks/render/viewer/`, embedded at build time) and the timeline as inline JSON;
//! nothing is fetched when it is viewed.

use super::{
    AnimationOptions, PredictionSource, Timeline, TimelineFrame, TimelinePrediction, TimelineTrack,
};
use crate::error::{Error, Result};
use crate::sinks::render::input::{AgentKind, AgentRole, FeatureKind, MapFeature, SignalState};
use crate::sinks::render::style;
use glam::Vec2;
use plotters::style::RGBColor;
use serde::Serialize;

const VIEWER_JS: &str = include_str!("../viewer/viewer.js");
const VIEWER_CSS: &str = include_str!("../viewer/viewer.css");
/// Map polylines are simplified to within this distance (m) of the original.
const SIMPLIFY: f32 = 0.05;

/// The viewer of `timeline` as an HTML document: the map, agents and predictions as SVG, a
/// time slider with play/pause, a toggle per mode (the modes of
/// [`AnimationOptions::modes`] on at first), hover details (track id, type, speed), zoom
/// (wheel) and pan (drag), a scale bar and the legend. The view opens at
/// `options.picture`'s size, scale and centre; its state lives in the URL fragment,
/// `#t=35&modes=0,2` (frame index; mode ranks from 0, most probable first), so that a link
/// opens the same view.
pub fn render_html(timeline: &Timeline, options: &AnimationOptions) -> Result<String> {
    options.check()?;
    timeline.validate()?;
    let data = Data::new(timeline, options);
    let json = serde_json::to_string(&data)
        .map_err(|e| Error::Render(format!("viewer data: {e}")))?
        // Inside a <script> element: no `</script>` (nor `<!--`) can occur.
        .replace('<', "\\u003c");
    let title = escape(timeline.title.as_deref().unwrap_or("jam"));
    Ok(format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <title>{title} · jam</title>\n<style>\n{VIEWER_CSS}</style>\n</head>\n<body>\n\
         <div id=\"jam-viewer\"></div>\n\
         <script type=\"application/json\" id=\"jam-data\">{json}</script>\n\
         <script>\n{VIEWER_JS}</script>\n</body>\n</html>\n"
    ))
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn hex(c: RGBColor) -> String {
    format!("#{:02x}{:02x}{:02x}", c.0, c.1, c.2)
}

/// Metres rounded to the centimetre (what the viewer needs, and a third of the bytes).
fn cm(v: f32) -> f64 {
    (f64::from(v) * 100.0).round() / 100.0
}

fn flat(points: &[Vec2]) -> Vec<f64> {
    points.iter().flat_map(|p| [cm(p.x), cm(p.y)]).collect()
}

/// The viewer's input (field names are the script's).
#[derive(Serialize)]
struct Data {
    title: Option<String>,
    width: u32,
    height: u32,
    ppm: f32,
    centre: [f64; 2],
    fps: f32,
    modes_on: Vec<usize>,
    times: Vec<f64>,
    map: Vec<Feature>,
    stops: Vec<f64>,
    /// Per frame: x, y, colour index into `style.signals`, arrow (0/1), flat.
    signals: Vec<Vec<f64>>,
    tracks: Vec<Track>,
    predictions: Vec<Prediction>,
    /// Per frame: [prediction, elapsed] pairs.
    shown: Vec<Vec<[usize; 2]>>,
    style: Style,
}

#[derive(Serialize)]
struct Feature {
    /// Stroke colour.
    c: String,
    /// Stroke width (px).
    w: u32,
    /// Dashed.
    d: bool,
    /// Closed and filled (crosswalks).
    f: bool,
    /// x, y, x, y, ...
    p: Vec<f64>,
}

#[derive(Serialize)]
struct Track {
    id: Option<i64>,
    kind: &'static str,
    /// 0 agent 0, 1 agent 1, 2 other.
    role: u8,
    /// Per frame: null, or [x, y, heading (centirad), length, width, speed, observed (0/1)].
    s: Vec<Option<[f64; 7]>>,
}

#[derive(Serialize)]
struct Prediction {
    tracks: [usize; 2],
    issued: usize,
    origin: [f64; 4],
    fallback: Option<String>,
    /// Per mode: probability and the two flat trajectories.
    modes: Vec<Mode>,
    gt: [Vec<f64>; 2],
}

#[derive(Serialize)]
struct Mode {
    p: f32,
    a: [Vec<f64>; 2],
}

#[derive(Serialize)]
struct Style {
    background: String,
    agents: [String; 3],
    outlines: [String; 3],
    modes: Vec<[String; 2]>,
    ground_truth: String,
    fallback: String,
    stop_sign: String,
    signals: [String; 4],
    text: String,
}

impl Data {
    fn new(timeline: &Timeline, options: &AnimationOptions) -> Data {
        let centre = timeline.centre(&options.picture);
        let modes_count = timeline
            .predictions
            .iter()
            .map(|p| p.modes.len())
            .max()
            .unwrap_or(0);
        Data {
            title: timeline.title.clone(),
            width: options.picture.width,
            height: options.picture.height,
            ppm: options.picture.pixels_per_metre,
            centre: [f64::from(centre.x), f64::from(centre.y)],
            fps: options.fps,
            modes_on: (0..modes_count)
                .filter(|&r| options.shows_mode(r))
                .collect(),
            times: timeline
                .frames
                .iter()
                .map(|f| (f.time * 1000.0).round() / 1000.0)
                .collect(),
            map: timeline.map.features.iter().map(Feature::new).collect(),
            stops: flat(&timeline.map.stop_signs),
            signals: timeline.frames.iter().map(frame_signals).collect(),
            tracks: timeline.tracks.iter().map(Track::new).collect(),
            predictions: timeline.predictions.iter().map(Prediction::new).collect(),
            shown: timeline
                .frames
                .iter()
                .map(|f| {
                    f.predictions
                        .iter()
                        .map(|s| [s.prediction, s.elapsed])
                        .collect()
                })
                .collect(),
            style: Style::new(modes_count),
        }
    }
}

/// The three roles, in the order of the viewer's colour arrays (and [`Track::role`]).
const ROLES: [AgentRole; 3] = [AgentRole::Target0, AgentRole::Target1, AgentRole::Other];

impl Feature {
    /// A map feature, simplified, with its stroke.
    fn new(f: &MapFeature) -> Feature {
        let points = simplify(&f.points, SIMPLIFY);
        let (c, w, d, fill) = match f.kind {
            FeatureKind::Crosswalk => (style::CROSSWALK, 1, false, true),
            FeatureKind::LaneCentre => (style::LANE_CENTRE, 1, false, false),
            FeatureKind::RoadLine(k) => (style::road_line_colour(k), 1, k.is_broken(), false),
            FeatureKind::RoadEdge(k) => (style::road_edge_colour(k), 2, false, false),
        };
        Feature {
            c: hex(c),
            w,
            d,
            f: fill,
            p: flat(&points),
        }
    }
}

/// A frame's signals, flat: x, y, colour index into `style.signals`, arrow (0/1).
fn frame_signals(frame: &TimelineFrame) -> Vec<f64> {
    let colour = |s: SignalState| match s {
        SignalState::Stop | SignalState::ArrowStop | SignalState::FlashingStop => 0.0,
        SignalState::Caution | SignalState::ArrowCaution | SignalState::FlashingCaution => 1.0,
        SignalState::Go | SignalState::ArrowGo => 2.0,
        SignalState::Unknown => 3.0,
    };
    frame
        .signals
        .iter()
        .flat_map(|s| {
            [
                cm(s.position.x),
                cm(s.position.y),
                colour(s.state),
                f64::from(u8::from(s.state.is_arrow())),
            ]
        })
        .collect()
}

impl Track {
    fn new(t: &TimelineTrack) -> Track {
        Track {
            id: t.id,
            kind: match t.kind {
                AgentKind::Vehicle => "vehicle",
                AgentKind::Pedestrian => "pedestrian",
                AgentKind::Cyclist => "cyclist",
                AgentKind::Other => "other",
            },
            role: match t.role {
                AgentRole::Target0 => 0,
                AgentRole::Target1 => 1,
                AgentRole::Other => 2,
            },
            s: t.states
                .iter()
                .map(|s| {
                    s.map(|s| {
                        [
                            cm(s.position.x),
                            cm(s.position.y),
                            (f64::from(s.heading) * 100.0).round(),
                            cm(s.length),
                            cm(s.width),
                            cm(s.speed),
                            f64::from(u8::from(s.observed)),
                        ]
                    })
                })
                .collect(),
        }
    }
}

impl Prediction {
    fn new(p: &TimelinePrediction) -> Prediction {
        Prediction {
            tracks: p.tracks,
            issued: p.issued,
            origin: [
                cm(p.origin[0].x),
                cm(p.origin[0].y),
                cm(p.origin[1].x),
                cm(p.origin[1].y),
            ],
            fallback: match &p.source {
                PredictionSource::Network => None,
                PredictionSource::Fallback(r) => Some(r.clone()),
            },
            modes: p
                .modes
                .iter()
                .map(|m| Mode {
                    p: (m.probability * 1e4).round() / 1e4,
                    a: [flat(&m.trajectories[0]), flat(&m.trajectories[1])],
                })
                .collect(),
            gt: [flat(&p.ground_truth[0]), flat(&p.ground_truth[1])],
        }
    }
}

impl Style {
    /// The colours the still pictures use, with a mode palette of at least `modes_count`.
    fn new(modes_count: usize) -> Style {
        let palette_len = style::MODE_PALETTE.len().max(modes_count);
        Style {
            background: hex(style::BACKGROUND),
            agents: ROLES.map(|r| hex(style::agent_colour(r))),
            outlines: ROLES.map(|r| hex(style::shade(style::agent_colour(r), 0.55))),
            modes: (0..palette_len)
                .map(|r| [hex(style::mode_colour(r, 0)), hex(style::mode_colour(r, 1))])
                .collect(),
            ground_truth: hex(style::GROUND_TRUTH),
            fallback: hex(super::draw::FALLBACK),
            stop_sign: hex(style::STOP_SIGN),
            signals: [
                SignalState::Stop,
                SignalState::Caution,
                SignalState::Go,
                SignalState::Unknown,
            ]
            .map(|s| hex(style::signal_colour(s))),
            text: hex(style::TEXT),
        }
    }
}

/// `points` with the points dropped that lie within `epsilon` of the line through their
/// neighbours kept (Ramer–Douglas–Peucker); the ends are kept.
fn simplify(points: &[Vec2], epsilon: f32) -> Vec<Vec2> {
    if points.len() < 3 {
        return points.to_vec();
    }
    let mut keep = vec![false; points.len()];
    keep[0] = true;
    keep[points.len() - 1] = true;
    let mut stack = vec![(0, points.len() - 1)];
    while let Some((a, b)) = stack.pop() {
        let (pa, pb) = (points[a], points[b]);
        let dir = pb - pa;
        let len = dir.length();
        let distance = |p: Vec2| {
            if len < 1e-6 {
                p.distance(pa)
            } else {
                (dir.perp_dot(p - pa) / len).abs()
            }
        };
        let farthest =
            (a + 1..b).max_by(|&i, &j| distance(points[i]).total_cmp(&distance(points[j])));
        if let Some(i) = farthest
            && distance(points[i]) > epsilon
        {
            keep[i] = true;
            stack.push((a, i));
            stack.push((i, b));
        }
    }
    points
        .iter()
        .zip(keep)
        .filter_map(|(&p, k)| k.then_some(p))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn simplify_keeps_corners_and_drops_collinear_points() {
        let line: Vec<Vec2> = (0..=10).map(|i| Vec2::new(i as f32, 0.0)).collect();
        assert_eq!(simplify(&line, 0.05), vec![line[0], line[10]]);
        let corner = vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(2.0, 0.0),
            Vec2::new(2.0, 1.0),
            Vec2::new(2.0, 2.0),
        ];
        assert_eq!(
            simplify(&corner, 0.05),
            vec![corner[0], corner[2], corner[4]]
        );
        // A bump of 4 cm stays under a 5 cm tolerance, one of 6 cm does not.
        let bump = |h: f32| vec![Vec2::ZERO, Vec2::new(1.0, h), Vec2::new(2.0, 0.0)];
        assert_eq!(simplify(&bump(0.04), 0.05).len(), 2);
        assert_eq!(simplify(&bump(0.06), 0.05).len(), 3);
    }

    #[test]
    fn text_cannot_close_the_script_or_the_title() {
        assert_eq!(escape("a<b>&\"c"), "a&lt;b&gt;&amp;&quot;c");
    }
}

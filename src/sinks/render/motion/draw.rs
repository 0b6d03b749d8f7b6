//! Drawing one frame of a [`Timeline`] on top of its static map, with the still picture's
//! primitives: signals, other agents, ground truth, predictions, target agents, legend.

use super::{AnimationOptions, PredictionSource, ShownPrediction, Timeline, TimelinePrediction};
use crate::error::Result;
use crate::sinks::render::draw::{
    self as still, Px, Row, Swatch, View, fill, opaque, render_error, stroke,
};
use crate::sinks::render::input::{AgentRole, RenderAgent};
use crate::sinks::render::style;
use glam::Vec2;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

/// Fallback predictions (constant velocity): dashed, in this slate grey (off the pure greys of
/// text and map, so that it is told apart in a GIF's palette too).
pub const FALLBACK: RGBColor = RGBColor(95, 95, 122);
/// Frames of trail behind an agent that is not a target (1 s).
const TRAIL_OTHER: usize = 10;
/// Frames of trail behind a target agent (at most).
const TRAIL_TARGET: usize = 200;
/// Opacity of an agent drawn where it was last seen.
const UNOBSERVED_ALPHA: f64 = 0.35;
/// The share of a mode's opacity its not-yet-reached part is drawn with.
const AHEAD_SHARE: f64 = 0.4;

/// The view of `timeline` for `options`.
pub(super) fn view(timeline: &Timeline, options: &AnimationOptions) -> View {
    View::centred(timeline.centre(&options.picture), &options.picture)
}

/// The static part: background, map features, stop signs.
pub(super) fn draw_base<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    view: &View,
    timeline: &Timeline,
) -> Result<()> {
    area.fill(&style::BACKGROUND).map_err(render_error)?;
    still::draw_map(area, view, &timeline.map)
}

/// The agent of `track` at frame `f` as the still picture's model, with its trail.
fn agent_at(timeline: &Timeline, track: usize, f: usize) -> Option<(RenderAgent, bool)> {
    let t = &timeline.tracks[track];
    let state = t.states[f]?;
    let trail = if t.role == AgentRole::Other {
        TRAIL_OTHER
    } else {
        TRAIL_TARGET
    };
    let history = t.states[f.saturating_sub(trail)..=f]
        .iter()
        .flatten()
        .filter(|s| s.observed)
        .map(|s| s.position)
        .collect();
    Some((
        RenderAgent {
            position: state.position,
            heading: state.heading,
            length: state.length,
            width: state.width,
            kind: t.kind,
            role: t.role,
            history,
        },
        state.observed,
    ))
}

/// Everything that changes from frame to frame, drawn over the base.
pub(super) fn draw_frame<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    view: &View,
    timeline: &Timeline,
    f: usize,
    options: &AnimationOptions,
) -> Result<()> {
    let frame = &timeline.frames[f];
    still::draw_signals(area, view, &frame.signals)?;
    let agents: Vec<(RenderAgent, bool)> = (0..timeline.tracks.len())
        .filter_map(|t| agent_at(timeline, t, f))
        .collect();
    for (agent, observed) in agents.iter().filter(|(a, _)| a.role == AgentRole::Other) {
        still::draw_history(area, view, agent)?;
        still::draw_box_faded(area, view, agent, alpha(*observed))?;
    }
    for shown in &frame.predictions {
        let p = &timeline.predictions[shown.prediction];
        draw_ground_truth(area, view, p)?;
    }
    for shown in &frame.predictions {
        draw_prediction(
            area,
            view,
            &timeline.predictions[shown.prediction],
            *shown,
            options,
        )?;
    }
    let targets: Vec<&(RenderAgent, bool)> = agents
        .iter()
        .filter(|(a, _)| a.role != AgentRole::Other)
        .collect();
    for (agent, _) in &targets {
        still::draw_history(area, view, agent)?;
    }
    for (agent, observed) in &targets {
        still::draw_box_faded(area, view, agent, alpha(*observed))?;
    }
    if options.picture.legend {
        still::draw_scale_bar(area, view)?;
        let keep_clear: Vec<Px> = targets.iter().map(|(a, _)| view.px(a.position)).collect();
        let rows = legend(timeline, view, f, options);
        still::draw_legend_rows(area, view, &rows, &keep_clear)?;
    }
    Ok(())
}

fn alpha(observed: bool) -> f64 {
    if observed { 1.0 } else { UNOBSERVED_ALPHA }
}

fn draw_ground_truth<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    view: &View,
    p: &TimelinePrediction,
) -> Result<()> {
    for (a, future) in p.ground_truth.iter().enumerate() {
        if future.is_empty() || !view.sees(future, 5.0) {
            continue;
        }
        let line: Vec<Vec2> = std::iter::once(p.origin[a])
            .chain(future.iter().copied())
            .collect();
        area.draw(&DashedPathElement::new(
            view.pxs(&line),
            7,
            5,
            stroke(opaque(style::GROUND_TRUTH), 2),
        ))
        .map_err(render_error)?;
    }
    Ok(())
}

/// Where mode trajectory `points` (from `origin`) has the agent after `elapsed` steps: `None`
/// at the issue time.
pub(super) fn head(points: &[Vec2], elapsed: usize) -> Option<Vec2> {
    if elapsed == 0 {
        return None;
    }
    points
        .get(elapsed.min(points.len()).checked_sub(1)?)
        .copied()
}

/// One prediction's shown modes, least probable first: the whole path at the issue frame;
/// later the part already run bold up to a marker at where the mode has the agent now, the
/// rest lighter. A fallback is dashed grey.
fn draw_prediction<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    view: &View,
    p: &TimelinePrediction,
    shown: ShownPrediction,
    options: &AnimationOptions,
) -> Result<()> {
    let fallback = matches!(p.source, PredictionSource::Fallback(_));
    let p_max = p.modes.iter().map(|m| m.probability).fold(0.0, f32::max);
    for (rank, mode) in p.modes.iter().enumerate().rev() {
        if !fallback && !options.shows_mode(rank) {
            continue;
        }
        let opacity = if fallback {
            0.9
        } else {
            style::mode_opacity(mode.probability, p_max)
        };
        for (a, future) in mode.trajectories.iter().enumerate() {
            let Some(&end) = future.last() else {
                continue;
            };
            let colour = if fallback {
                FALLBACK
            } else {
                style::mode_colour(rank, a)
            };
            let path: Vec<Vec2> = std::iter::once(p.origin[a])
                .chain(future.iter().copied())
                .collect();
            let split = shown.elapsed.min(future.len());
            let line = |points: &[Vec2], width: u32, share: f64| -> Result<()> {
                let s = stroke(style::with_alpha(colour, opacity * share), width);
                if points.len() < 2 {
                    return Ok(());
                }
                if fallback {
                    area.draw(&DashedPathElement::new(view.pxs(points), 6, 5, s))
                } else {
                    area.draw(&PathElement::new(view.pxs(points), s))
                }
                .map_err(render_error)
            };
            if split == 0 {
                line(&path, 2, 1.0)?;
                area.draw(&Circle::new(
                    view.px(end),
                    4,
                    fill(style::with_alpha(colour, opacity)),
                ))
                .map_err(render_error)?;
                continue;
            }
            line(&path[split..], 2, AHEAD_SHARE)?;
            area.draw(&Circle::new(
                view.px(end),
                3,
                fill(style::with_alpha(colour, opacity * AHEAD_SHARE)),
            ))
            .map_err(render_error)?;
            line(&path[..=split], 3, 1.0)?;
            if let Some(at) = head(future, shown.elapsed) {
                let at = view.px(at);
                area.draw(&Circle::new(at, 7, fill(opaque(WHITE))))
                    .map_err(render_error)?;
                area.draw(&Circle::new(at, 5, fill(opaque(colour))))
                    .map_err(render_error)?;
            }
        }
    }
    Ok(())
}

/// The legend of frame `f`: title, time, agent key, ground truth, the map's marks in view,
/// fallbacks with their reasons, and the shown modes of the first network prediction with
/// their probabilities.
fn legend(timeline: &Timeline, view: &View, f: usize, options: &AnimationOptions) -> Vec<Row> {
    let frame = &timeline.frames[f];
    let mut rows = Vec::new();
    if let Some(title) = &timeline.title {
        rows.push(Row {
            label: title.chars().take(60).collect(),
            swatch: Swatch::None,
        });
    }
    let mut time = format!("t = {:.1} s", frame.time);
    let shown: Vec<&TimelinePrediction> = frame
        .predictions
        .iter()
        .map(|s| &timeline.predictions[s.prediction])
        .collect();
    if let Some(p) = shown.first()
        && p.issued != f
    {
        time.push_str(&format!(
            "  (predicted at {:.1} s)",
            timeline.frames[p.issued].time
        ));
    }
    rows.push(Row {
        label: time,
        swatch: Swatch::None,
    });
    let present = |role| {
        timeline
            .tracks
            .iter()
            .any(|t| t.role == role && t.states[f].is_some())
    };
    for (role, label) in [
        (AgentRole::Target0, "agent 0"),
        (AgentRole::Target1, "agent 1"),
        (AgentRole::Other, "other agents"),
    ] {
        if present(role) {
            rows.push(Row {
                label: label.into(),
                swatch: Swatch::Box(style::agent_colour(role)),
            });
        }
    }
    if shown
        .iter()
        .any(|p| p.ground_truth.iter().any(|g| !g.is_empty()))
    {
        rows.push(Row {
            label: "logged future".into(),
            swatch: Swatch::Dashed(style::GROUND_TRUTH),
        });
    }
    let in_view = |p: Vec2| view.sees(&[p], 1.5);
    if timeline.map.stop_signs.iter().any(|&p| in_view(p)) {
        rows.push(Row {
            label: "stop sign".into(),
            swatch: Swatch::StopSign,
        });
    }
    if frame.signals.iter().any(|s| in_view(s.position)) {
        rows.push(Row {
            label: "light: stop/caution/go".into(),
            swatch: Swatch::Signals,
        });
    }
    for p in &shown {
        if let PredictionSource::Fallback(reason) = &p.source {
            rows.push(Row {
                label: format!("fallback: {}", reason.chars().take(48).collect::<String>()),
                swatch: Swatch::Dashed(FALLBACK),
            });
        }
    }
    if let Some(p) = shown.iter().find(|p| p.source == PredictionSource::Network) {
        let p_max = p.modes.iter().map(|m| m.probability).fold(0.0, f32::max);
        for (rank, mode) in p.modes.iter().enumerate() {
            if options.shows_mode(rank) {
                rows.push(Row {
                    label: style::mode_label(rank, mode.probability),
                    swatch: Swatch::Mode(rank, style::mode_opacity(mode.probability, p_max)),
                });
            }
        }
        let others = shown
            .iter()
            .filter(|q| q.source == PredictionSource::Network)
            .count()
            - 1;
        if others > 0 {
            rows.push(Row {
                label: format!("(+{others} more pairs)"),
                swatch: Swatch::None,
            });
        }
    }
    rows
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_head_follows_the_elapsed_steps() {
        let points: Vec<Vec2> = (1..=5).map(|i| Vec2::new(i as f32, 0.0)).collect();
        assert_eq!(head(&points, 0), None);
        assert_eq!(head(&points, 1), Some(Vec2::new(1.0, 0.0)));
        assert_eq!(head(&points, 3), Some(Vec2::new(3.0, 0.0)));
        // After the horizon the head stays at the end.
        assert_eq!(head(&points, 9), Some(Vec2::new(5.0, 0.0)));
        assert_eq!(head(&[], 3), None);
    }
}

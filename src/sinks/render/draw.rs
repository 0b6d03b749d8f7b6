//! Drawing a [`RenderInput`] on any plotters back end, back to front: map, other agents,
//! ground truth, joint modes, target agents, legend.

use super::input::{
    AgentRole, FeatureKind, MapLayer, RenderAgent, RenderInput, SignalMark, SignalState,
};
use super::style::{self, RenderOptions};
use crate::error::{Error, Result};
use glam::Vec2;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// The one font, registered with plotters under this family name (see [`super::font`]).
const FONT: &str = "monospace";
/// Legend text size (px).
const TEXT_SIZE: f64 = 15.0;
/// Legend line height (px).
const LINE: i32 = 20;
/// Smallest drawn box side (px), so that pedestrians stay visible: other agents, targets.
const MIN_BOX_PX: [f32; 2] = [4.0, 10.0];
/// Width of the white halo around a target agent's box (px), which keeps it readable on top
/// of its own modes.
const HALO_PX: f32 = 2.0;
/// Space kept between the legend and a target agent (px).
const LEGEND_CLEARANCE: i32 = 12;
/// The largest radius of a stop-sign or signal mark (px).
const MARK_RADIUS_PX: f32 = 7.0;

pub(super) type Px = (i32, i32);

/// Maps scene-frame metres to pixels: fixed scale, +y up, `centre` at the picture's centre.
pub(super) struct View {
    pub(super) centre: Vec2,
    pub(super) scale: f32,
    pub(super) size: Vec2,
}

impl View {
    fn new(input: &RenderInput, options: &RenderOptions) -> View {
        View::centred(options.centre.unwrap_or_else(|| input.focus()), options)
    }

    /// The view of `options`' size and scale with `centre` at the picture's centre.
    pub(super) fn centred(centre: Vec2, options: &RenderOptions) -> View {
        View {
            centre,
            scale: options.pixels_per_metre,
            size: Vec2::new(options.width as f32, options.height as f32),
        }
    }

    pub(super) fn px(&self, p: Vec2) -> Px {
        let d = (p - self.centre) * self.scale;
        let x = self.size.x / 2.0 + d.x;
        let y = self.size.y / 2.0 - d.y;
        // Clamped far outside the picture, so that a wild point cannot overflow.
        let limit = 1.0e6;
        (
            x.clamp(-limit, limit).round() as i32,
            y.clamp(-limit, limit).round() as i32,
        )
    }

    pub(super) fn pxs(&self, points: &[Vec2]) -> Vec<Px> {
        points.iter().map(|&p| self.px(p)).collect()
    }

    /// Whether any part of the points' bounding box (grown by `margin` m) is in the picture.
    pub(super) fn sees(&self, points: &[Vec2], margin: f32) -> bool {
        let Some(first) = points.first() else {
            return false;
        };
        let (lo, hi) = points
            .iter()
            .fold((*first, *first), |(lo, hi), &p| (lo.min(p), hi.max(p)));
        let half = self.size / (2.0 * self.scale) + Vec2::splat(margin);
        let (view_lo, view_hi) = (self.centre - half, self.centre + half);
        lo.x <= view_hi.x && hi.x >= view_lo.x && lo.y <= view_hi.y && hi.y >= view_lo.y
    }
}

pub(super) fn render_error(e: impl std::fmt::Display) -> Error {
    Error::Render(e.to_string())
}

pub(super) fn stroke(colour: RGBAColor, width: u32) -> ShapeStyle {
    ShapeStyle {
        color: colour,
        filled: false,
        stroke_width: width,
    }
}

pub(super) fn fill(colour: RGBAColor) -> ShapeStyle {
    ShapeStyle {
        color: colour,
        filled: true,
        stroke_width: 1,
    }
}

pub(super) fn opaque(c: RGBColor) -> RGBAColor {
    c.to_rgba()
}

/// Draws the whole picture on `area`.
pub(crate) fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    input: &RenderInput,
    options: &RenderOptions,
) -> Result<()> {
    let view = View::new(input, options);
    area.fill(&style::BACKGROUND).map_err(render_error)?;
    draw_map(area, &view, &input.map)?;
    draw_signals(area, &view, &input.map.signals)?;
    let (targets, others): (Vec<&RenderAgent>, Vec<&RenderAgent>) = input
        .agents
        .iter()
        .partition(|a| a.role != AgentRole::Other);
    for agent in &others {
        draw_history(area, &view, agent)?;
        draw_box(area, &view, agent)?;
    }
    draw_ground_truth(area, &view, input)?;
    draw_modes(area, &view, input)?;
    for agent in &targets {
        draw_history(area, &view, agent)?;
    }
    for agent in &targets {
        draw_box(area, &view, agent)?;
    }
    if options.legend {
        draw_scale_bar(area, &view)?;
        draw_legend(area, &view, input)?;
    }
    area.present().map_err(render_error)
}

/// The map's features and stop signs (not its signal states: [`draw_signals`]).
pub(super) fn draw_map<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    view: &View,
    map: &MapLayer,
) -> Result<()> {
    let features = &map.features;
    let of_kind = |pick: fn(&FeatureKind) -> bool| {
        features
            .iter()
            .filter(move |f| pick(&f.kind) && view.sees(&f.points, 1.0))
    };
    for f in of_kind(|k| *k == FeatureKind::Crosswalk) {
        let mut outline = view.pxs(&f.points);
        area.draw(&Polygon::new(
            outline.clone(),
            fill(style::with_alpha(style::CROSSWALK, 0.18)),
        ))
        .map_err(render_error)?;
        outline.push(outline[0]);
        area.draw(&PathElement::new(
            outline,
            stroke(opaque(style::CROSSWALK), 1),
        ))
        .map_err(render_error)?;
    }
    for f in of_kind(|k| *k == FeatureKind::LaneCentre) {
        area.draw(&PathElement::new(
            view.pxs(&f.points),
            stroke(opaque(style::LANE_CENTRE), 1),
        ))
        .map_err(render_error)?;
    }
    for f in of_kind(|k| matches!(k, FeatureKind::RoadLine(_))) {
        let FeatureKind::RoadLine(kind) = f.kind else {
            continue;
        };
        let line = stroke(opaque(style::road_line_colour(kind)), 1);
        if kind.is_broken() {
            area.draw(&DashedPathElement::new(view.pxs(&f.points), 6, 6, line))
        } else {
            area.draw(&PathElement::new(view.pxs(&f.points), line))
        }
        .map_err(render_error)?;
    }
    for f in of_kind(|k| matches!(k, FeatureKind::RoadEdge(_))) {
        let FeatureKind::RoadEdge(kind) = f.kind else {
            continue;
        };
        area.draw(&PathElement::new(
            view.pxs(&f.points),
            stroke(opaque(style::road_edge_colour(kind)), 2),
        ))
        .map_err(render_error)?;
    }
    // Marks are drawn when their centre is in the picture, or near enough for their rim.
    let mark_margin = MARK_RADIUS_PX / view.scale;
    for &p in &map.stop_signs {
        if view.sees(&[p], mark_margin) {
            draw_stop_sign(area, view.px(p))?;
        }
    }
    Ok(())
}

/// Traffic-light states, where the picture shows them.
pub(super) fn draw_signals<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    view: &View,
    signals: &[SignalMark],
) -> Result<()> {
    let mark_margin = MARK_RADIUS_PX / view.scale;
    for s in signals {
        if view.sees(&[s.position], mark_margin) {
            draw_signal(area, view.px(s.position), s.state)?;
        }
    }
    Ok(())
}

/// A red octagon with a white rim.
fn draw_stop_sign<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, at: Px) -> Result<()> {
    let octagon = |r: f32| -> Vec<Px> {
        (0..8)
            .map(|i| {
                let a = std::f32::consts::PI / 8.0 * (2 * i + 1) as f32;
                (
                    at.0 + (r * a.cos()).round() as i32,
                    at.1 + (r * a.sin()).round() as i32,
                )
            })
            .collect()
    };
    area.draw(&Polygon::new(octagon(7.0), fill(opaque(WHITE))))
        .map_err(render_error)?;
    area.draw(&Polygon::new(octagon(5.5), fill(opaque(style::STOP_SIGN))))
        .map_err(render_error)
}

/// A disc (a triangle for arrow states) in the state's colour with a dark rim.
fn draw_signal<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    at: Px,
    state: SignalState,
) -> Result<()> {
    let colour = opaque(style::signal_colour(state));
    let rim = opaque(RGBColor(40, 40, 40));
    if state.is_arrow() {
        let triangle = |r: i32| vec![(at.0, at.1 - r), (at.0 - r, at.1 + r), (at.0 + r, at.1 + r)];
        area.draw(&Polygon::new(triangle(7), fill(rim)))
            .map_err(render_error)?;
        area.draw(&Polygon::new(triangle(5), fill(colour)))
            .map_err(render_error)
    } else {
        area.draw(&Circle::new(at, 6, fill(rim)))
            .map_err(render_error)?;
        area.draw(&Circle::new(at, 4, fill(colour)))
            .map_err(render_error)
    }
}

pub(super) fn draw_history<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    view: &View,
    agent: &RenderAgent,
) -> Result<()> {
    if agent.history.len() < 2 || !view.sees(&agent.history, 5.0) {
        return Ok(());
    }
    let (alpha, width) = match agent.role {
        AgentRole::Other => (0.8, 1),
        _ => (0.6, 3),
    };
    let colour = style::with_alpha(style::agent_colour(agent.role), alpha);
    area.draw(&PathElement::new(
        view.pxs(&agent.history),
        stroke(colour, width),
    ))
    .map_err(render_error)
}

/// An oriented box with a lighter triangle in its front third showing the heading; a target
/// agent's box has a white halo.
fn draw_box<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    view: &View,
    agent: &RenderAgent,
) -> Result<()> {
    draw_box_faded(area, view, agent, 1.0)
}

/// [`draw_box`] at opacity `alpha` (an agent drawn where it was last seen is faded).
pub(super) fn draw_box_faded<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    view: &View,
    agent: &RenderAgent,
    alpha: f64,
) -> Result<()> {
    if !view.sees(&[agent.position], 10.0) {
        return Ok(());
    }
    let min = MIN_BOX_PX[usize::from(agent.role != AgentRole::Other)] / view.scale;
    let (half_l, half_w) = (agent.length.max(min) / 2.0, agent.width.max(min) / 2.0);
    let dir = Vec2::from_angle(agent.heading);
    let at =
        |along: f32, across: f32| view.px(agent.position + dir.rotate(Vec2::new(along, across)));
    let corners = vec![
        at(half_l, half_w),
        at(-half_l, half_w),
        at(-half_l, -half_w),
        at(half_l, -half_w),
    ];
    if agent.role != AgentRole::Other {
        let h = HALO_PX / view.scale;
        let halo = vec![
            at(half_l + h, half_w + h),
            at(-half_l - h, half_w + h),
            at(-half_l - h, -half_w - h),
            at(half_l + h, -half_w - h),
        ];
        area.draw(&Polygon::new(halo, fill(style::with_alpha(WHITE, alpha))))
            .map_err(render_error)?;
    }
    let colour = style::agent_colour(agent.role);
    area.draw(&Polygon::new(
        corners.clone(),
        fill(style::with_alpha(colour, alpha)),
    ))
    .map_err(render_error)?;
    let mut outline = corners;
    outline.push(outline[0]);
    area.draw(&PathElement::new(
        outline,
        stroke(style::with_alpha(style::shade(colour, 0.55), alpha), 1),
    ))
    .map_err(render_error)?;
    if 2.0 * half_l * view.scale >= 10.0 {
        let back = half_l * 0.4;
        let arrow = vec![
            at(half_l * 0.9, 0.0),
            at(back, half_w * 0.6),
            at(back, -half_w * 0.6),
        ];
        area.draw(&Polygon::new(
            arrow,
            fill(style::with_alpha(WHITE, 0.75 * alpha)),
        ))
        .map_err(render_error)?;
    }
    Ok(())
}

/// The polyline from target agent `a`'s current position through `points`.
fn from_target(input: &RenderInput, a: usize, points: &[Vec2]) -> Vec<Vec2> {
    let role = [AgentRole::Target0, AgentRole::Target1][a];
    input
        .target(role)
        .into_iter()
        .chain(points.iter().copied())
        .collect()
}

fn draw_ground_truth<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    view: &View,
    input: &RenderInput,
) -> Result<()> {
    for (a, future) in input.ground_truth.iter().enumerate() {
        if !view.sees(future, 5.0) {
            continue;
        }
        let line = from_target(input, a, future);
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

/// The joint modes, least probable first so the likeliest lie on top; each agent's line ends
/// in a dot.
fn draw_modes<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    view: &View,
    input: &RenderInput,
) -> Result<()> {
    let p_max = input
        .modes
        .iter()
        .map(|m| m.probability)
        .fold(0.0, f32::max);
    for (rank, mode) in input.modes.iter().enumerate().rev() {
        let alpha = style::mode_opacity(mode.probability, p_max);
        for (a, future) in mode.trajectories.iter().enumerate() {
            let Some(&end) = future.last() else {
                continue;
            };
            let colour = style::with_alpha(style::mode_colour(rank, a), alpha);
            let line = from_target(input, a, future);
            area.draw(&PathElement::new(view.pxs(&line), stroke(colour, 2)))
                .map_err(render_error)?;
            area.draw(&Circle::new(view.px(end), 4, fill(colour)))
                .map_err(render_error)?;
        }
    }
    Ok(())
}

/// A bar of a round length near 100 px, bottom left.
pub(super) fn draw_scale_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    view: &View,
) -> Result<()> {
    let metres = [1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0, 500.0]
        .into_iter()
        .rev()
        .find(|&m| m * view.scale <= 120.0)
        .unwrap_or(1.0);
    let length = (metres * view.scale).round() as i32;
    let (x0, y) = (16, view.size.y as i32 - 20);
    let text = text_style().pos(Pos::new(HPos::Left, VPos::Center));
    let label = format!("{metres} m");
    let (label_w, _) = area
        .estimate_text_size(&label, &text)
        .map_err(render_error)?;
    area.draw(&Rectangle::new(
        [
            (x0 - 6, y - 12),
            (x0 + length + 8 + label_w as i32 + 6, y + 12),
        ],
        fill(style::with_alpha(WHITE, 0.85)),
    ))
    .map_err(render_error)?;
    let ink = stroke(opaque(style::TEXT), 2);
    area.draw(&PathElement::new(vec![(x0, y), (x0 + length, y)], ink))
        .map_err(render_error)?;
    for x in [x0, x0 + length] {
        area.draw(&PathElement::new(vec![(x, y - 5), (x, y + 5)], ink))
            .map_err(render_error)?;
    }
    area.draw(&Text::new(label, (x0 + length + 8, y), text))
        .map_err(render_error)
}

fn text_style() -> TextStyle<'static> {
    TextStyle::from((FONT, TEXT_SIZE).into_font()).color(&style::TEXT)
}

/// One legend row: a swatch drawn by `swatch` in a 24 × LINE cell, then the label.
pub(super) struct Row {
    pub(super) label: String,
    pub(super) swatch: Swatch,
}

pub(super) enum Swatch {
    None,
    Box(RGBColor),
    Dashed(RGBColor),
    Mode(usize, f64),
    StopSign,
    Signals,
}

/// Where a `size` legend goes in the picture: the first of the top-left, top-right and
/// bottom-right corners whose box (grown by [`LEGEND_CLEARANCE`]) holds none of `keep_clear`
/// (the target agents' pixels); top left when every corner does.
fn legend_origin(size: (i32, i32), picture: (i32, i32), keep_clear: &[Px]) -> Px {
    let margin = 10;
    let corners = [
        (margin, margin),
        (picture.0 - size.0 - margin, margin),
        (picture.0 - size.0 - margin, picture.1 - size.1 - margin),
    ];
    let clear = |&(x, y): &Px| {
        let c = LEGEND_CLEARANCE;
        !keep_clear.iter().any(|&(px, py)| {
            (x - c..=x + size.0 + c).contains(&px) && (y - c..=y + size.1 + c).contains(&py)
        })
    };
    corners
        .into_iter()
        .find(|corner| corner.0 >= 0 && corner.1 >= 0 && clear(corner))
        .unwrap_or((margin, margin))
}

/// Title, agent key, the map marks shown and one row per joint mode with its probability, in a
/// corner clear of the target agents (see [`legend_origin`]).
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    view: &View,
    input: &RenderInput,
) -> Result<()> {
    let mut rows = Vec::new();
    if let Some(title) = &input.title {
        let title: String = title.chars().take(60).collect();
        rows.push(Row {
            label: title,
            swatch: Swatch::None,
        });
    }
    let has = |role| input.agents.iter().any(|a| a.role == role);
    for (role, label) in [
        (AgentRole::Target0, "agent 0"),
        (AgentRole::Target1, "agent 1"),
        (AgentRole::Other, "other agents"),
    ] {
        if has(role) {
            rows.push(Row {
                label: label.into(),
                swatch: Swatch::Box(style::agent_colour(role)),
            });
        }
    }
    if input.ground_truth.iter().any(|g| !g.is_empty()) {
        rows.push(Row {
            label: "ground truth".into(),
            swatch: Swatch::Dashed(style::GROUND_TRUTH),
        });
    }
    // The map's marks, when the picture shows any.
    let mark_margin = MARK_RADIUS_PX / view.scale;
    let shown = |p: Vec2| view.sees(&[p], mark_margin);
    if input.map.stop_signs.iter().any(|&p| shown(p)) {
        rows.push(Row {
            label: "stop sign".into(),
            swatch: Swatch::StopSign,
        });
    }
    if input.map.signals.iter().any(|s| shown(s.position)) {
        rows.push(Row {
            label: "light: stop/caution/go".into(),
            swatch: Swatch::Signals,
        });
    }
    let p_max = input
        .modes
        .iter()
        .map(|m| m.probability)
        .fold(0.0, f32::max);
    for (rank, mode) in input.modes.iter().enumerate() {
        rows.push(Row {
            label: style::mode_label(rank, mode.probability),
            swatch: Swatch::Mode(rank, style::mode_opacity(mode.probability, p_max)),
        });
    }
    let targets: Vec<Px> = input
        .agents
        .iter()
        .filter(|a| a.role != AgentRole::Other)
        .map(|a| view.px(a.position))
        .collect();
    draw_legend_rows(area, view, &rows, &targets)
}

/// A legend of `rows` in a corner clear of the pixels `keep_clear` (see [`legend_origin`]).
pub(super) fn draw_legend_rows<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    view: &View,
    rows: &[Row],
    keep_clear: &[Px],
) -> Result<()> {
    if rows.is_empty() {
        return Ok(());
    }
    let text = text_style().pos(Pos::new(HPos::Left, VPos::Center));
    let swatch_w = 28;
    let pad = 8;
    let mut text_w = 0;
    for row in rows {
        let (w, _) = area
            .estimate_text_size(&row.label, &text)
            .map_err(render_error)?;
        text_w = text_w.max(w as i32);
    }
    let width = pad + swatch_w + 6 + text_w + pad;
    let height = pad + LINE * rows.len() as i32 + pad;
    let picture = (view.size.x as i32, view.size.y as i32);
    let (x0, y0) = legend_origin((width, height), picture, keep_clear);
    area.draw(&Rectangle::new(
        [(x0, y0), (x0 + width, y0 + height)],
        fill(style::with_alpha(WHITE, 0.88)),
    ))
    .map_err(render_error)?;
    area.draw(&Rectangle::new(
        [(x0, y0), (x0 + width, y0 + height)],
        stroke(opaque(RGBColor(160, 160, 160)), 1),
    ))
    .map_err(render_error)?;

    for (i, row) in rows.iter().enumerate() {
        let y = y0 + pad + LINE * i as i32 + LINE / 2;
        let sx = x0 + pad;
        match row.swatch {
            Swatch::None => {}
            Swatch::Box(c) => area
                .draw(&Rectangle::new(
                    [(sx + 6, y - 5), (sx + swatch_w - 6, y + 5)],
                    fill(opaque(c)),
                ))
                .map_err(render_error)?,
            Swatch::Dashed(c) => area
                .draw(&DashedPathElement::new(
                    vec![(sx, y), (sx + swatch_w, y)],
                    6,
                    4,
                    stroke(opaque(c), 2),
                ))
                .map_err(render_error)?,
            Swatch::StopSign => draw_stop_sign(area, (sx + swatch_w / 2, y))?,
            Swatch::Signals => {
                let states = [SignalState::Stop, SignalState::Caution, SignalState::Go];
                for (i, state) in states.into_iter().enumerate() {
                    let at = (sx + 4 + 10 * i as i32, y);
                    area.draw(&Circle::new(at, 5, fill(opaque(RGBColor(40, 40, 40)))))
                        .map_err(render_error)?;
                    area.draw(&Circle::new(
                        at,
                        3,
                        fill(opaque(style::signal_colour(state))),
                    ))
                    .map_err(render_error)?;
                }
            }
            Swatch::Mode(rank, alpha) => {
                // The mode's family: agent 0's shade above, agent 1's below.
                for (a, dy) in [(0, -3), (1, 3)] {
                    let c = style::with_alpha(style::mode_colour(rank, a), alpha);
                    area.draw(&PathElement::new(
                        vec![(sx, y + dy), (sx + swatch_w, y + dy)],
                        stroke(c, 3),
                    ))
                    .map_err(render_error)?;
                }
            }
        }
        let tx = match row.swatch {
            Swatch::None => sx,
            _ => sx + swatch_w + 6,
        };
        area.draw(&Text::new(row.label.clone(), (tx, y), text.clone()))
            .map_err(render_error)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn view() -> View {
        View {
            centre: Vec2::new(10.0, 5.0),
            scale: 4.0,
            size: Vec2::new(200.0, 100.0),
        }
    }

    #[test]
    fn view_maps_metres_to_pixels_with_y_up() {
        let v = view();
        assert_eq!(v.px(Vec2::new(10.0, 5.0)), (100, 50));
        assert_eq!(v.px(Vec2::new(11.0, 5.0)), (104, 50));
        assert_eq!(v.px(Vec2::new(10.0, 6.0)), (100, 46));
        assert_eq!(v.px(Vec2::new(1.0e9, -1.0e9)), (1_000_000, 1_000_000));
    }

    #[test]
    fn legend_avoids_the_target_agents() {
        let (size, picture) = ((200, 100), (800, 600));
        assert_eq!(legend_origin(size, picture, &[(400, 300)]), (10, 10));
        // A target under the top-left corner's box, then under the top-right one's too.
        assert_eq!(legend_origin(size, picture, &[(100, 50)]), (590, 10));
        assert_eq!(
            legend_origin(size, picture, &[(100, 50), (700, 100)]),
            (590, 490)
        );
        // Within the clearance counts as under.
        assert_eq!(legend_origin(size, picture, &[(215, 50)]), (590, 10));
        assert_eq!(legend_origin(size, picture, &[(225, 50)]), (10, 10));
        // Nowhere clear: top left.
        let everywhere = [(100, 50), (700, 50), (700, 550)];
        assert_eq!(legend_origin(size, picture, &everywhere), (10, 10));
        // A legend wider than the picture stays top left.
        assert_eq!(legend_origin((900, 100), picture, &[(100, 50)]), (10, 10));
    }

    #[test]
    fn view_sees_what_overlaps_the_picture() {
        let v = view();
        // The picture spans x in -15..35 and y in -7.5..17.5.
        assert!(v.sees(&[Vec2::new(30.0, 0.0)], 0.0));
        assert!(!v.sees(&[Vec2::new(40.0, 0.0)], 0.0));
        assert!(v.sees(&[Vec2::new(40.0, 0.0)], 6.0));
        // A line crossing the picture with both ends outside.
        assert!(v.sees(&[Vec2::new(-100.0, 0.0), Vec2::new(100.0, 0.0)], 0.0));
        assert!(!v.sees(&[], 100.0));
    }
}

//! Picture options and the colour scheme.

use super::input::{AgentRole, RoadEdgeKind, RoadLineKind, SignalState};
use glam::Vec2;
use plotters::style::{RGBAColor, RGBColor};

/// How a picture is framed.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderOptions {
    /// Picture width (px).
    pub width: u32,
    /// Picture height (px).
    pub height: u32,
    /// The fixed scale (px per m).
    pub pixels_per_metre: f32,
    /// The scene-frame point at the picture's centre; `None` centres on the pair
    /// ([`super::RenderInput::focus`]).
    pub centre: Option<Vec2>,
    /// Whether to draw the legend (title, agents, mode probabilities) and the scale bar.
    pub legend: bool,
}

impl Default for RenderOptions {
    /// 800 × 800 px at 5 px/m: a 160 m square, enough for 8 s of most vehicles' futures.
    fn default() -> Self {
        RenderOptions {
            width: 800,
            height: 800,
            pixels_per_metre: 5.0,
            centre: None,
            legend: true,
        }
    }
}

/// The picture's background.
pub const BACKGROUND: RGBColor = RGBColor(255, 255, 255);
/// Lane centre lines.
pub const LANE_CENTRE: RGBColor = RGBColor(185, 185, 185);
/// White road lines (drawn grey on the white background).
pub const ROAD_LINE_WHITE: RGBColor = RGBColor(150, 150, 150);
/// Yellow road lines.
pub const ROAD_LINE_YELLOW: RGBColor = RGBColor(224, 168, 0);
/// Road edges (the road's boundary, or of unknown type).
pub const ROAD_EDGE: RGBColor = RGBColor(70, 70, 70);
/// Median edges.
pub const MEDIAN_EDGE: RGBColor = RGBColor(125, 105, 80);
/// Crosswalk outline; the fill is the same colour, mostly transparent.
pub const CROSSWALK: RGBColor = RGBColor(120, 120, 170);
/// Stop-sign marks.
pub const STOP_SIGN: RGBColor = RGBColor(200, 0, 0);
/// Ground-truth futures.
pub const GROUND_TRUTH: RGBColor = RGBColor(20, 20, 20);
/// Text.
pub const TEXT: RGBColor = RGBColor(30, 30, 30);

/// The box colour of target agent 0.
pub const AGENT_0: RGBColor = RGBColor(25, 80, 200);
/// The box colour of target agent 1.
pub const AGENT_1: RGBColor = RGBColor(205, 30, 30);
/// The box colour of every other agent.
pub const AGENT_OTHER: RGBColor = RGBColor(175, 175, 175);

/// Mode colours, most probable mode first; cycled when there are more modes. Hues away from
/// the two agents' blue and red.
pub const MODE_PALETTE: [RGBColor; 6] = [
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(23, 190, 207),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
];

/// The box colour of an agent with `role`.
pub fn agent_colour(role: AgentRole) -> RGBColor {
    match role {
        AgentRole::Target0 => AGENT_0,
        AgentRole::Target1 => AGENT_1,
        AgentRole::Other => AGENT_OTHER,
    }
}

/// The colour of mode `rank` (0 = most probable) for target agent `agent`: the mode's hue,
/// a darker shade of it for agent 1, so that one joint mode reads as one colour family.
pub fn mode_colour(rank: usize, agent: usize) -> RGBColor {
    let base = MODE_PALETTE[rank % MODE_PALETTE.len()];
    if agent == 0 { base } else { shade(base, 0.7) }
}

/// A mode's legend label: its rank from 0 (most probable first, as the HTML viewer's toggles,
/// its `#modes=` fragment and the order of the prediction JSON's `modes`) and its probability.
pub fn mode_label(rank: usize, p: f32) -> String {
    format!("mode {rank}  p = {p:.3}")
}

/// The opacity of a mode of probability `p` when the most probable has `p_max`: from 0.25 for
/// a negligible mode to 1 for the most probable.
pub fn mode_opacity(p: f32, p_max: f32) -> f64 {
    let share = if p_max > 0.0 { p / p_max } else { 1.0 };
    0.25 + 0.75 * f64::from(share.clamp(0.0, 1.0))
}

/// `c` scaled towards black by `factor` (1 = unchanged).
pub fn shade(c: RGBColor, factor: f32) -> RGBColor {
    let f = |v: u8| (f32::from(v) * factor).round().clamp(0.0, 255.0) as u8;
    RGBColor(f(c.0), f(c.1), f(c.2))
}

/// `c` with opacity `alpha`.
pub fn with_alpha(c: RGBColor, alpha: f64) -> RGBAColor {
    RGBAColor(c.0, c.1, c.2, alpha)
}

/// The colour of a road line.
pub fn road_line_colour(kind: RoadLineKind) -> RGBColor {
    if kind.is_yellow() {
        ROAD_LINE_YELLOW
    } else {
        ROAD_LINE_WHITE
    }
}

/// The colour of a road edge.
pub fn road_edge_colour(kind: RoadEdgeKind) -> RGBColor {
    match kind {
        RoadEdgeKind::Median => MEDIAN_EDGE,
        RoadEdgeKind::Boundary | RoadEdgeKind::Unknown => ROAD_EDGE,
    }
}

/// The colour of a traffic-light state.
pub fn signal_colour(state: SignalState) -> RGBColor {
    use SignalState::*;
    match state {
        Stop | ArrowStop | FlashingStop => RGBColor(220, 20, 20),
        Caution | ArrowCaution | FlashingCaution => RGBColor(240, 180, 0),
        Go | ArrowGo => RGBColor(20, 170, 40),
        Unknown => RGBColor(130, 130, 130),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn opacity_follows_probability() {
        assert_eq!(mode_opacity(0.4, 0.4), 1.0);
        assert_eq!(mode_opacity(0.0, 0.4), 0.25);
        assert!(mode_opacity(0.1, 0.4) < mode_opacity(0.2, 0.4));
        assert_eq!(mode_opacity(0.3, 0.0), 1.0);
    }

    #[test]
    fn medians_are_told_from_road_boundaries() {
        assert_eq!(road_edge_colour(RoadEdgeKind::from_womd(1)), ROAD_EDGE);
        assert_eq!(road_edge_colour(RoadEdgeKind::from_womd(2)), MEDIAN_EDGE);
        assert_eq!(road_edge_colour(RoadEdgeKind::from_womd(0)), ROAD_EDGE);
        assert_ne!(MEDIAN_EDGE, ROAD_EDGE);
    }

    #[test]
    fn a_joint_mode_is_one_colour_family() {
        for rank in 0..8 {
            let (a, b) = (mode_colour(rank, 0), mode_colour(rank, 1));
            assert_ne!(a, b, "the two agents are told apart");
            assert_eq!(b, shade(a, 0.7));
            assert_ne!(a, AGENT_0);
            assert_ne!(a, AGENT_1);
        }
        assert_ne!(mode_colour(0, 0), mode_colour(1, 0));
    }
}

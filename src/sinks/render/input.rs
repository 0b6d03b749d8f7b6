//! The drawing model: what a picture shows, independent of where it came from.
//!
//! Every coordinate is in metres in ONE frame, the scene frame (agent 0 at the current step at
//! the origin, facing +x; see [`crate::modes`]). A source with a global frame (a full WOMD map,
//! an autonomy stack's tracks) converts its points with [`crate::scene::Pose::to_scene`] before
//! filling these types.

use glam::Vec2;

/// Everything one picture shows.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RenderInput {
    /// A title drawn above the legend (e.g. the scene's name).
    pub title: Option<String>,
    /// The static map and the signal states at the current step.
    pub map: MapLayer,
    /// Agents at the current step, with their histories.
    pub agents: Vec<RenderAgent>,
    /// The predicted joint modes, most probable first (empty: no prediction drawn).
    pub modes: Vec<RenderMode>,
    /// Ground-truth futures of target agents 0 and 1 (valid steps only; empty: unknown).
    pub ground_truth: [Vec<Vec2>; 2],
}

/// The map: polylines and polygons with their kinds, and point features.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MapLayer {
    /// Lane centre lines, road lines, road edges and crosswalk polygons.
    pub features: Vec<MapFeature>,
    /// Stop-sign positions.
    pub stop_signs: Vec<Vec2>,
    /// Traffic-light states at the current step, each on a lane point (its stop point).
    pub signals: Vec<SignalMark>,
}

/// One map polyline (or polygon, for crosswalks) with its kind.
#[derive(Clone, Debug, PartialEq)]
pub struct MapFeature {
    /// What the points outline.
    pub kind: FeatureKind,
    /// The points in order; a crosswalk's polygon is closed implicitly.
    pub points: Vec<Vec2>,
}

/// The kinds of map polylines.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FeatureKind {
    /// A lane's centre line.
    LaneCentre,
    /// A painted road line.
    RoadLine(RoadLineKind),
    /// A road edge (a road's boundary or a median's).
    RoadEdge(RoadEdgeKind),
    /// A crosswalk polygon.
    Crosswalk,
}

/// Painted road-line types, as WOMD's `RoadLine.RoadLineType`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RoadLineKind {
    /// Type not known.
    Unknown,
    /// Broken single white.
    BrokenSingleWhite,
    /// Solid single white.
    SolidSingleWhite,
    /// Solid double white.
    SolidDoubleWhite,
    /// Broken single yellow.
    BrokenSingleYellow,
    /// Broken double yellow.
    BrokenDoubleYellow,
    /// Solid single yellow.
    SolidSingleYellow,
    /// Solid double yellow.
    SolidDoubleYellow,
    /// Passing double yellow.
    PassingDoubleYellow,
}

impl RoadLineKind {
    /// The kind of WOMD road-line type `t` (0..=8); other values read as unknown.
    pub fn from_womd(t: i32) -> Self {
        use RoadLineKind::*;
        match t {
            1 => BrokenSingleWhite,
            2 => SolidSingleWhite,
            3 => SolidDoubleWhite,
            4 => BrokenSingleYellow,
            5 => BrokenDoubleYellow,
            6 => SolidSingleYellow,
            7 => SolidDoubleYellow,
            8 => PassingDoubleYellow,
            _ => Unknown,
        }
    }

    /// Whether the line is yellow.
    pub fn is_yellow(self) -> bool {
        use RoadLineKind::*;
        matches!(
            self,
            BrokenSingleYellow
                | BrokenDoubleYellow
                | SolidSingleYellow
                | SolidDoubleYellow
                | PassingDoubleYellow
        )
    }

    /// Whether the line is broken (drawn dashed).
    pub fn is_broken(self) -> bool {
        use RoadLineKind::*;
        matches!(
            self,
            BrokenSingleWhite | BrokenSingleYellow | BrokenDoubleYellow
        )
    }
}

/// Road-edge types, as WOMD's `RoadEdge.RoadEdgeType`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RoadEdgeKind {
    /// Type not known.
    Unknown,
    /// The road's boundary (kerb).
    Boundary,
    /// A median's edge.
    Median,
}

impl RoadEdgeKind {
    /// The kind of WOMD road-edge type `t` (1 boundary, 2 median); other values read as
    /// unknown.
    pub fn from_womd(t: i32) -> Self {
        match t {
            1 => RoadEdgeKind::Boundary,
            2 => RoadEdgeKind::Median,
            _ => RoadEdgeKind::Unknown,
        }
    }
}

/// A traffic-light state at a lane point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SignalMark {
    /// Where the state is drawn (the lane's stop point).
    pub position: Vec2,
    /// The state at the current step.
    pub state: SignalState,
}

/// Traffic-light states, as WOMD's `TrafficSignalLaneState.State`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SignalState {
    /// State not known.
    Unknown,
    /// Red arrow.
    ArrowStop,
    /// Yellow arrow.
    ArrowCaution,
    /// Green arrow.
    ArrowGo,
    /// Red.
    Stop,
    /// Yellow.
    Caution,
    /// Green.
    Go,
    /// Flashing red.
    FlashingStop,
    /// Flashing yellow.
    FlashingCaution,
}

impl SignalState {
    /// The state of WOMD signal state `s` (0..=8); other values read as unknown.
    pub fn from_womd(s: i32) -> Self {
        use SignalState::*;
        match s {
            1 => ArrowStop,
            2 => ArrowCaution,
            3 => ArrowGo,
            4 => Stop,
            5 => Caution,
            6 => Go,
            7 => FlashingStop,
            8 => FlashingCaution,
            _ => Unknown,
        }
    }

    /// Whether the state is an arrow (drawn as a triangle rather than a disc).
    pub fn is_arrow(self) -> bool {
        matches!(
            self,
            SignalState::ArrowStop | SignalState::ArrowCaution | SignalState::ArrowGo
        )
    }
}

/// What an agent is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AgentKind {
    /// A vehicle.
    Vehicle,
    /// A pedestrian.
    Pedestrian,
    /// A cyclist.
    Cyclist,
    /// Type not known.
    Other,
}

impl AgentKind {
    /// The kind of scene / WOMD agent type `t` (1 vehicle, 2 pedestrian, 3 cyclist).
    pub fn from_type(t: i32) -> Self {
        match t {
            1 => AgentKind::Vehicle,
            2 => AgentKind::Pedestrian,
            3 => AgentKind::Cyclist,
            _ => AgentKind::Other,
        }
    }
}

/// An agent's part in the prediction.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AgentRole {
    /// Target agent 0 (the scene frame's origin).
    Target0,
    /// Target agent 1.
    Target1,
    /// Any other agent.
    Other,
}

/// One agent at the current step, drawn as an oriented box.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderAgent {
    /// Box centre (m).
    pub position: Vec2,
    /// Heading (rad, counter-clockwise from +x).
    pub heading: f32,
    /// Box length along the heading (m).
    pub length: f32,
    /// Box width across the heading (m).
    pub width: f32,
    /// What the agent is.
    pub kind: AgentKind,
    /// Its part in the prediction.
    pub role: AgentRole,
    /// Past positions, oldest first (valid steps only; may include the current one).
    pub history: Vec<Vec2>,
}

/// One predicted joint mode: a future for both target agents.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderMode {
    /// The scene-level probability.
    pub probability: f32,
    /// Future positions of target agents 0 and 1, first step first.
    pub trajectories: [Vec<Vec2>; 2],
}

impl RenderInput {
    /// The current position of the agent with `role`, if there is one.
    pub fn target(&self, role: AgentRole) -> Option<Vec2> {
        self.agents
            .iter()
            .find(|a| a.role == role)
            .map(|a| a.position)
    }

    /// Where a view centred on the pair looks: the midpoint of the two target agents (the one
    /// present, the origin when neither is).
    pub fn focus(&self) -> Vec2 {
        match (
            self.target(AgentRole::Target0),
            self.target(AgentRole::Target1),
        ) {
            (Some(a), Some(b)) => (a + b) / 2.0,
            (Some(a), None) | (None, Some(a)) => a,
            (None, None) => Vec2::ZERO,
        }
    }
}

//! [`RenderInput::from_scenario`]: a picture of one pair of a scenario with the scenario's whole
//! map and every agent, rather than the crop the model sees.
//!
//! The flow: the scene's pose takes every global point into the scene frame; the map features
//! within [`MAP_RADIUS`] of the pair are kept; every track valid at the current step becomes an
//! agent (the scene's two target agents found by track id); the targets' valid future steps are
//! the ground truth; the prediction is already in the scene frame.

use super::from_scene::modes_from_prediction;
use super::input::{
    AgentKind, AgentRole, FeatureKind, MapFeature, MapLayer, RenderAgent, RenderInput,
    RoadEdgeKind, RoadLineKind, SignalMark, SignalState,
};
use crate::error::{Error, Result};
use crate::modes::JointModes;
use crate::scene::input::{MapPoint, ScenarioInput, Track, TrackState};
use crate::scene::{FUTURE, Pose, Scene};
use glam::Vec2;

/// Map features and agents further than this (m) from the pair are left out: several times
/// the default picture's half-width, so that only much wider pictures find the map cut.
pub const MAP_RADIUS: f32 = 400.0;

impl RenderInput {
    /// The picture of the pair `scene` of `scenario` and, when given, its prediction: the
    /// scenario's lane centre lines, road lines, road edges, crosswalks, stop signs and the
    /// traffic-light states at the current step; every track valid at the current step, with
    /// its valid history; the two target agents' valid future steps as the ground truth.
    ///
    /// `scene` must come from `scenario` (as [`crate::scene::scenario_pairs`] builds it):
    /// its pose places the scenario in the scene frame and its track ids name the target
    /// agents. A scene without them, whose track ids are not in the scenario, or whose
    /// scenario id (when it has one) is another's, is an [`Error::Invalid`]. The prediction,
    /// when given, must be the scene's (it is drawn in the scene frame as it is).
    ///
    /// Map features with a point within [`MAP_RADIUS`] of the pair and agents within it are
    /// kept; drawing skips whatever falls outside the picture.
    pub fn from_scenario(
        scenario: &ScenarioInput,
        scene: &Scene,
        prediction: Option<&JointModes>,
    ) -> Result<RenderInput> {
        let name = scene.meta.name.as_deref().unwrap_or("the scene");
        let pose = scene.meta.pose.ok_or_else(|| {
            Error::Invalid(format!(
                "{name} has no pose: it cannot be placed on scenario {}'s map",
                scenario.scenario_id
            ))
        })?;
        let track_ids = scene.meta.track_ids.ok_or_else(|| {
            Error::Invalid(format!(
                "{name} has no track ids: its agents cannot be found in scenario {}",
                scenario.scenario_id
            ))
        })?;
        if let Some(id) = &scene.meta.scenario_id
            && *id != scenario.scenario_id
        {
            return Err(Error::Invalid(format!(
                "{name} is a pair of scenario {id}, not of scenario {}",
                scenario.scenario_id
            )));
        }
        let frame = Frame::new(pose, scenario.current_time_index);
        let targets = track_ids.map(|id| scenario.tracks.iter().find(|t| t.id == id));
        let [Some(target0), Some(target1)] = targets else {
            return Err(Error::Invalid(format!(
                "{name}: tracks {track_ids:?} are not both in scenario {}",
                scenario.scenario_id
            )));
        };
        let current: Vec<Vec2> = [target0, target1]
            .iter()
            .filter_map(|t| frame.current(t))
            .map(|s| frame.point(s.x, s.y))
            .collect();
        // The pair's midpoint at the current step (the one valid target alone), as the view's.
        let focus = current.iter().sum::<Vec2>() / current.len().max(1) as f32;
        let near = |p: Vec2| p.distance(focus) <= MAP_RADIUS;

        Ok(RenderInput {
            title: scene.meta.name.clone(),
            map: map_from_scenario(scenario, &frame, &near),
            agents: agents_from_scenario(scenario, &frame, track_ids, &near),
            modes: prediction.map(modes_from_prediction).unwrap_or_default(),
            ground_truth: [target0, target1].map(|t| frame.future(t)),
        })
    }
}

/// The scene frame of one scenario step: global points and headings → scene frame.
pub(super) struct Frame {
    pose: Pose,
    current: usize,
}

impl Frame {
    pub(super) fn new(pose: Pose, current: usize) -> Frame {
        Frame { pose, current }
    }

    pub(super) fn point(&self, x: f64, y: f64) -> Vec2 {
        let (x, y) = self.pose.to_scene(x, y);
        Vec2::new(x as f32, y as f32)
    }

    fn points(&self, points: &[MapPoint]) -> Vec<Vec2> {
        points.iter().map(|p| self.point(p.x, p.y)).collect()
    }

    pub(super) fn heading(&self, global: f32) -> f32 {
        (f64::from(global) - self.pose.heading) as f32
    }

    /// The track's state at the current step, if valid.
    fn current<'t>(&self, track: &'t Track) -> Option<&'t TrackState> {
        track.states.get(self.current).filter(|s| s.valid)
    }

    /// The valid positions of `states`, in order.
    fn path(&self, states: &[TrackState]) -> Vec<Vec2> {
        states
            .iter()
            .filter(|s| s.valid)
            .map(|s| self.point(s.x, s.y))
            .collect()
    }

    /// The valid history positions (steps `0..=current`).
    fn history(&self, track: &Track) -> Vec<Vec2> {
        let end = (self.current + 1).min(track.states.len());
        self.path(&track.states[..end])
    }

    /// The valid future positions (the [`FUTURE`] steps after the current one).
    pub(super) fn future(&self, track: &Track) -> Vec<Vec2> {
        let start = (self.current + 1).min(track.states.len());
        let end = (start + FUTURE).min(track.states.len());
        self.path(&track.states[start..end])
    }
}

/// The target agents first (agent 0, agent 1), then every other track valid at the current
/// step near the pair, in track order.
fn agents_from_scenario(
    scenario: &ScenarioInput,
    frame: &Frame,
    track_ids: [i64; 2],
    near: &impl Fn(Vec2) -> bool,
) -> Vec<RenderAgent> {
    let role_of = |id: i64| match id {
        id if id == track_ids[0] => AgentRole::Target0,
        id if id == track_ids[1] => AgentRole::Target1,
        _ => AgentRole::Other,
    };
    let mut agents: Vec<RenderAgent> = scenario
        .tracks
        .iter()
        .filter_map(|track| {
            let state = frame.current(track)?;
            let position = frame.point(state.x, state.y);
            let role = role_of(track.id);
            (role != AgentRole::Other || near(position)).then(|| RenderAgent {
                position,
                heading: frame.heading(state.heading),
                length: state.length,
                width: state.width,
                kind: AgentKind::from_type(track.object_type),
                role,
                history: frame.history(track),
            })
        })
        .collect();
    agents.sort_by_key(|a| match a.role {
        AgentRole::Target0 => 0,
        AgentRole::Target1 => 1,
        AgentRole::Other => 2,
    });
    agents
}

/// The map features with a point near the pair, the stop signs and the current step's
/// signal states near it.
pub(super) fn map_from_scenario(
    scenario: &ScenarioInput,
    frame: &Frame,
    near: &impl Fn(Vec2) -> bool,
) -> MapLayer {
    let mut features = Vec::new();
    let mut add = |kind: FeatureKind, points: &[MapPoint], min_points: usize| {
        let points = frame.points(points);
        if points.len() >= min_points && points.iter().any(|&p| near(p)) {
            features.push(MapFeature { kind, points });
        }
    };
    for crosswalk in &scenario.crosswalks {
        add(FeatureKind::Crosswalk, &crosswalk.polygon, 3);
    }
    for lane in &scenario.lanes {
        add(FeatureKind::LaneCentre, &lane.polyline, 2);
    }
    for line in &scenario.road_lines {
        let kind = FeatureKind::RoadLine(RoadLineKind::from_womd(line.line_type));
        add(kind, &line.polyline, 2);
    }
    for edge in &scenario.road_edges {
        let kind = FeatureKind::RoadEdge(RoadEdgeKind::from_womd(edge.edge_type));
        add(kind, &edge.polyline, 2);
    }

    let stop_signs = scenario
        .stop_signs
        .iter()
        .map(|s| frame.point(s.position.x, s.position.y))
        .filter(|&p| near(p))
        .collect();
    let signals = scenario
        .traffic_signals
        .get(frame.current)
        .into_iter()
        .flatten()
        .map(|s| SignalMark {
            position: frame.point(s.stop_point.x, s.stop_point.y),
            state: SignalState::from_womd(s.state),
        })
        .filter(|s| near(s.position))
        .collect();
    MapLayer {
        features,
        stop_signs,
        signals,
    }
}

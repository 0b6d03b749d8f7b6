//! `RenderInput::from_scene`: what a scene's own arrays turn into.

use crate::render_support;

use glam::Vec2;
use jam::sinks::render::{
    AgentKind, AgentRole, FeatureKind, RenderInput, RoadEdgeKind, RoadLineKind, SignalState,
};
use render_support::{AGENT_1_AT, MODES, NEIGHBOUR_AT, prediction, scene};

fn count(input: &RenderInput, kind: FeatureKind) -> usize {
    input.map.features.iter().filter(|f| f.kind == kind).count()
}

#[test]
fn agents_come_from_the_current_step_and_padding_is_skipped() {
    let input = RenderInput::from_scene(&scene(true, true, false), None);
    let roles: Vec<AgentRole> = input.agents.iter().map(|a| a.role).collect();
    assert_eq!(
        roles,
        [AgentRole::Target0, AgentRole::Target1, AgentRole::Other]
    );
    let a1 = &input.agents[1];
    assert_eq!(a1.position, Vec2::new(AGENT_1_AT.0, AGENT_1_AT.1));
    assert!((a1.heading + std::f32::consts::FRAC_PI_2).abs() < 1e-6);
    assert_eq!((a1.length, a1.width), (4.8, 2.1));
    assert_eq!(a1.kind, AgentKind::Vehicle);
    assert_eq!(a1.history.len(), 11);
    assert_eq!(a1.history[0], Vec2::new(AGENT_1_AT.0, AGENT_1_AT.1 + 8.0));
    assert_eq!(
        input.agents[2].position,
        Vec2::new(NEIGHBOUR_AT.0, NEIGHBOUR_AT.1)
    );
    assert_eq!(input.focus(), Vec2::new(AGENT_1_AT.0, AGENT_1_AT.1) / 2.0);
}

#[test]
fn map_features_come_from_the_lanes_and_crosswalks() {
    let input = RenderInput::from_scene(&scene(false, true, false), None);
    assert_eq!(count(&input, FeatureKind::LaneCentre), 2);
    assert_eq!(
        count(&input, FeatureKind::RoadEdge(RoadEdgeKind::Boundary)),
        2
    );
    assert_eq!(
        count(
            &input,
            FeatureKind::RoadLine(RoadLineKind::BrokenSingleWhite)
        ),
        1
    );
    assert_eq!(
        count(
            &input,
            FeatureKind::RoadLine(RoadLineKind::SolidSingleYellow)
        ),
        1
    );
    assert_eq!(count(&input, FeatureKind::Crosswalk), 1);
    let lane = &input.map.features[0];
    assert_eq!(lane.kind, FeatureKind::LaneCentre);
    assert_eq!(lane.points.len(), 100);
    assert_eq!(lane.points[0], Vec2::new(-30.5, 0.0));
    // The stop sign ends the stop-controlled run (points 0..25 of agent 0's lane).
    assert_eq!(input.map.stop_signs, [Vec2::new(-6.5, 0.0)]);
    // One red light, where agent 1's lane first comes near the stop point.
    assert_eq!(input.map.signals.len(), 1);
    assert_eq!(input.map.signals[0].state, SignalState::Stop);
    assert_eq!(input.map.signals[0].position, Vec2::new(10.0, 5.0));
}

#[test]
fn prediction_and_ground_truth_are_carried() {
    let scene = scene(false, false, true);
    let modes = prediction(&scene);
    let input = RenderInput::from_scene(&scene, Some(&modes));
    assert_eq!(input.modes.len(), MODES);
    assert!(
        input
            .modes
            .windows(2)
            .all(|w| w[0].probability >= w[1].probability)
    );
    let first = &modes.modes[0].agents[1].scene[0];
    assert_eq!(
        input.modes[0].trajectories[1][0],
        Vec2::new(first.x, first.y)
    );
    assert_eq!(input.ground_truth[0].len(), 80);
    assert_eq!(input.ground_truth[1].len(), 60, "invalid steps are dropped");
    assert_eq!(input.title.as_deref(), Some("synthetic <pair> & crossing"));

    let bare = RenderInput::from_scene(&scene, None);
    assert!(bare.modes.is_empty());
}

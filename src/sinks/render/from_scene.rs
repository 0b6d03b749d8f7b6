//! [`RenderInput::from_scene`]: a picture of a [`Scene`] from its own arrays.
//!
//! The map is what the model sees: the lanes and crosswalks gathered for the two target agents.
//! Lane columns (see [`crate::scene`]): 0-1 centre, 3-4 left boundary, 6-7 right boundary, 11/12
//! boundary types (1..=8 road-line types, 9 and above road edges: the reference preprocessing
//! writes a road edge as its WOMD type + 8), 13 traffic-light state, 14 "near the signal's stop
//! point", 16 "lane controlled by a stop sign". A point whose x is exactly 0 is padding.

use super::input::{
    AgentKind, AgentRole, FeatureKind, MapFeature, MapLayer, RenderAgent, RenderInput, RenderMode,
    RoadEdgeKind, RoadLineKind, SignalMark, SignalState,
};
use crate::modes::JointModes;
use crate::scene::{
    CROSSWALK_DIM, CROSSWALK_POINTS, FUTURE, GT_DIM, HISTORY, LANE_DIM, LANE_POINTS, NEIGHBORS,
    STATE_DIM, Scene,
};
use glam::Vec2;

/// Consecutive points further apart than this (m) start a new polyline: the lane sequences
/// the preprocessing samples are never this sparse, so a longer step is a jump between two
/// different boundaries.
const MAX_STEP: f32 = 6.0;
/// Point features closer than this (m) are one (both target agents see the same signals).
const SAME_POINT: f32 = 1.0;

impl RenderInput {
    /// The picture of `scene` and, when given, its prediction: map from the scene's own lanes
    /// and crosswalks, every non-padding agent at the current step with its valid history, the
    /// joint modes in the scene frame, and the ground truth's valid steps when the scene's
    /// metadata has it.
    pub fn from_scene(scene: &Scene, prediction: Option<&JointModes>) -> RenderInput {
        RenderInput {
            title: scene.meta.name.clone(),
            map: map_from_scene(scene),
            agents: agents_from_scene(scene),
            modes: prediction.map(modes_from_prediction).unwrap_or_default(),
            ground_truth: ground_truth_from_scene(scene),
        }
    }
}

/// The agents: target agent 0, target agent 1, then the non-padding neighbours.
fn agents_from_scene(scene: &Scene) -> Vec<RenderAgent> {
    (0..=NEIGHBORS)
        .filter_map(|a| {
            let rows = scene.agent_history(a)?;
            let role = match a {
                0 => AgentRole::Target0,
                1 => AgentRole::Target1,
                _ => AgentRole::Other,
            };
            agent_from_rows(rows, role)
        })
        .collect()
}

/// One agent from its `[11, 9]` rows; `None` for padding (current row summing to 0).
fn agent_from_rows(rows: &[f32], role: AgentRole) -> Option<RenderAgent> {
    let row = |t: usize| &rows[t * STATE_DIM..(t + 1) * STATE_DIM];
    let current = row(HISTORY - 1);
    if current.iter().sum::<f32>() == 0.0 {
        return None;
    }
    let history = (0..HISTORY)
        .map(row)
        .filter(|r| r.iter().sum::<f32>() != 0.0)
        .map(|r| Vec2::new(r[0], r[1]))
        .collect();
    Some(RenderAgent {
        position: Vec2::new(current[0], current[1]),
        heading: current[2],
        length: current[5],
        width: current[6],
        kind: AgentKind::from_type(current[8].trunc() as i32),
        role,
        history,
    })
}

pub(super) fn modes_from_prediction(prediction: &JointModes) -> Vec<RenderMode> {
    prediction
        .modes
        .iter()
        .map(|mode| RenderMode {
            probability: mode.probability,
            trajectories: [0, 1].map(|a| {
                mode.agents[a]
                    .scene
                    .iter()
                    .map(|p| Vec2::new(p.x, p.y))
                    .collect()
            }),
        })
        .collect()
}

fn ground_truth_from_scene(scene: &Scene) -> [Vec<Vec2>; 2] {
    let Some(gt) = &scene.meta.ground_truth else {
        return Default::default();
    };
    [0, 1].map(|a| {
        (0..FUTURE)
            .filter(|&t| gt.valid[a * FUTURE + t])
            .map(|t| {
                let s = &gt.states[(a * FUTURE + t) * GT_DIM..];
                Vec2::new(s[0], s[1])
            })
            .collect()
    })
}

pub(super) fn map_from_scene(scene: &Scene) -> MapLayer {
    let mut map = MapLayer::default();
    for lane in scene.map_lanes().chunks_exact(LANE_POINTS * LANE_DIM) {
        add_lane(&mut map, lane);
    }
    for crosswalk in scene
        .map_crosswalks()
        .chunks_exact(CROSSWALK_POINTS * CROSSWALK_DIM)
    {
        let points: Vec<Vec2> = crosswalk
            .chunks_exact(CROSSWALK_DIM)
            .filter(|p| p[0] != 0.0)
            .map(|p| Vec2::new(p[0], p[1]))
            .collect();
        if points.len() >= 3 {
            add_feature(&mut map, FeatureKind::Crosswalk, points);
        }
    }
    map
}

/// Adds one lane's centre line, boundaries, stop sign and signal marks.
fn add_lane(map: &mut MapLayer, lane: &[f32]) {
    let points: Vec<&[f32]> = lane.chunks_exact(LANE_DIM).collect();
    let centre_kind = |p: &[f32]| (p[0] != 0.0).then_some(FeatureKind::LaneCentre);
    let left_kind = |p: &[f32]| (p[3] != 0.0).then(|| boundary_kind(p[11]));
    let right_kind = |p: &[f32]| (p[6] != 0.0).then(|| boundary_kind(p[12]));
    for (kind, run) in runs(&points, centre_kind, 0) {
        add_feature(map, kind, run);
    }
    for (kind, run) in runs(&points, left_kind, 3) {
        add_feature(map, kind, run);
    }
    for (kind, run) in runs(&points, right_kind, 6) {
        add_feature(map, kind, run);
    }

    let valid: Vec<&[f32]> = points.iter().copied().filter(|p| p[0] != 0.0).collect();
    let at = |p: &[f32]| Vec2::new(p[0], p[1]);
    // A stop sign stands where a run of stop-controlled points ends (unless the lane's data
    // ends there too, when the sign lies beyond what the scene holds).
    for i in 0..valid.len().saturating_sub(1) {
        if valid[i][16] != 0.0 && valid[i + 1][16] == 0.0 {
            add_point(&mut map.stop_signs, at(valid[i]));
        }
    }
    // A signal's state is drawn where its lane first comes within 3 m of the stop point.
    for i in 0..valid.len() {
        let starts_run = valid[i][14] != 0.0 && (i == 0 || valid[i - 1][14] == 0.0);
        let state = valid[i][13].trunc() as i32;
        if starts_run && state > 0 {
            let position = at(valid[i]);
            if !map
                .signals
                .iter()
                .any(|s| s.position.distance(position) < SAME_POINT)
            {
                map.signals.push(SignalMark {
                    position,
                    state: SignalState::from_womd(state),
                });
            }
        }
    }
}

/// The kind of a boundary of (scene) type `t`.
fn boundary_kind(t: f32) -> FeatureKind {
    match t.trunc() as i32 {
        t @ 0..=8 => FeatureKind::RoadLine(RoadLineKind::from_womd(t)),
        // A road edge is written as its WOMD type + 8.
        t => FeatureKind::RoadEdge(RoadEdgeKind::from_womd(t - 8)),
    }
}

/// Splits `points` into runs of consecutive points of one kind, taking (x, y) from columns
/// `col`, `col + 1`; a point whose `kind_of` is `None` ends a run, and so does a step longer
/// than [`MAX_STEP`].
fn runs(
    points: &[&[f32]],
    kind_of: impl Fn(&[f32]) -> Option<FeatureKind>,
    col: usize,
) -> Vec<(FeatureKind, Vec<Vec2>)> {
    let mut out: Vec<(FeatureKind, Vec<Vec2>)> = Vec::new();
    let mut current: Option<(FeatureKind, Vec<Vec2>)> = None;
    for p in points {
        let kind = kind_of(p);
        let xy = Vec2::new(p[col], p[col + 1]);
        current = match (current.take(), kind) {
            (Some((k, mut run)), Some(kind))
                if k == kind && run.last().is_some_and(|l| l.distance(xy) <= MAX_STEP) =>
            {
                run.push(xy);
                Some((k, run))
            }
            (previous, kind) => {
                out.extend(previous);
                kind.map(|k| (k, vec![xy]))
            }
        };
    }
    out.extend(current);
    out.retain(|(_, run)| run.len() >= 2);
    out
}

/// Adds a feature unless the map already has it (both target agents often see the same lane).
fn add_feature(map: &mut MapLayer, kind: FeatureKind, points: Vec<Vec2>) {
    let duplicate = map
        .features
        .iter()
        .any(|f| f.kind == kind && f.points == points);
    if !duplicate {
        map.features.push(MapFeature { kind, points });
    }
}

fn add_point(points: &mut Vec<Vec2>, p: Vec2) {
    if !points.iter().any(|q| q.distance(p) < SAME_POINT) {
        points.push(p);
    }
}

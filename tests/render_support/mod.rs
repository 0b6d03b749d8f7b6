//! A small hand-built scene for the render tests: agent 0 at the origin driving +x, agent 1
//! 10 m ahead and 8 m to the left driving −y across its path, one parked neighbour, two straight
//! lanes with boundaries, a crosswalk, a red light and a stop sign; and a synthetic prediction.
#![allow(dead_code)]

use jam::scene::GroundTruth;
use jam::scene::{
    CROSSWALK_DIM, CROSSWALK_POINTS, CROSSWALKS, FUTURE, GT_DIM, HISTORY, LANE_DIM, LANE_POINTS,
    LANES, NEIGHBORS, PREDICTED, STATE_DIM,
};
use jam::{JointModes, RawOutputs, Scene, SceneArrays, SceneMeta};

/// Agent 1's current position.
pub const AGENT_1_AT: (f32, f32) = (10.0, 8.0);
/// The neighbour's current position.
pub const NEIGHBOUR_AT: (f32, f32) = (-12.0, -5.0);
/// Joint modes in the synthetic prediction.
pub const MODES: usize = 6;

/// An [11, 9] history ending at (x, y) with `heading`, moving `step` m per 0.1 s.
fn history(x: f32, y: f32, heading: f32, step: f32, size: (f32, f32), kind: f32) -> Vec<f32> {
    let (s, c) = heading.sin_cos();
    (0..HISTORY)
        .flat_map(|t| {
            let back = (HISTORY - 1 - t) as f32 * step;
            [
                x - c * back,
                y - s * back,
                heading,
                c * step * 10.0,
                s * step * 10.0,
                size.0,
                size.1,
                1.5,
                kind,
            ]
        })
        .collect()
}

fn put_agent(neighbors: &mut [f32], row: usize, rows: &[f32]) {
    let n = HISTORY * STATE_DIM;
    neighbors[row * n..(row + 1) * n].copy_from_slice(rows);
}

/// Writes a straight lane for target `agent`, lane `lane`: from `start` along `dir`, 1 m per
/// point, boundaries 1.75 m to each side with types `left`, `right`; `extra(i, point)` may set
/// the categorical columns.
#[allow(clippy::too_many_arguments)]
fn put_lane(
    lanes: &mut [f32],
    agent: usize,
    lane: usize,
    start: (f32, f32),
    dir: (f32, f32),
    left: f32,
    right: f32,
    extra: impl Fn(usize, &mut [f32]),
) {
    let heading = dir.1.atan2(dir.0);
    let normal = (-dir.1, dir.0);
    for i in 0..LANE_POINTS {
        let off = ((agent * LANES + lane) * LANE_POINTS + i) * LANE_DIM;
        let p = &mut lanes[off..off + LANE_DIM];
        let (x, y) = (start.0 + dir.0 * i as f32, start.1 + dir.1 * i as f32);
        p[0..3].copy_from_slice(&[x, y, heading]);
        p[3..6].copy_from_slice(&[x + normal.0 * 1.75, y + normal.1 * 1.75, heading]);
        p[6..9].copy_from_slice(&[x - normal.0 * 1.75, y - normal.1 * 1.75, heading]);
        p[9] = 13.0;
        p[10] = 2.0;
        p[11] = left;
        p[12] = right;
        extra(i, p);
    }
}

/// The scene's arrays with or without neighbour and map.
pub fn arrays(with_neighbour: bool, with_map: bool) -> SceneArrays {
    let ego_state = history(0.0, 0.0, 0.0, 1.0, (4.5, 2.0), 1.0);
    let mut neighbors_state = vec![0.0; NEIGHBORS * HISTORY * STATE_DIM];
    let (x1, y1) = AGENT_1_AT;
    let half_pi = std::f32::consts::FRAC_PI_2;
    put_agent(
        &mut neighbors_state,
        0,
        &history(x1, y1, -half_pi, 0.8, (4.8, 2.1), 1.0),
    );
    if with_neighbour {
        let (x, y) = NEIGHBOUR_AT;
        put_agent(
            &mut neighbors_state,
            1,
            &history(x, y, 0.0, 0.0, (4.2, 1.9), 1.0),
        );
    }
    let mut map_lanes = vec![0.0; PREDICTED * LANES * LANE_POINTS * LANE_DIM];
    let mut map_crosswalks = vec![0.0; PREDICTED * CROSSWALKS * CROSSWALK_POINTS * CROSSWALK_DIM];
    if with_map {
        // Agent 0's lane along y = 0 (x never exactly 0: that marks padding), a stop sign controlling its first 25 points; a broken
        // white line on the left, a road edge on the right.
        put_lane(
            &mut map_lanes,
            0,
            0,
            (-30.5, 0.0),
            (1.0, 0.0),
            1.0,
            9.0,
            |i, p| p[16] = if i < 25 { 1.0 } else { 0.0 },
        );
        // Agent 1's lane along x = 10 southwards, a red light whose stop point is at y = 3.
        put_lane(
            &mut map_lanes,
            1,
            0,
            (10.0, 40.0),
            (0.0, -1.0),
            6.0,
            9.0,
            |i, p| {
                p[13] = 4.0;
                p[14] = if (35..=39).contains(&i) { 1.0 } else { 0.0 };
            },
        );
        // A crosswalk across agent 0's lane at x = 4..7, y = -6..6 (agent 1's list).
        let corners = [
            (4.0, -6.0),
            (7.0, -6.0),
            (7.0, 6.0),
            (4.0, 6.0),
            (4.0, -6.0),
        ];
        let off = CROSSWALKS * CROSSWALK_POINTS * CROSSWALK_DIM;
        for (i, (x, y)) in corners.iter().enumerate() {
            map_crosswalks[off + i * CROSSWALK_DIM..off + (i + 1) * CROSSWALK_DIM]
                .copy_from_slice(&[*x, *y, 0.0]);
        }
    }
    SceneArrays {
        ego_state,
        neighbors_state,
        map_lanes,
        map_crosswalks,
    }
}

/// Ground truth: agent 0 keeps going at 10 m/s, agent 1 at 8 m/s; the last 20 steps of agent 1
/// are invalid.
pub fn ground_truth() -> GroundTruth {
    let mut states = vec![0.0; PREDICTED * FUTURE * GT_DIM];
    let mut valid = vec![true; PREDICTED * FUTURE];
    for t in 0..FUTURE {
        let d = (t + 1) as f32;
        let s0 = &mut states[t * GT_DIM..(t + 1) * GT_DIM];
        s0.copy_from_slice(&[d, 0.0, 0.0, 10.0, 0.0]);
        let s1 = &mut states[(FUTURE + t) * GT_DIM..(FUTURE + t + 1) * GT_DIM];
        s1.copy_from_slice(&[AGENT_1_AT.0, AGENT_1_AT.1 - 0.8 * d, 0.0, 0.0, -8.0]);
        valid[FUTURE + t] = t < FUTURE - 20;
    }
    GroundTruth { states, valid }
}

/// The scene; `with_gt` adds the ground truth and a name.
pub fn scene(with_neighbour: bool, with_map: bool, with_gt: bool) -> Scene {
    let meta = if with_gt {
        SceneMeta {
            name: Some("synthetic <pair> & crossing".into()),
            ground_truth: Some(ground_truth()),
            ..SceneMeta::default()
        }
    } else {
        SceneMeta::default()
    };
    match Scene::new(arrays(with_neighbour, with_map), meta) {
        Ok(s) => s,
        Err(e) => panic!("the test scene is invalid: {e}"),
    }
}

/// A synthetic prediction: in mode j agent 0 drifts left or right by a mode-dependent amount
/// and agent 1 swerves and brakes by mode-dependent amounts; mode 0 is the most probable.
pub fn prediction(scene: &Scene) -> JointModes {
    let (m, k, t) = (1, MODES, FUTURE);
    let mut joint = vec![0.0; PREDICTED * k * t * 4];
    for j in 0..k {
        let lateral = (j as f32 - 2.5) * 0.05;
        let braking = j as f32 * 0.001;
        for s in 0..t {
            let d = (s + 1) as f32;
            let a0 = (j * t + s) * 4;
            joint[a0..a0 + 4].copy_from_slice(&[d, lateral * d * d * 0.05, 0.0, 0.0]);
            let a1 = ((k + j) * t + s) * 4;
            let x = AGENT_1_AT.0 - lateral * d * d * 0.02;
            let y = AGENT_1_AT.1 - (0.8 * d - braking * d * d).max(0.0);
            joint[a1..a1 + 4].copy_from_slice(&[x, y, 0.0, 0.0]);
        }
    }
    let scores: Vec<f32> = (0..k).map(|j| -(j as f32) * 0.25).collect();
    let joint_scores = [scores.clone(), scores].concat();
    let raw = RawOutputs {
        marginal_interactions: vec![0.0; PREDICTED * m * t * 4],
        marginal_scores: vec![0.0; PREDICTED * m],
        joint_interactions: joint,
        joint_scores,
        marginal_modes: m,
        joint_modes: k,
        future_len: t,
    };
    JointModes::from_raw(scene, raw)
}

/// The text of every `<text>` element of an SVG document, trimmed.
pub fn texts(doc: &roxmltree::Document) -> Vec<String> {
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text().map(|t| t.trim().to_string()))
        .collect()
}

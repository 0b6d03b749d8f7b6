//! The constant-velocity baseline: each target agent keeps its last observed velocity for the
//! whole future, as one joint mode of probability 1. Scored by the same metrics code as the
//! network (`jam eval --baseline constant-velocity`), it is the yardstick a trained model must
//! beat.

use crate::Result;
use crate::modes::{JointModes, RawOutputs};
use crate::scene::{FUTURE, HISTORY, STATE_DIM, STEP_SECONDS, Scene};

/// The constant-velocity prediction of each scene: one joint mode in which both target agents
/// move from their current position at their current velocity (the scene frame's `vx`, `vy`).
pub fn constant_velocity(scenes: &[Scene]) -> Result<Vec<JointModes>> {
    Ok(scenes.iter().map(scene_constant_velocity).collect())
}

fn scene_constant_velocity(scene: &Scene) -> JointModes {
    let current = |rows: &[f32]| {
        let r = &rows[(HISTORY - 1) * STATE_DIM..HISTORY * STATE_DIM];
        (r[0], r[1], r[3], r[4])
    };
    let agents = [
        current(scene.ego_state()),
        current(&scene.neighbors_state()[..HISTORY * STATE_DIM]),
    ];
    let mut joint = Vec::with_capacity(2 * FUTURE * 4);
    for (x, y, vx, vy) in agents {
        for step in 1..=FUTURE {
            let t = (step as f64 * STEP_SECONDS) as f32;
            joint.extend([x + vx * t, y + vy * t, 0.0, 0.0]);
        }
    }
    let raw = RawOutputs {
        marginal_interactions: joint.clone(),
        marginal_scores: vec![0.0; 2],
        joint_interactions: joint,
        joint_scores: vec![0.0; 2],
        marginal_modes: 1,
        joint_modes: 1,
        future_len: FUTURE,
    };
    JointModes::from_raw(scene, raw)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::modes::TrajectoryPoint;
    use crate::scene::{
        CROSSWALK_DIM, CROSSWALK_POINTS, CROSSWALKS, LANE_DIM, LANE_POINTS, LANES, NEIGHBORS,
        PREDICTED, SceneArrays, SceneMeta,
    };

    #[test]
    fn both_agents_keep_their_velocity() {
        let last = (HISTORY - 1) * STATE_DIM;
        let mut ego_state = vec![0.0; HISTORY * STATE_DIM];
        let mut neighbors_state = vec![0.0; NEIGHBORS * HISTORY * STATE_DIM];
        // agent 0 at (1, 2) moving at (3, -1) m/s; agent 1 at (-5, 0) moving at (0, 2) m/s
        ego_state[last..last + 5].copy_from_slice(&[1.0, 2.0, 0.0, 3.0, -1.0]);
        neighbors_state[last..last + 5].copy_from_slice(&[-5.0, 0.0, 1.5, 0.0, 2.0]);
        let arrays = SceneArrays {
            ego_state,
            neighbors_state,
            map_lanes: vec![0.0; PREDICTED * LANES * LANE_POINTS * LANE_DIM],
            map_crosswalks: vec![0.0; PREDICTED * CROSSWALKS * CROSSWALK_POINTS * CROSSWALK_DIM],
        };
        let scene = Scene::new(arrays, SceneMeta::default()).unwrap();
        let modes = &constant_velocity(&[scene]).unwrap()[0];
        assert_eq!(modes.modes.len(), 1);
        assert_eq!(modes.modes[0].probability, 1.0);
        let [a, b] = &modes.modes[0].agents;
        let close =
            |p: &TrajectoryPoint, x: f32, y: f32| (p.x - x).abs() < 1e-4 && (p.y - y).abs() < 1e-4;
        assert_eq!(a.scene.len(), FUTURE);
        // 8 s out: (1 + 3·8, 2 − 1·8) and (−5, 0 + 2·8); 0.1 s out: (1.3, 1.9) and (−5, 0.2)
        assert!(close(&a.scene[79], 25.0, -6.0), "{:?}", a.scene[79]);
        assert!(close(&b.scene[79], -5.0, 16.0), "{:?}", b.scene[79]);
        assert!(close(&a.scene[0], 1.3, 1.9), "{:?}", a.scene[0]);
        assert!(close(&b.scene[0], -5.0, 0.2), "{:?}", b.scene[0]);
    }
}

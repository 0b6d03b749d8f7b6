//! Agent arrays: the two target agents' histories (`ego`), their 32 nearest neighbours
//! (`neighbors`), and their futures (`gt_future_states`), in the global frame, as the
//! reference's `ego_process`, `neighbors_process` and `ground_truth_process` fill them; plus the
//! reference's imputation of invalid history steps.

use super::input::{ScenarioInput, TrackState};
use super::pairs::state_at;
use crate::scene::{FUTURE, GT_DIM, HISTORY, STATE_DIM};

/// Neighbour slots besides the two target agents.
pub const NEIGHBOR_SLOTS: usize = 32;

/// One history row: x, y, heading, vx, vy, length, width, height, type.
fn state_row(s: &TrackState, object_type: f32) -> [f32; STATE_DIM] {
    [
        s.x as f32,
        s.y as f32,
        s.heading,
        s.vx,
        s.vy,
        s.length,
        s.width,
        s.height,
        object_type,
    ]
}

/// The `[11 × 9]` history of `track` (steps `current-10 ..= current`): valid steps filled, invalid
/// steps all zero. `object_type` is written into the type column of valid steps.
pub fn history(input: &ScenarioInput, track: usize, object_type: f32) -> Vec<f32> {
    let first = input.current_time_index + 1 - HISTORY;
    let mut rows = vec![0f32; HISTORY * STATE_DIM];
    for (t, row) in rows.chunks_exact_mut(STATE_DIM).enumerate() {
        let s = state_at(input, track, first + t);
        if s.valid {
            row.copy_from_slice(&state_row(&s, object_type));
        }
    }
    rows
}

/// The `[80 × 5]` future of `track` (x, y, heading, vx, vy), copied whether or not a step is
/// valid, and each step's validity.
pub fn future(input: &ScenarioInput, track: usize) -> (Vec<f32>, Vec<bool>) {
    let first = input.current_time_index + 1;
    let mut rows = vec![0f32; FUTURE * GT_DIM];
    let mut valid = vec![false; FUTURE];
    for (t, row) in rows.chunks_exact_mut(GT_DIM).enumerate() {
        let s = state_at(input, track, first + t);
        row.copy_from_slice(&state_row(&s, 0.0)[..GT_DIM]);
        valid[t] = s.valid;
    }
    (rows, valid)
}

/// The up to 32 tracks nearest to either target agent at the current step, valid then and not
/// a target: all (track, distance to agent 0) then all (track, distance to agent 1), stably
/// sorted, first occurrence of each track kept.
pub fn nearest_neighbors(input: &ScenarioInput, pair: [usize; 2]) -> Vec<usize> {
    let current = input.current_time_index;
    let mut candidates = Vec::new();
    for &target in &pair {
        let t = state_at(input, target, current);
        for track in 0..input.tracks.len() {
            let s = state_at(input, track, current);
            if !pair.contains(&track) && s.valid {
                candidates.push((track, super::geometry::dist([s.x, s.y], [t.x, t.y])));
            }
        }
    }
    candidates.sort_by(|a, b| a.1.total_cmp(&b.1));
    let mut chosen: Vec<usize> = Vec::with_capacity(NEIGHBOR_SLOTS);
    for (track, _) in candidates {
        if chosen.len() >= NEIGHBOR_SLOTS {
            break;
        }
        if !chosen.contains(&track) {
            chosen.push(track);
        }
    }
    chosen
}

/// The neighbour type column: the raw type when 1..=3, else 0.
pub fn neighbor_type(object_type: i32) -> f32 {
    if (1..=3).contains(&object_type) {
        object_type as f32
    } else {
        0.0
    }
}

/// The reference's imputer on an `[11 × 9]` history, in place, float32: walking back from the
/// current step, every step whose x is exactly 0 takes the next step's velocity and heading and
/// the position one velocity step (0.1 s) before it. The current step must have x ≠ 0.
pub fn impute(rows: &mut [f32]) {
    // 0.1 in f32, as the reference's float32 arrays compute it.
    const STEP: f32 = crate::scene::STEP_SECONDS as f32;
    let n = rows.len() / STATE_DIM;
    for t in (0..n.saturating_sub(1)).rev() {
        if rows[t * STATE_DIM] != 0.0 {
            continue;
        }
        let next: [f32; 5] = std::array::from_fn(|c| rows[(t + 1) * STATE_DIM + c]);
        let row = &mut rows[t * STATE_DIM..t * STATE_DIM + 5];
        row[3] = next[3];
        row[4] = next[4];
        row[0] = next[0] - row[3] * STEP;
        row[1] = next[1] - row[4] * STEP;
        row[2] = next[2];
    }
}

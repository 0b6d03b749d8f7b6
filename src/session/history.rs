//! Each agent's last 11 states on the 10 Hz grid, and the frame-to-grid rule.

use crate::scene::Object;
use crate::scene::input::TrackState;
use crate::scene::{GRID_TOLERANCE, HISTORY, STEP_SECONDS};

/// One agent's states over the history window, by grid step.
#[derive(Clone, Debug)]
pub(crate) struct AgentHistory {
    pub id: i64,
    /// The type of its latest observation.
    pub object_type: i32,
    /// Ring of (step, state), slot `step % 11`; a slot whose step is not the one asked for is
    /// unobserved.
    slots: [(i64, TrackState); HISTORY],
    /// The latest step it was observed at.
    pub last_step: i64,
}

impl AgentHistory {
    pub fn new(object: &Object, step: i64) -> Self {
        let mut h = AgentHistory {
            id: object.id,
            object_type: object.object_type,
            slots: [(i64::MIN, TrackState::default()); HISTORY],
            last_step: step,
        };
        h.observe(object, step);
        h
    }

    pub fn observe(&mut self, object: &Object, step: i64) {
        self.object_type = object.object_type;
        self.last_step = step;
        self.slots[slot(step)] = (step, object.state());
    }

    /// The state at `step`: the observation, or all zero and invalid (WOMD's convention).
    pub fn at(&self, step: i64) -> TrackState {
        match self.slots[slot(step)] {
            (s, state) if s == step => state,
            _ => TrackState::default(),
        }
    }

    /// The 11 states of the window ending at `current`.
    pub fn window(&self, current: i64) -> Vec<TrackState> {
        (0..HISTORY as i64)
            .map(|k| self.at(current - (HISTORY as i64 - 1) + k))
            .collect()
    }

    /// Observed steps in the window ending at `current`.
    pub fn observed_steps(&self, current: i64) -> usize {
        let first = current - (HISTORY as i64 - 1);
        self.slots
            .iter()
            .filter(|(s, _)| (first..=current).contains(s))
            .count()
    }
}

fn slot(step: i64) -> usize {
    step.rem_euclid(HISTORY as i64) as usize
}

/// The grid step of a frame at `time` on the grid starting at `origin`, or `None` when the
/// time lies more than [`GRID_TOLERANCE`] from every step.
pub(crate) fn grid_step(origin: f64, time: f64) -> Option<i64> {
    let steps = (time - origin) / STEP_SECONDS;
    let k = steps.round();
    if !k.is_finite() || k.abs() > (1u64 << 52) as f64 {
        return None;
    }
    ((time - (origin + k * STEP_SECONDS)).abs() <= GRID_TOLERANCE + 1e-9).then_some(k as i64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_steps_within_the_tolerance() {
        assert_eq!(grid_step(5.0, 5.0), Some(0));
        assert_eq!(grid_step(5.0, 5.1), Some(1));
        assert_eq!(grid_step(5.0, 5.119), Some(1));
        assert_eq!(grid_step(5.0, 5.081), Some(1));
        assert_eq!(grid_step(5.0, 5.13), None);
        assert_eq!(grid_step(5.0, 5.05), None);
        assert_eq!(grid_step(0.0, 1000.02), Some(10_000));
        assert_eq!(grid_step(0.0, f64::NAN), None);
    }

    #[test]
    fn the_window_holds_only_the_last_eleven_steps() {
        let o = |x: f64| Object {
            id: 7,
            object_type: 1,
            x,
            ..Object::default()
        };
        let mut h = AgentHistory::new(&o(1.0), 0);
        for step in [1, 2, 5, 12] {
            h.observe(&o(step as f64 + 1.0), step);
        }
        // Window 2..=12: steps 2, 5 and 12 observed; 0 and 1 fell out, the rest missed.
        let w = h.window(12);
        let valid: Vec<usize> = (0..HISTORY).filter(|&k| w[k].valid).collect();
        assert_eq!(valid, vec![0, 3, 10]);
        assert_eq!(w[0].x, 3.0);
        assert_eq!(w[3].x, 6.0);
        assert_eq!(w[10].x, 13.0);
        assert_eq!(h.observed_steps(12), 3);
        // Step 1's slot was overwritten by step 12: asking for step 1 finds nothing.
        assert!(!h.at(1).valid);
    }
}

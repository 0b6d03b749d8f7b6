//! Each agent's last 11 states on the 10 Hz grid, and the frame-to-grid rule.

use crate::scene::HISTORY;
use crate::scene::Object;
use crate::scene::input::TrackState;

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

#[cfg(test)]
mod tests {
    use super::*;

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

//! Which agent pairs a scenario yields, as the reference's `process_data` chooses them.

use super::input::{ScenarioInput, TrackState};
use super::{Scene, SceneBuilder};
use crate::error::{Error, Result};
use crate::limits::{MAX_SCENARIO_PAIRS, check};
use serde::{Deserialize, Serialize};

/// Which of the reference's two pair selections to reproduce.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum PairMode {
    /// `process_data(test=False)`: several pairs per scenario, with ground truth.
    Training,
    /// `process_data(test=True)`: the one interactive pair, without ground truth.
    Test,
}

/// An ordered agent pair: agent 0 (whose frame everything is in) and agent 1, as indices into
/// [`ScenarioInput::tracks`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct AgentPair {
    /// Track indices of agents 0 and 1.
    pub agents: [usize; 2],
    /// Whether the pair is labelled `interest` (both objects of interest, or the test pair)
    /// rather than `r`.
    pub interest: bool,
}

impl AgentPair {
    /// The reference's file stem: `<scenario>_<a>_<b>_<interest|r>`.
    pub fn file_stem(&self, scenario_id: &str) -> String {
        let label = if self.interest { "interest" } else { "r" };
        format!(
            "{scenario_id}_{}_{}_{label}",
            self.agents[0], self.agents[1]
        )
    }
}

/// The state of `track` at `step`, all zero (invalid) where the track has no such step or the
/// state has a non-finite value (the rule of [`crate::scene::input`]).
pub(crate) fn state_at(input: &ScenarioInput, track: usize, step: usize) -> TrackState {
    input
        .tracks
        .get(track)
        .and_then(|t| t.states.get(step))
        .filter(|s| s.is_finite())
        .copied()
        .unwrap_or_default()
}

fn distance(a: &TrackState, b: &TrackState) -> f64 {
    super::geometry::dist([a.x, a.y], [b.x, b.y])
}

/// Stable sort by distance (Python's `sorted(key=...)`).
fn sort_by_distance(candidates: &mut [(usize, f64)]) {
    candidates.sort_by(|a, b| a.1.total_cmp(&b.1));
}

/// The pairs of a scenario, in the reference's order.
///
/// Errors for the whole scenario (the reference raises or writes nothing): a current step
/// other than 10, a scenario over the limits or with a repeated track id (see
/// [`crate::scene::input`]), no tracks_to_predict, a tracks_to_predict index outside `tracks`, an object of interest that is
/// not among the tracks to predict, and, in test mode, a tracks_to_predict list the reference's
/// test path cannot handle (it needs 2 entries, or at least 2 when the first is a vehicle),
/// and more pairs than [`MAX_SCENARIO_PAIRS`].
pub fn select_pairs(input: &ScenarioInput, mode: PairMode) -> Result<Vec<AgentPair>> {
    super::validate::check_scenario(input)?;
    let id = &input.scenario_id;
    let to_predict = &input.tracks_to_predict;
    if to_predict.is_empty() {
        return Err(Error::Invalid(format!(
            "scenario {id}: no tracks_to_predict, so no agent pair to build"
        )));
    }
    if let Some(&bad) = to_predict.iter().find(|&&i| i >= input.tracks.len()) {
        return Err(Error::Invalid(format!(
            "scenario {id}: tracks_to_predict index {bad} is outside the {} tracks",
            input.tracks.len()
        )));
    }
    let mut interest = Vec::with_capacity(input.objects_of_interest.len());
    for &object in &input.objects_of_interest {
        // The reference maps track ids to tracks_to_predict indices (a later entry wins).
        let index = to_predict
            .iter()
            .rev()
            .find(|&&i| input.tracks[i].id == object);
        match index {
            Some(&i) => interest.push(i),
            None => {
                return Err(Error::Invalid(format!(
                    "scenario {id}: object of interest with track id {object} is not among \
                     the tracks_to_predict, so the interacting pair is undefined"
                )));
            }
        }
    }
    match mode {
        PairMode::Test => test_pair(input, to_predict).map(|p| vec![p]),
        PairMode::Training => training_pairs(input, to_predict, &interest),
    }
}

/// Test mode: `(T[1], T[0])` when `T[0]` is a vehicle, else `T` itself (which must then hold
/// exactly 2 tracks).
fn test_pair(input: &ScenarioInput, to_predict: &[usize]) -> Result<AgentPair> {
    let id = &input.scenario_id;
    let first_is_vehicle = input.tracks[to_predict[0]].object_type == 1;
    match (first_is_vehicle, to_predict) {
        (true, [a, b, ..]) => Ok(AgentPair {
            agents: [*b, *a],
            interest: true,
        }),
        (false, [a, b]) => Ok(AgentPair {
            agents: [*a, *b],
            interest: true,
        }),
        _ => Err(Error::Invalid(format!(
            "scenario {id}: test mode needs 2 tracks_to_predict (or at least 2 when the first \
             is a vehicle), found {} with the first of type {}; the reference preprocessing \
             crashes on this scenario",
            to_predict.len(),
            input.tracks[to_predict[0]].object_type
        ))),
    }
}

/// Training mode: for each track to predict, the interest pairs with the other objects of
/// interest, then the nearest other tracks to predict up to a budget of 2 (a single track to
/// predict pairs with its 2 nearest valid tracks instead). More than [`MAX_SCENARIO_PAIRS`]
/// pairs is an error, raised as soon as the count passes it.
fn training_pairs(
    input: &ScenarioInput,
    to_predict: &[usize],
    interest: &[usize],
) -> Result<Vec<AgentPair>> {
    let current = input.current_time_index;
    let mut is_interest = vec![false; input.tracks.len()];
    for &i in interest {
        is_interest[i] = true;
    }
    let mut pairs = Vec::new();
    let push = |pairs: &mut Vec<AgentPair>, pair: AgentPair| {
        pairs.push(pair);
        check(
            "MAX_SCENARIO_PAIRS",
            MAX_SCENARIO_PAIRS,
            "agent pairs (training mode)",
            format_args!("scenario {}", input.scenario_id),
            pairs.len() as u64,
        )
    };
    for &ego in to_predict {
        let ego_state = state_at(input, ego, current);
        let mut budget: isize = 2;
        let mut candidates = Vec::new();
        if to_predict.len() == 1 {
            for track in 0..input.tracks.len() {
                let state = state_at(input, track, current);
                if track != ego && state.valid {
                    candidates.push((track, distance(&state, &ego_state)));
                }
            }
        } else {
            for &other in to_predict {
                if other == ego {
                    continue;
                }
                if is_interest[other] && is_interest[ego] {
                    push(
                        &mut pairs,
                        AgentPair {
                            agents: [ego, other],
                            interest: true,
                        },
                    )?;
                    budget -= 1;
                    continue;
                }
                let state = state_at(input, other, current);
                candidates.push((other, distance(&state, &ego_state)));
            }
        }
        sort_by_distance(&mut candidates);
        // Python's `[:budget]`: a negative budget drops that many from the end.
        let keep = if budget >= 0 {
            (budget as usize).min(candidates.len())
        } else {
            candidates.len().saturating_sub(budget.unsigned_abs())
        };
        for &(other, _) in &candidates[..keep] {
            push(
                &mut pairs,
                AgentPair {
                    agents: [ego, other],
                    interest: false,
                },
            )?;
        }
    }
    Ok(pairs)
}

/// One agent pair of a scenario: its reference file stem and its scene, or why it has none.
pub struct ScenarioPair {
    /// `<scenario>_<a>_<b>_<interest|r>`.
    pub name: String,
    /// The model input, or this pair's error.
    pub scene: Result<Scene>,
}

/// The pairs of a scenario in `mode` (the pairs `jam preprocess` writes), sorted by name. The
/// outer error is for the scenario as a whole.
pub fn scenario_pairs(input: &ScenarioInput, mode: PairMode) -> Result<Vec<ScenarioPair>> {
    let builder = SceneBuilder::new(input)?;
    let mut pairs: Vec<ScenarioPair> = builder
        .pairs(mode)?
        .into_iter()
        .map(|pair| ScenarioPair {
            name: pair.file_stem(&input.scenario_id),
            scene: builder.scene(pair, mode),
        })
        .collect();
    pairs.sort_by(|a, b| a.name.cmp(&b.name));
    Ok(pairs)
}

/// Whether agents of WOMD type `object_type` can be a pair's agents: vehicles, pedestrians
/// and cyclists (the scene of an unset or "other" agent is refused).
pub fn predictable(object_type: i32) -> bool {
    use crate::scene::input::object_type::{CYCLIST, VEHICLE};
    (VEHICLE..=CYCLIST).contains(&object_type)
}

/// The closest approach (m) of two agents moving at constant velocity over `[0, horizon]`.
pub fn closest_approach(a: &TrackState, b: &TrackState, horizon: f64) -> f64 {
    let (px, py) = (b.x - a.x, b.y - a.y);
    let (vx, vy) = ((b.vx - a.vx) as f64, (b.vy - a.vy) as f64);
    let v2 = vx * vx + vy * vy;
    let t = if v2 > 0.0 {
        (-(px * vx + py * vy) / v2).clamp(0.0, horizon)
    } else {
        0.0
    };
    (px + vx * t).hypot(py + vy * t)
}

/// The pair rule of `jam predict --lanelet2` ([`crate::sources::interaction::full_history_pairs`])
/// on `agents` (key, position now), in their order: each
/// with its nearest other (the first at equal distance), a pair already taken the other way
/// round not repeated.
pub fn nearest_pairs<K: Copy + PartialEq>(agents: &[(K, [f64; 2])]) -> Vec<(K, K)> {
    let mut pairs: Vec<(K, K)> = Vec::new();
    for &(a, pa) in agents {
        let d = |p: [f64; 2]| (p[0] - pa[0]).hypot(p[1] - pa[1]);
        let nearest = agents
            .iter()
            .filter(|b| b.0 != a)
            .min_by(|b, c| d(b.1).total_cmp(&d(c.1)));
        if let Some(&(b, _)) = nearest
            && !pairs.contains(&(b, a))
        {
            pairs.push((a, b));
        }
    }
    pairs
}

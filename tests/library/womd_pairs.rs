//! Pair selection rules of the reference (`womd/README.md`, "How pairs are chosen") on
//! variations of the shared scenario ee519cf571686d19.

use crate::common;

use jam::ScenarioInput;
use jam::scene::{PairMode, select_pairs};

fn scenario() -> Option<ScenarioInput> {
    let path = common::fixture("womd/womd_scenario_input.tfrecord")?;
    jam::sources::womd::read_scenarios(path)
        .unwrap()
        .next()
        .map(|s| s.unwrap())
}

fn stems(input: &ScenarioInput, mode: PairMode) -> Vec<String> {
    select_pairs(input, mode)
        .unwrap()
        .iter()
        .map(|p| p.file_stem(&input.scenario_id))
        .collect()
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn pairs_in_reference_order() {
    let Some(input) = scenario() else { return };
    // The order the reference emits them in, from the README's distances at t = 10: 229's
    // nearest are 26 (22.6 m) then 18 (28.4 m); 26's are 18 (15.7 m) then 234 (18.6 m).
    let expected = [
        "18_234_interest",
        "18_26_r",
        "234_18_interest",
        "234_26_r",
        "229_26_r",
        "229_18_r",
        "26_18_r",
        "26_234_r",
    ]
    .map(|s| format!("ee519cf571686d19_{s}"));
    assert_eq!(stems(&input, PairMode::Training), expected);
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn single_track_to_predict_pairs_with_two_nearest_valid_tracks() {
    let Some(mut input) = scenario() else { return };
    input.tracks_to_predict = vec![18];
    input.objects_of_interest.clear();
    let ego = input.tracks[18].states[10];
    let mut by_distance: Vec<(usize, f64)> = input
        .tracks
        .iter()
        .enumerate()
        .filter(|(i, t)| *i != 18 && t.states[10].valid)
        .map(|(i, t)| (i, (t.states[10].x - ego.x).hypot(t.states[10].y - ego.y)))
        .collect();
    by_distance.sort_by(|a, b| a.1.partial_cmp(&b.1).unwrap());
    let expected: Vec<String> = by_distance[..2]
        .iter()
        .map(|(i, _)| format!("ee519cf571686d19_18_{i}_r"))
        .collect();
    assert_eq!(stems(&input, PairMode::Training), expected);
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn negative_budget_drops_candidates_from_the_end() {
    let Some(mut input) = scenario() else { return };
    // Four objects of interest and one other track to predict (track 0, valid or not: the
    // partner's validity is not checked).
    input.tracks_to_predict = vec![18, 234, 229, 26, 0];
    input.objects_of_interest = [18, 234, 229, 26]
        .iter()
        .map(|&i| input.tracks[i].id)
        .collect();
    let pairs = stems(&input, PairMode::Training);
    // Ego 18: three interest pairs, budget 2 - 3 = -1, so `[:-1]` of one candidate is empty.
    let from_18: Vec<&String> = pairs
        .iter()
        .filter(|p| p.starts_with("ee519cf571686d19_18_"))
        .collect();
    assert_eq!(
        from_18,
        [
            "ee519cf571686d19_18_234_interest",
            "ee519cf571686d19_18_229_interest",
            "ee519cf571686d19_18_26_interest"
        ]
    );
    // Ego 0 (not of interest): its two nearest among the four others, labelled r.
    let from_0 = pairs
        .iter()
        .filter(|p| p.starts_with("ee519cf571686d19_0_"))
        .count();
    assert_eq!(from_0, 2);
    assert_eq!(pairs.len(), 4 * 3 + 2);
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn test_mode_pair_order() {
    let Some(mut input) = scenario() else { return };
    // First entry a vehicle (18): (T[1], T[0]).
    assert_eq!(
        stems(&input, PairMode::Test),
        ["ee519cf571686d19_234_18_interest"]
    );
    // First entry a pedestrian and exactly two entries: T itself.
    input.tracks_to_predict = vec![234, 18];
    assert_eq!(
        stems(&input, PairMode::Test),
        ["ee519cf571686d19_234_18_interest"]
    );
    input.tracks_to_predict = vec![229, 26];
    input.objects_of_interest.clear();
    assert_eq!(
        stems(&input, PairMode::Test),
        ["ee519cf571686d19_229_26_interest"]
    );
    // A single vehicle: the reference has no T[1].
    input.tracks_to_predict = vec![18];
    let err = select_pairs(&input, PairMode::Test)
        .unwrap_err()
        .to_string();
    assert!(err.contains("test mode"), "{err}");
}

//! Decoding the shared WOMD scenarios into `ScenarioInput`: the counts `womd/README.md` gives
//! for each scenario (tracks, types, validity, map features, signals, predicted tracks).

use crate::common;

use jam::ScenarioInput;

fn load(rel: &str) -> Option<ScenarioInput> {
    let path = common::fixture(rel)?;
    let mut all: Vec<_> = jam::sources::womd::read_scenarios(path)
        .unwrap()
        .collect::<jam::Result<_>>()
        .unwrap();
    assert_eq!(all.len(), 1);
    all.pop()
}

fn count_type(s: &ScenarioInput, t: i32) -> usize {
    s.tracks.iter().filter(|tr| tr.object_type == t).count()
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn decode_ee519cf571686d19_matches_readme_counts() {
    let Some(s) = load("womd/womd_scenario_input.tfrecord") else {
        return;
    };
    assert_eq!(s.scenario_id, "ee519cf571686d19");
    assert_eq!(s.current_time_index, 10);
    assert_eq!(s.tracks.len(), 257);
    assert_eq!((count_type(&s, 1), count_type(&s, 2)), (189, 68));
    assert!(s.tracks.iter().all(|t| t.states.len() == 91));
    assert_eq!(s.tracks.iter().filter(|t| t.states[10].valid).count(), 84);
    assert_eq!(s.lanes.len(), 114);
    assert_eq!(s.road_edges.len(), 75);
    assert_eq!(s.road_lines.len(), 12);
    assert_eq!(s.crosswalks.len(), 4);
    assert_eq!(s.stop_signs.len(), 4);
    assert_eq!(s.traffic_signals.len(), 91);
    assert_eq!(s.traffic_signals[10].len(), 0);
    assert_eq!(s.tracks_to_predict, [18, 234, 229, 26]);
    let types: Vec<i32> = s
        .tracks_to_predict
        .iter()
        .map(|&i| s.tracks[i].object_type)
        .collect();
    assert_eq!(types, [1, 2, 2, 1]);
    assert_eq!(s.objects_of_interest, [625, 2694]);
    assert_eq!((s.tracks[18].id, s.tracks[234].id), (625, 2694));
    // Lanes carry their graph and boundaries (decoded from the right tags).
    assert!(s.lanes.iter().any(|l| !l.exit_lanes.is_empty()));
    assert!(s.lanes.iter().any(|l| !l.entry_lanes.is_empty()));
    assert!(s.lanes.iter().any(|l| !l.left_boundaries.is_empty()));
    assert!(s.lanes.iter().any(|l| !l.right_neighbors.is_empty()));
    assert!(s.lanes.iter().all(|l| (0..=3).contains(&l.lane_type)));
    assert!(s.lanes.iter().any(|l| l.speed_limit_mph > 0.0));
    assert!(s.stop_signs.iter().all(|ss| !ss.lanes.is_empty()));
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn decode_637f20cafde22ff8_matches_readme_counts() {
    let Some(s) = load("womd/motion_data_one_scenario.tfrecord") else {
        return;
    };
    assert_eq!(s.scenario_id, "637f20cafde22ff8");
    assert_eq!(s.tracks.len(), 83);
    assert_eq!(
        (count_type(&s, 1), count_type(&s, 2), count_type(&s, 3)),
        (70, 10, 3)
    );
    assert_eq!(s.tracks.iter().filter(|t| t.states[10].valid).count(), 50);
    assert_eq!(s.lanes.len(), 199);
    assert_eq!(s.road_lines.len(), 59);
    assert_eq!(s.road_edges.len(), 28);
    assert_eq!(s.stop_signs.len(), 8);
    assert_eq!(s.crosswalks.len(), 4);
    assert_eq!(s.traffic_signals[10].len(), 12);
    assert!(
        s.traffic_signals[10]
            .iter()
            .all(|sig| (0..=8).contains(&sig.state))
    );
    assert_eq!(s.tracks_to_predict, [72, 43, 42]);
    assert!(s.objects_of_interest.is_empty());
}

#[test]
#[cfg_attr(
    not(jam_fixtures),
    ignore = "needs the shared fixtures (../shared or JAM_FIXTURES)"
)]
fn scenario_input_round_trips_through_json() {
    let Some(s) = load("womd/womd_scenario_input.tfrecord") else {
        return;
    };
    let json = serde_json::to_string(&s).unwrap();
    let back: ScenarioInput = serde_json::from_str(&json).unwrap();
    assert_eq!(back, s);
}

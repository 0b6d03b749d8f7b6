//! The integration path without WOMD: a hand-made `ScenarioInput` (two vehicles on a straight
//! lane) through the scene builder, with the expected values worked out by hand from the
//! reference's rules.

use jam::ScenarioInput;
use jam::scene::input::{Lane, MapPoint, Track, TrackState};
use jam::scene::{PairMode, SceneBuilder};

/// A vehicle driving along +x at 10 m/s, at `x0` at step 10, observed from step `first`.
fn vehicle(id: i64, x0: f64, first: usize) -> Track {
    let states = (0..91)
        .map(|t| TrackState {
            x: x0 + (t as f64 - 10.0),
            y: 50.0,
            z: 0.0,
            heading: 0.0,
            vx: 10.0,
            vy: 0.0,
            length: 4.5,
            width: 2.0,
            height: 1.5,
            valid: t >= first,
        })
        .collect();
    Track {
        id,
        object_type: 1,
        states,
    }
}

fn scenario() -> ScenarioInput {
    ScenarioInput {
        scenario_id: "synthetic".into(),
        current_time_index: 10,
        tracks: vec![vehicle(7, 100.0, 0), vehicle(8, 110.0, 5)],
        lanes: vec![Lane {
            id: 1,
            lane_type: 2,
            speed_limit_mph: 22.37,
            polyline: (0..=200)
                .map(|i| MapPoint {
                    x: i as f64,
                    y: 50.0,
                    z: 0.0,
                })
                .collect(),
            ..Lane::default()
        }],
        tracks_to_predict: vec![0, 1],
        ..ScenarioInput::default()
    }
}

#[test]
fn synthetic_scenario_builds_the_expected_scene() {
    let input = scenario();
    let builder = SceneBuilder::new(&input).unwrap();
    let pairs: Vec<String> = builder
        .pairs(PairMode::Training)
        .unwrap()
        .iter()
        .map(|p| p.file_stem("synthetic"))
        .collect();
    assert_eq!(pairs, ["synthetic_0_1_r", "synthetic_1_0_r"]);
    let pair = builder.pairs(PairMode::Training).unwrap()[0];
    let arrays = builder.build(pair, PairMode::Training).unwrap();

    // Agent 0 at the origin facing +x; agent 1 10 m ahead.
    let row = |agent: usize, t: usize| &arrays.ego[(agent * 11 + t) * 9..(agent * 11 + t + 1) * 9];
    assert_eq!(row(0, 10), [0.0, 0.0, 0.0, 10.0, 0.0, 4.5, 2.0, 1.5, 1.0]);
    assert_eq!(row(1, 10), [10.0, 0.0, 0.0, 10.0, 0.0, 4.5, 2.0, 1.5, 1.0]);
    assert_eq!(row(0, 0), [-10.0, 0.0, 0.0, 10.0, 0.0, 4.5, 2.0, 1.5, 1.0]);
    // Agent 1 is unobserved before step 5: imputed back at 10 m/s, without box or type.
    let imputed = row(1, 4);
    assert!((imputed[0] - 4.0).abs() < 1e-4, "{imputed:?}");
    assert_eq!(&imputed[1..], [0.0, 0.0, 10.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    assert!(arrays.neighbors.iter().all(|&v| v == 0.0));

    // Agent 0's lane starts at its first point within 3.5 m (x = 97, 104 points to x = 200),
    // resampled to 300 points with floor(k * 104 / 300).
    let lane = &arrays.map_lanes[..300 * 17];
    let point = |k: usize| &lane[k * 17..(k + 1) * 17];
    assert_eq!(point(0)[..3], [-3.0, 0.0, 0.0]);
    assert_eq!(point(299)[0], 100.0); // index 103: x = 200
    assert_eq!(point(100)[0], 31.0); // floor(100 * 104 / 300) = 34: x = 131
    assert!(
        (point(0)[9] - 10.0).abs() < 1e-5,
        "22.37 mph / 2.237 = 10 m/s"
    );
    assert_eq!(point(0)[10], 2.0);
    // Only one lane sequence; agent 1's lane starts at x = 107 (97 + 10 m).
    assert!(
        arrays.map_lanes[300 * 17..6 * 300 * 17]
            .iter()
            .all(|&v| v == 0.0)
    );
    assert_eq!(arrays.map_lanes[6 * 300 * 17], 7.0);
    assert!(arrays.map_crosswalks.iter().all(|&v| v == 0.0));

    // Ground truth: 1 m per step ahead, all valid.
    let gt = arrays.gt_future_states.as_ref().unwrap();
    assert_eq!(gt[..5], [1.0, 0.0, 0.0, 10.0, 0.0]);
    assert!(arrays.gt_valid.as_ref().unwrap().iter().all(|&v| v));
    assert_eq!(arrays.current_state, [100.0, 50.0, 0.0, 0.0]);

    let scene = arrays.to_scene().unwrap();
    assert_eq!(scene.meta.track_ids, Some([7, 8]));
    assert_eq!(scene.neighbors_state()[10 * 9], 10.0);
}

#[test]
fn history_only_tracks_give_invalid_ground_truth() {
    let mut input = scenario();
    for track in &mut input.tracks {
        track.states.truncate(11);
    }
    let builder = SceneBuilder::new(&input).unwrap();
    let pair = builder.pairs(PairMode::Training).unwrap()[0];
    let arrays = builder.build(pair, PairMode::Training).unwrap();
    assert!(arrays.gt_valid.as_ref().unwrap().iter().all(|&v| !v));
    assert!(
        arrays
            .gt_future_states
            .as_ref()
            .unwrap()
            .iter()
            .all(|&v| v == 0.0)
    );
    let test = builder
        .build(builder.pairs(PairMode::Test).unwrap()[0], PairMode::Test)
        .unwrap();
    assert_eq!(test.name, "synthetic_1_0_interest");
    assert!(test.gt_future_states.is_none());
}

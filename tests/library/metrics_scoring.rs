//! Hand-derived cases for each metric (challenge configuration). Unless said otherwise agent
//! A (id 1) drives along y = 0 and agent B (id 2) along a far parallel line, both at 20 m/s
//! (speed scale 1) with heading 0, so x = 2·(t − 10) and point i lies at x = 10·(i + 1).

use crate::metrics_support;

use jam::metrics::{EvalScenario, EvalTrack, ObjectType};
use metrics_support::*;

fn pair(zero_at: usize) -> (EvalTrack, EvalTrack) {
    (
        straight(1, 0.0, 20.0, zero_at),
        straight(2, -20.0, 20.0, zero_at),
    )
}

// ---------------------------------------------------------------- minADE / minFDE

#[test]
fn min_ade_and_min_fde_take_the_best_mode_per_step() {
    let (a, b) = pair(10);
    // Mode 0: A off by (i + 1) m along x at point i, B exact.
    //   joint ADE(s) = (mean_{i ≤ s} (i + 1) + 0) / 2 = (s + 2) / 4; joint FDE(s) = (s + 1) / 2.
    // Mode 1: A exact, B off by 4 m across: joint ADE = joint FDE = (0 + 4) / 2 = 2.
    let s = scenario(
        "ade",
        vec![a.clone(), b.clone()],
        [1, 2],
        vec![
            mode(
                0.6,
                (1, shifted(&a, |i| ((i + 1) as f32, 0.0))),
                (2, gt_points(&b)),
            ),
            mode(0.4, (1, gt_points(&a)), (2, shifted(&b, |_| (0.0, 4.0)))),
        ],
    );
    let r = report(&[s]);
    // Step 5: ADE min(7/4, 2) = 1.75; FDE min(3, 2) = 2.
    close(bucket(&r, "TYPE_VEHICLE_5").min_ade, 1.75);
    close(bucket(&r, "TYPE_VEHICLE_5").min_fde, 2.0);
    // Step 9: ADE min(11/4, 2) = 2; FDE min(5, 2) = 2.
    close(bucket(&r, "TYPE_VEHICLE_9").min_ade, 2.0);
    close(bucket(&r, "TYPE_VEHICLE_9").min_fde, 2.0);
    // Step 15: ADE min(17/4, 2) = 2; FDE min(8, 2) = 2.
    close(bucket(&r, "TYPE_VEHICLE_15").min_ade, 2.0);
    close(bucket(&r, "TYPE_VEHICLE_15").min_fde, 2.0);
}

#[test]
fn invalid_ground_truth_steps_are_skipped_not_zero() {
    let ramp = |i: usize| ((i + 1) as f32, 0.0);
    // Scenario 1: A invalid at point 1 (track index 20).
    //   ADE(5) of A over points {0, 2, 3, 4, 5}: (1 + 3 + 4 + 5 + 6) / 5 = 3.8 → joint 1.9.
    //   FDE(5) of A: 6 → joint 3. Lateral 0, longitudinal 6 > 2: a miss.
    let (mut a1, b1) = pair(10);
    a1.states[track_step(1)].valid = false;
    let s1 = scenario(
        "gap",
        vec![a1.clone(), b1.clone()],
        [1, 2],
        vec![mode(1.0, (1, shifted(&a1, ramp)), (2, gt_points(&b1)))],
    );
    // Scenario 2: A invalid at point 5 (track index 40), the measurement step.
    //   ADE(5) over points 0..=4: (1 + 2 + 3 + 4 + 5) / 5 = 3 → joint 1.5.
    //   FDE(5): not measurable, so no measurement; no miss-rate measurement either.
    let (mut a2, b2) = pair(10);
    a2.states[track_step(5)].valid = false;
    let s2 = scenario(
        "final",
        vec![a2.clone(), b2.clone()],
        [1, 2],
        vec![mode(1.0, (1, shifted(&a2, ramp)), (2, gt_points(&b2)))],
    );
    let r = report(&[s1, s2]);
    let at5 = bucket(&r, "TYPE_VEHICLE_5");
    close(at5.min_ade, (1.9 + 1.5) / 2.0);
    // One measurement (3); counting scenario 2 as 0 would give 1.5.
    close(at5.min_fde, 3.0);
    // One measurement (a miss); counting scenario 2 would give 0.5.
    close(at5.miss_rate, 1.0);
}

#[test]
fn an_agent_without_valid_steps_makes_the_mode_unmeasurable() {
    // A invalid at points 0..=5, B 2 m off everywhere. At step 5 A has nothing to measure, so
    // the joint mode has no ADE (not B's alone: (0 + 2)/2 = 1) and the bucket has no
    // measurement (value 0, Waymo's mean of none). At step 9 A has points 6..=9 with errors
    // 7, 8, 9, 10 → 8.5, B 2: joint (8.5 + 2)/2 = 5.25.
    let (mut a, b) = pair(10);
    for i in 0..=5 {
        a.states[track_step(i)].valid = false;
    }
    let s = scenario(
        "blind",
        vec![a.clone(), b.clone()],
        [1, 2],
        vec![mode(
            1.0,
            (1, shifted(&a, |i| ((i + 1) as f32, 0.0))),
            (2, shifted(&b, |_| (0.0, 2.0))),
        )],
    );
    let r = report(&[s]);
    assert_eq!(bucket(&r, "TYPE_VEHICLE_5").min_ade, 0.0);
    assert_eq!(bucket(&r, "TYPE_VEHICLE_5").miss_rate, 0.0);
    close(bucket(&r, "TYPE_VEHICLE_9").min_ade, 5.25);
}

// ---------------------------------------------------------------- matches and miss rate

/// Miss rate at step `s` of one scenario with one mode: A (velocity `velocity` at the current
/// step, 20 m/s along x elsewhere) and B exact except point `s`, moved by `offset_a` and
/// `offset_b`. The ground truth is at x = 0 at point `s`, so errors there are exact.
fn miss_rate_at(
    s: usize,
    velocity: [(f32, f32); 2],
    offset_a: (f32, f32),
    offset_b: (f32, f32),
) -> f64 {
    let zero = track_step(s);
    let agent = |id: i64, y: f64, v: (f32, f32)| {
        track(id, ObjectType::Vehicle, |t| {
            let x = 2.0 * (t as f64 - zero as f64);
            let (vx, vy) = if t == 10 { v } else { (20.0, 0.0) };
            state(x, y, 0.0, vx, vy)
        })
    };
    let a = agent(1, 0.0, velocity[0]);
    let b = agent(2, -20.0, velocity[1]);
    let at = |off: (f32, f32)| move |i: usize| if i == s { off } else { (0.0, 0.0) };
    let sc = scenario(
        "miss",
        vec![a.clone(), b.clone()],
        [1, 2],
        vec![mode(
            1.0,
            (1, shifted(&a, at(offset_a))),
            (2, shifted(&b, at(offset_b))),
        )],
    );
    bucket(&report(&[sc]), &format!("TYPE_VEHICLE_{s}")).miss_rate
}

const FAST: [(f32, f32); 2] = [(20.0, 0.0), (20.0, 0.0)];

#[test]
fn exact_hits_at_each_threshold_and_misses_just_beyond() {
    for (s, lat, lon) in [(5, 1.0f32, 2.0f32), (9, 1.8, 3.6), (15, 3.0, 6.0)] {
        // Heading 0: lateral error = error in y, longitudinal = error in x. At 20 m/s the
        // scale is 1, so an error equal to the threshold is a hit (|e| ≤ threshold) ...
        for off in [(0.0, lat), (0.0, -lat), (lon, 0.0), (-lon, 0.0), (lon, lat)] {
            assert_eq!(
                miss_rate_at(s, FAST, off, (0.0, 0.0)),
                0.0,
                "step {s} {off:?}"
            );
            assert_eq!(
                miss_rate_at(s, FAST, (0.0, 0.0), off),
                0.0,
                "step {s} {off:?}"
            );
        }
        // ... and one just beyond is a miss.
        for off in [
            (0.0, lat + 1e-3),
            (0.0, -lat - 1e-3),
            (lon + 1e-3, 0.0),
            (-lon - 1e-3, 0.0),
        ] {
            assert_eq!(
                miss_rate_at(s, FAST, off, (0.0, 0.0)),
                1.0,
                "step {s} {off:?}"
            );
            assert_eq!(
                miss_rate_at(s, FAST, (0.0, 0.0), off),
                1.0,
                "step {s} {off:?}"
            );
        }
    }
}

#[test]
fn speed_scale_at_its_bounds_and_in_between() {
    // Step 5, thresholds 1.0 lateral / 2.0 longitudinal, scaled by the agent's speed at the
    // current step.
    let both = |v: (f32, f32)| [v, v];
    // 0 and 1 m/s are below 1.4: scale 0.5 → 0.5 m / 1.0 m.
    // 1.4 m/s is the lower bound itself: interpolation at fraction 0 → 0.5.
    for v in [(0.0, 0.0), (1.0, 0.0), (1.4, 0.0)] {
        assert_eq!(
            miss_rate_at(5, both(v), (0.0, 0.5), (0.0, 0.0)),
            0.0,
            "{v:?}"
        );
        assert_eq!(
            miss_rate_at(5, both(v), (0.0, 0.51), (0.0, 0.0)),
            1.0,
            "{v:?}"
        );
        assert_eq!(
            miss_rate_at(5, both(v), (1.0, 0.0), (0.0, 0.0)),
            0.0,
            "{v:?}"
        );
        assert_eq!(
            miss_rate_at(5, both(v), (1.01, 0.0), (0.0, 0.0)),
            1.0,
            "{v:?}"
        );
    }
    // 11 m/s is the upper bound (fraction 1 → 1.0); 30 m/s is above it (1.0).
    for v in [(11.0, 0.0), (30.0, 0.0)] {
        assert_eq!(
            miss_rate_at(5, both(v), (0.0, 1.0), (0.0, 0.0)),
            0.0,
            "{v:?}"
        );
        assert_eq!(
            miss_rate_at(5, both(v), (0.0, 1.01), (0.0, 0.0)),
            1.0,
            "{v:?}"
        );
    }
    // Velocity (3, 4): speed 5, scale 0.5 + 0.5·(5 − 1.4)/(11 − 1.4) = 0.5 + 0.5·0.375 =
    // 0.6875 → 0.6875 m lateral, 1.375 m longitudinal. Only the current step's speed counts
    // (the track is at 20 m/s elsewhere, which would give scale 1).
    let mid = both((3.0, 4.0));
    assert_eq!(miss_rate_at(5, mid, (0.0, 0.687), (0.0, 0.0)), 0.0);
    assert_eq!(miss_rate_at(5, mid, (0.0, 0.688), (0.0, 0.0)), 1.0);
    assert_eq!(miss_rate_at(5, mid, (1.374, 0.0), (0.0, 0.0)), 0.0);
    assert_eq!(miss_rate_at(5, mid, (1.376, 0.0), (0.0, 0.0)), 1.0);
}

#[test]
fn each_agent_has_its_own_scale_and_both_must_match() {
    // A at 1 m/s (lateral threshold 0.5), B at 20 m/s (1.0).
    let v = [(1.0, 0.0), (20.0, 0.0)];
    assert_eq!(miss_rate_at(5, v, (0.0, 0.4), (0.0, 0.9)), 0.0);
    // A at 0.9 is beyond its 0.5 (though within B's 1.0): the joint mode misses.
    assert_eq!(miss_rate_at(5, v, (0.0, 0.9), (0.0, 0.4)), 1.0);
    // B alone beyond: a miss too.
    assert_eq!(miss_rate_at(5, FAST, (0.0, 0.0), (0.0, 1.5)), 1.0);
}

#[test]
fn errors_are_measured_in_the_agent_frame() {
    // A drives north (heading π/2) through (0, 0) at point 5; its lateral axis is global −x,
    // its longitudinal axis global +y.
    let zero = track_step(5);
    let north = track(1, ObjectType::Vehicle, |t| {
        let y = 2.0 * (t as f64 - zero as f64);
        state(0.0, y, std::f32::consts::FRAC_PI_2, 0.0, 20.0)
    });
    let b = straight(2, -20.0, 20.0, zero);
    let rate = |off: (f32, f32)| {
        let at = move |i: usize| if i == 5 { off } else { (0.0, 0.0) };
        let s = scenario(
            "north",
            vec![north.clone(), b.clone()],
            [1, 2],
            vec![mode(1.0, (1, shifted(&north, at)), (2, gt_points(&b)))],
        );
        bucket(&report(&[s]), "TYPE_VEHICLE_5").miss_rate
    };
    // 1.9 m along y is longitudinal (threshold 2): a hit, though it exceeds the lateral 1.
    assert_eq!(rate((0.0, 1.9)), 0.0);
    assert_eq!(rate((0.0, 2.1)), 1.0);
    // 0.9 m along x is lateral (threshold 1): a hit; 1.1 m a miss, though within 2.
    assert_eq!(rate((0.9, 0.0)), 0.0);
    assert_eq!(rate((1.1, 0.0)), 1.0);
}

#[test]
fn miss_rate_is_one_measurement_per_scenario() {
    let (a, b) = pair(10);
    let off = |_: usize| (0.0, 5.0);
    // Scenario 1: mode 0 misses (5 m lateral > 3 m at every step), mode 1 hits: not a miss.
    let s1 = scenario(
        "hit",
        vec![a.clone(), b.clone()],
        [1, 2],
        vec![
            mode(0.9, (1, shifted(&a, off)), (2, gt_points(&b))),
            mode(0.1, (1, gt_points(&a)), (2, gt_points(&b))),
        ],
    );
    // Scenario 2: both modes miss.
    let s2 = scenario(
        "miss",
        vec![a.clone(), b.clone()],
        [1, 2],
        vec![
            mode(0.5, (1, shifted(&a, off)), (2, gt_points(&b))),
            mode(0.5, (1, gt_points(&a)), (2, shifted(&b, off))),
        ],
    );
    assert_eq!(
        bucket(&report(std::slice::from_ref(&s1)), "TYPE_VEHICLE_9").miss_rate,
        0.0
    );
    assert_eq!(
        bucket(&report(std::slice::from_ref(&s2)), "TYPE_VEHICLE_9").miss_rate,
        1.0
    );
    // Together: 1 miss in 2 scenarios, at every step.
    let r = report(&[s1, s2]);
    for step in [5, 9, 15] {
        assert_eq!(bucket(&r, &format!("TYPE_VEHICLE_{step}")).miss_rate, 0.5);
    }
}

// ---------------------------------------------------------------- mAP and soft mAP

/// A scenario of the straight pair whose modes each hit (`true`: exact) or miss (5 m lateral
/// for A at every point, beyond every threshold).
fn ranked(name: &str, modes: &[(f32, bool)]) -> EvalScenario {
    let (a, b) = pair(10);
    let modes = modes
        .iter()
        .map(|&(c, hit)| {
            let lateral = if hit { 0.0 } else { 5.0 };
            mode(c, (1, shifted(&a, |_| (0.0, lateral))), (2, gt_points(&b)))
        })
        .collect();
    scenario(name, vec![a, b], [1, 2], modes)
}

#[test]
fn a_second_match_is_a_false_positive_for_map_and_skipped_for_soft_map() {
    // Both scenarios are straight (one trajectory-type bucket); 2 trajectories.
    // S1: 0.9 hit, 0.8 hit. S2: 0.85 miss, 0.1 hit.
    let r = report(&[
        ranked("s1", &[(0.9, true), (0.8, true)]),
        ranked("s2", &[(0.85, false), (0.1, true)]),
    ]);
    // mAP samples: 0.9 T, 0.85 F, 0.8 F (second match of S1), 0.1 T.
    //   Curve (P, R): (1, 1/2), (1/2, 1/2), (1/3, 1/2), (1/2, 1).
    //   From the end: highest (1/2, 1); (1, 1/2) is higher: + 1/2·(1 − 1/2) = 1/4;
    //   remainder 1/2·1. AP = 3/4.
    // Soft mAP samples: 0.9 T, 0.85 F, 0.1 T (0.8 skipped).
    //   Curve: (1, 1/2), (1/2, 1/2), (2/3, 1). From the end: highest (2/3, 1); (1, 1/2) is
    //   higher: + 2/3·(1 − 1/2) = 1/3; remainder 1/2. AP = 5/6.
    for step in [5, 9, 15] {
        let m = bucket(&r, &format!("TYPE_VEHICLE_{step}"));
        close_ap(m.map, 0.75);
        close_ap(m.soft_map, 5.0 / 6.0);
    }
}

#[test]
fn equal_confidences_rank_false_positives_first() {
    // One trajectory; 0.5 miss and 0.5 hit tie: the miss ranks first whatever the submission
    // order. Curve: (0, 0), (1/2, 1) → AP = 1·(1/2) = 1/2 (hit first would give 1).
    for modes in [[(0.5, false), (0.5, true)], [(0.5, true), (0.5, false)]] {
        let r = report(&[ranked("tie", &modes)]);
        let m = bucket(&r, "TYPE_VEHICLE_5");
        close_ap(m.map, 0.5);
        close_ap(m.soft_map, 0.5);
    }
    // Across scenarios too: S1's hit and S2's miss at 0.4, 2 trajectories.
    // Sorted: F, T → (0, 0), (1/2, 1/2) → AP = 1/2·1/2 = 1/4.
    let r = report(&[ranked("s1", &[(0.4, true)]), ranked("s2", &[(0.4, false)])]);
    close_ap(bucket(&r, "TYPE_VEHICLE_5").map, 0.25);
}

#[test]
fn an_unmeasurable_scenario_adds_no_trajectory_to_map() {
    // S1: one exact mode at 0.9. S2: one exact mode at 0.95, but A's ground truth is invalid
    // at point 5: at step 5 it adds no sample and no trajectory, so AP = 1 (counting its
    // trajectory would cap recall at 1/2: AP 1/2). At step 9 both count: AP 1.
    let s1 = ranked("s1", &[(0.9, true)]);
    let mut s2 = ranked("s2", &[(0.95, true)]);
    s2.tracks[0].states[track_step(5)].valid = false;
    let r = report(&[s1, s2]);
    close_ap(bucket(&r, "TYPE_VEHICLE_5").map, 1.0);
    close_ap(bucket(&r, "TYPE_VEHICLE_9").map, 1.0);
}

#[test]
fn map_is_the_mean_over_trajectory_type_buckets() {
    // S1 (straight): 0.9 hit → straight bucket AP 1.
    // S2 (A turns left): 0.95 miss → left-turn bucket AP 0.
    // mAP = (1 + 0)/2 = 1/2. Pooling both into one bucket would give: 0.95 F, 0.9 T over 2
    // trajectories → (0, 0), (1/2, 1/2) → 1/4.
    let s1 = ranked("straight", &[(0.9, true)]);
    // Left turn: east at 20 m/s to (80, 0) at t = 50, then north to (80, 80), heading π/2.
    let turn = track(1, ObjectType::Vehicle, |t| {
        if t <= 50 {
            state(2.0 * (t as f64 - 10.0), 0.0, 0.0, 20.0, 0.0)
        } else {
            state(
                80.0,
                2.0 * (t as f64 - 50.0),
                std::f32::consts::FRAC_PI_2,
                0.0,
                20.0,
            )
        }
    });
    let b = straight(2, -20.0, 20.0, 10);
    let s2 = scenario(
        "left",
        vec![turn.clone(), b.clone()],
        [1, 2],
        // 5 m off in both x and y: lateral 5 > 3 whichever the heading.
        vec![mode(
            0.95,
            (1, shifted(&turn, |_| (5.0, 5.0))),
            (2, gt_points(&b)),
        )],
    );
    let r = report(&[s1, s2]);
    for step in [5, 9, 15] {
        let m = bucket(&r, &format!("TYPE_VEHICLE_{step}"));
        close_ap(m.map, 0.5);
        close_ap(m.soft_map, 0.5);
    }
}

// ---------------------------------------------------------------- overlap rate

/// A (along y = 0) with its point 7 (t = 50, x = 80) moved by `shift` in the `first`
/// (confidence `c_first`) of two modes; the other mode is exact. B far away; `others` added.
fn overlap_case(
    shift: (f32, f32),
    c_first: f32,
    c_second: f32,
    others: Vec<EvalTrack>,
) -> [f64; 3] {
    let (a, b) = pair(10);
    let moved = shifted(&a, |i| if i == 7 { shift } else { (0.0, 0.0) });
    let mut tracks = vec![a.clone(), b.clone()];
    tracks.extend(others);
    let s = scenario(
        "overlap",
        tracks,
        [1, 2],
        vec![
            mode(c_first, (1, moved), (2, gt_points(&b))),
            mode(c_second, (1, gt_points(&a)), (2, gt_points(&b))),
        ],
    );
    let r = report(&[s]);
    [5, 9, 15].map(|step| bucket(&r, &format!("TYPE_VEHICLE_{step}")).overlap_rate)
}

#[test]
fn overlap_when_boxes_cross_from_the_step_they_do() {
    // A parked 4 × 2 car at (80, 5). A's point 7 moved to (80, 5): heading from its
    // neighbours (70, 0) and (90, 0) is the mean of atan2(−5, 10) and atan2(5, 10) = 0, size
    // 4 × 2 from A's ground truth: the same box as the parked car. Point 7 is after step 5
    // and within steps 9 and 15.
    assert_eq!(
        overlap_case((0.0, 5.0), 0.7, 0.3, vec![parked(3, 80.0, 5.0)]),
        [0.0, 1.0, 1.0]
    );
}

#[test]
fn touching_boxes_do_not_overlap_and_missing_ones_neither() {
    // Moved to (80, 3): box y ∈ [2, 4] touches the parked car's [4, 6] along y = 4: area 0.
    assert_eq!(
        overlap_case((0.0, 3.0), 0.7, 0.3, vec![parked(3, 80.0, 5.0)]),
        [0.0; 3]
    );
    // 1 cm further, y ∈ [2.01, 4.01]: 4 m × 0.01 m of overlap.
    assert_eq!(
        overlap_case((0.0, 3.01), 0.7, 0.3, vec![parked(3, 80.0, 5.0)]),
        [0.0, 1.0, 1.0]
    );
    // Moved to (80, 8): y ∈ [7, 9] misses [4, 6].
    assert_eq!(
        overlap_case((0.0, 8.0), 0.7, 0.3, vec![parked(3, 80.0, 5.0)]),
        [0.0; 3]
    );
}

#[test]
fn overlap_looks_at_the_most_confident_mode_only() {
    let car = || vec![parked(3, 80.0, 5.0)];
    // The overlapping mode is the less confident one: no overlap.
    assert_eq!(overlap_case((0.0, 5.0), 0.3, 0.7, car()), [0.0; 3]);
    // Equal confidences: the first mode is taken.
    assert_eq!(overlap_case((0.0, 5.0), 0.5, 0.5, car()), [0.0, 1.0, 1.0]);
    // Confidences summing to 0 are uniform: the first again.
    assert_eq!(overlap_case((0.0, 5.0), 0.0, 0.0, car()), [0.0, 1.0, 1.0]);
}

#[test]
fn overlap_counts_tracks_valid_now_and_then() {
    // The parked car invalid at t = 50: nothing to hit.
    let mut gone = parked(3, 80.0, 5.0);
    gone.states[50].valid = false;
    assert_eq!(overlap_case((0.0, 5.0), 0.7, 0.3, vec![gone]), [0.0; 3]);
    // Invalid at the current step (t = 10) but valid at t = 50: not considered.
    let mut late = parked(3, 80.0, 5.0);
    late.states[10].valid = false;
    assert_eq!(overlap_case((0.0, 5.0), 0.7, 0.3, vec![late]), [0.0; 3]);
}

#[test]
fn overlap_sees_the_other_predicted_agent_but_not_the_agent_itself() {
    // Exact predictions sit on their own ground-truth boxes: no overlap.
    assert_eq!(overlap_case((0.0, 0.0), 0.7, 0.3, vec![]), [0.0; 3]);
    // B on y = 5 beside A (boxes y ∈ [4, 6] and [−1, 1]); A's point 7 moved onto B's box at
    // t = 50, (80, 5).
    let a = straight(1, 0.0, 20.0, 10);
    let b = straight(2, 5.0, 20.0, 10);
    let moved = shifted(&a, |i| if i == 7 { (0.0, 5.0) } else { (0.0, 0.0) });
    let s = scenario(
        "pair",
        vec![a.clone(), b.clone()],
        [1, 2],
        vec![mode(1.0, (1, moved), (2, gt_points(&b)))],
    );
    let r = report(&[s]);
    assert_eq!(bucket(&r, "TYPE_VEHICLE_5").overlap_rate, 0.0);
    assert_eq!(bucket(&r, "TYPE_VEHICLE_9").overlap_rate, 1.0);
}

#[test]
fn predicted_box_takes_the_agents_ground_truth_size_at_that_step() {
    // A's ground-truth length at t = 50 is 0: its predicted box there has no area.
    let (mut a, b) = pair(10);
    a.states[50].length = 0.0;
    let moved = shifted(&a, |i| if i == 7 { (0.0, 5.0) } else { (0.0, 0.0) });
    let s = scenario(
        "size",
        vec![a, b.clone(), parked(3, 80.0, 5.0)],
        [1, 2],
        vec![mode(1.0, (1, moved), (2, gt_points(&b)))],
    );
    assert_eq!(bucket(&report(&[s]), "TYPE_VEHICLE_15").overlap_rate, 0.0);
}

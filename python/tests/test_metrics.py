"""jam.metrics through the array API of Waymo's op: the cases of the Rust metric tests
(`tests/metrics_waymo_cases.rs`, `tests/metrics_scoring.rs`, `tests/metrics_cli.rs` on
`examples/metrics_case.json`), whose expected values are Waymo's own test assertions or worked
out by hand in those files' comments; accumulation, merging and pickling; configurations."""

import json
import math
import pickle
import struct

import numpy as np
import pytest

import jam
from jam.metrics import Accumulator, MotionMetricsConfig, breakdown_names, motion_metrics
from conftest import repo_file

# ---------------------------------------------------------------- building the op's arrays


def op_arrays(scenarios, num_steps):
    """The op's inputs for `scenarios`, one batch row each (M = 1, N = 2). A scenario is
    `(tracks, predicted, modes)`: tracks `(object_type, [(x, y, length, width, heading, vx,
    vy)] * TG, valid [TG])`, the two predicted track indices, modes `(confidence, xy_a,
    xy_b)`. Rows are padded with all-invalid agents."""
    b = len(scenarios)
    a = max(len(s[0]) for s in scenarios)
    k = max(len(s[2]) for s in scenarios)
    assert all(len(s[2]) == k for s in scenarios), "one K per call"
    tg = len(scenarios[0][0][0][1])
    gt = np.zeros((b, a, tg, 7), np.float32)
    valid = np.zeros((b, a, tg), bool)
    types = np.zeros((b, a), np.int64)
    pred = np.zeros((b, 1, k, 2, num_steps, 2), np.float32)
    score = np.zeros((b, 1, k), np.float32)
    indices = np.zeros((b, 1, 2), np.int64)
    for i, (tracks, predicted, modes) in enumerate(scenarios):
        for j, (object_type, states, v) in enumerate(tracks):
            gt[i, j] = states
            valid[i, j] = v
            types[i, j] = object_type
        indices[i, 0] = predicted
        for m, (confidence, xy_a, xy_b) in enumerate(modes):
            score[i, 0, m] = confidence
            pred[i, 0, m, 0] = xy_a
            pred[i, 0, m, 1] = xy_b
    return dict(
        prediction_trajectory=pred,
        prediction_score=score,
        ground_truth_trajectory=gt,
        ground_truth_is_valid=valid,
        prediction_ground_truth_indices=indices,
        prediction_ground_truth_indices_mask=np.ones((b, 1, 2), bool),
        object_type=types,
    )


def by_name(result, metric):
    return dict(zip(result.breakdown_names, getattr(result, metric).tolist()))


# ---------------------------------------------------------------- Waymo's own op test cases

# The configuration of Waymo's op tests: 10 Hz tracks and predictions, no history, 4 future
# states, one measurement step (3) with thresholds 1 m lateral / 2 m longitudinal, speed
# scale 1 unless changed. Given as protobuf text, as Waymo's tests build it.
WAYMO_TEST_CONFIG = """
    track_steps_per_second: 10
    prediction_steps_per_second: 10
    track_history_samples: 0
    track_future_samples: 4
    speed_lower_bound: 1.4
    speed_upper_bound: 11.0
    speed_scale_lower: 1.0
    speed_scale_upper: 1.0
    max_predictions: 6
    step_configurations { measurement_step: 3 lateral_miss_threshold: 1.0
                          longitudinal_miss_threshold: 2.0 }
"""


def waymo_gt(vx1=-10.0, vy1=0.0):
    """Agent 0 along the diagonal (2, 2) → (10, 10), heading π/4, velocity (20, 20); agent 1
    westwards (−1, 0) → (−5, 0), heading 3.14159, velocity (vx1, vy1); 1 × 1 boxes."""
    a0 = [(2.0 + 2 * t, 2.0 + 2 * t, 1, 1, 0.78539816, 20.0, 20.0) for t in range(5)]
    a1 = [(-1.0 - t, 0.0, 1, 1, 3.14159, vx1, vy1) for t in range(5)]
    return [(1, a0, [True] * 5), (1, a1, [True] * 5)]


ONE = [(4, 4), (6, 6), (8, 8), (10, 10)]
TWO = [(-2, 0), (-3, 0), (-4, 0), (-5, 0)]


def waymo_case(modes, config=WAYMO_TEST_CONFIG, tracks=None):
    arrays = op_arrays([(tracks or waymo_gt(), [0, 1], modes)], num_steps=4)
    result = motion_metrics(config=config, **arrays)
    # Three breakdowns (vehicle, pedestrian, cyclist at step 3); only vehicles were scored.
    assert result.breakdown_names == ["TYPE_VEHICLE_3", "TYPE_PEDESTRIAN_3", "TYPE_CYCLIST_3"]
    for metric in result:
        assert metric.shape == (3,) and metric.dtype == np.float32
        assert metric[1] == metric[2] == -1.0
    return result


def miss_and_map(modes, **kw):
    r = waymo_case(modes, **kw)
    return float(r.miss_rate[0]), float(r.mean_average_precision[0])


def test_waymo_exact_prediction_is_no_miss():
    assert miss_and_map([(0.5, ONE, TWO)]) == (0.0, 1.0)


def test_waymo_prediction_order_follows_the_indices():
    # The trajectories in the other order, with the indices swapped.
    arrays = op_arrays([(waymo_gt(), [1, 0], [(0.5, TWO, ONE)])], num_steps=4)
    r = motion_metrics(config=WAYMO_TEST_CONFIG, **arrays)
    assert (r.miss_rate[0], r.mean_average_precision[0]) == (0.0, 1.0)


@pytest.mark.parametrize(
    "one, two",
    [
        # 1.01 m to the side of agent 1.
        (ONE, [(-2, 1.01), (-3, 1.01), (-4, 1.01), (-5, 1.01)]),
        # (−0.708, 0.708) across heading π/4: 1.0013 m lateral.
        ([(4, 4), (6, 6), (8, 8), (9.292, 10.708)], TWO),
        # 2.01 m too far for agent 1.
        (ONE, [(-2, 0), (-3, 0), (-4, 0), (-7.01, 0)]),
        # 2.0011 m ahead along the diagonal.
        ([(4, 4), (6, 6), (8, 8), (11.415, 11.415)], TWO),
    ],
)
def test_waymo_errors_beyond_the_thresholds_miss(one, two):
    assert miss_and_map([(0.5, one, two)]) == (1.0, 0.0)


def test_waymo_error_within_the_longitudinal_threshold_hits():
    # 1.9997 m ahead along the diagonal.
    assert miss_and_map([(0.5, [(4, 4), (6, 6), (8, 8), (11.414, 11.414)], TWO)]) == (0.0, 1.0)


@pytest.mark.parametrize(
    "last, hits",
    [
        # 0.75 m lateral for agent 1: scale 1 at 10 m/s, 0.5 at rest, 0.74975 at 1.999 m/s,
        # 0.75025 at 2.001 m/s (0.5 below 1 m/s to 1.0 above 3 m/s).
        ((-5, 0.75), {-10.0: True, 0.0: False, 1.999: False, 2.001: True}),
        # 1.5 m longitudinal: threshold 2 m times the same scales.
        ((-6.5, 0), {-10.0: True, 0.0: False, 1.999: False, 2.001: True}),
    ],
)
def test_waymo_speed_scaling(last, hits):
    config = MotionMetricsConfig.from_text(WAYMO_TEST_CONFIG)
    config.speed_scale_lower, config.speed_scale_upper = 0.5, 1.0
    config.speed_lower_bound, config.speed_upper_bound = 1.0, 3.0
    for speed, hit in hits.items():
        modes = [(0.5, ONE, TWO[:3] + [last])]
        miss, _ = miss_and_map(modes, config=config, tracks=waymo_gt(vx1=speed))
        assert miss == (0.0 if hit else 1.0), speed


def test_waymo_two_joint_predictions():
    long = [(-2, 0), (-3, 0), (-4, 0), (-7.01, 0)]
    # 0.8 misses, 0.5 is exact: no miss; samples 0.8 F, 0.5 T over 1 trajectory → AP 1/2.
    assert miss_and_map([(0.8, ONE, long), (0.5, ONE, TWO)]) == (0.0, 0.5)
    # Both miss.
    far = [(4, 4), (6, 6), (8, 8), (14, 14)]
    assert miss_and_map([(0.8, ONE, long), (0.5, far, TWO)]) == (1.0, 0.0)


def test_waymo_min_ade_and_min_fde():
    # Mode 0: agent 0 on the x axis (errors 4, 6, 8, 10 → ADE 7, FDE 10), agent 1 on the y
    # axis (errors 2√2·(1, 1.5, 2, 2.5) → ADE 3.5√2, FDE 5√2); mode 1 further off.
    r = waymo_case(
        [
            (0.5, [(4, 0), (6, 0), (8, 0), (10, 0)], [(0, 2), (0, 3), (0, 4), (0, 5)]),
            (0.5, [(14, 0), (16, 0), (18, 0), (20, 0)], [(0, 22), (0, 23), (0, 24), (0, 25)]),
        ]
    )
    assert abs(r.min_ade[0] - 5.97487) < 1e-4
    assert abs(r.min_fde[0] - 8.53553) < 1e-4
    assert abs(r.min_ade[0] - (7 + 3.5 * math.sqrt(2)) / 2) <= 1e-6
    assert abs(r.min_fde[0] - (10 + 5 * math.sqrt(2)) / 2) <= 1e-6


def test_waymo_object_type_of_the_higher_priority_agent():
    # Agent 0 parked at the origin (stationary), agent 1 a pedestrian: the pedestrian bucket.
    tracks = waymo_gt()
    tracks[0] = (1, [(0, 0, 1, 1, 0.78539816, 0, 0)] * 5, [True] * 5)
    tracks[1] = (2,) + tracks[1][1:]
    zero = [(0, 0)] * 4
    long = [(-2, 0), (-3, 0), (-4, 0), (-7.01, 0)]
    arrays = op_arrays([(tracks, [0, 1], [(0.8, zero, long), (0.5, zero, TWO)])], 4)
    r = motion_metrics(config=WAYMO_TEST_CONFIG, **arrays)
    assert r.miss_rate.tolist() == [-1.0, 0.0, -1.0]
    assert r.mean_average_precision.tolist() == [-1.0, 0.5, -1.0]


# ---------------------------------------------------------------- challenge configuration


def straight(y, speed=20.0, size=(4.0, 2.0)):
    """A vehicle along +x on the line y at `speed` (heading 0), x = 0 at track index 10."""
    states = [(speed * 0.1 * (t - 10), y, size[0], size[1], 0.0, speed, 0.0) for t in range(91)]
    return (1, states, [True] * 91)


def points(track, offset=lambda i: (0.0, 0.0)):
    """The track's positions at the 16 prediction points (track index (i + 1)·5 + 10), point
    i moved by offset(i)."""
    states = track[1]
    out = []
    for i in range(16):
        x, y = states[(i + 1) * 5 + 10][:2]
        dx, dy = offset(i)
        out.append((x + dx, y + dy))
    return out


A, B = straight(0.0), straight(-20.0)


def ranked(modes):
    """The straight pair; each mode hits (exact) or misses (A 5 m to the side everywhere)."""
    return (
        [A, B],
        [0, 1],
        [(c, points(A, lambda i: (0.0, 0.0 if hit else 5.0)), points(B)) for c, hit in modes],
    )


def test_min_ade_and_min_fde_take_the_best_mode_per_step():
    # Mode 0: A off by (i + 1) m along x, B exact: ADE(s) = (s + 2)/4, FDE(s) = (s + 1)/2.
    # Mode 1: A exact, B 4 m across: ADE = FDE = 2.
    s = (
        [A, B],
        [0, 1],
        [
            (0.6, points(A, lambda i: (i + 1.0, 0.0)), points(B)),
            (0.4, points(A), points(B, lambda i: (0.0, 4.0))),
        ],
    )
    r = motion_metrics(**op_arrays([s], 16))
    assert by_name(r, "min_ade")["TYPE_VEHICLE_5"] == 1.75
    for step in (5, 9, 15):
        assert by_name(r, "min_fde")[f"TYPE_VEHICLE_{step}"] == 2.0
    for step in (9, 15):
        assert by_name(r, "min_ade")[f"TYPE_VEHICLE_{step}"] == 2.0


def test_a_second_match_is_a_false_positive_for_map_and_skipped_for_soft_map():
    # S1: 0.9 hit, 0.8 hit. S2: 0.85 miss, 0.1 hit. mAP samples 0.9 T, 0.85 F, 0.8 F, 0.1 T
    # → AP 3/4; soft mAP skips 0.8 → 0.9 T, 0.85 F, 0.1 T → AP 5/6.
    arrays = op_arrays([ranked([(0.9, True), (0.8, True)]), ranked([(0.85, False), (0.1, True)])], 16)
    r = motion_metrics(**arrays)
    for step in (5, 9, 15):
        name = f"TYPE_VEHICLE_{step}"
        assert abs(by_name(r, "mean_average_precision")[name] - 0.75) <= 1e-6
        assert abs(by_name(r, "soft_mean_average_precision")[name] - 5 / 6) <= 1e-6
    assert r.scenarios == 2


def test_equal_confidences_rank_false_positives_first():
    for modes in ([(0.5, False), (0.5, True)], [(0.5, True), (0.5, False)]):
        r = motion_metrics(**op_arrays([ranked(modes)], 16))
        assert abs(by_name(r, "mean_average_precision")["TYPE_VEHICLE_5"] - 0.5) <= 1e-6


def test_overlap_with_a_track_that_is_not_predicted():
    # A parked 4 × 2 car at (80, 5); A's point 7 (t = 50) moved onto it in the more confident
    # mode: an overlap from step 9 on (point 7 is after step 5).
    parked = (1, [(80.0, 5.0, 4.0, 2.0, 0.0, 0.0, 0.0)] * 91, [True] * 91)
    moved = points(A, lambda i: (0.0, 5.0) if i == 7 else (0.0, 0.0))
    s = ([A, B, parked], [0, 1], [(0.7, moved, points(B)), (0.3, points(A), points(B))])
    r = motion_metrics(**op_arrays([s], 16))
    overlap = by_name(r, "overlap_rate")
    assert [overlap[f"TYPE_VEHICLE_{s}"] for s in (5, 9, 15)] == [0.0, 1.0, 1.0]
    # Without the parked car among the agents there is nothing to hit.
    s = ([A, B], [0, 1], [(0.7, moved, points(B)), (0.3, points(A), points(B))])
    r = motion_metrics(**op_arrays([s], 16))
    assert by_name(r, "overlap_rate")["TYPE_VEHICLE_15"] == 0.0


# ---------------------------------------------------------------- the example case


def example_case_arrays():
    """examples/metrics_case.json (the `jam metrics` schema) as one batch of op arrays per
    scenario (their numbers of modes differ)."""
    case = json.loads(repo_file("examples/metrics_case.json").read_text())
    codes = {"unset": 0, "vehicle": 1, "pedestrian": 2, "cyclist": 3, "other": 4}
    batches = []
    for s in case["scenarios"]:
        ids = [t["id"] for t in s["tracks"]]
        tracks = [
            (
                codes[t["object_type"]],
                [
                    (st["x"], st["y"], st["length"], st["width"], st["heading"], st["vx"], st["vy"])
                    for st in t["states"]
                ],
                [st["valid"] for st in t["states"]],
            )
            for t in s["tracks"]
        ]
        a, b = s["predicted_ids"]
        modes = []
        for m in s["modes"]:
            xy = {t["id"]: t["xy"] for t in m["trajectories"]}
            modes.append((m["confidence"], xy[a], xy[b]))
        arrays = op_arrays([(tracks, [ids.index(a), ids.index(b)], modes)], 16)
        arrays["object_id"] = np.array([ids])
        arrays["scenario_id"] = [s["scenario_id"]]
        batches.append(arrays)
    return batches


def test_the_example_case():
    acc = Accumulator()
    for arrays in example_case_arrays():
        assert acc.add(**arrays) == 1
    r = acc.result()
    # The values worked out in tests/metrics_cli.rs: scenario 1 is two vehicles, scenario 2 a
    # vehicle and a pedestrian (pedestrian bucket); no cyclists.
    assert by_name(r, "min_fde")["TYPE_VEHICLE_5"] == 0.0
    assert by_name(r, "miss_rate")["TYPE_VEHICLE_5"] == 0.0
    assert abs(by_name(r, "min_fde")["TYPE_VEHICLE_9"] - 0.5) < 1e-6
    assert by_name(r, "overlap_rate")["TYPE_VEHICLE_9"] == 0.0
    assert by_name(r, "overlap_rate")["TYPE_VEHICLE_15"] == 1.0
    assert by_name(r, "miss_rate")["TYPE_VEHICLE_15"] == 1.0
    assert all(by_name(r, "min_ade")[f"TYPE_PEDESTRIAN_{s}"] >= 0.0 for s in (5, 9, 15))
    assert all(by_name(r, "min_ade")[f"TYPE_CYCLIST_{s}"] == -1.0 for s in (5, 9, 15))
    assert r.scenarios == 2
    assert set(r.avg) == {
        "min_ade",
        "min_fde",
        "miss_rate",
        "overlap_rate",
        "mean_average_precision",
        "soft_mean_average_precision",
    }
    # The paper's All (Avg): the mean over the 6 breakdowns with scenarios.
    present = [v for v in r.min_ade.tolist() if v != -1.0]
    assert len(present) == 6
    assert abs(r.avg["min_ade"] - sum(present) / 6) < 1e-6


# ---------------------------------------------------------------- accumulation


def several_batches():
    batches = [ranked([(0.9, True), (0.8, True)]), ranked([(0.85, False), (0.1, True)])]
    batches += [ranked([(0.3, False), (0.2, True)]), ranked([(0.6, True), (0.55, False)])]
    return [op_arrays([s], 16) for s in batches]


def concatenated(batches):
    return {key: np.concatenate([b[key] for b in batches]) for key in batches[0]}


def assert_same_result(a, b):
    assert a.breakdown_names == b.breakdown_names
    for metric in ("min_ade", "min_fde", "miss_rate", "overlap_rate", "mean_average_precision", "soft_mean_average_precision"):
        np.testing.assert_array_equal(getattr(a, metric), getattr(b, metric), err_msg=metric)
    assert a.avg == b.avg and a.scenarios == b.scenarios


def test_accumulated_batches_equal_one_call():
    batches = several_batches()
    one_call = motion_metrics(**concatenated(batches))
    acc = Accumulator()
    for b in reversed(batches):
        acc.add(**b)
    assert_same_result(acc.result(), one_call)
    # Averaging per-batch mAP instead would be wrong: the per-batch APs differ from the pooled.
    per_batch = [motion_metrics(**b).mean_average_precision[0] for b in batches]
    assert abs(np.mean(per_batch) - one_call.mean_average_precision[0]) > 1e-3


def test_merged_and_pickled_shards_equal_one_call():
    batches = several_batches()
    one_call = motion_metrics(**concatenated(batches))
    shards = [Accumulator(), Accumulator()]
    for i, b in enumerate(batches):
        shards[i % 2].add(**b)
    # A shard travels as a pickle (as from a worker process) and merges exactly.
    restored = pickle.loads(pickle.dumps(shards[1]))
    assert restored.scenarios == 2
    shards[0].merge(restored)
    assert_same_result(shards[0].result(), one_call)
    # The other shard is unchanged by being merged.
    assert restored.scenarios == 2


def test_an_invalid_batch_adds_nothing():
    acc = Accumulator()
    good = several_batches()
    acc.add(**good[0])
    before = acc.result()
    bad = concatenated(good[1:3])
    bad["prediction_ground_truth_indices"][1, 0, 1] = 7
    with pytest.raises(jam.InvalidInputError, match=r"prediction_ground_truth_indices\[1, 0, 1\] = 7"):
        acc.add(**bad)
    assert_same_result(acc.result(), before)


def test_merging_different_configurations_fails():
    other = MotionMetricsConfig()
    other.max_predictions = 5
    with pytest.raises(jam.InvalidInputError, match="different configurations"):
        Accumulator().merge(Accumulator(other))


def test_padding_predictions_are_skipped():
    arrays = several_batches()[0]
    padded = {k: np.concatenate([v, v]) for k, v in arrays.items()}
    padded["prediction_ground_truth_indices_mask"][1] = False
    assert_same_result(motion_metrics(**padded), motion_metrics(**arrays))


# ---------------------------------------------------------------- results and configurations


def test_the_result_unpacks_like_the_op_and_names_like_the_reference():
    r = motion_metrics(**several_batches()[0])
    min_ade, min_fde, miss_rate, overlap_rate, mean_ap = r
    assert len(r) == 5 and r[4] is mean_ap and min_ade is r.min_ade
    d = r.to_dict()
    assert d["mAP_TYPE_VEHICLE_5"] == float(mean_ap[0])
    assert d["soft_mAP_TYPE_CYCLIST_15"] == -1.0
    assert len(d) == 6 * 9


def test_breakdown_names_follow_waymo_order():
    assert breakdown_names() == [
        f"TYPE_{t}_{s}" for t in ("VEHICLE", "PEDESTRIAN", "CYCLIST") for s in (5, 9, 15)
    ]


def test_the_challenge_config_round_trips_through_text_and_proto_bytes():
    text = """
        track_steps_per_second: 10  prediction_steps_per_second: 2
        track_history_samples: 10  track_future_samples: 80
        speed_lower_bound: 1.4  speed_upper_bound: 11.0
        speed_scale_lower: 0.5  speed_scale_upper: 1.0
        step_configurations { measurement_step: 5 lateral_miss_threshold: 1.0 longitudinal_miss_threshold: 2.0 }
        step_configurations { measurement_step: 9 lateral_miss_threshold: 1.8 longitudinal_miss_threshold: 3.6 }
        step_configurations { measurement_step: 15 lateral_miss_threshold: 3.0 longitudinal_miss_threshold: 6.0 }
        max_predictions: 6  # the challenge's K
    """
    assert MotionMetricsConfig.from_text(text) == MotionMetricsConfig()

    # The same configuration serialised by hand in the protobuf wire format (field numbers
    # of Waymo's motion_metrics.proto): what `config.SerializeToString()` gives.
    def varint_field(number, value):
        return bytes([number << 3, value])

    def float_field(number, value):
        return bytes([number << 3 | 5]) + struct.pack("<f", value)

    def step(measurement_step, lateral, longitudinal):
        body = varint_field(1, measurement_step) + float_field(2, lateral) + float_field(3, longitudinal)
        return bytes([9 << 3 | 2, len(body)]) + body

    wire = b"".join(
        [varint_field(1, 10), varint_field(2, 2), varint_field(3, 10), varint_field(4, 80)]
        + [float_field(5, 1.4), float_field(6, 11.0), float_field(7, 0.5), float_field(8, 1.0)]
        + [step(5, 1.0, 2.0), step(9, 1.8, 3.6), step(15, 3.0, 6.0), varint_field(10, 6)]
    )
    # Single-precision fields come back as the float32 values the proto holds.
    assert MotionMetricsConfig.from_proto(wire) == MotionMetricsConfig()
    arrays = several_batches()[0]
    assert_same_result(motion_metrics(config=wire, **arrays), motion_metrics(**arrays))


def test_unset_proto_fields_take_the_proto_defaults():
    # max_predictions and one measurement step set: every other scalar takes its [default = ...].
    step = bytes([1 << 3, 5, 2 << 3 | 5]) + struct.pack("<f", 1.0) + bytes([3 << 3 | 5]) + struct.pack("<f", 2.0)
    config = MotionMetricsConfig.from_proto(bytes([10 << 3, 5, 9 << 3 | 2, len(step)]) + step)
    assert config.max_predictions == 5
    assert config.track_future_samples == 80 and len(config.step_configurations) == 1
    # With no measurement step at all nothing would be measured: the crate refuses the config.
    with pytest.raises(jam.InvalidInputError, match="step_configurations is empty"):
        MotionMetricsConfig.from_proto(bytes([10 << 3, 5]))


def test_invalid_configurations_raise_the_crates_message():
    with pytest.raises(jam.InvalidInputError, match="unknown field"):
        MotionMetricsConfig.from_dict({"max_prediction": 3})
    config = MotionMetricsConfig()
    config.prediction_steps_per_second = 3
    with pytest.raises(jam.InvalidInputError, match="integer multiple"):
        Accumulator(config)
    with pytest.raises(jam.InvalidInputError, match="unknown field 'max_prediction'"):
        MotionMetricsConfig.from_text("max_prediction: 3")
    with pytest.raises(TypeError):
        Accumulator(config=3.5)

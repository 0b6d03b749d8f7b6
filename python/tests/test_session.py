"""jam.Session, the 10 Hz loop: a WOMD scenario replayed frame by frame predicts, at its
current step, what the batch path (jam.womd.pairs -> jam.Predictor.predict) predicts for the
same pairs, bit for bit; the GIL is released while predicting; bad frames raise
jam.InvalidInputError and change nothing; deadlines and fallbacks."""

import math
import sys
import threading

import numpy as np
import pytest

import jam
from conftest import OUTPUT_NAMES, fixture, repo_file

WEIGHTS = "weights/jam_paper_f16.safetensors"


@pytest.fixture(scope="module")
def predictor():
    return jam.Predictor(repo_file(WEIGHTS))


@pytest.fixture(scope="module")
def womd():
    """The shared WOMD scenario, its frames (steps 0..10) and up to 8 of its training pairs
    as the batch path builds them: (track ids, pair arrays)."""
    path = fixture("womd/womd_scenario_input.tfrecord")
    scenario = next(iter(jam.womd.scenarios(path)))
    pairs = []
    for name, arrays in jam.womd.pairs(scenario, on_error="skip"):
        a, b = (int(i) for i in name.split("_")[-3:-1])
        pairs.append(((scenario.tracks[a].id, scenario.tracks[b].id), arrays))
    assert pairs, "no pair"
    return path, scenario, scenario.frames()[:11], pairs[:8]


def frames_from_tracks(scenario, steps):
    """The objects of each step built from the tracks directly: valid and finite states, in
    track order, at 0.1 * step s (jam::session::scenario_frames' rule)."""
    keys = ("x", "y", "z", "heading", "vx", "vy", "length", "width", "height")
    out = []
    for step in range(steps):
        objects = []
        for t in scenario.tracks:
            s = t.states[step]
            if t.valid[step] and np.isfinite(s).all():
                objects.append({"id": t.id, "object_type": t.object_type, **dict(zip(keys, map(float, s)))})
        out.append((0.1 * step, objects))
    return out


def replay(session, frames):
    for step, frame in enumerate(frames):
        report = session.observe(frame["time"], frame["objects"], frame["signals"])
        assert report["step"] == step and report["missed_steps"] == 0


def test_frames_are_the_tracks_valid_at_each_step(womd):
    _, scenario, frames, _ = womd
    for (time, objects), frame in zip(frames_from_tracks(scenario, 11), frames):
        assert frame["time"] == time
        assert frame["objects"] == objects


def test_replay_equals_the_batch_path_bit_for_bit(womd, predictor):
    path, scenario, frames, pairs = womd
    ids = [p[0] for p in pairs]
    expected = predictor.predict(jam.womd.model_inputs([p[1] for p in pairs]))
    for source in (path, scenario):  # a map file and a decoded Scenario
        session = jam.Session(predictor, source)
        replay(session, frames)
        assert session.now == (1.0, 10)
        assert "now 1 s (step 10), deadline None" in repr(session)
        out = session.predict(ids)
        assert out["step"] == 10 and math.isclose(out["time"], 1.0)
        assert [p["track_ids"] for p in out["pairs"]] == ids
        for i, p in enumerate(out["pairs"]):
            assert p["predicted"], p["reason"]
            for name in OUTPUT_NAMES:
                got, want = p["raw"][name], expected[name][i]
                assert got.dtype == np.float32 and got.shape == want.shape, name
                assert np.array_equal(got, want), f"pair {ids[i]}: {name} differs"
            assert np.array_equal(p["joint_probs"], expected["joint_probs"][i])
            # Ranked: the probabilities sorted, the network indices a permutation of them.
            assert np.array_equal(p["probabilities"], p["joint_probs"][p["mode_index"]])
            assert np.all(np.diff(p["probabilities"]) <= 0)
            assert p["trajectories"].shape == (6, 2, 80, 6)
            # Agent 0's trajectory in the global frame: the scene frame's points turned by the
            # pose (the raw channels are scene-frame x, y).
            x0, y0, h = p["pose"]
            k = int(p["mode_index"][0])
            sx, sy = p["raw"]["joint_interactions"][0, k, :, 0], p["raw"]["joint_interactions"][0, k, :, 1]
            gx = x0 + np.cos(h) * sx.astype(np.float64) - np.sin(h) * sy.astype(np.float64)
            assert np.allclose(p["trajectories"][0, 0, :, 0], gx, atol=1e-6)


def test_predict_around_is_predict_of_its_pairs(womd, predictor):
    path, _, frames, pairs = womd
    session = jam.Session(predictor, path)
    replay(session, frames)
    ego = pairs[0][0][0]
    around = session.pairs_around(ego, k=3)
    assert 0 < len(around) <= 3 and all(a == ego for a, _ in around)
    a = session.predict_around(ego, k=3)
    b = session.predict(around)
    assert [p["track_ids"] for p in a["pairs"]] == around
    for p, q in zip(a["pairs"], b["pairs"]):
        for name in OUTPUT_NAMES:
            assert np.array_equal(p["raw"][name], q["raw"][name])


def test_the_gil_is_released_while_predicting(womd, predictor):
    """While predict runs, another Python thread keeps counting. Were the GIL held for the
    whole call, the counter could move only in the switch intervals just before and after it
    (0.1 ms here: a few thousand counts; with the GIL released it counts for the whole call,
    hundreds of milliseconds: hundreds of thousands)."""
    path, _, frames, pairs = womd
    session = jam.Session(predictor, path)
    replay(session, frames)
    ids = [p[0] for p in pairs]
    count = [0]
    stop = threading.Event()

    def counter():
        while not stop.is_set():
            count[0] += 1

    interval = sys.getswitchinterval()
    sys.setswitchinterval(1e-4)
    thread = threading.Thread(target=counter)
    thread.start()
    try:
        while count[0] == 0:
            pass
        before = count[0]
        session.predict(ids)
        during = count[0] - before
    finally:
        stop.set()
        thread.join()
        sys.setswitchinterval(interval)
    assert during > 50_000, f"the counter advanced {during} times during predict"


def test_bad_frames_raise_and_change_nothing(womd, predictor):
    path, _, frames, pairs = womd
    ids = [p[0] for p in pairs][:2]
    session = jam.Session(predictor, path)
    replay(session, frames[:10])
    good = frames[10]
    objects = good["objects"]
    bad = [
        (math.nan, objects, "not finite"),
        (0.9, objects, "not after"),
        (1.05, objects, "off the 10 Hz grid"),
        (1.0, objects + [dict(objects[0])], "appears twice"),
        (1.0, [dict(objects[0], x=math.nan)] + objects[1:], r"\) x: non-finite value"),
        (1.0, [dict(objects[0], object_type=9)] + objects[1:], "type: value 9 .* is outside 0..5"),
        (1.0, [dict(objects[0], speed=3.0)] + objects[1:], "unknown key 'speed'"),
        (1.0, [{k: v for k, v in objects[0].items() if k != "vx"}] + objects[1:], "the key 'vx' is missing"),
        (1.0, [dict(objects[0], id="car")] + objects[1:], r"objects\[0\]\['id'\]: expected an integer \(int\), got str"),
        (1.0, ["not a dict"], "expected a dict"),
        (1.0, 5, "expected a list of dicts"),
    ]
    for time, objs, needle in bad:
        with pytest.raises(jam.InvalidInputError, match=needle):
            session.observe(time, objs, good["signals"])
    with pytest.raises(jam.InvalidInputError, match="state: value 11"):
        session.observe(1.0, objects, [{"lane": 1, "state": 11, "stop_point": (1.0, 2.0, 0.0)}])
    with pytest.raises(ValueError):  # InvalidInputError is a ValueError too
        session.observe(1.0, objects, [{"lane": 1, "state": 4, "stop_point": (1.0,)}])
    # Nothing of it stuck: the good frame is step 10, and the predictions are a clean
    # session's, bit for bit.
    assert session.now == (pytest.approx(0.9), 9)
    assert session.observe(good["time"], objects, good["signals"])["step"] == 10
    clean = jam.Session(predictor, path)
    replay(clean, frames)
    for p, q in zip(session.predict(ids)["pairs"], clean.predict(ids)["pairs"]):
        assert np.array_equal(p["raw"]["joint_interactions"], q["raw"]["joint_interactions"])
    with pytest.raises(jam.InvalidInputError, match="not held"):
        session.predict([(ids[0][0], 123456789)])
    with pytest.raises(jam.InvalidInputError, match="itself"):
        session.predict([(ids[0][0], ids[0][0])])
    with pytest.raises(jam.InvalidInputError, match="horizon"):
        session.predict_around(ids[0][0], horizon=math.nan)


def test_deadlines_and_fallbacks(womd, predictor):
    path, _, frames, pairs = womd
    ids = [p[0] for p in pairs]
    session = jam.Session(predictor, path, deadline_ms=0.0)
    assert session.deadline_ms == 0.0
    replay(session, frames)
    out = session.predict(ids)
    for p in out["pairs"]:
        assert not p["predicted"] and p["fallback"] == "deadline" and "deadline" in p["reason"]
        assert p["raw"] is None and p["probabilities"].tolist() == [1.0]
        assert p["trajectories"].shape == (1, 2, 80, 6)
        assert np.all(p["trajectories"][..., 4:] == 0.0)  # no uncertainty
    # Agent 0's constant velocity from its current state, by hand (float32 as the library).
    a = ids[0][0]
    o = next(o for o in frames[10]["objects"] if o["id"] == a)
    t = 0.1 * np.arange(1, 81)
    x = (o["x"] + np.float64(np.float32(o["vx"])) * t).astype(np.float32)
    assert np.array_equal(out["pairs"][0]["trajectories"][0, 0, :, 0].astype(np.float32), x)
    session.deadline_ms = None
    assert session.deadline_ms is None
    assert all(p["predicted"] for p in session.predict(ids)["pairs"])
    for bad in (-1.0, math.nan, math.inf):
        with pytest.raises(jam.InvalidInputError, match="deadline_ms"):
            session.deadline_ms = bad
    assert session.deadline_ms is None
    assert session.warm_up() > 0.0


def test_construction_errors(predictor, tmp_path):
    empty = tmp_path / "empty_map.json"
    empty.write_text('{"lanes": [], "road_lines": [], "road_edges": [], "crosswalks": [], "stop_signs": []}')
    with pytest.raises(jam.InvalidInputError, match="max_batch"):
        jam.Session(predictor, empty, max_batch=0)
    with pytest.raises(jam.InvalidInputError, match="map file"):
        jam.Session(predictor, tmp_path / "map.txt")
    with pytest.raises(jam.FileError):
        jam.Session(predictor, tmp_path / "missing.json")
    with pytest.raises(jam.InvalidInputError, match="map"):
        jam.Session(predictor, 42)
    session = jam.Session(predictor, empty)
    with pytest.raises(jam.InvalidInputError, match="before any frame"):
        session.predict([(1, 2)])

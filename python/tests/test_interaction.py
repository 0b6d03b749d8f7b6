"""INTERACTION tracks on a Lanelet2 map: `jam.read_tracks` against the CSV's own columns (read
here with the csv module), and a `jam.Session` on the INTERACTION test map (in lat/lon:
origin (0, 0)) fed those frames: the pairs, their status as the history rule defines it, a
hand-worked constant-velocity fallback, and the same results from the frames built here."""

import csv
from collections import defaultdict

import numpy as np
import pytest

import jam
from conftest import repo_file

WEIGHTS = "weights/jam_paper_f16.safetensors"
MAP = "tests/data/lanelet2/interaction_test_map.osm"
TRACKS = "tests/data/lanelet2/interaction_test_vehicle_tracks_000.csv"
VEHICLE = 1  # WOMD's object type, jam.Session.observe's `object_type`


def f32(text):
    """A CSV value as the session keeps it: float32, handed back as a Python float."""
    return float(np.float32(float(text)))


def csv_frames(path):
    """One frame per `timestamp_ms` (time = ms / 1000), its rows in file order: the test file
    has only cars, with `psi_rad`, `length` and `width`; heights are the documented 1.5 m for
    vehicles, z = 0."""
    by_ms = defaultdict(list)
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            assert row["agent_type"] == "car"
            by_ms[int(row["timestamp_ms"])].append(
                {
                    "id": int(row["track_id"]),
                    "object_type": VEHICLE,
                    "x": float(row["x"]),
                    "y": float(row["y"]),
                    "z": 0.0,
                    "heading": f32(row["psi_rad"]),
                    "vx": f32(row["vx"]),
                    "vy": f32(row["vy"]),
                    "length": f32(row["length"]),
                    "width": f32(row["width"]),
                    "height": 1.5,
                }
            )
    return [{"time": ms / 1000, "objects": objs, "signals": []} for ms, objs in sorted(by_ms.items())]


@pytest.fixture(scope="module")
def predictor():
    return jam.Predictor(repo_file(WEIGHTS))


@pytest.fixture(scope="module")
def frames():
    return jam.read_tracks(repo_file(TRACKS))


def test_the_frames_are_the_csv_rows(frames):
    by_hand = csv_frames(repo_file(TRACKS))
    assert len(frames) == len(by_hand) == 100
    assert frames == by_hand
    # The first frame holds car 1 alone, as the file's first row says.
    assert frames[0] == {
        "time": 0.1,
        "objects": [
            {"id": 1, "object_type": 1, "x": 1.0, "y": 2.5, "z": 0.0, "heading": 0.0, "vx": 10.0,
             "vy": 0.0, "length": 4.0, "width": f32("1.8"), "height": 1.5}
        ],
        "signals": [],
    }
    # A list of paths is the same as one path.
    assert jam.read_tracks([repo_file(TRACKS)]) == frames


def test_the_map_needs_its_origin(predictor, tmp_path):
    with pytest.raises(jam.InvalidInputError, match="origin"):
        jam.Session(predictor, repo_file(MAP))
    empty = tmp_path / "empty_map.json"
    empty.write_text('{"lanes": [], "road_lines": [], "road_edges": [], "crosswalks": [], "stop_signs": []}')
    with pytest.raises(jam.InvalidInputError, match="Lanelet2"):
        jam.Session(predictor, empty, origin=(0.0, 0.0))
    for bad, needle in (((0.0,), "2 values|got 1 values"), ("0,0", "got str"), ((float("nan"), 0.0), "origin")):
        with pytest.raises(jam.InvalidInputError, match=needle):
            jam.Session(predictor, repo_file(MAP), origin=bad)


def run(session, frames, last):
    for k, frame in enumerate(frames[: last + 1]):
        report = session.observe(**frame)
        assert report["step"] == k and report["missed_steps"] == 0


def test_a_session_on_the_lanelet2_map_with_the_interaction_tracks(predictor, frames):
    session = jam.Session(predictor, repo_file(MAP), origin=(0.0, 0.0))
    assert isinstance(session.map_warnings, list)
    assert all(isinstance(w, str) for w in session.map_warnings)
    # Car 2 first appears in frame 30 (3.1 s): one observed step, fewer than the default
    # min_history_steps of 2, so the pair falls back.
    run(session, frames, 29)
    with pytest.raises(jam.InvalidInputError, match="not held"):
        session.predict([(1, 2)])
    report = session.observe(**frames[30])
    assert report["agents"] == 2
    (pair,) = session.predict([(1, 2)])["pairs"]
    assert pair["track_ids"] == (1, 2) and not pair["predicted"]
    assert pair["fallback"] == "short_history"
    # Car 1's fallback, by hand: constant velocity 10 m/s along +x from (31, 2.5) at 3.1 s.
    car1 = next(o for o in frames[30]["objects"] if o["id"] == 1)
    assert (car1["x"], car1["y"], car1["vx"], car1["vy"]) == (31.0, 2.5, 10.0, 0.0)
    t = 0.1 * np.arange(1, 81)
    points = pair["trajectories"][0, 0]
    assert np.array_equal(points[:, 0].astype(np.float32), (31.0 + 10.0 * t).astype(np.float32))
    assert np.all(points[:, 1].astype(np.float32) == np.float32(2.5))
    # From frame 31 both cars have two steps: the network predicts the pair.
    for k in range(31, 41):
        session.observe(**frames[k])
        (pair,) = session.predict([(1, 2)])["pairs"]
        assert pair["track_ids"] == (1, 2) and pair["predicted"], pair["reason"]
        assert pair["fallback"] is None and pair["reason"] is None
        traj = pair["trajectories"]
        assert traj.shape == (6, 2, 80, 6) and np.isfinite(traj).all()
        p = pair["probabilities"]
        assert np.all(np.diff(p) <= 0) and abs(float(p.sum()) - 1.0) < 1e-5
    around = session.predict_around(1)["pairs"]
    assert [q["track_ids"] for q in around] == [(1, 2)]
    assert np.array_equal(around[0]["trajectories"], pair["trajectories"])


def test_the_frames_built_here_predict_the_same(predictor, frames):
    """The session fed the frames built from the CSV here predicts what it predicts from
    jam.read_tracks' frames, bit for bit."""
    by_hand = csv_frames(repo_file(TRACKS))
    results = []
    for source in (frames, by_hand):
        session = jam.Session(predictor, repo_file(MAP), origin=(0.0, 0.0))
        run(session, source, 40)
        results.append(session.predict([(1, 2)])["pairs"][0])
    a, b = results
    assert a["predicted"] and b["predicted"]
    for key in ("probabilities", "mode_index", "trajectories"):
        assert np.array_equal(a[key], b[key])
    assert a["pose"] == b["pose"]


def test_read_tracks_errors(tmp_path):
    missing = tmp_path / "vehicle_tracks_999.csv"
    with pytest.raises(jam.FileError):
        jam.read_tracks(missing)
    with pytest.raises(jam.InvalidInputError, match="no track file"):
        jam.read_tracks([])
    with pytest.raises(jam.InvalidInputError, match=r"paths\[1\]: expected a path .*, got int"):
        jam.read_tracks([repo_file(TRACKS), 3])
    with pytest.raises(jam.InvalidInputError, match="paths: expected a path .*, got float"):
        jam.read_tracks(1.5)

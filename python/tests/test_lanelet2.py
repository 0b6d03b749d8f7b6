"""`jam map` against Lanelet2's own Python package (`lanelet2` on PyPI), the independent oracle
for the Lanelet2 conversion: the projection, the centre lines, and the routing graph for
vehicles (following, left, right) on Lanelet2's example map.

Needs the `jam` binary (env `JAM_BIN`, else `target/release/jam`, which `cargo test --release`
builds) and the `lanelet2` package (`python/ci.sh` installs it where PyPI has a wheel for the
interpreter). Without either the tests are skipped with the reason; under CI a missing binary
fails.
"""

import json
import math
import os
import subprocess
from pathlib import Path

import pytest

from conftest import REPO, repo_file

lanelet2 = pytest.importorskip(
    "lanelet2", reason="needs the lanelet2 package (pip install lanelet2; no wheel for this Python?)"
)
from lanelet2.io import Origin  # noqa: E402
from lanelet2.projection import UtmProjector  # noqa: E402

ORIGIN = (49.0, 8.4)
VEHICLE_LANES = (1, 2)  # WOMD freeway, surface street


def jam_binary() -> Path:
    env = os.environ.get("JAM_BIN")
    path = Path(env) if env else REPO / "target" / "release" / "jam"
    if not path.exists():
        message = f"needs the jam binary (cargo build --release --bin jam, or set JAM_BIN); not at {path}"
        if os.environ.get("CI") == "true":
            pytest.fail(message)
        pytest.skip(message)
    return path


@pytest.fixture(scope="module")
def converted(tmp_path_factory):
    osm = repo_file("tests/data/lanelet2/mapping_example.osm")
    out = tmp_path_factory.mktemp("l2") / "map.json"
    subprocess.run(
        [str(jam_binary()), "map", str(osm), "--origin", f"{ORIGIN[0]},{ORIGIN[1]}", "--out", str(out)],
        check=True,
        capture_output=True,
    )
    scenario = json.loads(out.read_text())
    lanelet_map = lanelet2.io.load(str(osm), UtmProjector(Origin(*ORIGIN)))
    rules = lanelet2.traffic_rules.create(
        lanelet2.traffic_rules.Locations.Germany, lanelet2.traffic_rules.Participants.Vehicle
    )
    graph = lanelet2.routing.RoutingGraph(lanelet_map, rules)
    return scenario, lanelet_map, rules, graph


def lane_id(ll) -> int:
    """Our lane id of a (possibly inverted) Lanelet2 lanelet: the reverse direction is -id."""
    return -ll.id if ll.inverted() else ll.id


def test_projection_matches_utm_projector_within_a_centimetre(converted):
    scenario, lanelet_map, _, _ = converted
    worst = 0.0
    checked = 0
    for feature in scenario["road_lines"] + scenario["road_edges"]:
        ls = lanelet_map.lineStringLayer[feature["id"]]
        assert len(ls) == len(feature["polyline"])
        for p, q in zip(feature["polyline"], ls):
            worst = max(worst, math.hypot(p["x"] - q.x, p["y"] - q.y))
            checked += 1
    assert checked > 1000
    assert worst < 0.01, f"worst projection difference {worst} m"


def test_every_vehicle_lanelet_is_a_lane_with_lanelet2s_successors_and_neighbours(converted):
    scenario, lanelet_map, rules, graph = converted
    lanes = {lane["id"]: lane for lane in scenario["lanes"]}
    vehicle = {i for i, lane in lanes.items() if lane["lane_type"] in VEHICLE_LANES}
    checked = 0
    for ll in lanelet_map.laneletLayer:
        for directed in (ll, ll.invert()):
            if not rules.canPass(directed):
                continue
            ours = lanes.get(lane_id(directed))
            assert ours is not None, f"lanelet {lane_id(directed)} is not a lane"
            assert lane_id(directed) in vehicle
            following = {lane_id(x) for x in graph.following(directed)}
            assert set(ours["exit_lanes"]) & vehicle == following, f"successors of {lane_id(directed)}"
            for side, near, adjacent in (
                ("left_neighbors", graph.left(directed), graph.adjacentLeft(directed)),
                ("right_neighbors", graph.right(directed), graph.adjacentRight(directed)),
            ):
                expected = {lane_id(x) for x in (near, adjacent) if x is not None}
                got = {n["feature_id"] for n in ours[side]} & vehicle
                assert got == expected, f"{side} of {lane_id(directed)}: {got} vs {expected}"
            checked += 1
    assert checked == 388  # 328 passable lanelets and the 60 passable in reverse


def test_centre_lines_lie_on_the_midline_and_end_where_lanelet2s_do(converted):
    """Our centre line starts and ends where Lanelet2's does (the midpoints of the bounds' end
    points), and wherever a centre point has both bounds alongside (its nearest point on each
    is not a bound's end point), it is as far from one bound as from the other within 0.25 m:
    |d(left) - d(right)| / 2, measured with Lanelet2's geometry on Lanelet2's projection."""
    from lanelet2.core import BasicPoint2d
    from lanelet2.geometry import distance, project, to2D

    scenario, lanelet_map, _, _ = converted

    def alongside(ls, p):
        q = project(ls, p)
        return min(math.hypot(q.x - e.x, q.y - e.y) for e in (ls[0], ls[len(ls) - 1])) > 1e-6

    worst, checked = (0.0, None), 0
    for lane in scenario["lanes"]:
        if lane["id"] < 0:
            continue
        ll = lanelet_map.laneletLayer[lane["id"]]
        ours = lane["polyline"]
        theirs = ll.centerline
        for p, q in ((ours[0], theirs[0]), (ours[-1], theirs[len(theirs) - 1])):
            assert math.hypot(p["x"] - q.x, p["y"] - q.y) < 0.01, f"lane {lane['id']} ends elsewhere"
        spacing = max(math.hypot(a["x"] - b["x"], a["y"] - b["y"]) for a, b in zip(ours, ours[1:]))
        assert spacing <= 0.5 + 1e-9
        left, right = to2D(ll.leftBound), to2D(ll.rightBound)
        for p in ours:
            bp = BasicPoint2d(p["x"], p["y"])
            if alongside(left, bp) and alongside(right, bp):
                off = abs(distance(left, bp) - distance(right, bp)) / 2
                worst = max(worst, (off, lane["id"]))
                checked += 1
    assert checked > 5000
    assert worst[0] <= 0.25, f"lane {worst[1]}: {worst[0]} m off the midline"

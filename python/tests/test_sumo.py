"""jam.sumo: the SUMO network, FCD and TLS state files under tests/data/sumo/ (made by SUMO 1.29,
see the README there) read into a session's map and frames, and replayed through a session.

Expected values come from the files themselves, parsed here with xml.etree, and from SUMO's
conventions worked out by hand (angle in degrees clockwise from north; the FCD position is the
front bumper), not from the reader's output."""

import math
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import jam
from conftest import repo_file

WEIGHTS = "weights/jam_paper_f16.safetensors"
# WOMD's traffic-signal states of SUMO's link state characters (WOMD: 4 stop, 5 caution,
# 6 go, 7 flashing stop, 8 flashing caution, 0 unknown).
WOMD_STATE = {"G": 6, "g": 6, "y": 5, "r": 4, "u": 4, "s": 7, "o": 8, "O": 0}


def data(name):
    return repo_file(f"tests/data/sumo/{name}")


def parse(name):
    return ET.parse(data(name)).getroot()


def allows_a_road_vehicle(lane):
    """Whether SUMO lets anything but pedestrians use the lane (no `allow`: every class)."""
    allow = lane.get("allow")
    return allow is None or bool(set(allow.split()) - {"pedestrian"})


def expected_lanes():
    """The `<lane>`s of normal and internal edges that a road vehicle may use, in file order."""
    return [
        lane
        for edge in parse("jam.net.xml").iter("edge")
        if edge.get("function") in (None, "internal")
        for lane in edge.iter("lane")
        if allows_a_road_vehicle(lane)
    ]


def shape(text):
    return [tuple(float(c) for c in p.split(",")[:2]) for p in text.split()]


@pytest.fixture(scope="module")
def network():
    return jam.sumo.read_network(data("jam.net.xml"))


@pytest.fixture(scope="module")
def types():
    return [data("types.add.xml"), data("bikes.trips.xml")]


@pytest.fixture(scope="module")
def tracks(network, types):
    return jam.sumo.read_fcd(data("fcd.xml"), network, types=types, tls=data("tls.xml"))


def test_the_network_has_the_files_vehicle_lanes_in_file_order(network):
    root = parse("jam.net.xml")
    lanes = expected_lanes()
    names = [lane.get("id") for lane in lanes]
    assert len(names) == 50  # the README's count: 50 driving and bike lanes
    assert network.counts()["lanes"] == len(network) == len(names)
    assert network.lane_names == names
    for k, name in enumerate(names):
        assert network.lane_id(name) == k + 1
        assert network.lane_name(k + 1) == name
    # Sidewalks (pedestrian-only lanes of normal edges) and walking areas are left out.
    sidewalks = [
        lane.get("id")
        for edge in root.iter("edge")
        if edge.get("function") is None
        for lane in edge.iter("lane")
        if not allows_a_road_vehicle(lane)
    ]
    assert len(sidewalks) == 6
    assert all(network.lane_id(s) is None for s in sidewalks)
    assert network.lane_name(0) is None and network.lane_name(len(names) + 1) is None
    walking = [e for e in root.iter("edge") if e.get("function") == "walkingarea"]
    assert network.skipped["sidewalks (lanes for pedestrians only)"] == len(sidewalks)
    assert network.skipped['walking areas (function="walkingarea")'] == len(walking)
    # Crossings are the crosswalks; the lights are the tlLogics.
    crossings = [
        lane.get("id")
        for edge in root.iter("edge")
        if edge.get("function") == "crossing"
        for lane in edge.iter("lane")
    ]
    assert network.crosswalk_names == crossings
    assert network.counts()["crosswalks"] == len(crossings) == 4
    assert network.traffic_lights == [t.get("id") for t in root.iter("tlLogic")]
    offset = tuple(float(v) for v in root.find("location").get("netOffset").split(","))
    assert network.net_offset == offset
    assert network.warnings == []
    assert "50 lanes, 4 crosswalks, 1 traffic lights" in repr(network)


def test_the_fcd_reads_as_one_frame_per_timestep(tracks):
    steps = list(parse("fcd.xml").iter("timestep"))
    assert len(steps) == 150
    assert len(tracks) == len(steps)
    assert tracks.times == [float(s.get("time")) for s in steps]
    assert tracks.warnings == []
    frames = tracks.frames()
    assert [f["time"] for f in frames] == tracks.times
    # Tracks are numbered 1, 2, ... in order of first appearance; persons and vehicles apart.
    seen = []
    for frame, step in zip(frames, steps):
        rows = list(step)
        assert len(frame["objects"]) == len(rows)
        for obj, row in zip(frame["objects"], rows):
            key = (row.tag, row.get("id"))
            if key not in seen:
                seen.append(key)
            assert obj["id"] == seen.index(key) + 1
            assert tracks.id_of(row.get("id"), person=row.tag == "person") == obj["id"]
    assert tracks.objects == seen
    assert tracks.id_of("nobody") is None
    assert tracks.id_of("car0", person=True) is None


def hand_object(row, length, width, height):
    """An FCD row by SUMO's conventions: the angle is degrees clockwise from north, so the
    heading (radians counter-clockwise from +x) is 90 degrees minus it; the position is the
    front bumper, so the box centre is half a length behind it along the heading."""
    degrees = (90.0 - float(row.get("angle"))) % 360.0  # wrapped to (-180, 180]
    heading = math.radians(degrees - 360.0 if degrees > 180.0 else degrees)
    speed = float(row.get("speed"))
    x, y = float(row.get("x")), float(row.get("y"))
    return {
        "x": x - length / 2 * math.cos(heading),
        "y": y - length / 2 * math.sin(heading),
        "heading": heading,
        "vx": speed * math.cos(heading),
        "vy": speed * math.sin(heading),
        "length": length,
        "width": width,
        "height": height,
    }


def test_a_cars_row_matches_the_hand_computation(tracks):
    car = parse("types.add.xml").find("vType")
    assert car.get("id") == "car" and car.get("vClass") == "passenger"
    size = [float(car.get(k)) for k in ("length", "width", "height")]
    steps = {float(s.get("time")): s for s in parse("fcd.xml").iter("timestep")}
    frames = {f["time"]: f for f in tracks.frames()}
    # car0 at 8.5 s: angle 180.87 (just west of south), front bumper at (258.33, 99.88),
    # 6.05 m/s, 4.5 m long: heading 90 - 180.87 = -90.87 deg = -1.58598 rad; the centre is
    # 2.25 m behind, (258.33 + 2.25 * 0.015184, 99.88 + 2.25 * 0.999885) = (258.3642, 102.1297).
    row = next(r for r in steps[8.5] if r.get("id") == "car0")
    assert (row.get("x"), row.get("y"), row.get("angle")) == ("258.33", "99.88", "180.87")
    car0 = next(o for o in frames[8.5]["objects"] if o["id"] == tracks.id_of("car0"))
    assert car0["object_type"] == 1  # WOMD vehicle
    assert car0["x"] == pytest.approx(258.3642, abs=1e-4)
    assert car0["y"] == pytest.approx(102.1297, abs=1e-4)
    assert car0["heading"] == pytest.approx(-1.58598, abs=1e-5)
    assert car0["vx"] == pytest.approx(-0.09186, abs=1e-5)
    assert car0["vy"] == pytest.approx(-6.04930, abs=1e-5)
    # Every car row of the file, by the same hand formula.
    checked = 0
    for t, step in steps.items():
        by_id = {o["id"]: o for o in frames[t]["objects"]}
        for row in step:
            if row.get("type") != "car":
                continue
            obj = by_id[tracks.id_of(row.get("id"))]
            want = hand_object(row, *size)
            for key in ("x", "y"):
                assert obj[key] == pytest.approx(want[key], abs=1e-9), (t, row.attrib, key)
            for key in ("heading", "vx", "vy", "length", "width", "height"):
                # float32 in the session's objects
                assert obj[key] == pytest.approx(want[key], abs=1e-5), (t, row.attrib, key)
            assert obj["z"] == 0.0 and obj["object_type"] == 1
            checked += 1
    assert checked > 100


def test_classes_come_from_the_vehicle_types(tracks):
    bike = parse("bikes.trips.xml").find("vType")
    assert bike.get("vClass") == "bicycle"
    kinds = {"car": 1, bike.get("id"): 3}  # WOMD vehicle, cyclist
    for frame, step in zip(tracks.frames(), parse("fcd.xml").iter("timestep")):
        for obj, row in zip(frame["objects"], step):
            want = 2 if row.tag == "person" else kinds[row.get("type")]  # 2: pedestrian
            assert obj["object_type"] == want, row.attrib


def test_the_signals_are_the_recorded_tls_states(network, tracks, types):
    root = parse("jam.net.xml")
    starts = {lane.get("id"): shape(lane.get("shape"))[0] for lane in root.iter("lane")}
    # Light C's vehicle links: connections with a link index through a via lane.
    links = {
        c.get("via"): int(c.get("linkIndex"))
        for c in root.iter("connection")
        if c.get("tl") == "C" and c.get("linkIndex") is not None and c.get("via")
    }
    assert len(links) == 14
    switches = [(float(s.get("time")), s.get("state")) for s in parse("tls.xml").iter("tlsState")]
    assert len(switches) == 3
    for frame in tracks.frames():
        state = [s for t, s in switches if t <= frame["time"] + 1e-6][-1]
        got = {network.lane_name(s["lane"]): s for s in frame["signals"]}
        assert set(got) == set(links), frame["time"]
        for via, index in links.items():
            assert got[via]["state"] == WOMD_STATE[state[index]], (frame["time"], via)
            assert got[via]["stop_point"][:2] == starts[via]
    # Without a state file, the network's own static program: the same switches here.
    programs = jam.sumo.read_fcd(data("fcd.xml"), network, types=types)
    assert programs.frames() == tracks.frames()
    # Without a network, no signals.
    bare = jam.sumo.read_fcd(data("fcd.xml"), types=types)
    assert all(f["signals"] == [] for f in bare.frames())
    assert [f["objects"] for f in bare.frames()] == [f["objects"] for f in tracks.frames()]


def test_a_session_replays_the_simulation_and_predicts(network, tracks):
    session = jam.Session(jam.Predictor(repo_file(WEIGHTS)), network)
    # Up to 5 s: car0, bike0 and ped0 have been there since 0 s (the FCD's first timestep).
    first = {row.get("id") for row in next(parse("fcd.xml").iter("timestep"))}
    assert first == {"car0", "bike0", "ped0"}
    frames = [f for f in tracks.frames() if f["time"] <= 5.0 + 1e-9]
    assert len(frames) == 51
    for k, frame in enumerate(frames):
        report = session.observe(frame["time"], frame["objects"], frame["signals"])
        assert report["step"] == k and report["missed_steps"] == 0
    assert session.now == (5.0, 50)
    car, bike = tracks.id_of("car0"), tracks.id_of("bike0")
    ped = tracks.id_of("ped0", person=True)
    out = session.predict([(car, bike), (car, ped)])
    assert out["step"] == 50
    now = {o["id"]: o for o in frames[-1]["objects"]}
    assert [p["track_ids"] for p in out["pairs"]] == [(car, bike), (car, ped)]
    for p in out["pairs"]:
        assert p["predicted"], p["reason"]
        traj = p["trajectories"]
        assert traj.shape == (6, 2, 80, 6) and np.isfinite(traj).all()
        assert p["probabilities"].sum() == pytest.approx(1.0, abs=1e-5)
        # 0.1 s ahead every mode starts next to where the agent is now (at most 12 m/s here).
        for agent, track_id in enumerate(p["track_ids"]):
            o = now[track_id]
            gap = np.hypot(traj[:, agent, 0, 0] - o["x"], traj[:, agent, 0, 1] - o["y"])
            assert gap.max() < 3.0, (track_id, gap)


def test_missing_files_raise_file_error(tmp_path, network):
    with pytest.raises(jam.FileError, match="no_such.net.xml"):
        jam.sumo.read_network(tmp_path / "no_such.net.xml")
    with pytest.raises(jam.FileError, match="no_such.fcd.xml"):
        jam.sumo.read_fcd(tmp_path / "no_such.fcd.xml")
    with pytest.raises(jam.FileError, match="no_such.add.xml"):
        jam.sumo.read_fcd(data("fcd.xml"), types=tmp_path / "no_such.add.xml")
    with pytest.raises(jam.FileError, match="no_such.tls.xml"):
        jam.sumo.read_fcd(data("fcd.xml"), network, tls=tmp_path / "no_such.tls.xml")
    assert issubclass(jam.FileError, OSError)


def test_malformed_files_raise_format_error_with_the_readers_message(tmp_path, network):
    text = data("jam.net.xml").read_text()
    cut = tmp_path / "cut.net.xml"
    cut.write_text(text[: len(text) // 2])
    with pytest.raises(jam.FormatError, match="cut.net.xml") as e:
        jam.sumo.read_network(cut)
    assert "truncated" in str(e.value) or "XML error" in str(e.value)
    with pytest.raises(jam.FormatError, match="not a SUMO network"):
        jam.sumo.read_network(data("fcd.xml"))
    fcd = tmp_path / "bad.fcd.xml"
    fcd.write_text(
        '<fcd-export><timestep time="0"><vehicle id="v" x="nan" y="2" angle="0" speed="1"/>'
        "</timestep></fcd-export>"
    )
    with pytest.raises(jam.FormatError, match="vehicle v at 0 s"):
        jam.sumo.read_fcd(fcd)
    with pytest.raises(jam.FormatError, match="not a SUMO FCD file"):
        jam.sumo.read_fcd(data("tls.xml"))
    tls = tmp_path / "bad.tls.xml"
    tls.write_text(
        '<tlsStates><tlsState time="5" id="C" state="G"/><tlsState time="4" id="C" state="r"/>'
        "</tlsStates>"
    )
    with pytest.raises(jam.FormatError, match="out of order"):
        jam.sumo.read_fcd(data("fcd.xml"), network, tls=tls)
    types = tmp_path / "bad.add.xml"
    types.write_text('<additional><vType id="t" length="-1"/></additional>')
    with pytest.raises(jam.FormatError, match="vType t"):
        jam.sumo.read_fcd(data("fcd.xml"), types=types)
    assert issubclass(jam.FormatError, jam.JamError)


def test_a_tls_file_needs_the_network_and_session_maps_are_checked():
    with pytest.raises(jam.InvalidInputError, match="needs the network"):
        jam.sumo.read_fcd(data("fcd.xml"), tls=data("tls.xml"))
    predictor = jam.Predictor(repo_file(WEIGHTS))
    with pytest.raises(jam.InvalidInputError, match="jam.sumo.Network"):
        jam.Session(predictor, 42)

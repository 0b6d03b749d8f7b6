"""The SUMO data recipe (`training/make_data.py`) end to end on two of its networks, one for
training and one for the test, with one short simulation each: SUMO's own tools make the
networks and the traffic, `jam sumo-scenarios` and `jam preprocess` the scenarios and the pair
files.

Needs SUMO (`pip install eclipse-sumo`, which `python/ci.sh` installs) and the `jam` binary
(env `JAM_BIN`, else `target/release/jam`). Without either the test is skipped with the
reason; under CI a missing one fails.
"""

import json
import os
import struct
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from conftest import REPO


def need(what: str):
    message = f"needs {what}"
    if os.environ.get("CI") == "true":
        pytest.fail(message)
    pytest.skip(message)


def records(path: Path):
    """The records of a TFRecord file, from its framing (length, CRC, data, CRC)."""
    data = path.read_bytes()
    out, at = [], 0
    while at < len(data):
        (length,) = struct.unpack_from("<Q", data, at)
        out.append(data[at + 12 : at + 12 + length])
        at += 12 + length + 4
    return out


def test_make_data_splits_by_network_and_writes_scenarios_and_pairs(tmp_path):
    try:
        import sumo  # noqa: F401
    except ImportError:
        need("SUMO's Python package (pip install eclipse-sumo)")
    jam = Path(os.environ.get("JAM_BIN", REPO / "target" / "release" / "jam"))
    if not jam.exists():
        need(f"the jam binary (cargo build --release --bin jam), not at {jam}")
    out = tmp_path / "sumo"
    subprocess.run(
        [sys.executable, str(REPO / "training" / "make_data.py"), "--out", str(out),
         "--jam", str(jam), "--networks", "grid3_tl_2l", "rand45_tl", "--seeds", "1",
         "--eval-seeds", "1", "--sim-s", "60", "--stride-s", "10", "--jobs", "1"],
        check=True, capture_output=True, text=True,
    )
    manifest = json.loads((out / "manifest.json").read_text())
    assert [(n["name"], n["split"]) for n in manifest["networks"]] == [
        ("grid3_tl_2l", "train"), ("rand45_tl", "test")]
    assert manifest["sumo"].startswith("Eclipse SUMO sumo"), manifest["sumo"]
    # one run per network, named after network and seed (training seeds from 100, test from 300)
    train = sorted(p.name for p in (out / "scenarios" / "train").iterdir())
    test = sorted(p.name for p in (out / "scenarios" / "test").iterdir())
    assert train == ["grid3_tl_2l_s100.tfrecord"] and test == ["rand45_tl_s300.tfrecord"]
    assert not list((out / "scenarios" / "valid").iterdir())
    # 60 s of traffic, windows of 9.1 s every 10 s: at most 6 windows (starts 0 .. 50 s);
    # the first, before the traffic has filled the network, may have no pair
    for split, name in [("train", train[0]), ("test", test[0])]:
        n = len(records(out / "scenarios" / split / name))
        assert 1 <= n <= 6, (split, n)
        pairs = sorted((out / "pairs" / split).glob("*.npz"))
        # each scenario's pair twice, each agent as agent 0 once
        assert len(pairs) == 2 * n, (split, len(pairs), n)
        assert manifest["pairs"][split] == len(pairs)
        stem = name.removesuffix(".tfrecord")
        assert all(p.name.startswith(stem + "_") for p in pairs)
        d = np.load(pairs[0])
        assert d["ego"].shape == (2, 11, 9) and d["gt_future_states"].shape == (2, 80, 5)
        # the pair moves: at least one of its two agents travels 5 m over the window
        ego = d["ego"]
        travel = [np.hypot(*(d["gt_future_states"][a, -1, :2] - ego[a, 0, :2])) for a in (0, 1)]
        assert max(travel) >= 5.0, travel
    # nothing is left behind but the outputs
    assert sorted(p.name for p in out.iterdir()) == ["manifest.json", "nets", "pairs", "scenarios"]

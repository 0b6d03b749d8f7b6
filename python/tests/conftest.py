"""Shared helpers: the repository's files, the shared fixtures, a safetensors reader.

Fixtures come from `JAM_FIXTURES` if set, else `../shared` beside the repository (as the Rust
tests find them). A test that needs them is skipped with the reason when they are absent, and
fails instead under CI (`CI=true`), where they must be present.
"""

import json
import os
import struct
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]


def repo_file(rel: str) -> Path:
    """A file of the repository (weights/, tests/data/, examples/)."""
    path = REPO / rel
    assert path.exists(), f"{path} is part of the repository and must exist"
    return path


def fixtures_root() -> Path:
    env = os.environ.get("JAM_FIXTURES")
    return Path(env) if env else REPO.parent / "shared"


def fixture(rel: str) -> Path:
    """The path of shared fixture `rel`; skips the test when it is missing (fails under CI)."""
    path = fixtures_root() / rel
    if not path.exists():
        message = (
            f"needs the shared fixture {rel} (set JAM_FIXTURES to the folder holding golden/ "
            f"and womd/, or place it at ../shared beside the repository); not found at {path}"
        )
        if os.environ.get("CI") == "true":
            pytest.fail(message)
        pytest.skip(message)
    return path


_DTYPES = {"F32": np.float32, "F16": np.float16, "F64": np.float64, "I64": np.int64}


def load_safetensors(path: Path) -> dict:
    """Every tensor of a safetensors file as a numpy array (format: u64 header length, JSON
    header with dtype, shape and byte offsets, then the data)."""
    data = path.read_bytes()
    (n,) = struct.unpack("<Q", data[:8])
    header = json.loads(data[8 : 8 + n])
    header.pop("__metadata__", None)
    body = memoryview(data)[8 + n :]
    out = {}
    for name, info in header.items():
        start, end = info["data_offsets"]
        array = np.frombuffer(body[start:end], dtype=_DTYPES[info["dtype"]])
        out[name] = array.reshape(info["shape"])
    return out


INPUT_NAMES = ("ego_state", "neighbors_state", "map_lanes", "map_crosswalks")
OUTPUT_NAMES = (
    "marginal_interactions",
    "marginal_scores",
    "joint_interactions",
    "joint_scores",
)

"""Every exception jam raises carries the error's structured fields as attributes (`kind`,
`what`, `index`, `value`, `limit`, `limit_name`, `input`, `path`), besides its message; the
expected values come from the inputs made here and the constants of `src/limits.rs`."""

import math

import numpy as np
import pytest

import jam
from conftest import INPUT_NAMES, load_safetensors, repo_file

FIELDS = ("what", "index", "value", "limit", "limit_name", "input", "path")


@pytest.fixture(scope="module")
def predictor():
    return jam.Predictor(repo_file("weights/jam_paper_f16.safetensors"))


@pytest.fixture()
def inputs():
    golden = load_safetensors(repo_file("tests/data/shipped_f16.safetensors"))
    return {name: golden[name][:2].copy() for name in INPUT_NAMES}


def fields(e):
    return {name: getattr(e, name) for name in FIELDS}


def test_a_limit_error():
    # tests/formats_support/deep.pth nests its pickle deeper than PICKLE_MAX_DEPTH = 256.
    path = repo_file("tests/formats_support/deep.pth")
    with pytest.raises(jam.LimitError) as raised:
        jam.Predictor(path)
    e = raised.value
    assert e.kind == "limit"
    assert e.limit_name == "PICKLE_MAX_DEPTH" and e.limit == 256
    assert isinstance(e.value, int) and e.value == 257  # refused at the first level too deep
    assert isinstance(e.what, str) and e.what
    assert "deep.pth" in e.input
    assert e.limit_name in str(e) and str(e.limit) in str(e)
    assert e.index is None and e.path is None


def test_a_non_finite_value(predictor, inputs):
    inputs["map_lanes"][1, 0, 2, 5, 3] = np.nan
    with pytest.raises(jam.InvalidInputError) as raised:
        predictor.predict(inputs)
    e = raised.value
    assert e.kind == "input"
    assert "map_lanes" in e.what and "batch row 1" in e.what
    assert e.index == (0, 2, 5, 3)
    assert math.isnan(e.value)
    assert e.limit is None and e.limit_name is None and e.input is None and e.path is None


def test_a_category_error(predictor, inputs):
    inputs["ego_state"][0, 10, 8] = 7  # agent type 7 of the table 0..4
    with pytest.raises(jam.InvalidInputError) as raised:
        predictor.predict(inputs)
    e = raised.value
    assert e.kind == "input"
    assert e.what == "batch row 0: ego_state type"
    assert e.value == 7.0 and e.limit == 4
    assert e.index == (10, 8)  # step 10, feature 8 (the type) of row 0
    assert e.limit_name is None and e.path is None


def test_a_missing_file(tmp_path):
    missing = tmp_path / "vehicle_tracks_404.csv"
    with pytest.raises(jam.FileError) as raised:
        jam.read_tracks(missing)
    e = raised.value
    assert e.kind == "io" and e.path == str(missing)
    assert all(getattr(e, name) is None for name in FIELDS if name != "path")


def test_a_format_error(tmp_path):
    bad = tmp_path / "vehicle_tracks_000.csv"
    bad.write_text("frame_id,timestamp_ms,agent_type,x,y\n1,100,car,0,0\n")
    with pytest.raises(jam.FormatError) as raised:
        jam.read_tracks(bad)
    e = raised.value
    assert e.kind == "format" and e.path == str(bad)
    assert "track_id" in str(e)


def test_an_invalid_input_has_its_kind_and_no_fields(predictor):
    with pytest.raises(jam.InvalidInputError) as raised:
        jam.Session(predictor, 42)
    e = raised.value
    assert e.kind == "input"
    assert fields(e) == dict.fromkeys(FIELDS)


def test_every_class_declares_the_attributes():
    for cls in (jam.JamError, jam.InvalidInputError, jam.LimitError, jam.FormatError, jam.FileError,
                jam.WeightsError, jam.PredictionError, jam.InternalError):
        for name in ("kind",) + FIELDS:
            assert hasattr(cls, name), (cls, name)

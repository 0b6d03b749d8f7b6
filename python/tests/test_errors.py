"""Bad input raises a `jam.JamError` subclass carrying the Rust crate's message (never a
crash, never NaN)."""

import numpy as np
import pytest

import jam
from conftest import INPUT_NAMES, fixture, load_safetensors, repo_file


@pytest.fixture(scope="module")
def predictor():
    return jam.Predictor(repo_file("weights/jam_paper_f16.safetensors"))


@pytest.fixture()
def inputs():
    golden = load_safetensors(repo_file("tests/data/shipped_f16.safetensors"))
    return {name: golden[name][:2].copy() for name in INPUT_NAMES}


def test_missing_weights_file(tmp_path):
    missing = tmp_path / "nope.safetensors"
    with pytest.raises(jam.FileError) as raised:
        jam.Predictor(missing)
    assert str(missing) in str(raised.value)
    assert isinstance(raised.value, OSError)


def test_a_file_that_is_not_weights(tmp_path):
    bogus = tmp_path / "bogus.safetensors"
    bogus.write_bytes(b"\x10\x00\x00\x00\x00\x00\x00\x00{not json at all}")
    with pytest.raises(jam.JamError) as raised:
        jam.Predictor(bogus)
    assert str(bogus) in str(raised.value)


def test_non_finite_input_names_the_row_and_index(predictor, inputs):
    inputs["map_lanes"][1, 0, 2, 5, 3] = np.nan
    with pytest.raises(jam.InvalidInputError) as raised:
        predictor.predict(inputs)
    message = str(raised.value)
    assert "batch row 1" in message and "map_lanes" in message and "[0, 2, 5, 3]" in message
    assert isinstance(raised.value, ValueError)


def test_category_out_of_range(predictor, inputs):
    inputs["ego_state"][0, 10, 8] = 7
    with pytest.raises(jam.InvalidInputError, match=r"ego_state type: value 7 .* outside 0\.\.4"):
        predictor.predict(inputs)


def test_padding_target_agent(predictor, inputs):
    inputs["neighbors_state"][0, 0] = 0
    with pytest.raises(jam.InvalidInputError, match="target agent 1 .* is padding"):
        predictor.predict(inputs)


def test_missing_array_and_wrong_shapes(predictor, inputs):
    partial = dict(inputs)
    del partial["map_crosswalks"]
    with pytest.raises(jam.InvalidInputError, match="no array `map_crosswalks`"):
        predictor.predict(partial)
    with pytest.raises(jam.InvalidInputError, match=r"jam\.womd\.model_inputs\(pair\)"):
        predictor.predict({"ego": inputs["ego_state"], "neighbors": inputs["neighbors_state"]})
    npz_layout = dict(inputs, map_lanes=np.zeros((2, 2, 6, 300, 17), np.float32))
    with pytest.raises(jam.InvalidInputError, match=r"map_lanes: expected shape \[B, 2, 6, 100, 17\].*:200:2"):
        predictor.predict(npz_layout)
    short = dict(inputs, ego_state=inputs["ego_state"][:1])
    with pytest.raises(jam.InvalidInputError, match="same batch size"):
        predictor.predict(short)
    empty = {k: v[:0] for k, v in inputs.items()}
    with pytest.raises(jam.InvalidInputError, match="empty batch"):
        predictor.predict(empty)
    with pytest.raises(jam.InvalidInputError, match=r"ego_state: expected an array-like of numbers \(numpy dtype float32\), got str"):
        predictor.predict(dict(inputs, ego_state="not an array"))
    with pytest.raises(jam.InvalidInputError, match="dict of the four input arrays"):
        predictor.predict(42)


def test_missing_npz(predictor, tmp_path):
    with pytest.raises(jam.JamError, match="nope.npz"):
        predictor.predict(tmp_path / "nope.npz")


def test_the_predictor_still_works_after_errors(predictor, inputs):
    bad = dict(inputs, ego_state=np.full_like(inputs["ego_state"], np.inf))
    with pytest.raises(jam.InvalidInputError):
        predictor.predict(bad)
    out = predictor.predict(inputs)
    assert all(np.isfinite(v).all() for v in out.values())


def test_a_corrupt_tfrecord(tmp_path):
    # A record header that claims 16 bytes but whose length checksum is wrong.
    path = tmp_path / "bad.tfrecord"
    path.write_bytes((16).to_bytes(8, "little") + b"\x00\x00\x00\x00" + b"x" * 20)
    with pytest.raises(jam.JamError) as raised:
        list(jam.womd.scenarios(path))
    assert "bad.tfrecord" in str(raised.value)
    with pytest.raises(jam.FileError):
        jam.womd.scenarios(tmp_path / "missing.tfrecord")


def test_a_truncated_copy_of_the_shared_scenario(tmp_path):
    data = fixture("womd/womd_scenario_input.tfrecord").read_bytes()
    path = tmp_path / "truncated.tfrecord"
    path.write_bytes(data[: len(data) // 2])
    with pytest.raises(jam.JamError, match="truncated.tfrecord"):
        list(jam.womd.pairs(path))


def test_metrics_errors_name_the_array():
    from test_metrics import A, B, op_arrays, points

    arrays = op_arrays([([A, B], [0, 1], [(0.5, points(A), points(B))])], 16)
    bad = dict(arrays, prediction_trajectory=arrays["prediction_trajectory"][..., :8, :])
    with pytest.raises(jam.InvalidInputError, match="prediction_trajectory .*trajectory_len"):
        jam.metrics.motion_metrics(**bad)
    bad = dict(arrays, object_type=np.array([[1, 9]]))
    with pytest.raises(jam.InvalidInputError, match=r"object_type .* value 9 at index \[0, 1\]"):
        jam.metrics.motion_metrics(**bad)
    bad = dict(arrays, prediction_ground_truth_indices_mask=np.array([[[True, False]]]))
    with pytest.raises(jam.InvalidInputError, match="1 unmasked agents"):
        jam.metrics.motion_metrics(**bad)
    bad = dict(arrays, prediction_score=np.full((1, 1, 1), np.nan, np.float32))
    with pytest.raises(jam.InvalidInputError, match="non-finite confidence"):
        jam.metrics.motion_metrics(**bad)
    seven = dict(arrays)
    seven["prediction_trajectory"] = np.repeat(arrays["prediction_trajectory"], 7, axis=2)
    seven["prediction_score"] = np.full((1, 1, 7), 0.1, np.float32)
    with pytest.raises(jam.InvalidInputError, match="more than max_predictions = 6"):
        jam.metrics.motion_metrics(**seven)


def test_a_corrupt_accumulator_state():
    with pytest.raises(jam.InvalidInputError, match="not a metrics accumulator state"):
        jam.metrics.Accumulator.__new__(jam.metrics.Accumulator).__setstate__({"state": "{}"})

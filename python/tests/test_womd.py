"""jam.womd against the reference preprocessing's .npz files of scenario ee519cf571686d19
(`../shared/womd/reference/`), at the tolerances of the Rust golden test (`tests/womd_golden.rs`):
shapes, dtypes, keys and categorical values exact, continuous values within 1e-4."""

import warnings

import numpy as np
import pytest

import jam
from conftest import fixture

TOL = 1e-4
# Columns of the last axis that are categorical (exact): agent type; lane types, signal and
# flags; none for crosswalks and ground truth.
EXACT_COLUMNS = {"ego": [8], "neighbors": [8], "map_lanes": [10, 11, 12, 13, 14, 15, 16]}
EXACT_ARRAYS = ("object_type", "object_index", "current_state", "region_6")


def scenario_file():
    return fixture("womd/womd_scenario_input.tfrecord")


def reference():
    files = sorted(fixture("womd/reference").glob("*.npz"))
    assert files
    return {f.stem: dict(np.load(f)) for f in files}


def reference_keys(stem):
    with np.load(fixture(f"womd/reference/{stem}.npz")) as npz:
        return list(npz.files)


def assert_pair_equal(name, ours, ref):
    assert list(ours) == list(ref), f"{name}: keys"
    for key, expected in ref.items():
        got = ours[key]
        assert got.shape == expected.shape, f"{name} {key}: shape"
        assert got.dtype == expected.dtype, f"{name} {key}: dtype {got.dtype} != {expected.dtype}"
        if key in EXACT_ARRAYS:
            np.testing.assert_array_equal(got, expected, err_msg=f"{name} {key}")
            continue
        exact = EXACT_COLUMNS.get(key, [])
        continuous = [c for c in range(expected.shape[-1]) if c not in exact]
        np.testing.assert_array_equal(got[..., exact], expected[..., exact], err_msg=f"{name} {key}")
        diff = np.abs(got[..., continuous] - expected[..., continuous]).max()
        assert diff <= TOL, f"{name} {key}: max |diff| {diff:.3e}"


def test_scenarios_stream_the_scenario():
    found = list(jam.womd.scenarios(scenario_file()))
    assert len(found) == 1
    s = found[0]
    # The facts of ../shared/womd/README.md.
    assert s.scenario_id == "ee519cf571686d19"
    assert len(s.tracks) == len(s) == 257
    assert s.current_time_index == 10
    assert s.tracks_to_predict == [18, 234, 229, 26]
    assert s.objects_of_interest == [625, 2694]
    assert (s.tracks[18].id, s.tracks[234].id) == (625, 2694)
    assert (s.tracks[18].object_type, s.tracks[234].object_type) == (1, 2)
    types = [t.object_type for t in s.tracks]
    assert (types.count(1), types.count(2)) == (189, 68)
    assert sum(bool(t.valid[10]) for t in s.tracks) == 84
    track = s.tracks[18]
    assert track.states.shape == (91, 9) and track.states.dtype == np.float64
    assert track.valid.shape == (91,) and track.valid.dtype == np.bool_


def test_ground_truth_arrays_are_the_tracks():
    s = next(iter(jam.womd.scenarios(scenario_file())))
    gt = s.ground_truth()
    assert gt["ground_truth_trajectory"].shape == (257, 91, 7)
    assert gt["ground_truth_trajectory"].dtype == np.float32
    assert gt["ground_truth_is_valid"].shape == (257, 91)
    assert gt["object_id"][18] == 625 and gt["object_type"][234] == 2
    t = s.tracks[234]
    # x, y, length, width, heading, vx, vy from the states' x, y, length, width, heading, vx, vy.
    columns = [0, 1, 6, 7, 3, 4, 5]
    np.testing.assert_array_equal(
        gt["ground_truth_trajectory"][234], t.states[:, columns].astype(np.float32)
    )
    np.testing.assert_array_equal(gt["ground_truth_is_valid"][234], t.valid)


def test_training_pairs_equal_the_reference_files():
    ref = reference()
    ours = dict(jam.womd.pairs(scenario_file()))
    assert sorted(ours) == sorted(ref)
    for name, arrays in ours.items():
        assert list(arrays) == reference_keys(name)
        assert_pair_equal(name, arrays, ref[name])


def test_pair_order_is_the_references():
    # Worked out by hand from the rules and distances in ../shared/womd/README.md: for each ego
    # in tracks_to_predict order (18, 234, 229, 26), its interest pair first (budget 2 - 1),
    # then the nearest candidates: 18 → 26 (15.7 m); 234 → 26 (18.6); 229 → 26 (22.6), 18
    # (28.4); 26 → 18 (15.7), 234 (18.6).
    names = [name for name, _ in jam.womd.pairs(scenario_file())]
    stems = [n.split("_", 1)[1] for n in names]
    assert stems == [
        "18_234_interest",
        "18_26_r",
        "234_18_interest",
        "234_26_r",
        "229_26_r",
        "229_18_r",
        "26_18_r",
        "26_234_r",
    ]


def test_test_mode_gives_the_interactive_pair_without_ground_truth():
    ours = list(jam.womd.pairs(scenario_file(), test_mode=True))
    assert [name for name, _ in ours] == ["ee519cf571686d19_234_18_interest"]
    expected = reference()["ee519cf571686d19_234_18_interest"]
    del expected["gt_future_states"]
    assert_pair_equal(ours[0][0], ours[0][1], expected)


def test_pairs_written_to_a_folder_are_the_yielded_arrays(tmp_path):
    yielded = dict(jam.womd.pairs(scenario_file(), out_dir=tmp_path / "out"))
    files = sorted((tmp_path / "out").glob("*.npz"))
    assert [f.stem for f in files] == sorted(yielded)
    for f in files:
        with np.load(f) as npz:
            assert list(npz.files) == list(yielded[f.stem])
            for key in npz.files:
                np.testing.assert_array_equal(npz[key], yielded[f.stem][key])
                assert npz[key].dtype == yielded[f.stem][key].dtype


def test_pairs_of_a_decoded_scenario_equal_those_of_the_file():
    s = next(iter(jam.womd.scenarios(scenario_file())))
    from_scenario = list(jam.womd.pairs(s))
    from_file = list(jam.womd.pairs(scenario_file()))
    assert [n for n, _ in from_scenario] == [n for n, _ in from_file]
    for (_, a), (_, b) in zip(from_scenario, from_file):
        for key in a:
            np.testing.assert_array_equal(a[key], b[key])


def test_pairs_feed_the_predictor():
    # A pair's arrays with the loader's slicing are the model input; predicting them equals
    # predicting the reference file.
    predictor = jam.Predictor(fixture("golden/jam_paper.safetensors"))
    built = list(jam.womd.pairs(scenario_file()))[:3]
    inputs = jam.womd.model_inputs([arrays for _, arrays in built])
    assert inputs["ego_state"].shape == (3, 11, 9)
    assert inputs["neighbors_state"].shape == (3, 33, 11, 9)
    assert inputs["map_lanes"].shape == (3, 2, 6, 100, 17)
    assert inputs["map_crosswalks"].shape == (3, 2, 4, 50, 3)
    from_arrays = predictor.predict(inputs)
    from_files = predictor.predict([fixture(f"womd/reference/{name}.npz") for name, _ in built])
    for key in from_files:
        assert np.abs(from_arrays[key] - from_files[key]).max() <= 1e-4, key
    one = predictor.predict(jam.womd.model_inputs(built[1][1]))
    for key in one:
        assert np.abs(one[key] - from_files[key][1:2]).max() <= 1e-4, key


def test_a_scenario_the_reference_crashes_on_follows_on_error():
    # 637f20cafde22ff8 in test mode: a pedestrian first among 3 tracks_to_predict, where the
    # reference raises IndexError (../shared/womd/README.md).
    path = fixture("womd/motion_data_one_scenario.tfrecord")
    with pytest.raises(jam.InvalidInputError) as raised:
        list(jam.womd.pairs(path, test_mode=True))
    assert "637f20cafde22ff8" in str(raised.value)
    with pytest.warns(jam.womd.PairSkippedWarning, match="637f20cafde22ff8"):
        assert list(jam.womd.pairs(path, test_mode=True, on_error="warn")) == []
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert list(jam.womd.pairs(path, test_mode=True, on_error="skip")) == []
    # In training mode it has its 6 pairs.
    assert len(list(jam.womd.pairs(path))) == 6

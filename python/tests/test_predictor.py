"""jam.Predictor against the reference PyTorch model's outputs (the golden files), at the
tolerances of the Rust golden tests: 1e-4 absolute on outputs and scores, 1e-5 on the
scene-level probabilities."""

import json
import struct
import threading
import time

import numpy as np
import pytest

import jam
from conftest import INPUT_NAMES, OUTPUT_NAMES, fixture, load_safetensors, repo_file

TOL = 1e-4
TOL_PROBS = 1e-5


def inputs_of(golden, rows=slice(None)):
    return {name: golden[name][rows] for name in INPUT_NAMES}


def assert_matches_reference(out, golden, rows=slice(None)):
    for name in OUTPUT_NAMES:
        reference = golden[f"out.{name}"][rows]
        assert out[name].shape == reference.shape, name
        assert out[name].dtype == np.float32, name
        diff = np.abs(out[name] - reference).max()
        assert diff <= TOL, f"{name}: max |diff| {diff:.3e} > {TOL}"
    diff = np.abs(out["joint_probs"] - golden["out.joint_probs"][rows]).max()
    assert diff <= TOL_PROBS, f"joint_probs: max |diff| {diff:.3e} > {TOL_PROBS}"


@pytest.fixture(scope="module")
def shipped():
    """The shipped f16 weights and the reference's outputs for them (in the repository)."""
    predictor = jam.Predictor(repo_file("weights/jam_paper_f16.safetensors"))
    return predictor, load_safetensors(repo_file("tests/data/shipped_f16.safetensors"))


def test_shipped_weights_batch_matches_reference(shipped):
    predictor, golden = shipped
    out = predictor.predict(inputs_of(golden))
    assert set(out) == set(OUTPUT_NAMES) | {"joint_probs"}
    assert_matches_reference(out, golden)


def test_shipped_weights_rows_alone_match_reference(shipped):
    predictor, golden = shipped
    for i in range(golden["ego_state"].shape[0]):
        rows = slice(i, i + 1)
        assert_matches_reference(predictor.predict(inputs_of(golden, rows)), golden, rows)


def test_inputs_of_other_dtypes_and_layouts_are_converted(shipped):
    predictor, golden = shipped
    rows = slice(0, 2)
    expected = predictor.predict(inputs_of(golden, rows))
    # float64, Fortran order, and a non-contiguous view give the same outputs.
    converted = {name: np.asfortranarray(golden[name][rows].astype(np.float64)) for name in INPUT_NAMES}
    wide = np.zeros((4,) + golden["ego_state"].shape[1:], np.float32)
    wide[::2] = golden["ego_state"][rows]
    converted["ego_state"] = wide[::2]
    out = predictor.predict(converted)
    for name in expected:
        np.testing.assert_array_equal(out[name], expected[name])


def test_config_is_inferred_from_the_weights(shipped):
    predictor, _ = shipped
    assert predictor.config == {
        "encoder_layers": 6,
        "marginal_modes": 64,
        "joint_modes": 6,
        "future_len": 80,
        "predicted_agents": 2,
    }


def test_joint_probs_are_the_softmax_of_the_summed_joint_scores(shipped):
    # The reference's submission code: softmax over modes of joint_scores summed over agents.
    predictor, golden = shipped
    out = predictor.predict(inputs_of(golden, slice(0, 3)))
    logits = out["joint_scores"].astype(np.float64).sum(axis=1)
    probs = np.exp(logits - logits.max(axis=1, keepdims=True))
    probs /= probs.sum(axis=1, keepdims=True)
    np.testing.assert_allclose(out["joint_probs"], probs, atol=1e-6)


@pytest.mark.parametrize("name", ["synthetic", "womd_ee519cf571686d19"])
def test_golden_weights_match_reference(name):
    predictor = jam.Predictor(fixture("golden/jam_paper.safetensors"))
    golden = load_safetensors(fixture(f"golden/{name}.safetensors"))
    assert_matches_reference(predictor.predict(inputs_of(golden)), golden)


def test_reference_checkpoint_loads():
    predictor = jam.Predictor(fixture("golden/jam_paper_ckpt.pth"))
    golden = load_safetensors(fixture("golden/synthetic.safetensors"))
    assert_matches_reference(predictor.predict(inputs_of(golden)), golden)


def test_reference_npz_files_are_predicted_with_the_loader_slicing():
    # The real-scene golden batch was built from the reference .npz files, in the order its
    # metadata lists; predicting the files must give the same outputs.
    golden_path = fixture("golden/womd_ee519cf571686d19.safetensors")
    raw = golden_path.read_bytes()
    (n,) = struct.unpack("<Q", raw[:8])
    sources = json.loads(json.loads(raw[8 : 8 + n])["__metadata__"]["source_files"])
    files = [fixture(f"womd/reference/{s}") for s in sources]
    predictor = jam.Predictor(fixture("golden/jam_paper.safetensors"))
    golden = load_safetensors(golden_path)
    assert_matches_reference(predictor.predict(files), golden)
    one = predictor.predict(str(files[3]))
    assert_matches_reference(one, golden, slice(3, 4))


def test_threads_share_one_predictor(shipped):
    """Predictions from several threads at once equal the sequential ones, bit for bit."""
    predictor, golden = shipped
    n = golden["ego_state"].shape[0]
    expected = [predictor.predict(inputs_of(golden, slice(i, i + 1))) for i in range(n)]
    results = [None] * n
    errors = []

    def work(i):
        try:
            results[i] = predictor.predict(inputs_of(golden, slice(i, i + 1)))
        except Exception as e:  # pragma: no cover - reported below
            errors.append(e)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(n)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors, errors
    for i in range(n):
        for name in expected[i]:
            np.testing.assert_array_equal(results[i][name], expected[i][name])


def test_the_gil_is_released_while_predicting(shipped):
    """While one thread predicts, another Python thread keeps running. If the GIL were held
    for the network, the main thread could not run at all in the middle of the call."""
    predictor, golden = shipped
    window = {}

    def predict():
        window["start"] = time.perf_counter()
        predictor.predict(inputs_of(golden))
        window["end"] = time.perf_counter()

    thread = threading.Thread(target=predict)
    ticks = []
    thread.start()
    while thread.is_alive():
        ticks.append(time.perf_counter())
    thread.join()
    start, end = window["start"], window["end"]
    margin = 0.2 * (end - start)
    middle = [t for t in ticks if start + margin < t < end - margin]
    assert middle, f"no Python progress during {end - start:.3f} s of prediction"


def test_reduced_precision_predicts_near_f32_and_names_its_layers(shipped):
    """int8 and bf16 on the shipped batch: the same output shapes, and scores near f32's (the
    golden tolerance does not hold in a reduced precision; 0.5 on the joint logits is a loose
    bound that a broken kernel, whose outputs are noise, would not meet). Which layers took the
    precision is listed, with the reason for those that stayed f32."""
    predictor, golden = shipped
    exact = predictor.predict(inputs_of(golden, slice(0, 2)))
    for precision in ("int8", "bf16"):
        reduced = jam.Predictor(repo_file("weights/jam_paper_f16.safetensors"), precision=precision)
        assert reduced.precision == precision
        layers = reduced.layer_precisions()
        assert {l["precision"] for l in layers} <= {precision, "f32"}
        kept = [l for l in layers if l["precision"] == "f32"]
        assert all(l["kept_f32"] for l in kept), kept
        out = reduced.predict(inputs_of(golden, slice(0, 2)))
        for name in OUTPUT_NAMES:
            assert out[name].shape == exact[name].shape, name
        diff = np.abs(out["joint_scores"] - exact["joint_scores"]).max()
        assert diff < 0.5, f"{precision}: joint scores differ by {diff}"


def test_unknown_precision_is_a_clear_error():
    with pytest.raises(Exception, match="precision"):
        jam.Predictor(repo_file("weights/jam_paper_f16.safetensors"), precision="int4")

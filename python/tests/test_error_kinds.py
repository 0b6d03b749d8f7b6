"""The shared bad inputs (`tests/data/error_cases.json`, fed to the Rust library and the C API by
their tests too): each raises the exception class of its error kind, by the one kind -> class
table of the README ("Errors")."""

import json

import pytest

import jam
from conftest import REPO, repo_file

# Written out here independently of python/src/errors.rs.
CLASS_OF_KIND = {
    "input": jam.InvalidInputError,
    "format": jam.FormatError,
    "weights": jam.WeightsError,
    "limit": jam.LimitError,
    "io": jam.FileError,
    "inference": jam.PredictionError,
    "internal": jam.InternalError,
}

CASES = json.loads((REPO / "tests" / "data" / "error_cases.json").read_text())


@pytest.fixture(scope="module")
def predictor():
    return jam.Predictor(repo_file("weights/jam_paper_f16.safetensors"))


def test_there_are_eleven_cases():
    assert len(CASES["weights"]) + len(CASES["pairs"]) == 11


@pytest.mark.parametrize("case", CASES["weights"], ids=lambda c: c["path"])
def test_loading_bad_weights(case):
    want = CLASS_OF_KIND[case["kind"]]
    with pytest.raises(jam.JamError) as raised:
        jam.Predictor(REPO / case["path"])
    assert type(raised.value) is want, f"{type(raised.value).__name__}: {raised.value}"


@pytest.mark.parametrize("case", CASES["pairs"], ids=lambda c: c["path"])
def test_predicting_bad_pair_files(predictor, case):
    want = CLASS_OF_KIND[case["kind"]]
    with pytest.raises(jam.JamError) as raised:
        predictor.predict([str(REPO / case["path"])])
    assert type(raised.value) is want, f"{type(raised.value).__name__}: {raised.value}"


def test_limit_errors_are_input_errors():
    assert issubclass(jam.LimitError, jam.InvalidInputError)
    assert issubclass(jam.LimitError, ValueError)
    assert issubclass(jam.InternalError, jam.JamError)

"""`jam.submit` and `jam.submit_check`: the submission archive of `jam submit`, its check, and
the cases where nothing may be written."""

import subprocess

import pytest

import jam
from conftest import REPO, fixture, repo_file

WEIGHTS = "weights/jam_paper_f16.safetensors"
METADATA = dict(
    account_name="me@example.com",
    method_name="JAM (test)",
    authors=["A B", "C D"],
    public_model_names=["none-1"],
)


@pytest.fixture(scope="module")
def predictor():
    return jam.Predictor(repo_file(WEIGHTS))


def test_the_interactive_scenario_is_submitted_and_passes_the_check(tmp_path, predictor):
    interactive = fixture("womd/womd_interactive_style.tfrecord")
    out = tmp_path / "submission.tar.gz"
    summary = jam.submit([interactive], out, weights=predictor, **METADATA)
    assert out.exists()
    assert not (tmp_path / "submission.tar.gz.partial").exists()
    assert summary["records"] == 1 and summary["entries"] == 1
    assert summary["not_submitted"] == []
    assert [m["name"] for m in summary["members"]] == ["submission_00000.bin"]
    assert summary["members"][0]["entries"] == 1
    assert summary["members"][0]["bytes"] > 0
    assert summary["check"]["valid"]

    report = jam.submit_check(out, [interactive])
    assert report["valid"], report["summary"]
    assert report["entries"] == 1 and report["ids_checked"] == 1
    assert report["not_in_archive"] == [] and report["unknown"] == []
    assert report["invalid"] == [] and report["metadata_problems"] == []
    # The model's 6 joint modes (the shipped weights' configuration).
    assert report["modes"] == {predictor.config["joint_modes"]: 1}
    metadata = report["metadata"]
    assert metadata["account_name"] == "me@example.com"
    assert metadata["unique_method_name"] == "JAM (test)"
    assert metadata["authors"] == ["A B", "C D"]
    assert metadata["public_model_names"] == ["none-1"]
    assert metadata["uses_lidar_data"] is False
    assert metadata["num_model_parameters"] == summary["num_model_parameters"]
    assert "result: valid" in report["summary"]

    # The archive does not depend on the number of worker threads, nor on how the weights
    # are given (a path loads the same model).
    again = tmp_path / "again.tar.gz"
    jam.submit([interactive], again, weights=repo_file(WEIGHTS), jobs=2, **METADATA)
    assert again.read_bytes() == out.read_bytes()


def _cli_with_submit():
    """The release `jam` binary, if it is built and has the `submit` command."""
    cli = REPO / "target" / "release" / "jam"
    if not cli.exists():
        pytest.skip(f"needs the release CLI at {cli} (cargo build --release)")
    probe = subprocess.run([cli, "submit", "--help"], capture_output=True)
    if probe.returncode != 0:
        pytest.skip(f"{cli} predates `jam submit` (rebuild it: cargo build --release)")
    return cli


def test_the_archive_is_the_one_the_cli_writes(tmp_path, predictor):
    interactive = fixture("womd/womd_interactive_style.tfrecord")
    cli = _cli_with_submit()
    ours = tmp_path / "python.tar.gz"
    jam.submit([interactive], ours, weights=predictor, **METADATA)
    theirs = tmp_path / "cli.tar.gz"
    run = subprocess.run(
        [
            cli, "submit", interactive, "--out", theirs, "--weights", repo_file(WEIGHTS),
            "--account-name", METADATA["account_name"],
            "--method-name", METADATA["method_name"],
            "--authors", ",".join(METADATA["authors"]),
            "--public-model-names", ",".join(METADATA["public_model_names"]),
        ],
        capture_output=True,
        text=True,
    )
    assert run.returncode == 0, run.stderr
    assert ours.read_bytes() == theirs.read_bytes()


def test_a_scenario_that_cannot_be_submitted(tmp_path, predictor):
    interactive = fixture("womd/womd_interactive_style.tfrecord")
    # Its test-style pair is not the scenario's tracks_to_predict (tests/submit_cli.rs).
    ee519 = fixture("womd/womd_scenario_input.tfrecord")
    out = tmp_path / "s.tar.gz"
    with pytest.raises(jam.InvalidInputError) as raised:
        jam.submit([interactive, ee519], out, weights=predictor, **METADATA)
    message = str(raised.value)
    assert "1 of 2 records cannot be submitted" in message
    assert "allow_missing=True" in message
    assert "ee519cf571686d19 (validate)" in message
    assert "tracks_to_predict" in message
    assert not out.exists()
    assert not (tmp_path / "s.tar.gz.partial").exists()

    # Alone, there is nothing to submit even with allow_missing.
    with pytest.raises(jam.InvalidInputError, match="nothing to submit"):
        jam.submit([ee519], out, weights=predictor, allow_missing=True, **METADATA)
    assert not out.exists()

    summary = jam.submit(
        [interactive, ee519], out, weights=predictor, allow_missing=True, **METADATA
    )
    assert out.exists()
    assert summary["records"] == 2 and summary["entries"] == 1
    (missing,) = summary["not_submitted"]
    assert missing["file"] == str(ee519)
    assert missing["record"] == 0
    assert missing["scenario_id"] == "ee519cf571686d19"
    assert missing["stage"] == "validate"
    assert "tracks_to_predict" in missing["reason"]

    # Both files hold scenario ee519… (the first with interactive-style tracks_to_predict):
    # its entry is checked against the first record's ids.
    report = jam.submit_check(out, [interactive, ee519])
    assert report["valid"], report["summary"]
    assert report["ids_checked"] == 1 and report["not_in_archive"] == []
    # A scenario among the inputs without an entry is listed (the archive stays valid).
    f637 = fixture("womd/motion_data_one_scenario.tfrecord")
    report = jam.submit_check(out, [interactive, f637])
    assert report["valid"], report["summary"]
    assert report["not_in_archive"] == ["637f20cafde22ff8"]


@pytest.mark.parametrize("missing", ["account_name", "method_name"])
def test_missing_metadata_raises_before_anything_is_read(tmp_path, predictor, missing):
    metadata = {k: v for k, v in METADATA.items() if k != missing}
    out = tmp_path / "s.tar.gz"
    # The scenario file does not exist: the metadata is checked first.
    with pytest.raises(jam.InvalidInputError) as raised:
        jam.submit([tmp_path / "none.tfrecord"], out, weights=predictor, **metadata)
    assert "the submission metadata is incomplete" in str(raised.value)
    assert not out.exists()


def test_a_missing_scenario_file(tmp_path, predictor):
    missing = tmp_path / "none.tfrecord"
    with pytest.raises(jam.FileError) as raised:
        jam.submit([missing], tmp_path / "s.tar.gz", weights=predictor, **METADATA)
    assert str(missing) in str(raised.value)


def test_jobs_must_be_positive(tmp_path, predictor):
    with pytest.raises(jam.InvalidInputError, match="jobs must be at least 1"):
        jam.submit([tmp_path / "x"], tmp_path / "s.tar.gz", weights=predictor, jobs=0, **METADATA)


def test_checking_a_file_that_is_not_an_archive(tmp_path):
    bogus = tmp_path / "bogus.tar.gz"
    bogus.write_bytes(b"not a gzip file")
    with pytest.raises(jam.FormatError, match="not a readable tar.gz archive"):
        jam.submit_check(bogus)

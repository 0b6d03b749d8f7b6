"""A frame's value of the wrong type is named by its place and its Python type, never by a Rust
type: `objects[0]['x']: expected a number (float or int), got str`."""

import re

import pytest

import jam
from conftest import repo_file

GOOD = {"id": 1, "object_type": 1, "x": 0.0, "y": 0.0, "z": 0.0, "heading": 0.0, "vx": 0.0,
        "vy": 0.0, "length": 4.0, "width": 1.8, "height": 1.5}
# Words a Rust type name would show.
RUST = re.compile(r"\b(f64|f32|i64|i32|u64|usize|alloc|String|Vec|PathBuf|PyAny)\b|::")


@pytest.fixture(scope="module")
def session():
    predictor = jam.Predictor(repo_file("weights/jam_paper_f16.safetensors"))
    return jam.Session(predictor, repo_file("tests/data/lanelet2/interaction_test_map.osm"), origin=(0, 0))


def message(call):
    with pytest.raises(jam.InvalidInputError) as raised:
        call()
    text = str(raised.value)
    assert not RUST.search(text), text
    return text


@pytest.mark.parametrize(
    "key,value,expected,got",
    [
        ("x", "a", "a number (float or int)", "str"),
        ("y", None, "a number (float or int)", "NoneType"),
        ("heading", [1.0], "a number (float or int)", "list"),
        ("z", "0", "a number (float or int)", "str"),
        ("id", 1.5, "an integer (int)", "float"),
        ("id", "car", "an integer (int)", "str"),
        ("object_type", 2.0, "an integer (int) in the 32-bit range", "float"),
        ("object_type", 2**40, "an integer (int) in the 32-bit range", "int"),
    ],
)
def test_an_object_field_of_the_wrong_type(session, key, value, expected, got):
    obj = dict(GOOD, **{key: value})
    text = message(lambda: session.observe(0.0, [GOOD, obj]))
    assert text.endswith(f"objects[1]['{key}']: expected {expected}, got {got}"), text


def test_signals_and_containers(session):
    sig = {"lane": 1, "state": 4, "stop_point": (1.0, 2.0)}
    cases = [
        ((0.0, [GOOD], [dict(sig, lane="l")]), "signals[0]['lane']: expected an integer (int), got str"),
        ((0.0, [GOOD], [dict(sig, stop_point="12")]), "signals[0]['stop_point']: expected a sequence of numbers, got str"),
        ((0.0, [GOOD], [dict(sig, stop_point=(1.0, "b"))]), "signals[0]['stop_point']: expected a sequence of numbers, got tuple"),
        ((0.0, [GOOD], [5]), "signals[0]: expected a dict, got int"),
        ((0.0, [GOOD, "o"]), "objects[1]: expected a dict, got str"),
        ((0.0, 7), "objects: expected a list of dicts, got int"),
        (("now", [GOOD]), "time: expected a number (float or int), got str"),
    ]
    for args, want in cases:
        text = message(lambda: session.observe(*args))
        assert text.endswith(want), text
    text = message(lambda: session.observe(0.0, [{k: v for k, v in GOOD.items() if k != "vx"}]))
    assert text.endswith("objects[0]: the key 'vx' is missing"), text
    text = message(lambda: session.observe(0.0, [dict(GOOD, speed=1.0)]))
    assert "objects[0]: unknown key 'speed'" in text, text
    # Nothing was taken: the session has no frame yet.
    assert session.now is None


def test_the_map_argument_lists_the_formats(session):
    predictor = jam.Predictor(repo_file("weights/jam_paper_f16.safetensors"))
    text = message(lambda: jam.Session(predictor, 42))
    for fmt in (".json", ".tfrecord", ".osm", ".net.xml"):
        assert fmt in text, text
    assert text.endswith("got int"), text


def test_an_array_of_the_wrong_type_names_numpy_dtypes():
    predictor = jam.Predictor(repo_file("weights/jam_paper_f16.safetensors"))
    with pytest.raises(jam.JamError) as raised:
        predictor.predict({"ego_state": object()})
    assert not RUST.search(str(raised.value)), str(raised.value)

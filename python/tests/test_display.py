"""The results of Predictor.predict (`jam.Prediction`) and Session.predict (`jam.SessionPrediction`)
display themselves in Jupyter and draw themselves with `render`, while staying the dicts they
were.

PNGs are read by the small decoder below (chunks, CRCs, zlib, the five row filters), the HTML
viewer's data from its inline JSON; neither by the package.
"""

import copy
import json
import pickle
import struct
import zlib

import numpy as np
import pytest

import jam
from conftest import INPUT_NAMES, OUTPUT_NAMES, fixture, load_safetensors, repo_file

SCENE = repo_file("examples/intersection.json")
WEIGHTS = repo_file("weights/jam_paper_f16.safetensors")
# The most probable mode's colour (drawn at full opacity, and in its legend swatch).
MODE_0 = (255, 127, 14)
SHAPES = {
    "ego_state": (11, 9),
    "neighbors_state": (33, 11, 9),
    "map_lanes": (2, 6, 100, 17),
    "map_crosswalks": (2, 4, 50, 3),
}


@pytest.fixture(scope="module")
def predictor():
    return jam.Predictor(WEIGHTS)


def scene_inputs(rows=1):
    """The model inputs of examples/intersection.json (its shorter lists padded with zeros,
    as the crate reads the file), `rows` times."""
    scene = json.loads(SCENE.read_text())
    one = {}
    for name, shape in SHAPES.items():
        array = np.zeros(shape, np.float32)
        value = scene[name]
        if name == "ego_state":
            array[:] = value
        elif name == "neighbors_state":
            array[: len(value)] = value
        else:
            for agent, items in enumerate(value):
                array[agent, : len(items)] = items
        one[name] = array
    return {name: np.stack([a] * rows) for name, a in one.items()}


def png_info(data: bytes):
    """(width, height, RGB pixels as [H, W, 3] uint8) of an 8-bit RGB PNG, every chunk's CRC
    checked."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n", data[:8]
    pos, chunks = 8, []
    while pos < len(data):
        (n,) = struct.unpack(">I", data[pos : pos + 4])
        kind, body = data[pos + 4 : pos + 8], data[pos + 8 : pos + 8 + n]
        (crc,) = struct.unpack(">I", data[pos + 8 + n : pos + 12 + n])
        assert zlib.crc32(kind + body) == crc, f"bad CRC in {kind!r}"
        chunks.append((kind, body))
        pos += 12 + n
    assert chunks[0][0] == b"IHDR" and chunks[-1][0] == b"IEND"
    width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", chunks[0][1])
    assert (depth, colour, interlace) == (8, 2, 0), "8-bit RGB, not interlaced"
    raw = zlib.decompress(b"".join(body for kind, body in chunks if kind == b"IDAT"))
    stride = width * 3
    assert len(raw) == height * (stride + 1)
    rows = np.zeros((height, stride), np.int32)
    previous = np.zeros(stride, np.int32)
    for y in range(height):
        kind = raw[y * (stride + 1)]
        line = np.frombuffer(raw, np.uint8, stride, y * (stride + 1) + 1).astype(np.int32)
        if kind == 0:
            out = line
        elif kind == 2:
            out = (line + previous) & 255
        else:
            out = line.copy()
            for x in range(stride):
                a = out[x - 3] if x >= 3 else 0
                b = previous[x]
                if kind == 1:
                    out[x] = (out[x] + a) & 255
                elif kind == 3:
                    out[x] = (out[x] + (a + b) // 2) & 255
                elif kind == 4:
                    c = previous[x - 3] if x >= 3 else 0
                    p = a + b - c
                    pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                    pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                    out[x] = (out[x] + pred) & 255
                else:
                    raise AssertionError(f"filter {kind}")
        rows[y] = out
        previous = out
    return width, height, rows.reshape(height, width, 3).astype(np.uint8)


def png_size(data: bytes):
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and data[12:16] == b"IHDR"
    return struct.unpack(">II", data[16:24])


def count(pixels, colour):
    return int(np.all(pixels == np.array(colour, np.uint8), axis=-1).sum())


def srcdoc(html: str) -> str:
    """The document of `<iframe srcdoc="...">` (after an optional caption)."""
    start = html.index('<iframe srcdoc="') + len('<iframe srcdoc="')
    end = html.index('"', start)
    return html[start:end].replace("&quot;", '"').replace("&amp;", "&")


def inline_data(html: str) -> dict:
    start = '<script type="application/json" id="jam-data">'
    i = html.index(start) + len(start)
    return json.loads(html[i : html.index("</script>", i)])


def assert_self_contained_viewer(doc: str):
    assert doc.lstrip().startswith("<!DOCTYPE html") and doc.rstrip().endswith("</html>")
    assert "<script>" in doc or "<script " in doc
    assert "https://" not in doc
    # The only http:// is the SVG namespace (an identifier, nothing is fetched).
    assert doc.count("http://") == doc.count("http://www.w3.org/2000/svg")


def assert_magic(prediction, tmp_path, **options):
    magic = {"png": b"\x89PNG\r\n\x1a\n", "gif": b"GIF89a", "html": b"<!DOCTYPE html"}
    for format, start in magic.items():
        data = prediction.render(format, **options)
        assert isinstance(data, bytes) and data.startswith(start), format
    svg = prediction.render("svg", **options).lstrip()
    assert svg.startswith(b"<svg") or svg.startswith(b"<?xml")
    for format in ("png", "svg", "gif", "html"):
        path = tmp_path / f"picture.{format}"
        assert prediction.render(format, path, **options) is None
        assert path.read_bytes() == prediction.render(format, **options), format


# --- jam.Prediction ------------------------------------------------------------------------


def test_a_prediction_is_still_the_dict_of_arrays(predictor):
    golden = load_safetensors(repo_file("tests/data/shipped_f16.safetensors"))
    out = predictor.predict({name: golden[name] for name in INPUT_NAMES})
    assert type(out) is jam.Prediction and isinstance(out, dict)
    assert list(out) == list(OUTPUT_NAMES) + ["joint_probs"]
    for name in OUTPUT_NAMES:
        assert out[name].dtype == np.float32
        assert np.abs(out[name] - golden[f"out.{name}"]).max() <= 1e-4, name
    assert np.abs(out["joint_probs"] - golden["out.joint_probs"]).max() <= 1e-5
    # A plain dict of the same arrays: dict(), .copy(), and pickling (which needs no jam).
    for plain in (dict(out), out.copy(), pickle.loads(pickle.dumps(out))):
        assert type(plain) is dict and list(plain) == list(out)
        for name in out:
            assert np.array_equal(plain[name], out[name])
    # copy.copy shares the arrays and keeps the display; deepcopy copies the arrays.
    shallow, deep = copy.copy(out), copy.deepcopy(out)
    assert type(shallow) is jam.Prediction and shallow["joint_probs"] is out["joint_probs"]
    assert type(deep) is jam.Prediction and deep["joint_probs"] is not out["joint_probs"]
    assert np.array_equal(deep["joint_probs"], out["joint_probs"])
    assert shallow._repr_png_() == deep._repr_png_() == out._repr_png_()


def test_the_png_display_is_the_still_of_row_0_with_its_modes(predictor):
    out = predictor.predict(scene_inputs())
    png = out._repr_png_()
    assert png_size(png) == (800, 800)
    assert png == out.render("png")
    # The same scene without a prediction (the file, drawn alone): no mode colour anywhere.
    small = dict(width=240, height=240)
    _, _, with_modes = png_info(out.render("png", **small))
    _, _, without = png_info(jam.render(SCENE, "png", **small))
    assert count(with_modes, MODE_0) > 20
    assert count(without, MODE_0) == 0


def test_the_html_display_is_the_viewer_of_row_0_with_its_probabilities(predictor):
    out = predictor.predict(scene_inputs())
    html = out._repr_html_()
    assert html.startswith("<iframe srcdoc=") and 'sandbox="allow-scripts"' in html
    doc = srcdoc(html)
    assert_self_contained_viewer(doc)
    data = inline_data(doc)
    assert len(data["times"]) == 91 and len(data["predictions"]) == 1
    shown = [m["p"] for m in data["predictions"][0]["modes"]]
    expected = sorted(out["joint_probs"][0].tolist(), reverse=True)
    assert shown == pytest.approx(expected, abs=1e-4)
    assert doc == out.render("html").decode()


def test_a_batch_shows_row_0_and_says_so(predictor):
    inputs = scene_inputs(3)
    inputs["ego_state"][1, :, 0] += 2.0  # row 1 moved 2 m along x
    out = predictor.predict(inputs)
    html = out._repr_html_()
    caption = html[: html.index("<iframe")]
    assert "batch row 0 of 3" in caption
    assert inline_data(srcdoc(html))["title"] == "batch row 0 of 3"
    assert out.render("png", row=0) == out._repr_png_()
    assert out.render("png", row=1) != out.render("png", row=0)
    assert out.render("png", row=-1) == out.render("png", row=2)
    with pytest.raises(jam.InvalidInputError, match="row 3: the batch has 3 row"):
        out.render("png", row=3)
    with pytest.raises(jam.InvalidInputError, match="format"):
        out.render("bmp")
    # One row: no caption.
    assert predictor.predict(scene_inputs())._repr_html_().startswith("<iframe")


def test_every_format_and_path(predictor, tmp_path):
    out = predictor.predict(scene_inputs())
    assert_magic(out, tmp_path, width=200, height=150, fps=5)


def test_a_npz_prediction_is_the_picture_of_jam_render():
    """For a reference .npz, the display is `jam.render(file, predictor=...)`, byte for byte,
    and without the predictor the mode colours are gone."""
    predictor = jam.Predictor(fixture("golden/jam_paper.safetensors"))
    path = fixture("womd/reference/ee519cf571686d19_18_234_interest.npz")
    out = predictor.predict(str(path))
    assert out._repr_png_() == jam.render(path, "png", predictor=predictor)
    assert out.render("html") == jam.render(path, "html", predictor=predictor)
    small = dict(width=240, height=240)
    _, _, with_modes = png_info(out.render("png", **small))
    _, _, without = png_info(jam.render(path, "png", **small))
    assert count(with_modes, MODE_0) > 20 and count(without, MODE_0) == 0


def test_a_dict_made_by_hand_has_no_display():
    made = jam.Prediction({"joint_probs": np.zeros((1, 6), np.float32)})
    assert made._repr_html_() is None and made._repr_png_() is None
    with pytest.raises(ValueError, match="nothing to draw"):
        made.render("png")


# --- jam.SessionPrediction -----------------------------------------------------------------


@pytest.fixture(scope="module")
def session_frame():
    """A replayed WOMD scenario (steps 0..10) whose last frame predicts three pairs: a
    training pair (a, b), predicted; (a, c) where c was seen only at steps 9 and 10, a
    short-history fallback (the session wants 3 steps); (a, d) where d is missing from step 10,
    a no-current-state fallback that the picture cannot place."""
    path = fixture("womd/womd_scenario_input.tfrecord")
    scenario = next(iter(jam.womd.scenarios(path)))
    frames = scenario.frames()[:11]
    name, _ = next(iter(jam.womd.pairs(scenario, on_error="skip")))
    a, b = (scenario.tracks[int(i)].id for i in name.split("_")[-3:-1])
    everywhere = set.intersection(*({o["id"] for o in f["objects"]} for f in frames))
    c, d = sorted(everywhere - {a, b})[:2]
    for step, frame in enumerate(frames):
        drop = ({c} if step < 9 else set()) | ({d} if step == 10 else set())
        frame["objects"] = [o for o in frame["objects"] if o["id"] not in drop]
    return path, frames, (a, b), (a, c), (a, d)


def replayed(predictor, path, frames):
    session = jam.Session(predictor, path, min_history_steps=3)
    for frame in frames:
        session.observe(frame["time"], frame["objects"], frame["signals"])
    return session


def test_a_session_prediction_is_still_its_dict_and_displays_its_frame(
    predictor, session_frame, tmp_path
):
    path, frames, ab, ac, ad = session_frame
    session = replayed(predictor, path, frames)
    out = session.predict([ab, ac, ad])
    assert type(out) is jam.SessionPrediction and isinstance(out, dict)
    assert list(out) == ["time", "step", "timing", "pairs"]
    assert out["step"] == 10 and [p["track_ids"] for p in out["pairs"]] == [ab, ac, ad]
    predicted, short, missing = out["pairs"]
    assert predicted["predicted"] and type(predicted) is dict
    assert short["fallback"] == "short_history" and missing["fallback"] == "no_current_state"
    # The same values as a second, identical session's (the result is content, not state).
    again = replayed(predictor, path, frames).predict([ab, ac, ad])
    assert np.array_equal(predicted["trajectories"], again["pairs"][0]["trajectories"])
    assert np.array_equal(predicted["raw"]["joint_interactions"], again["pairs"][0]["raw"]["joint_interactions"])
    plain = pickle.loads(pickle.dumps(out))
    assert type(plain) is dict and plain["step"] == 10
    assert np.array_equal(plain["pairs"][0]["probabilities"], predicted["probabilities"])

    # HTML: the frame with the predicted pair's probabilities and the fallback with its reason.
    html = out._repr_html_()
    doc = srcdoc(html)
    assert_self_contained_viewer(doc)
    data = inline_data(doc)
    assert len(data["times"]) == 1
    ids = [t["id"] for t in data["tracks"]]
    by_pair = {tuple(ids[t] for t in p["tracks"]): p for p in data["predictions"]}
    assert set(by_pair) == {ab, ac}
    network, fallback = by_pair[ab], by_pair[ac]
    assert network["fallback"] is None
    assert [m["p"] for m in network["modes"]] == pytest.approx(predicted["probabilities"].tolist(), abs=1e-4)
    assert fallback["fallback"] == short["reason"] and "short history" in fallback["fallback"]
    assert [m["p"] for m in fallback["modes"]] == [1.0]
    # The pair that cannot be placed is named in the caption.
    caption = html[: html.index("<iframe")]
    named = f"pair ({ad[0]}, {ad[1]})"
    assert named in caption and "not in this frame" in caption
    assert len(out.not_drawn) == 1 and out.not_drawn[0].startswith(named)

    # PNG: the still of the frame, the predicted modes drawn; without pairs, none.
    png = out._repr_png_()
    assert png_size(png) == (800, 800) and png == out.render("png")
    small = dict(width=300, height=300)
    _, _, pixels = png_info(out.render("png", **small))
    _, _, empty = png_info(session.predict([]).render("png", **small))
    assert count(pixels, MODE_0) > 20 and count(empty, MODE_0) == 0
    assert_magic(out, tmp_path, **small)


def test_a_session_frame_with_only_fallbacks(predictor, session_frame):
    path, frames, ab, ac, _ = session_frame
    session = replayed(predictor, path, frames)
    session.deadline_ms = 0.0
    out = session.predict([ab, ac])
    assert [p["fallback"] for p in out["pairs"]] == ["deadline", "short_history"]
    data = inline_data(srcdoc(out._repr_html_()))
    reasons = sorted(p["fallback"] for p in data["predictions"])
    assert reasons == sorted(p["reason"] for p in out["pairs"])
    assert any(r.startswith("short history") for r in reasons)
    assert out.not_drawn == [] and out._repr_html_().startswith("<iframe")

"""`jam.render` and the Jupyter displays of `jam.womd.Scenario`.

The GIF's frames and delays are read by the small block walker below (the GIF89a layout), not
by the package.
"""

import json
import struct

import pytest

import jam
from conftest import fixture, repo_file

SCENE = repo_file("examples/intersection.json")
WEIGHTS = repo_file("weights/jam_paper_f16.safetensors")


def gif_frames(data: bytes):
    """(width, height, [delay in cs per frame]) of a GIF, from its blocks."""
    assert data[:6] == b"GIF89a"
    width, height, flags = struct.unpack("<HHB", data[6:11])
    pos = 13
    if flags & 0x80:
        pos += 3 * (2 << (flags & 7))
    delays, delay = [], None

    def skip_sub_blocks(pos):
        while data[pos]:
            pos += data[pos] + 1
        return pos + 1

    while True:
        block = data[pos]
        if block == 0x3B:  # trailer
            return width, height, delays
        if block == 0x21:  # extension
            label = data[pos + 1]
            if label == 0xF9:  # graphic control: delay at bytes 4..6 of its sub-block
                (delay,) = struct.unpack("<H", data[pos + 4 : pos + 6])
            pos = skip_sub_blocks(pos + 2)
        elif block == 0x2C:  # image descriptor
            local = data[pos + 9]
            pos += 10
            if local & 0x80:
                pos += 3 * (2 << (local & 7))
            pos = skip_sub_blocks(pos + 1)  # LZW minimum code size, then the data
            delays.append(delay)
        else:
            raise AssertionError(f"unexpected block {block:#x} at {pos}")


def inline_data(html: str) -> dict:
    start = '<script type="application/json" id="jam-data">'
    i = html.index(start) + len(start)
    return json.loads(html[i : html.index("</script>", i)])


def test_a_scene_file_as_every_format():
    gif = jam.render(SCENE, "gif", width=200, height=150, fps=5)
    assert gif_frames(gif) == (200, 150, [20] * 91)
    assert jam.render(SCENE, "png", width=64, height=48)[:8] == b"\x89PNG\r\n\x1a\n"
    assert jam.render(str(SCENE), "svg").lstrip().startswith(b"<svg")
    html = jam.render(SCENE, "html").decode()
    data = inline_data(html)
    assert len(data["times"]) == 91 and data["predictions"][0]["modes"] == []


def test_a_prediction_drawn_and_written_to_a_file(tmp_path):
    predictor = jam.Predictor(WEIGHTS)
    out = tmp_path / "scene.html"
    assert jam.render(SCENE, "html", out, predictor=predictor, modes=[0, 2]) is None
    html = out.read_text()
    data = inline_data(html)
    assert data["modes_on"] == [0, 2]
    assert len(data["predictions"][0]["modes"]) == 6
    probabilities = [m["p"] for m in data["predictions"][0]["modes"]]
    assert probabilities == sorted(probabilities, reverse=True)
    # Self-contained: the only URL is the SVG namespace.
    assert html.count("http") == html.count("http://www.w3.org/2000/svg")


def test_bad_arguments_are_invalid_input():
    with pytest.raises(jam.InvalidInputError, match="format"):
        jam.render(SCENE, "bmp")
    with pytest.raises(jam.InvalidInputError, match="Scenario or the path"):
        jam.render(42, "png")
    with pytest.raises(jam.InvalidInputError, match="frame rate"):
        jam.render(SCENE, "gif", fps=0)
    with pytest.raises(jam.FileError):
        jam.render(SCENE.parent / "missing.json", "png")


def test_a_scenario_displays_itself_and_renders_its_pairs():
    scenario = next(iter(jam.womd.scenarios(fixture("womd/womd_scenario_input.tfrecord"))))
    assert scenario._repr_png_()[:8] == b"\x89PNG\r\n\x1a\n"
    html = scenario._repr_html_()
    assert html.startswith("<iframe srcdoc=") and "jam-data" in html
    gif = jam.render(scenario, "gif", width=160, height=160, test_mode=False, pair=1)
    assert gif_frames(gif) == (160, 160, [10] * 91)
    with pytest.raises(jam.InvalidInputError, match="no pair 99"):
        jam.render(scenario, "png", pair=99)

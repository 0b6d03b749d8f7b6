"""The examples of python/README.md run as written (from the repository root)."""

import re

import pytest

from conftest import REPO, fixture

BLOCKS = re.findall(r"```python\n(.*?)```", (REPO / "python" / "README.md").read_text(), re.S)


def test_the_readme_has_its_seven_examples():
    assert len(BLOCKS) == 7


@pytest.mark.parametrize("index", range(len(BLOCKS)), ids=["predict", "session", "sumo", "interaction", "pairs", "metrics", "render"][: len(BLOCKS)])
def test_readme_example_runs(index, monkeypatch, capsys):
    code = BLOCKS[index]
    # The examples' `womd/...` placeholders are the fixtures of the same name.
    for rel in set(re.findall(r'"(womd/[^"]+)"', code)):
        code = code.replace(f'"{rel}"', repr(str(fixture(rel))))
    monkeypatch.chdir(REPO)
    exec(compile(code, f"python/README.md example {index + 1}", "exec"), {})
    printed = capsys.readouterr().out
    assert printed.strip(), "the example prints its results"

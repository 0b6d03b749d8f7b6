"""The modules of the extension (`python/src/*.rs`) form no import cycle: the `crate::<module>`
paths of each file, read here, make a graph that has a topological order."""

import re
from pathlib import Path

from conftest import REPO

SRC = REPO / "python" / "src"


def uses(text):
    """The modules a file names as `crate::<module>` or inside `use crate::{...}`."""
    out = set()
    for m in re.finditer(r"crate::(\{[^}]*\}|[a-z_][a-z0-9_]*)", text):
        part = m.group(1)
        names = part[1:-1].split(",") if part.startswith("{") else [part]
        for name in names:
            name = re.match(r"\s*([a-z_][a-z0-9_]*)", name)
            if name:
                out.add(name.group(1))
    return out


def graph():
    modules = {p.stem for p in SRC.glob("*.rs")} - {"lib"}
    edges = {}
    for m in modules:
        text = (SRC / f"{m}.rs").read_text()
        edges[m] = {u for u in uses(text) if u in modules and u != m}
    return edges


def cycle(edges):
    """A cycle as a list of modules, or None (depth-first search)."""
    state = {}
    stack = []

    def visit(m):
        state[m] = "open"
        stack.append(m)
        for n in sorted(edges[m]):
            if state.get(n) == "open":
                return stack[stack.index(n):] + [n]
            if n not in state:
                found = visit(n)
                if found:
                    return found
        stack.pop()
        state[m] = "done"
        return None

    for m in sorted(edges):
        if m not in state:
            found = visit(m)
            if found:
                return found
    return None


def test_the_parser_and_the_cycle_search():
    assert uses("use crate::errors::{IntoPy, invalid};\nuse crate::{convert, arrays::output};") == {
        "errors", "convert", "arrays"}
    assert cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert cycle({"a": {"b"}, "b": {"c"}, "c": set()}) is None


def test_python_src_has_no_import_cycle():
    edges = graph()
    assert len(edges) >= 10, edges
    found = cycle(edges)
    assert found is None, " -> ".join(found)


def test_lib_rs_does_not_host_helpers_the_modules_use():
    """A module using `crate::<item of lib.rs>` would make lib.rs part of a cycle."""
    modules = {p.stem for p in SRC.glob("*.rs")} - {"lib"}
    for m in modules:
        for u in uses((SRC / f"{m}.rs").read_text()):
            assert u in modules, f"src/{m}.rs uses crate::{u}, which is no module"

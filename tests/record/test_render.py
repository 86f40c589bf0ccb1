"""Rendering in the paper's notation; colouring by a recorded tick."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from motiontree.record.render import (
    STATUS_COLOURS,
    UNKNOWN_COLOUR,
    RenderError,
    render_tree,
    tree_graph,
)
from motiontree.tree import ParallelFf, ParallelFs, Selector, load_tree_text
from tests.analysis.prims import INSERT_YAML, registry


def tree():  # type: ignore[no-untyped-def]
    return load_tree_text(INSERT_YAML, registry())


def test_processor_symbols_conditions_and_motion_fields() -> None:
    src = tree_graph(tree()).source
    for proc in (ParallelFf, Selector, ParallelFs):
        assert f">{proc.symbol.replace('>', '&gt;')}<" in src or proc.symbol in src
    assert '<B>Branch1</B><BR/><FONT POINT-SIZE="18">?</FONT>' in src
    assert "<B>ForceSuccess</B>" in src  # decorators by their kind, then their name
    assert "pre: allen(piston during target on x)" in src  # one line per condition
    assert "k_3=0 c_F3=-80" in src  # what Push contributes
    assert src.count(" -> ") == len(tree().paths()) - 1  # one edge per parent link


def test_statuses_colour_the_nodes_and_add_a_legend() -> None:
    t = tree()
    statuses = {p: "IDLE" for p in t.paths()}
    statuses["Insert/Config/Branch1/Align"] = "RUNNING"
    del statuses["Insert/Ctrl"]
    src = tree_graph(t, statuses=statuses, title="run at 1 s").source
    assert src.count(f'fillcolor="{STATUS_COLOURS["RUNNING"]}"') == 2  # node + legend
    assert f'fillcolor="{UNKNOWN_COLOUR}"' in src and "cluster_legend" in src
    assert "run at 1 s" in src


def test_dot_needs_no_binary_and_svg_png_do(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    out = render_tree(tree(), tmp_path / "t.dot")
    assert out.read_text().startswith("digraph")
    with pytest.raises(RenderError, match="unknown output format"):
        render_tree(tree(), tmp_path / "t.jpeg2000")
    monkeypatch.setenv("PATH", str(tmp_path))  # no dot on this PATH
    with pytest.raises(RenderError, match="needs the Graphviz 'dot' program"):
        render_tree(tree(), tmp_path / "t.svg")
    assert render_tree(tree(), tmp_path / "u.gv").exists()  # still fine without dot


@pytest.mark.skipif(shutil.which("dot") is None, reason="Graphviz dot not installed")
def test_svg_and_png_with_dot(tmp_path: Path) -> None:
    svg = render_tree(tree(), tmp_path / "t.svg").read_text()
    assert "<svg" in svg and "Branch1" in svg
    png = render_tree(tree(), tmp_path / "t.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"

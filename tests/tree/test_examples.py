"""The example tree: a reactive Selector over a world model that changes with the ticks."""

from __future__ import annotations

from motiontree.tree import Status
from tests.tree.example_tree import build_example, run_example


def test_run_example_aligns_then_pushes_then_is_done() -> None:
    lines: list[str] = []
    assert run_example(out=lines.append) is Status.SUCCESS
    winners = [line.split("active=")[1].split()[0] for line in lines]
    order = [w for i, w in enumerate(winners) if i == 0 or winners[i - 1] != w]
    assert order == ["Align", "Push", "Done"]
    assert "root=SUCCESS" in lines[-1]


def test_example_tree_loads_with_world() -> None:
    tree = build_example()
    assert tree.node("Insert/Branch1").processor_name == "Selector"  # type: ignore[attr-defined]
    (pre,) = tree.node("Insert/Branch1/Done").pre  # a YAML list is one "all of" condition
    assert len(pre.children) == 2  # type: ignore[attr-defined]

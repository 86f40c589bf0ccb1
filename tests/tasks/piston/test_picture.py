"""Tree pictures: DOT source, text picture, PNG."""

from __future__ import annotations

from pathlib import Path

from motiontree.tasks.piston.picture import render_tree_png, tree_dot, tree_text
from motiontree.tasks.piston.tree import load_insert_tree


def test_dot_and_text_show_every_node_and_the_conditions(tmp_path: Path) -> None:
    tree = load_insert_tree("C")
    dot, text = tree_dot(tree), tree_text(tree)
    assert dot.startswith("digraph") and dot.count("->") == len(tree.paths()) - 1
    for name in (
        "Insert",
        "Config",
        "Done",
        "Push",
        "Align",
        "Shake",
        "CheckCollision",
        "Lift",
        "Wait",
        "MotionCtrl",
    ):
        assert name in text and name in dot
    assert "allen(gripper during target on x)" in text
    assert "$force_threshold_n" in text
    png = render_tree_png(tree, tmp_path / "tree.png")
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"

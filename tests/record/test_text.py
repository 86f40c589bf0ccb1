"""The text picture of a tree."""

from __future__ import annotations

from motiontree.record.text import tree_text
from tests.tasks.piston.helpers import insert_tree


def test_text_shows_every_node_and_the_conditions() -> None:
    tree, _, _ = insert_tree("C")
    text = tree_text(tree)
    assert len(text.splitlines()) == len(tree.paths())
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
        assert name in text
    assert "allen(gripper during target on x)" in text
    assert "$force_threshold_n" in text

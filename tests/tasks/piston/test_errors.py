"""Errors of the piston task name where and why."""

from __future__ import annotations

from motiontree.skills import SkillConfigError
from motiontree.tasks.piston.errors import ExperimentSpecError


def test_messages_name_file_node_field_and_reason() -> None:
    e = SkillConfigError(
        "Insert/Push", "fields.c_F9", "unknown motion parameter key", file="insert.yaml"
    )
    assert str(e) == (
        "insert.yaml: node Insert/Push: field fields.c_F9: unknown motion parameter key"
    )
    assert isinstance(e, ValueError)  # what callers catching ValueError rely on
    s = ExperimentSpecError("robot", "must be one of ('iiwa', 'gantry')")
    assert s.field == "robot" and "robot" in str(s)

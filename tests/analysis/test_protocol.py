"""The motion-primitive contract: contribution, statuses, written params."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import pytest

from motiontree.analysis.errors import AnalysisError
from motiontree.analysis.protocol import (
    ALL_STATUSES,
    MotionPrimitive,
    contributions_of,
    is_motion_primitive,
    tick_statuses_of,
    written_params_of,
)
from motiontree.tree import ParamSpec, Status

from .prims import Ctrl, Motion, Scripted, Wait


def test_a_motion_primitive_contributes_from_its_effective_params() -> None:
    m = Motion("Push", params={"fields": {"k_3": 0.0, "c_F3": -80.0}})
    assert is_motion_primitive(m) and isinstance(m, MotionPrimitive)
    [c] = contributions_of(m)
    assert c.fields["c_F3"] == -80.0 and c.source == "Push"
    assert contributions_of(Ctrl()) == () and not is_motion_primitive(Ctrl())
    assert contributions_of(Motion("Empty", params={"fields": {}})) == ()


def test_hook_errors_name_node_and_field() -> None:
    m = Motion("Push", params={"fields": {"k_3": -1.0}})
    with pytest.raises(AnalysisError) as e:
        contributions_of(m, file="t.yaml")
    assert (e.value.file, e.value.node_path, e.value.field) == ("t.yaml", "Push", "k_3")

    class Liar(Motion):
        def motion_contributions(self, params: Mapping[str, Any]) -> Any:
            return ({"k_3": 0.0},)

    with pytest.raises(AnalysisError, match="returned dict, not MotionContributions"):
        contributions_of(Liar("L", params={"fields": {"k_1": 1.0}}))


def test_tick_statuses_declared_or_all() -> None:
    assert tick_statuses_of(Motion("M", params={"fields": {}})) == {Status.RUNNING}
    assert tick_statuses_of(Scripted("S", params={"fields": {}})) == ALL_STATUSES

    class Bad(Wait):
        tick_statuses = frozenset({Status.IDLE})

    with pytest.raises(AnalysisError, match="tick_statuses"):
        tick_statuses_of(Bad())


def test_written_params_are_those_declared_out_or_inout() -> None:
    assert written_params_of(Wait()) == frozenset()
    assert written_params_of(Scripted("S", params={"fields": {}})) == frozenset()

    class Writes(Wait):
        params = (
            ParamSpec("duration_s", "float", default=5.0),
            ParamSpec("done_at_s", "float", direction="out"),
            ParamSpec("count", "int", direction="inout"),
        )

    assert written_params_of(Writes()) == {"done_at_s", "count"}

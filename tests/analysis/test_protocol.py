"""The motion-primitive contract: contribution, statuses, written params."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import pytest

from motiontree.analysis.errors import AnalysisError
from motiontree.analysis.protocol import (
    ALL_STATUSES,
    MotionPrimitive,
    contribution_of,
    is_motion_primitive,
    tick_statuses_of,
    writes_params_of,
)
from motiontree.motion import MotionContribution
from motiontree.tree import Status

from .prims import Ctrl, Motion, Scripted, Wait


def test_a_motion_primitive_contributes_from_its_effective_params() -> None:
    m = Motion("Push", params={"fields": {"k_3": 0.0, "c_F3": -80.0}})
    assert is_motion_primitive(m) and isinstance(m, MotionPrimitive)
    c = contribution_of(m)
    assert c is not None and c.fields["c_F3"] == -80.0
    assert contribution_of(Ctrl()) is None and not is_motion_primitive(Ctrl())
    assert contribution_of(Motion("Empty", params={"fields": {}})) is None


def test_hook_errors_name_node_and_field() -> None:
    m = Motion("Push", params={"fields": {"k_3": -1.0}})
    with pytest.raises(AnalysisError) as e:
        contribution_of(m, file="t.yaml")
    assert (e.value.file, e.value.node_path, e.value.field) == ("t.yaml", "Push", "k_3")

    class Liar(Motion):
        def motion_contribution(self, params: Mapping[str, Any]) -> Any:
            return {"k_3": 0.0}

    with pytest.raises(AnalysisError, match="not a MotionContribution"):
        contribution_of(Liar("L", params={"fields": {"k_1": 1.0}}))


def test_tick_statuses_declared_or_all() -> None:
    assert tick_statuses_of(Motion("M", params={"fields": {}})) == {Status.RUNNING}
    assert tick_statuses_of(Scripted("S", params={"fields": {}})) == ALL_STATUSES

    class Bad(Wait):
        tick_statuses = frozenset({Status.IDLE})

    with pytest.raises(AnalysisError, match="tick_statuses"):
        tick_statuses_of(Bad())


def test_writes_params_declared_must_be_params() -> None:
    assert writes_params_of(Wait()) == frozenset()
    assert writes_params_of(Scripted("S", params={"fields": {}})) == {"contributions"}

    class Bad(Wait):
        writes_params = frozenset({"nope"})

    with pytest.raises(AnalysisError, match="nope"):
        writes_params_of(Bad())
    assert isinstance(MotionContribution("x", {}), MotionContribution)

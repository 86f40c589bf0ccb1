"""Conditions on one bound object: type, grounding, properties and property comparisons."""

from __future__ import annotations

import pytest

from motiontree.world.condition_spec import condition_from_spec
from motiontree.world.conditions import HasProperty, IsGrounded, IsType, ParamRef, PropertyCompare

from .helpers import ctx_for


def test_is_type_follows_ontology() -> None:
    ctx = ctx_for()
    assert IsType("piston", "Workpiece").evaluate(ctx)
    assert IsType("piston", "Piston").evaluate(ctx)
    assert not IsType("piston", "Fixture").evaluate(ctx)
    assert not IsType("unbound", "Thing").evaluate(ctx)


def test_is_grounded_and_has_property() -> None:
    ctx = ctx_for()
    assert IsGrounded("piston").evaluate(ctx)
    assert not IsGrounded("unbound").evaluate(ctx)
    assert HasProperty("src", "WrenchNorm").evaluate(ctx)
    assert not HasProperty("src", "Colour").evaluate(ctx)


@pytest.mark.parametrize(
    "cond",
    [
        IsType("piston", "Workpiece"),
        IsGrounded("piston"),
        HasProperty("src", "WrenchNorm"),
        PropertyCompare("src", "WrenchNorm", ">", ParamRef("force_max")),
    ],
)
def test_object_conditions_round_trip_through_their_spec(cond: object) -> None:
    assert condition_from_spec(cond.to_spec()) == cond  # type: ignore[attr-defined]


def test_object_conditions_read_their_param_and_threshold() -> None:
    assert IsType("a", "T").param_names() == {"a"}
    assert HasProperty("a", "K").param_names() == {"a"}
    assert PropertyCompare("a", "K", "<", 1).param_names() == {"a"}
    assert PropertyCompare("a", "K", "<", ParamRef("lim")).param_names() == {"a", "lim"}
    assert PropertyCompare("a", "K", "<", ParamRef("lim")).to_spec() == {
        "property": ["a", "K", "<", "$lim"]
    }

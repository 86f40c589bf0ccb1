"""Building a node's pre / post / hold conditions and checking the params they name."""

from __future__ import annotations

from motiontree.tree import ParamSpec, Registry
from motiontree.tree.builder import Builder
from motiontree.world import conditions
from motiontree.world.conditions import IsGrounded, PropertyCompare

SPECS = {"src": ParamSpec("src", "object", default="ft_sensor")}


def _builder() -> Builder:
    return Builder("f.yaml", Registry(), None, conditions)


def test_conditions_of_every_source_are_collected_per_field() -> None:
    b = _builder()
    d = {"pre": {"is_grounded": "src"}}
    spec = {"pre": {"property": ["src", "WrenchNorm", ">", 10]}, "hold": None}
    out = b._conds([d, spec], SPECS, {}, "p", frozenset())
    assert b.errors == []
    assert out == {
        "pre": [IsGrounded("src"), PropertyCompare("src", "WrenchNorm", ">", 10)],
        "post": [],
        "hold": [],
    }


def test_blackboard_keys_in_scope_are_visible_to_conditions() -> None:
    b = _builder()
    b.key_specs["limit"] = ParamSpec("limit", "float", default=1.0)
    spec = {"post": {"property": ["src", "WrenchNorm", "<", "$limit"]}}
    assert b._conds([spec], SPECS, {}, "p", frozenset({"limit"}))["post"]
    assert b.errors == []
    b._conds([spec], SPECS, {}, "p", frozenset())
    [e] = b.errors
    assert e.field == "post" and e.reason.startswith("condition names unknown param(s) ['limit']")


def test_a_bad_spec_is_reported_with_the_path_inside_it() -> None:
    b = _builder()
    out = b._conds([{"pre": {"not": {"frobnicate": 1}}}], SPECS, {}, "p", frozenset())
    assert out["pre"] == []
    [e] = b.errors
    assert e.node_path == "p" and e.field.startswith("pre.")

"""Binding a node's params at its call site: values, remaps, required params, key types."""

from __future__ import annotations

from motiontree.tree import ParamSpec, Registry
from motiontree.tree.builder import Builder
from motiontree.world import conditions

SPECS = {"n": ParamSpec("n", "int", default=0), "req": ParamSpec("req", "float", required=True)}


def _builder() -> Builder:
    return Builder("f.yaml", Registry(), None, conditions)


def test_values_are_type_checked_against_the_declarations() -> None:
    b = _builder()
    assert b._values(SPECS, None, "p", 1, "params") == {}
    assert b._values(SPECS, {"n": 3, "req": "x", "zz": 1}, "p", 1, "params") == {"n": 3}
    assert [e.field for e in b.errors] == ["params.req", "params.zz"]
    assert b.errors[0].reason == "expected float, got str 'x'"
    assert b._values(SPECS, [1], "p", 2, "params") == {} and b.errors[-1].line == 2


def test_remap_maps_declared_params_onto_non_empty_keys() -> None:
    b = _builder()
    got = b._remap(SPECS, {"remap": {"n": "count", "req": "", "zz": "k"}}, "p")
    assert got == {"n": "count"}
    assert [e.field for e in b.errors] == ["remap.req", "remap.zz"]
    assert b._remap(SPECS, {}, "p") == {}
    assert b._remap(SPECS, {"remap": ["n"]}, "p") == {} and b.errors[-1].field == "remap"


def test_required_params_and_one_type_per_blackboard_key() -> None:
    b = _builder()
    b._finish_params(SPECS, {}, {}, "a", 1, frozenset())
    [missing] = b.errors
    assert missing.field == "params.req" and "missing required param 'req'" in missing.reason
    assert b.key_types == {"n": ("int", "a"), "req": ("float", "a")}
    b._finish_params({"n": ParamSpec("n", "str")}, {}, {}, "b", 2, frozenset())
    assert b.errors[-1].reason == "blackboard key 'n' is int at a but str here"
    b._finish_params(SPECS, {"req": 1.0}, {"n": "m"}, "c", 3, frozenset({"req"}))
    assert len(b.errors) == 2 and b.key_types["m"] == ("int", "c")

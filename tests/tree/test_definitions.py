"""Skill definitions and param declarations, as the builder collects them."""

from __future__ import annotations

from motiontree.tree import Registry
from motiontree.tree.builder import Builder
from motiontree.world import conditions

from .helpers import Counter


def _builder() -> Builder:
    lib = Registry()
    lib.register(Counter)
    return Builder("f.yaml", lib, None, conditions)


def test_definitions_are_collected_by_name_and_type() -> None:
    b = _builder()
    b._collect_def("A", {"type": "Move", "processor": "Sequence", "params": {"x": "int"}}, 1)
    b._collect_def("B", {"type": "Move", "primitive": "Counter"}, 2)
    assert b.by_type == {"Move": ["A", "B"]} and set(b.defs) == {"A", "B"}
    assert [s.name for s in b.def_specs["A"]] == ["x"] and "B" not in b.def_specs
    assert b.errors == []


def test_malformed_definitions_are_reported() -> None:
    b = _builder()
    b._collect_def("A", ["not", "a", "mapping"], 4)
    b._collect_def("B", {"primitive": "Counter", "children": []}, 5)
    b._collect_def("C", {"params": {}}, 6)
    assert [(e.node_path, e.line, e.field) for e in b.errors] == [
        ("skills/A", 4, ""),
        ("skills/B", 5, "children"),
        ("skills/C", 6, ""),
    ]
    assert [e.reason for e in b.errors] == [
        "a skill definition is a mapping",
        "a primitive has no processor or children",
        "a skill definition needs 'primitive' or 'processor'",
    ]


def test_param_declarations() -> None:
    b = _builder()
    decls = {
        "a": "float",
        "b": {"type": "int", "default": 2, "required": True, "description": "two"},
        "c": 3,
        "d": {"type": "int", "colour": "red"},
        "e": {"type": "no-such-type"},
    }
    specs = b._param_decls(decls, "skills/S", 1)
    assert [s.name for s in specs] == ["a", "b", "d"]
    assert specs[1].default == 2 and specs[1].required and specs[1].description == "two"
    assert [e.field for e in b.errors] == ["params.c", "params.d", "params.e"]
    assert "unknown keys ['colour']" in b.errors[1].reason
    assert b._param_decls(["x"], "p", 9) == [] and b.errors[-1].field == "params"

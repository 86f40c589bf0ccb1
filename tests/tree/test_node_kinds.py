"""Node construction per kind: primitive leaves, compound skills, decorators."""

from __future__ import annotations

from typing import Any

from motiontree.tree import Registry, Skill
from motiontree.tree.builder import Builder
from motiontree.tree.decorators import Retry
from motiontree.world import conditions

from .helpers import Counter


def _build(doc: dict[str, Any]) -> tuple[Builder, Any]:
    lib = Registry()
    lib.register(Counter)
    b = Builder("f.yaml", lib, None, conditions)
    return b, b.build(doc)


def test_primitive_from_a_definition_merges_definition_and_call_site_params() -> None:
    doc = {
        "skills": {"C": {"primitive": "Counter", "params": {"n": 1}}},
        "tree": {"skill": "C", "name": "c", "params": {"n": 5}},
    }
    b, root = _build(doc)
    assert b.errors == [] and root.name == "c" and root.skill_type == "C"
    _, root = _build({"skills": {"C": {"primitive": "Counter", "params": {"n": 1}}}, "tree": "C"})
    assert root.name == "C"


def test_unknown_primitive_and_processor() -> None:
    b, root = _build({"skills": {"C": {"primitive": "Nope"}}, "tree": "C"})
    assert root is None and b.errors[0].field == "primitive"
    assert b.errors[0].reason.startswith("unknown primitive 'Nope'; registered:")
    b, _ = _build({"tree": {"processor": "Retry", "children": ["Counter"]}})
    [e] = b.errors
    assert e.field == "processor" and e.reason.endswith("(decorators use 'decorator:')")
    b, _ = _build({"tree": {"processor": ["Sequence"], "children": ["Counter"]}})
    assert b.errors[0].reason.startswith("unknown processor \"['Sequence']\"")


def test_compound_children() -> None:
    b, root = _build({"tree": {"processor": "Sequence", "name": "s", "children": ["Counter"]}})
    assert b.errors == [] and isinstance(root, Skill) and root.name == "s"
    b, _ = _build({"tree": {"processor": "Sequence", "children": []}})
    assert b.errors[0].reason == "Sequence needs at least one child"
    b, _ = _build({"tree": {"processor": "Sequence", "children": "Counter"}})
    assert b.errors[0].reason == "children must be a list"


def test_decorator_arguments_and_single_child() -> None:
    b, root = _build({"tree": {"decorator": "Retry", "attempts": 3, "child": "Counter"}})
    assert b.errors == [] and isinstance(root.processor, Retry)
    b, _ = _build({"tree": {"decorator": "Retry", "attempts": 2.5, "child": "Counter"}})
    assert [(e.field, e.reason) for e in b.errors] == [
        ("attempts", "Retry needs attempts (int), got 2.5")
    ]
    b, _ = _build({"tree": {"decorator": "Retry", "attempts": 1, "children": []}})
    assert b.errors[0].reason == "decorator Retry needs exactly one child, got 0"
    b, _ = _build({"tree": {"decorator": "Nope", "child": "Counter"}})
    assert b.errors[0].field == "decorator"

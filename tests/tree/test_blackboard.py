"""The blackboard: typed entries, one instance per tree execution (§III-C)."""

from __future__ import annotations

import pytest

from motiontree.tree import Blackboard, BlackboardKeyError, BlackboardTypeError, Tree

from .helpers import Counter


def test_declare_and_typed_set() -> None:
    bb = Blackboard()
    bb.declare("force_threshold_n", "float", 10.0)
    assert bb["force_threshold_n"] == 10.0
    bb["force_threshold_n"] = 12
    with pytest.raises(BlackboardTypeError, match="expected float"):
        bb["force_threshold_n"] = "high"


def test_unknown_key_is_a_typed_error() -> None:
    bb = Blackboard()
    with pytest.raises(BlackboardKeyError, match="never declared"):
        bb["nope"]
    with pytest.raises(BlackboardKeyError):
        bb.set("nope", 1)


def test_redeclare_with_other_type_is_an_error() -> None:
    bb = Blackboard()
    bb.declare("k", "int", 1)
    bb.declare("k", "int", 5)  # same type: value kept
    assert bb["k"] == 1
    with pytest.raises(BlackboardTypeError):
        bb.declare("k", "str")


def test_narrowing_an_any_key_checks_the_value_already_stored() -> None:
    bb = Blackboard()
    bb.declare("k", "any", "high")
    with pytest.raises(BlackboardTypeError, match="expected float") as err:
        bb.declare("k", "float", 1.0)
    assert err.value.key == "k" and err.value.value == "high"
    assert bb.types["k"] == "any" and bb["k"] == "high"  # the refused declare changed nothing
    bb.declare("k", "str")  # a type the stored value fits: narrowed, value kept
    assert bb.types["k"] == "str" and bb["k"] == "high"
    with pytest.raises(BlackboardTypeError):
        bb["k"] = 1.0


def test_each_tree_has_its_own_blackboard() -> None:
    a, b = Tree(Counter("c")), Tree(Counter("c"))
    a.tick(0.0)
    a.tick(0.1)
    b.tick(0.0)
    assert (a.blackboard["n"], b.blackboard["n"]) == (2, 1)
    assert a.blackboard is not b.blackboard


def test_snapshot_is_a_copy() -> None:
    bb = Blackboard()
    bb.declare("x", "int", 1)
    snap = bb.snapshot()
    bb["x"] = 2
    assert snap == {"x": 1} and len(bb) == 1 and list(bb) == ["x"] and "x" in bb


def test_mutable_defaults_are_not_shared_between_trees() -> None:
    from motiontree.tree import ParamSpec, Primitive, Status, TickContext

    class Append(Primitive):
        params = (ParamSpec("items", "list", default=[]),)

        def on_tick(self, ctx: TickContext) -> Status:
            self["items"].append(1)
            return Status.RUNNING

    a, b = Tree(Append()), Tree(Append())
    a.tick(0.0)
    assert (a.blackboard["items"], b.blackboard["items"], Append.params[0].default) == ([1], [], [])


def test_a_checker_taken_while_a_key_is_any_follows_a_later_narrowing() -> None:
    # a node bound first (key still `any`) must not keep pushing unchecked values once
    # another node declares the key float
    bb = Blackboard()
    bb.declare("k", "any", None)
    early = bb.checker("k")
    bb.declare("k", "float", None)
    assert early(1.5) and not early("x")

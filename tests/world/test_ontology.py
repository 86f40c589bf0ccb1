"""Ontology: reflexive, transitive subclass checks from a closure cached per class."""

from __future__ import annotations

import contextlib
import tracemalloc

import pytest
from hypothesis import given
from hypothesis import strategies as st

from motiontree.world.errors import OntologyError
from motiontree.world.ontology import Ontology, ontology_from_edges
from tests.world.piston_scene import piston_ontology


def test_piston_ontology_hierarchy() -> None:
    o = piston_ontology()
    assert o.is_subclass("Piston", "Workpiece")
    assert o.is_subclass("Piston", "Object")
    assert o.is_subclass("Piston", "Thing")
    assert o.is_subclass("Cylinder", "Location")
    assert o.is_subclass("MotorBlock", "Fixture")
    assert not o.is_subclass("Piston", "Fixture")
    assert not o.is_subclass("Workpiece", "Piston")
    assert set(o.classes()) >= {"Robot", "Gripper", "Sensor", "ConnectingRod"}


def test_reflexive_and_unknown_names_are_total() -> None:
    o = piston_ontology()
    assert o.is_subclass("Piston", "Piston")
    assert o.is_subclass("Nope", "Nope")
    assert not o.is_subclass("Nope", "Thing")


def test_multiple_parents_and_closure_refresh() -> None:
    o = Ontology()
    o.add_class("A")
    o.add_class("B")
    o.add_class("C", "A")
    assert not o.is_subclass("C", "B")
    o.add_class("C", "B")  # second parent
    assert o.is_subclass("C", "B") and o.is_subclass("C", "A")
    assert o.parents("C") == {"A", "B"}


def test_errors_name_the_class() -> None:
    o = Ontology()
    with pytest.raises(OntologyError, match=r"'X'.*unknown parent"):
        o.add_class("X", "Missing")
    o.add_class("A")
    o.add_class("B", "A")
    with pytest.raises(OntologyError, match="cycle"):
        o.add_class("A", "B")
    with pytest.raises(OntologyError, match="unknown class"):
        o.ancestors("Missing")
    with pytest.raises(OntologyError, match="never declared"):
        ontology_from_edges([("A", "B")])


def test_a_cycle_among_edges_is_reported_as_a_cycle() -> None:
    # every parent is declared, so "never declared" would send the user looking for a typo
    with pytest.raises(OntologyError, match="cycle"):
        ontology_from_edges([("A", "B"), ("B", "A")])
    with pytest.raises(OntologyError, match="cycle"):
        ontology_from_edges([("Object", "Thing"), ("A", "Object"), ("B", "C"), ("C", "B")])
    with pytest.raises(OntologyError, match="never declared"):  # a dangling parent still is
        ontology_from_edges([("A", "B"), ("B", "A"), ("D", "Missing")])


names = st.sampled_from([f"C{i}" for i in range(8)])


@given(st.lists(st.tuples(names, names), max_size=20))
def test_closure_equals_reachability(pairs: list[tuple[str, str]]) -> None:
    o = Ontology()
    for n in sorted({n for p in pairs for n in p}):
        o.add_class(n)
    for child, parent in pairs:
        # a pair that would close a cycle is rejected and leaves the ontology unchanged
        with contextlib.suppress(OntologyError):
            o.add_class(child, parent)
    for a in o.classes():
        # naive reachability over direct parents
        seen, stack = {a}, [a]
        while stack:
            for p in o.parents(stack.pop()):
                if p not in seen:
                    seen.add(p)
                    stack.append(p)
        for b in o.classes():
            assert o.is_subclass(a, b) == (b in seen)


def test_the_root_takes_no_parent_from_edges_either() -> None:
    # Thing above Gripper above Thing would make every class a Gripper
    with pytest.raises(OntologyError, match="root class cannot be a subclass") as info:
        ontology_from_edges([("Gripper", "Thing"), ("Thing", "Gripper")])
    assert info.value.class_name == "Thing"
    assert ontology_from_edges([("Thing", None), ("A", None)]).classes() == ["A", "Thing"]


@given(st.permutations([(f"C{i}", f"C{i - 1}" if i else None) for i in range(40)]))
def test_edges_in_any_order_give_the_same_ontology(edges: list[tuple[str, str | None]]) -> None:
    chain = ontology_from_edges(sorted(edges, key=lambda e: int(e[0][1:])))
    assert ontology_from_edges(edges) == chain


def test_a_10000_class_chain_answers_without_the_whole_closure() -> None:
    # the closure is built per queried class: one query on a 10,000-class chain holds
    # 10,001 names, where the whole closure would hold 50 million (~2 GB)
    depth = 10_000
    onto = ontology_from_edges([(f"C{i}", f"C{i - 1}" if i else None) for i in range(depth)])
    tracemalloc.start()
    try:
        assert onto.is_subclass(f"C{depth - 1}", "C0")
        peak_mb = tracemalloc.get_traced_memory()[1] / 1e6
    finally:
        tracemalloc.stop()
    assert peak_mb < 10.0
    assert not onto.is_subclass("C0", f"C{depth - 1}")
    assert len(onto.ancestors(f"C{depth - 1}")) == depth + 1  # itself, the chain, Thing

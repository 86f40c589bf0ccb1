"""Grounding conditions into literals: bindings, thresholds, normal forms."""

from __future__ import annotations

from motiontree.analysis.constraints import consistent
from motiontree.analysis.literals import (
    MAX_DNF_TERMS,
    Allen,
    Atom,
    Cmp,
    Grounder,
    NotAll,
    negate_dnf,
)
from motiontree.world.allen import AllenRelation
from motiontree.world.conditions import (
    All,
    AllenCondition,
    AnyOf,
    DistanceCompare,
    Not,
    ParamRef,
    PropertyCompare,
)

from .prims import FlagCond, Motion

STATIC = {"src": "ft_sensor", "thr": 10.0, "piston": "piston", "target": "target"}


def node() -> Motion:
    n = Motion("M", params={"fields": {"k_1": 1.0}})
    n.path = "T/M"
    return n


def g(pushed: frozenset[str] = frozenset()) -> Grounder:
    return Grounder(STATIC, pushed)


def test_property_with_threshold_param_becomes_a_comparison_on_the_bound_object() -> None:
    (conj,) = g().ground(PropertyCompare("src", "WrenchNorm", ">", ParamRef("thr")), node())
    assert conj == {Cmp(("prop", ("label", "ft_sensor"), "WrenchNorm"), ">", 10.0)}


def test_pushed_keys_are_unknown_and_node_local() -> None:
    (conj,) = g(frozenset({"src"})).ground(PropertyCompare("src", "F", ">", 1.0), node())
    (lit,) = conj
    assert isinstance(lit, Cmp) and lit.var[1] == ("?", "T/M", "src")
    # an unknown threshold makes the comparison opaque
    (conj,) = g(frozenset({"thr"})).ground(
        PropertyCompare("src", "F", ">", ParamRef("thr")), node()
    )
    assert isinstance(next(iter(conj)), Atom)


def test_absolute_distance_is_written_on_the_signed_distance() -> None:
    near = g().ground(DistanceCompare("piston", "target", "z", "<", 0.04, absolute=True), node())
    far = g().ground(DistanceCompare("piston", "target", "z", ">", 0.08, absolute=True), node())
    assert len(near) == 1 and len(far) == 2  # |d| > v is two cases
    assert not any(consistent(near[0] | f) for f in far)
    # the reversed pair is the negated distance
    rev = g().ground(DistanceCompare("target", "piston", "z", ">", 0.05), node())
    signed = g().ground(DistanceCompare("piston", "target", "z", "<", -0.05), node())
    assert signed[0] == rev[0]


def test_allen_is_normalised_with_the_inverse_relation() -> None:
    a = g().ground(AllenCondition("piston", AllenRelation.DURING, "x", "target"), node())
    b = g().ground(AllenCondition("target", AllenRelation.CONTAINS, "x", "piston"), node())
    assert a == b
    (lit,) = a[0]
    assert isinstance(lit, Allen)


def test_not_all_any_normal_forms() -> None:
    p, q = FlagCond("p"), FlagCond("q")
    assert len(g().ground(AnyOf((p, q)), node())) == 2
    assert len(g().ground(All((p, q)), node())) == 1
    (neg,) = g().ground(Not(All((p, q))), node())
    (lit,) = neg
    assert isinstance(lit, NotAll)
    (neg_any,) = g().ground(Not(AnyOf((p, q))), node())
    assert {str(x) for x in neg_any} == {"not flag(p)", "not flag(q)"}
    assert negate_dnf([frozenset()]) == []  # not True = no model
    assert g().ground(Not(Not(p)), node()) == g().ground(p, node())


def test_huge_normal_forms_fall_back_to_one_opaque_atom() -> None:
    big = All(tuple(AnyOf((FlagCond(f"a{i}"), FlagCond(f"b{i}"))) for i in range(10)))
    assert MAX_DNF_TERMS < 2**10
    (conj,) = g().ground(big, node())
    assert isinstance(next(iter(conj)), Atom)


def test_allen_with_zero_tolerance_is_not_merged_with_the_default_tolerance() -> None:
    # a = [0, 1], b = [1 - 5e-10, 2]: "a overlaps b" at tolerance 0 and "a meets b" at the
    # default 1e-9 both hold, so the pair of conditions must not be refuted
    from motiontree.world.allen import allen_relation

    assert allen_relation(0.0, 1.0, 1.0 - 5e-10, 2.0, 0.0) is AllenRelation.OVERLAPS
    assert allen_relation(0.0, 1.0, 1.0 - 5e-10, 2.0) is AllenRelation.MEETS
    exact = g().ground(
        AllenCondition("piston", AllenRelation.OVERLAPS, "x", "target", tolerance_m=0.0), node()
    )
    default = g().ground(AllenCondition("piston", AllenRelation.MEETS, "x", "target"), node())
    assert consistent(exact[0] | default[0])

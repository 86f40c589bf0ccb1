"""The satisfiability check: exact cases, and never refuting a satisfiable conjunction."""

from __future__ import annotations

import itertools
from typing import Any

from hypothesis import given, settings
from hypothesis import strategies as st

from motiontree.analysis.constraints import consistent, join
from motiontree.analysis.literals import OPS_EVAL, Allen, Atom, Cmp, NotAll
from motiontree.world.allen import AllenRelation

X = ("prop", ("label", "src"), "force")
Y = ("prop", ("label", "src"), "torque")
PAIR = (("label", "a"), ("label", "b"), "x", 1e-9)


def test_disjoint_intervals_contradict() -> None:
    assert not consistent(frozenset({Cmp(X, "<", 4.0), Cmp(X, ">", 8.0)}))
    assert consistent(frozenset({Cmp(X, ">", 4.0), Cmp(X, "<", 8.0)}))
    assert not consistent(frozenset({Cmp(X, ">=", 4.0), Cmp(X, "<", 4.0)}))
    assert consistent(frozenset({Cmp(X, ">=", 4.0), Cmp(X, "<=", 4.0)}))
    assert not consistent(frozenset({Cmp(X, "==", 4.0), Cmp(X, "!=", 4.0)}))
    assert consistent(frozenset({Cmp(X, "<", 4.0), Cmp(Y, ">", 8.0)}))  # other variable


def test_negations_also_hold_when_the_object_is_unbound() -> None:
    # not (x > 10) and not (x <= 10): both true when src is unbound or has no force
    assert consistent(frozenset({Cmp(X, ">", 10.0, neg=True), Cmp(X, "<=", 10.0, neg=True)}))
    # ... but not once some positive literal says the property exists
    assert not consistent(
        frozenset({Cmp(X, ">", 10.0, neg=True), Cmp(X, "<=", 10.0, neg=True), Cmp(X, ">", -1e9)})
    )


def test_exactly_one_allen_relation_holds() -> None:
    during, before = AllenRelation.DURING, AllenRelation.BEFORE
    assert not consistent(frozenset({Allen(PAIR, during), Allen(PAIR, before)}))
    assert not consistent(frozenset({Allen(PAIR, during), Allen(PAIR, during, neg=True)}))
    assert consistent(frozenset({Allen(PAIR, during, neg=True), Allen(PAIR, before, neg=True)}))
    every_neg = frozenset(Allen(PAIR, r, neg=True) for r in AllenRelation if r is not during)
    assert consistent(every_neg | {Allen(PAIR, during)})


def test_opaque_atoms_contradict_only_their_negation() -> None:
    a, b = Atom("a", "a"), Atom("b", "b")
    assert consistent(frozenset({a, b}))
    assert not consistent(frozenset({a, Atom("a", "a", neg=True)}))


def test_not_all_is_refuted_when_all_parts_follow() -> None:
    shake = NotAll(frozenset({Cmp(X, ">", 10.0), Cmp(Y, "<", 0.04)}))
    assert consistent(frozenset({shake, Cmp(X, ">", 10.0)}))
    assert not consistent(frozenset({shake, Cmp(X, ">", 20.0), Cmp(Y, "<", 0.01)}))


def test_join_prunes_and_reuses() -> None:
    a = frozenset({Cmp(X, "<", 4.0)})
    assert join(a, frozenset()) is a
    assert join(a, frozenset({Cmp(X, ">", 8.0)})) is None
    assert join(a, frozenset({Cmp(X, ">", 1.0)})) == a | {Cmp(X, ">", 1.0)}


VALUES = (-1.0, 0.0, 1.0, 2.0)
lits = st.builds(
    Cmp,
    st.sampled_from([X, Y]),
    st.sampled_from(sorted(OPS_EVAL)),
    st.sampled_from(VALUES),
    st.booleans(),
)


def _holds(lit: Cmp, env: dict[Any, float | None]) -> bool:
    v = env[lit.var]
    positive = v is not None and OPS_EVAL[lit.op](v, lit.value)
    return positive != lit.neg


@settings(max_examples=300, deadline=None)
@given(st.lists(lits, min_size=1, max_size=5))
def test_a_satisfiable_conjunction_is_never_refuted(conj: list[Cmp]) -> None:
    """Soundness of pruning: brute force over a grid that contains a witness whenever the
    conjunction (over these constants) is satisfiable, plus 'unbound'."""
    grid = [None, -1.5, -1.0, -0.5, 0.0, 0.5, 1.0, 1.5, 2.0, 2.5]
    sat = any(
        all(_holds(lit, {X: x, Y: y}) for lit in conj) for x, y in itertools.product(grid, grid)
    )
    if sat:
        assert consistent(frozenset(conj))
    else:
        assert not consistent(frozenset(conj))  # on one variable at a time it is exact

"""Is a conjunction of literals satisfiable? Interval reasoning, Allen exclusivity, atoms.

The check is *sound for pruning*: it answers ``False`` only when no world can satisfy the
conjunction. It may answer ``True`` for an unsatisfiable one (it over-approximates): numeric
variables are reasoned about one at a time (no arithmetic between variables, no link between
distances and Allen relations or between different axes), and a :class:`NotAll` is refuted
only when every one of its parts follows from the other literals.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import Any

from motiontree.analysis.literals import FLIP, Allen, Atom, Cmp, Conj, Lit, NotAll
from motiontree.world.allen import AllenRelation

_CACHE: dict[Conj, bool] = {}
_CACHE_SIZE = 1 << 16
N_RELATIONS = len(AllenRelation)


class _Var:
    """Bounds of one variable: ``lo``/``hi`` with strictness, excluded and required values."""

    __slots__ = ("defined", "eq", "hi", "hi_strict", "lo", "lo_strict", "ne", "other")

    def __init__(self) -> None:
        self.defined = False
        self.lo, self.lo_strict = -math.inf, False
        self.hi, self.hi_strict = math.inf, False
        self.ne: set[float] = set()
        self.eq: set[Any] = set()  # non-numeric required values
        self.other: set[Any] = set()  # non-numeric excluded values

    def add(self, op: str, v: Any) -> None:
        if not _num(v):
            (self.eq if op == "==" else self.other).add(v)
            return
        v = float(v)
        if op in (">", ">="):
            strict = op == ">"
            if v > self.lo or (v == self.lo and strict):
                self.lo, self.lo_strict = v, strict
        elif op in ("<", "<="):
            strict = op == "<"
            if v < self.hi or (v == self.hi and strict):
                self.hi, self.hi_strict = v, strict
        elif op == "==":
            self.add(">=", v)
            self.add("<=", v)
        else:
            self.ne.add(v)

    def empty(self) -> bool:
        if len(self.eq) > 1 or self.eq & self.other:
            return True
        if self.lo > self.hi:
            return True
        if self.lo == self.hi:
            return self.lo_strict or self.hi_strict or self.lo in self.ne
        return False

    def within(self, op: str, v: Any) -> bool:
        """Every value the variable may take satisfies ``op v``."""
        if self.empty():
            return True
        if not _num(v):
            if op == "==":
                return self.eq == {v}
            return v in self.other or (bool(self.eq) and v not in self.eq)
        v = float(v)
        if op == ">":
            return self.lo > v or (self.lo == v and self.lo_strict)
        if op == ">=":
            return self.lo >= v
        if op == "<":
            return self.hi < v or (self.hi == v and self.hi_strict)
        if op == "<=":
            return self.hi <= v
        if op == "==":
            return self.lo == self.hi == v
        return (
            v < self.lo
            or (v == self.lo and self.lo_strict)
            or v > self.hi
            or (v == self.hi and self.hi_strict)
            or v in self.ne
        )


def _num(v: Any) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool)


class Store:
    """The atomic literals of a conjunction, indexed for consistency and entailment."""

    __slots__ = ("allen_neg", "allen_pos", "atoms", "bad", "notalls", "vars")

    def __init__(self, lits: Iterable[Lit]) -> None:
        self.vars: dict[tuple[Any, ...], _Var] = {}
        self.allen_pos: dict[tuple[Any, ...], set[AllenRelation]] = {}
        self.allen_neg: dict[tuple[Any, ...], set[AllenRelation]] = {}
        self.atoms: dict[Any, set[bool]] = {}
        self.notalls: list[NotAll] = []
        self.bad = False
        for lit in lits:
            if isinstance(lit, Cmp):
                var = self.vars.get(lit.var)
                if var is None:
                    var = self.vars[lit.var] = _Var()
                if lit.neg:
                    # not (x op v): x flipped-op v, or x undefined (unbound / no property)
                    var.add(FLIP[lit.op], lit.value)
                else:
                    var.defined = True
                    var.add(lit.op, lit.value)
            elif isinstance(lit, Allen):
                side = self.allen_neg if lit.neg else self.allen_pos
                side.setdefault(lit.key, set()).add(lit.rel)
            elif isinstance(lit, Atom):
                self.atoms.setdefault(lit.key, set()).add(lit.neg)
            else:
                self.notalls.append(lit)

    def atoms_consistent(self) -> bool:
        for var in self.vars.values():
            if var.defined and var.empty():
                return False
        for key, rels in self.allen_pos.items():
            # exactly one Allen relation holds between two placed intervals
            if len(rels) > 1:
                return False
            negs = self.allen_neg.get(key, set())
            if rels & negs or len(negs) >= N_RELATIONS:
                return False
        return all(len(pols) == 1 for pols in self.atoms.values())

    def entails(self, lit: Lit) -> bool:
        """``lit`` holds in every world satisfying the atomic literals (incomplete)."""
        if isinstance(lit, Cmp):
            var = self.vars.get(lit.var)
            if var is None:
                return False
            if lit.neg:
                return var.within(FLIP[lit.op], lit.value)
            return var.defined and var.within(lit.op, lit.value)
        if isinstance(lit, Allen):
            pos = self.allen_pos.get(lit.key, set())
            if lit.neg:
                return bool(pos - {lit.rel}) or lit.rel in self.allen_neg.get(lit.key, set())
            return lit.rel in pos
        if isinstance(lit, Atom):
            return lit.neg in self.atoms.get(lit.key, set())
        return lit in self.notalls

    def consistent(self) -> bool:
        if not self.atoms_consistent():
            return False
        # a NotAll is refuted when every one of its parts follows from the rest
        return not any(all(self.entails(p) for p in na.parts) for na in self.notalls)


def consistent(conj: Conj) -> bool:
    """False only when no world satisfies every literal of ``conj``."""
    hit = _CACHE.get(conj)
    if hit is None:
        hit = Store(conj).consistent()
        if len(_CACHE) >= _CACHE_SIZE:
            _CACHE.clear()
        _CACHE[conj] = hit
    return hit


def join(a: Conj, b: Conj) -> Conj | None:
    """``a and b`` when satisfiable, else ``None``."""
    if not a or a is b:
        return b
    if not b or b <= a:
        return a
    if a <= b:
        return b
    u = a | b
    return u if consistent(u) else None

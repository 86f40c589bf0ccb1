"""Conditions grounded into literals the interval reasoner understands.

A condition of a node is *grounded* against the node's static bindings: an object param
becomes the label (or id) it is statically bound to, a ``$name`` threshold its static
value. Then it is rewritten into disjunctive normal form (a list of conjunctions of
literals):

* ``Cmp``   — ``var op value`` on a numeric or equality variable (a property of an object,
  the signed distance of two objects along an axis);
* ``Allen`` — "a RELATION b on axis" (exactly one of the 13 holds when both are placed);
* ``Atom``  — any other condition, kept opaque (only ``c`` and ``not c`` contradict);
* ``NotAll``— "at least one of these literals is false" (the negation of a conjunction,
  kept unsplit so negated pre-conditions do not multiply the cases).

Every literal with ``neg=True`` is the negation of the positive one; it also holds when the
object is unbound or the property missing, exactly like the world package's conditions
(``docs/world.md``: a condition about an unbound param is false).
"""

from __future__ import annotations

import operator
from collections.abc import Hashable, Iterable, Mapping
from dataclasses import dataclass
from itertools import product
from typing import Any, Union

from motiontree.analysis.protocol import written_params_of
from motiontree.tree import Tree
from motiontree.world.allen import ALLEN_TOLERANCE_M, AllenRelation
from motiontree.world.conditions import (
    All,
    AllenCondition,
    AnyOf,
    DistanceCompare,
    Not,
    ParamRef,
    PropertyCompare,
)

#: more conjunctions than this in one condition's normal form -> keep it as one opaque atom
MAX_DNF_TERMS = 256

#: the comparison each operator name means (for tests and explanations)
OPS_EVAL = {
    ">": operator.gt,
    "<": operator.lt,
    ">=": operator.ge,
    "<=": operator.le,
    "==": operator.eq,
    "!=": operator.ne,
}
FLIP = {">": "<=", "<=": ">", "<": ">=", ">=": "<", "==": "!=", "!=": "=="}
MIRROR = {">": "<", "<": ">", ">=": "<=", "<=": ">=", "==": "==", "!=": "!="}


@dataclass(frozen=True, slots=True)
class Cmp:
    """``var op value``; ``var`` is ``("prop", obj, key)`` or ``("dist", a, b, axis)``."""

    var: tuple[Any, ...]
    op: str
    value: Any
    neg: bool = False

    def __str__(self) -> str:
        text = f"{_var_text(self.var)} {self.op} {self.value}"
        return f"not ({text})" if self.neg else text


@dataclass(frozen=True, slots=True)
class Allen:
    """``key = (a, b, axis, tolerance_m)`` with ``a <= b`` (the other order is the inverse)."""

    key: tuple[Any, ...]
    rel: AllenRelation
    neg: bool = False

    def __str__(self) -> str:
        a, b, axis, _ = self.key
        text = f"{_obj_text(a)} {self.rel.value} {_obj_text(b)} on {axis}"
        return f"not ({text})" if self.neg else text


@dataclass(frozen=True, slots=True)
class Atom:
    """An opaque condition (with its grounded bindings) or its negation."""

    key: Hashable
    text: str
    neg: bool = False

    def __str__(self) -> str:
        return f"not {self.text}" if self.neg else self.text


@dataclass(frozen=True, slots=True)
class NotAll:
    """At least one of ``parts`` is false."""

    parts: frozenset[Lit]

    def __str__(self) -> str:
        return "not (" + " and ".join(sorted(str(p) for p in self.parts)) + ")"


Lit = Union[Cmp, Allen, Atom, NotAll]  # noqa: UP007 - used at run time by dataclasses
Conj = frozenset[Lit]
Dnf = list[Conj]
TRUE: Dnf = [frozenset()]


def negate_lit(lit: Lit) -> Conj:
    """The negation of one literal, as a conjunction."""
    if isinstance(lit, NotAll):
        return lit.parts
    if isinstance(lit, Cmp):
        return frozenset({Cmp(lit.var, lit.op, lit.value, not lit.neg)})
    if isinstance(lit, Allen):
        return frozenset({Allen(lit.key, lit.rel, not lit.neg)})
    return frozenset({Atom(lit.key, lit.text, not lit.neg)})


def negate_dnf(dnf: Dnf) -> Dnf:
    """``not (D1 or D2 ...)`` = ``not D1 and not D2 ...`` — always one conjunction (or none
    when some ``Di`` is empty, i.e. the formula was true)."""
    out: set[Lit] = set()
    for conj in dnf:
        if not conj:
            return []
        if len(conj) == 1:
            out |= negate_lit(next(iter(conj)))
        else:
            out.add(NotAll(conj))
    return [frozenset(out)]


def and_dnf(parts: Iterable[Dnf]) -> Dnf | None:
    """Conjunction of DNFs; ``None`` when the product would exceed :data:`MAX_DNF_TERMS`."""
    acc: Dnf = TRUE
    for d in parts:
        if len(acc) * len(d) > MAX_DNF_TERMS:
            return None
        acc = [a | b for a, b in product(acc, d)]
    return acc


def _obj_text(ref: Any) -> str:
    kind, *rest = ref
    if kind == "label":
        return str(rest[0])
    if kind == "id":
        return f"#{rest[0]}"
    return f"{rest[1]}@{rest[0]}"  # unknown: param@node


def _var_text(var: tuple[Any, ...]) -> str:
    if var[0] == "prop":
        return f"{_obj_text(var[1])}[{var[2]}]"
    return f"({_obj_text(var[1])} - {_obj_text(var[2])}).{var[3]}"


class Grounder:
    """Grounds the conditions of one tree's nodes (see the module docstring).

    ``static_values`` maps a blackboard key to its initial value; ``pushed_keys`` are the
    keys some primitive may write while the tree runs: a binding or threshold read from such
    a key is unknown statically and becomes node-local (never pruned against others).
    """

    def __init__(self, static_values: Mapping[str, Any], pushed_keys: frozenset[str]) -> None:
        self.static_values = static_values
        self.pushed_keys = pushed_keys

    # ------------------------------------------------------------ bindings
    def _lookup(self, node: Any, param: str) -> tuple[bool, Any]:
        """(known, value) of ``param`` as the node's conditions see it."""
        if param in node.consts and node.pushes:
            return True, node.consts[param]  # a primitive's literal: private and fixed
        if param in node.specs:
            key = node.blackboard_key(param)
        else:  # read through the blackboard, under an enclosing compound's remap
            key = getattr(node, "_scope", {}).get(param, param)
        if key in self.pushed_keys:
            return False, None
        if param in node.consts:
            return True, node.consts[param]
        return key in self.static_values, self.static_values.get(key)

    def obj(self, node: Any, param: str) -> tuple[Any, ...]:
        known, v = self._lookup(node, param)
        if known and isinstance(v, str):
            return ("label", v)
        if known and isinstance(v, int) and not isinstance(v, bool):
            return ("id", v)
        if known and hasattr(v, "label"):
            return ("label", v.label)
        return ("?", node.path, param)

    def value(self, node: Any, v: Any) -> tuple[bool, Any]:
        if isinstance(v, ParamRef):
            return self._lookup(node, v.name)
        return True, v

    # ------------------------------------------------------------ grounding
    def ground(self, cond: Any, node: Any) -> Dnf:
        """The DNF of ``cond`` at ``node`` (positive polarity)."""
        if isinstance(cond, All):
            d = and_dnf(self.ground(c, node) for c in cond.children)
            return d if d is not None else self._opaque(cond, node)
        if isinstance(cond, AnyOf):
            out: Dnf = []
            for c in cond.children:
                out.extend(self.ground(c, node))
            return out if len(out) <= MAX_DNF_TERMS else self._opaque(cond, node)
        if isinstance(cond, Not):
            return negate_dnf(self.ground(cond.child, node))
        if isinstance(cond, PropertyCompare):
            known, v = self.value(node, cond.value)
            if known and _comparable(cond.op, v):
                var = ("prop", self.obj(node, cond.param), cond.key)
                return [frozenset({Cmp(var, cond.op, v)})]
        elif isinstance(cond, DistanceCompare):
            known, v = self.value(node, cond.value)
            if known and _is_number(v):
                return self._distance(cond, node, float(v))
        elif isinstance(cond, AllenCondition):
            a, b = self.obj(node, cond.a), self.obj(node, cond.b)
            rel = cond.relation
            if repr(b) < repr(a):
                a, b, rel = b, a, rel.inverse
            # 0 is a valid tolerance (exact endpoints), not "unset": keep it in the key
            tol = ALLEN_TOLERANCE_M if cond.tolerance_m is None else float(cond.tolerance_m)
            key = (a, b, cond.axis, tol)
            return [frozenset({Allen(key, rel)})]
        return self._opaque(cond, node)

    def ground_all(self, conds: Iterable[Any], node: Any) -> Dnf:
        """A list of conditions means "all of" (docs/tree-format.md)."""
        conds = tuple(conds)
        if not conds:
            return TRUE
        d = and_dnf(self.ground(c, node) for c in conds)
        return d if d is not None else self._opaque(All(conds), node)

    def _distance(self, cond: DistanceCompare, node: Any, v: float) -> Dnf:
        a, b = self.obj(node, cond.a), self.obj(node, cond.b)
        sign = 1.0
        if repr(b) < repr(a):
            a, b, sign = b, a, -1.0  # d(b, a) = -d(a, b)
        var = ("dist", a, b, cond.axis)
        if not cond.absolute:
            op = cond.op if sign > 0 else MIRROR[cond.op]
            return [frozenset({Cmp(var, op, sign * v)})]
        # |d| op v, written on the signed distance (exact, possibly two cases)
        op = cond.op

        def c(o: str, x: float) -> Cmp:
            return Cmp(var, o, x)

        if op == "<":
            return [frozenset({c(">", -v), c("<", v)})]
        if op == "<=":
            return [frozenset({c(">=", -v), c("<=", v)})]
        if op == ">":
            return [frozenset({c(">", v)}), frozenset({c("<", -v)})]
        if op == ">=":
            return [frozenset({c(">=", v)}), frozenset({c("<=", -v)})]
        if op == "==":
            return [frozenset({c("==", v)}), frozenset({c("==", -v)})]
        return [frozenset({c("!=", v), c("!=", -v)})]

    def _opaque(self, cond: Any, node: Any) -> Dnf:
        try:
            names = sorted(cond.param_names())
        except Exception:  # a foreign condition without param_names: node-local
            names = []
        bindings = tuple((n, self.obj(node, n)) for n in names)
        try:
            hash(cond)
            ident: Hashable = cond
        except TypeError:
            ident = ("id", id(cond), node.path)
        return [frozenset({Atom((ident, bindings), str(cond))})]


def _is_number(v: Any) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool)


def _comparable(op: str, v: Any) -> bool:
    if _is_number(v):
        return True
    return op in ("==", "!=") and isinstance(v, str | bool)


def grounder_of(tree: Tree) -> Grounder:
    """The :class:`Grounder` of ``tree``: static values of blackboard keys; keys a primitive
    may push, or that compound skills publish with different values, are unknown."""
    pushed: set[str] = set()
    published: dict[str, set[Any]] = {}
    for node in tree.nodes():
        writes = written_params_of(node) if node.pushes else frozenset()
        for param in node.specs:
            key = node.blackboard_key(param)
            if node.pushes and param not in node.consts:
                if param in writes:
                    pushed.add(key)
            elif not node.pushes and param in node.consts:
                published.setdefault(key, set()).add(_freeze(node.consts[param]))
    data = dict(tree.blackboard.data)
    for key, values in published.items():
        values.add(_freeze(data.get(key)))
        if len(values) == 1:
            data[key] = next(iter(values))
        else:
            pushed.add(key)
    return Grounder(data, frozenset(pushed))


def _freeze(v: Any) -> Any:
    try:
        hash(v)
        return v
    except TypeError:
        return repr(v)

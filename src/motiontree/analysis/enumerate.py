"""Abstract interpretation of one tick: every set of motion primitives that can be active
together, with the conditions that must hold in that tick.

For every node we compute its possible *outcomes* in one tick, each a tuple
``(status, active, conj, stale)``: the status it answers, the motion primitives it made
active (their execution function ran and answered RUNNING or SUCCESS), the conjunction of
literals the conditions evaluated in that tick require, and whether a skill with
pre-conditions kept running from an earlier tick (its pre-conditions were not checked now).

A node is *fresh* in a tick when it is not RUNNING at the start of it (so it is activated
and its pre-conditions are checked) and *continuing* when it is (hold conditions checked,
pre-conditions not; §III-B). A node that is not RUNNING has no RUNNING descendant (every
processor halts running children when it finishes), so a fresh node's children are fresh;
which children of a continuing node may be continuing follows each processor's memory.
Each processor states that itself: the :class:`Enumerator` is the
:class:`~motiontree.tree.processor.TickAnalysis` its ``fresh_outcomes`` /
``continuing_outcomes`` combine their children's outcomes with (docs/analysis.md). World
states of different ticks are unrelated, so only literals of one tick are checked together.

Cost: near-linear in the tree (benchmarks/check.py). Inside, the active primitives of an
outcome are a bit set (an ``int``, one bit per motion primitive: a union is one ``|``, not a
copy of a growing frozenset), the folds over a processor's children keep their partial
outcomes in insertion-ordered dicts, and a serial processor's continuing tick is one pass over
its children, not one per child that may be the running one.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

from motiontree.analysis.constraints import consistent, join
from motiontree.analysis.errors import AnalysisError
from motiontree.analysis.literals import TRUE, Conj, Dnf, grounder_of, negate_dnf
from motiontree.analysis.protocol import is_motion_primitive, tick_statuses_of
from motiontree.tree import Node, Status, Tree

S, F, R = Status.SUCCESS, Status.FAILURE, Status.RUNNING
EMPTY_SET: frozenset[str] = frozenset()
EMPTY_CONJ: Conj = frozenset()
Outcome = tuple[Status, frozenset[str], Conj, bool]
"""An outcome as :meth:`Enumerator.root_outcomes` gives it: the active node paths."""
Out = tuple[Status, int, Conj, bool]
"""An outcome inside the analysis: the active primitives as a bit set."""
Partial = tuple[int, Conj, bool]  # a fold's partial outcome: active, conj, stale
NOTHING: Partial = (0, EMPTY_CONJ, False)

#: default bound on the outcomes of one node (a guard against exponential trees)
MAX_OUTCOMES = 50_000


def _dedupe(items: Iterable[Any]) -> list[Any]:
    return list(dict.fromkeys(items))


class Enumerator:
    """Computes the outcomes of every node of ``tree`` once (memoised, bottom-up); it is
    the :class:`~motiontree.tree.processor.TickAnalysis` the processors' rules use.
    :meth:`fresh` / :meth:`cont` give a node's outcomes with the active primitives as a bit
    set (:meth:`paths` names them); :meth:`root_outcomes` and :meth:`active_sets` give paths.

    >>> combos = Enumerator(tree).active_sets()   # {frozenset(paths): simultaneous?}
    """

    def __init__(
        self,
        tree: Tree,
        *,
        motion_paths: Iterable[str] | None = None,
        max_outcomes: int = MAX_OUTCOMES,
    ) -> None:
        self.tree = tree
        self.motion = frozenset(
            motion_paths
            if motion_paths is not None
            else (n.path for n in tree.nodes() if is_motion_primitive(n))
        )
        self.max_outcomes = max_outcomes
        self.grounder = grounder_of(tree)
        # one bit per motion primitive, in tree order
        self._order = [n.path for n in tree.nodes() if n.path in self.motion]
        self._bit = {p: 1 << i for i, p in enumerate(self._order)}
        self._fresh: dict[str, list[Out]] = {}
        self._cont: dict[str, list[Out]] = {}
        self._can: dict[str, frozenset[Status]] = {}
        self._failed: dict[tuple[str, bool], AnalysisError] = {}
        self._dnf: dict[tuple[str, str, bool], Dnf] = {}
        self._chosen: dict[str, set[str]] = {}
        self._where: list[str] = []  # the nodes whose body is being analysed, innermost last
        self._warm = False

    # ------------------------------------------------------------------ results
    def root_outcomes(self) -> list[Outcome]:
        return [(s, self.paths(a), c, st) for s, a, c, st in self._root()]

    def active_sets(self) -> dict[frozenset[str], tuple[bool, Conj]]:
        """Every reachable active set -> (reachable with all its skills activated in one
        tick, the conditions of one witness tick). The witness is a non-stale one when
        there is one, then the one with the fewest literals (then the first in sorted
        text), so it does not depend on the order the outcomes were found in."""
        best: dict[int, tuple[bool, Conj]] = {}
        for _, active, conj, stale in self._root():
            prev = best.get(active)
            if prev is None or _better(not stale, conj, prev):
                best[active] = (not stale, conj)
        return {self.paths(a): v for a, v in best.items()}

    def paths(self, active: int) -> frozenset[str]:
        """The node paths of a bit set of active primitives."""
        if not active:
            return EMPTY_SET
        order = self._order
        # bin() is linear in the bits; testing them one by one would be quadratic
        return frozenset(order[i] for i, b in enumerate(reversed(bin(active))) if b == "1")

    def _root(self) -> list[Out]:
        root = self.tree.root
        if not self._warm:
            self._warm = True
            self._warm_up()
        return _dedupe([*self.fresh(root), *self.cont(root)])

    def _warm_up(self) -> None:
        """Analyse every node children first (reversed depth-first order), so the
        recursion of a rule asking for its children's outcomes is one level deep even in a
        deep tree. What the root never asks for is computed too; an error there is kept
        and raised only if the root's analysis needs that node."""
        for node in reversed(list(self.tree.nodes())):
            for fresh in (True, False):
                with contextlib.suppress(AnalysisError):  # remembered in _failed
                    self.fresh(node) if fresh else self.cont(node)

    # ------------------------------------------------------------------ conditions
    def _conds(self, node: Node, field: str, positive: bool) -> Dnf:
        key = (node.path, field, positive)
        hit = self._dnf.get(key)
        if hit is None:
            conds = getattr(node, field)
            dnf = self.grounder.ground_all(conds, node)
            if not positive:
                dnf = negate_dnf(dnf) if conds else []
            hit = [c for c in _dedupe(dnf) if consistent(c)]
            self._dnf[key] = hit
        return hit

    # ------------------------------------------------------------------ nodes
    def fresh(self, node: Node) -> list[Out]:
        """Outcomes when ``node`` is activated in the tick."""
        hit = self._fresh.get(node.path)
        if hit is None:
            hit = self._memo(node, fresh=True)
        return hit

    def cont(self, node: Node) -> list[Out]:
        """Outcomes when ``node`` is RUNNING at the start of the tick ([] if it never runs)."""
        hit = self._cont.get(node.path)
        if hit is None:
            hit = self._memo(node, fresh=False)
        return hit

    def _memo(self, node: Node, *, fresh: bool) -> list[Out]:
        failed = self._failed.get((node.path, fresh))
        if failed is not None:
            raise failed
        try:
            if not fresh and not any(o[0] is R for o in self.fresh(node)):
                hit: list[Out] = []
            else:
                self._where.append(node.path)
                try:
                    hit = self._wrap(node, self._body(node, fresh=fresh), fresh=fresh)
                finally:
                    self._where.pop()
                self._bounded(node, hit)
        except AnalysisError as e:
            self._failed[(node.path, fresh)] = e
            raise
        (self._fresh if fresh else self._cont)[node.path] = hit
        return hit

    def fresh_or_cont(self, node: Node) -> list[Out]:
        return _dedupe([*self.fresh(node), *self.cont(node)])

    def can(self, node: Node, status: Status) -> bool:
        got = self._can.get(node.path)
        if got is None:
            got = frozenset(o[0] for o in (*self.fresh(node), *self.cont(node)))
            self._can[node.path] = got
        return status in got

    def _bounded(self, node: Node, outs: list[Out]) -> None:
        if len(outs) > self.max_outcomes:
            raise AnalysisError(
                f"more than {self.max_outcomes} distinct outcomes in one tick: the conditions "
                "of its parallel branches do not prune enough to enumerate them",
                file=self.tree.file,
                node_path=node.path,
            )

    def _wrap(self, node: Node, body: list[Out], *, fresh: bool) -> list[Out]:
        """Pre-conditions at activation, hold conditions while running, post on SUCCESS."""
        out: dict[Out, None] = {}
        gate = "pre" if fresh else "hold"
        if getattr(node, gate):
            for conj in self._conds(node, gate, False):
                out[(F, 0, conj, False)] = None
        gates = self._conds(node, gate, True) if getattr(node, gate) else [EMPTY_CONJ]
        # a continuing node whose pre-conditions were checked at an earlier tick is stale
        # (not when the hold conditions re-check every pre-condition each tick)
        stale_here = not fresh and bool(node.pre) and not set(node.pre) <= set(node.hold)
        post = bool(node.post)
        for g in gates:
            for status, active, conj, stale in body:
                j = join(g, conj)
                if j is None:
                    continue
                st = stale or stale_here
                if status is S and post:
                    for positive, answer in ((True, S), (False, F)):
                        for c in self._conds(node, "post", positive):
                            jc = join(j, c)
                            if jc is not None:
                                out[(answer, active, jc, st)] = None
                else:
                    out[(status, active, j, st)] = None
        return list(out)

    def _body(self, node: Node, *, fresh: bool) -> list[Out]:
        if node.kind == "primitive":
            active = self._bit.get(node.path, 0)
            return [
                (s, active if s is not F else 0, EMPTY_CONJ, False)
                for s in sorted(tick_statuses_of(node), key=lambda s: s.value)
            ]
        if node.kind == "procedure":
            return self._procedure(node, fresh)
        proc = getattr(node, "processor", None)
        if proc is None:  # a node kind we do not know: the sound fallback
            return self.anything(node.children)
        # the processor's own rule (motiontree.tree.processor.TickAnalysis)
        rule = proc.fresh_outcomes if fresh else proc.continuing_outcomes
        return list(rule(self, node.children))

    # ------------------------------------------------------------------ TickAnalysis
    def skipped(self) -> list[Out]:
        return [(S, 0, EMPTY_CONJ, False)]

    def halted(self) -> list[Out]:
        return [(F, 0, EMPTY_CONJ, False)]

    def union(self, *outcomes: list[Out]) -> list[Out]:
        return _dedupe(o for outs in outcomes for o in outs)

    def relabel(
        self, outcomes: list[Out], statuses: Mapping[Status, tuple[Status, ...]]
    ) -> list[Out]:
        return _dedupe((t, a, c, st) for s, a, c, st in outcomes for t in statuses.get(s, (s,)))

    def serial(self, lists: Sequence[list[Out]], *, go_on: Status) -> list[Out]:
        out: dict[Out, None] = {}
        states: dict[Partial, None] = {NOTHING: None}
        for lst in lists:
            nxt: dict[Partial, None] = {}
            _step(states, lst, go_on, nxt, out)
            states = nxt
            if not states:
                break
        for active, conj, stale in states:
            out[(go_on, active, conj, stale)] = None
        return list(out)

    def resume(self, children: Sequence[Node], *, go_on: Status, memory: bool) -> list[Out]:
        """The union, over every child j that may be the running one, of the serial fold
        of [the children before j fresh (or skipped), j continuing, those after j fresh] —
        in one pass left to right over two kinds of partial outcomes: ``before`` the
        running child and ``after`` it; at each child a ``before`` may make that child the
        running one. (One fold per j was quadratic in siblings.)"""
        n = len(children)
        # child j can only have been left RUNNING if the tick reached it: every child before
        # it answered go_on (SUCCESS for sequences, FAILURE for selectors)
        reach = next((k for k, c in enumerate(children) if not self.can(c, go_on)), n - 1)
        conts = [self.cont(c) for c in children[: reach + 1]]
        last = max((k for k, cj in enumerate(conts) if cj), default=-1)
        out: dict[Out, None] = {}
        before: dict[Partial, None] = {NOTHING: None}
        after: dict[Partial, None] = {}
        for k, child in enumerate(children):
            if not (before or after):
                break
            nxt: dict[Partial, None] = {}
            if after:
                _step(after, self.fresh(child), go_on, nxt, out)
            if before and k <= last and conts[k]:
                _step(before, conts[k], go_on, nxt, out)  # child k is the running one
            if k >= last:
                before = {}  # no running child further right
            elif not memory:
                # re-ticked fresh before the running one: one that now answers otherwise
                # ends the tick there (and the running child is halted)
                nxt_before: dict[Partial, None] = {}
                _step(before, self.fresh(child), go_on, nxt_before, out)
                before = nxt_before
            after = nxt
        for active, conj, stale in after:
            out[(go_on, active, conj, stale)] = None
        return list(out)

    def parallel(self, lists: Sequence[list[Out]], *, first_decides: bool) -> list[Out]:
        """ParallelFf (fail on the first failure, SUCCESS when all succeeded) or ParallelFs
        (the first child that finishes decides); children are folded left to right and
        every partial combination is pruned as soon as its conditions contradict."""
        out: dict[Out, None] = {}
        states: dict[tuple[int, Conj, bool, bool], None] = {(0, EMPTY_CONJ, False, True): None}
        for lst in lists:
            nxt: dict[tuple[int, Conj, bool, bool], None] = {}
            for active, conj, stale, all_done in states:
                for s, a, c, st in lst:
                    j = join(conj, c)
                    if j is None:
                        continue
                    act, stl = active | a, stale or st
                    if first_decides:
                        if s is R:
                            nxt[(act, j, stl, False)] = None
                        else:
                            out[(s, act, j, stl)] = None
                    elif s is F:
                        out[(F, act, j, stl)] = None
                    else:
                        nxt[(act, j, stl, all_done and s is S)] = None
            states = nxt
            if len(states) > self.max_outcomes:
                raise AnalysisError(
                    f"more than {self.max_outcomes} partial combinations in a parallel: its "
                    "branches' conditions do not prune enough to enumerate them (branches "
                    "that keep running are unconstrained: give them hold conditions, or "
                    "declare tick_statuses on their primitives)",
                    file=self.tree.file,
                    node_path=self._where[-1] if self._where else "",
                )
            if not states:
                break
        for active, conj, stale, all_done in states:
            out[(R if first_decides or not all_done else S, active, conj, stale)] = None
        return list(out)

    def anything(self, children: Sequence[Node]) -> list[Out]:
        """A processor without a rule: any child may or may not run, any status (sound)."""
        none: Out = (S, 0, EMPTY_CONJ, False)
        lists = [[none, *self.fresh(c), *self.cont(c)] for c in children]
        folded = self.parallel(lists, first_decides=False)
        return _dedupe((s, a, c, st) for _, a, c, st in folded for s in (S, F, R))

    # ------------------------------------------------------------------ procedures
    def _procedure(self, node: Node, fresh: bool) -> list[Out]:
        impls = node.children
        if not fresh:
            # only an implementation that can be chosen at activation can be running
            self.fresh(node)
            chosen = self._chosen.get(node.path, set())
            return _dedupe(o for impl in impls if impl.path in chosen for o in self.cont(impl))
        out: dict[Out, None] = {}
        chosen_paths = self._chosen.setdefault(node.path, set())
        # the first implementation whose pre-conditions hold is chosen (in order)
        prefix: list[Conj] = [EMPTY_CONJ]
        for impl in impls:
            for pre_conj in prefix:
                for g in self._conds(impl, "pre", True) if impl.pre else [EMPTY_CONJ]:
                    j = join(pre_conj, g)
                    if j is None:
                        continue
                    chosen_paths.add(impl.path)
                    for s, a, c, st in self.fresh(impl):
                        jj = join(j, c)
                        if jj is not None:
                            out[(s, a, jj, st)] = None
            if not impl.pre:
                prefix = []
                break
            prefix = _dedupe(
                jj
                for pc in prefix
                for n in self._conds(impl, "pre", False)
                if (jj := join(pc, n)) is not None
            )
        for pc in prefix:
            out[(F, 0, pc, False)] = None
        return list(out)


def _step(
    states: Iterable[Partial],
    outcomes: list[Out],
    go_on: Status,
    keep: dict[Partial, None],
    out: dict[Out, None],
) -> None:
    """One child of a serial fold: every partial outcome with every outcome of the child
    whose conditions fit; those answering ``go_on`` go on (``keep``), the others are the
    fold's answer (``out``)."""
    for active, conj, stale in states:
        for s, a, c, st in outcomes:
            j = join(conj, c)
            if j is None:
                continue
            if s is go_on:
                keep[(active | a, j, stale or st)] = None
            else:
                out[(s, active | a, j, stale or st)] = None


def _better(simultaneous: bool, conj: Conj, prev: tuple[bool, Conj]) -> bool:
    """Is (simultaneous, conj) a better witness than ``prev`` (see active_sets)?"""
    if simultaneous != prev[0]:
        return simultaneous
    if len(conj) != len(prev[1]):
        return len(conj) < len(prev[1])
    return sorted(map(str, conj)) < sorted(map(str, prev[1]))


__all__ = ["TRUE", "Enumerator", "Outcome"]

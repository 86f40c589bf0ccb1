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
which children of a continuing node may be continuing follows each processor's memory
(docs/analysis.md, "Semantics"). World states of different ticks are unrelated, so only
literals of one tick are checked together.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

from motiontree.analysis.constraints import consistent, join
from motiontree.analysis.errors import AnalysisError
from motiontree.analysis.literals import TRUE, Conj, Dnf, Grounder, negate_dnf
from motiontree.analysis.protocol import is_motion_primitive, tick_statuses_of, written_params_of
from motiontree.tree import Node, Status, Tree
from motiontree.tree import decorators as d
from motiontree.tree import processors as p

S, F, R = Status.SUCCESS, Status.FAILURE, Status.RUNNING
EMPTY_SET: frozenset[str] = frozenset()
EMPTY_CONJ: Conj = frozenset()
Outcome = tuple[Status, frozenset[str], Conj, bool]
State = tuple[frozenset[str], Conj, bool, bool]  # active, conj, stale, flag

#: default bound on the outcomes of one node (a guard against exponential trees)
MAX_OUTCOMES = 50_000


def _dedupe(items: Iterable[Any]) -> list[Any]:
    return list(dict.fromkeys(items))


class Enumerator:
    """Computes the outcomes of every node of ``tree`` once (memoised, bottom-up).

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
        self.grounder = _grounder(tree)
        self._fresh: dict[str, list[Outcome]] = {}
        self._cont: dict[str, list[Outcome]] = {}
        self._dnf: dict[tuple[str, str, bool], Dnf] = {}
        self._chosen: dict[str, set[str]] = {}

    # ------------------------------------------------------------------ results
    def root_outcomes(self) -> list[Outcome]:
        root = self.tree.root
        return _dedupe([*self.fresh(root), *self.cont(root)])

    def active_sets(self) -> dict[frozenset[str], tuple[bool, Conj]]:
        """Every reachable active set -> (reachable with all its skills activated in one
        tick, the conditions of one witness tick — a non-stale one when there is)."""
        out: dict[frozenset[str], tuple[bool, Conj]] = {}
        for _, active, conj, stale in self.root_outcomes():
            prev = out.get(active)
            if prev is None or (prev[0] is False and not stale):
                out[active] = (not stale, conj)
        return out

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
    def fresh(self, node: Node) -> list[Outcome]:
        hit = self._fresh.get(node.path)
        if hit is None:
            hit = self._wrap(node, self._body(node, fresh=True), fresh=True)
            self._fresh[node.path] = self._bounded(node, hit)
        return self._fresh[node.path]

    def cont(self, node: Node) -> list[Outcome]:
        """Outcomes when ``node`` is RUNNING at the start of the tick ([] if it never runs)."""
        hit = self._cont.get(node.path)
        if hit is None:
            if not any(o[0] is R for o in self.fresh(node)):
                hit = []
            else:
                hit = self._wrap(node, self._body(node, fresh=False), fresh=False)
            self._cont[node.path] = self._bounded(node, hit)
        return self._cont[node.path]

    def can(self, node: Node, status: Status) -> bool:
        return any(o[0] is status for o in (*self.fresh(node), *self.cont(node)))

    def _bounded(self, node: Node, outs: list[Outcome]) -> list[Outcome]:
        if len(outs) > self.max_outcomes:
            raise AnalysisError(
                f"more than {self.max_outcomes} distinct outcomes in one tick: the conditions "
                "of its parallel branches do not prune enough to enumerate them",
                file=self.tree.file,
                node_path=node.path,
            )
        return outs

    def _wrap(self, node: Node, body: list[Outcome], *, fresh: bool) -> list[Outcome]:
        """Pre-conditions at activation, hold conditions while running, post on SUCCESS."""
        out: list[Outcome] = []
        gate = "pre" if fresh else "hold"
        if getattr(node, gate):
            for conj in self._conds(node, gate, False):
                out.append((F, EMPTY_SET, conj, False))
        gates = self._conds(node, gate, True) if getattr(node, gate) else [EMPTY_CONJ]
        # a continuing node whose pre-conditions were checked at an earlier tick is stale
        # (not when the hold conditions re-check every pre-condition each tick)
        stale_here = not fresh and bool(node.pre) and not set(node.pre) <= set(node.hold)
        for g in gates:
            for status, active, conj, stale in body:
                j = join(g, conj)
                if j is None:
                    continue
                st = stale or stale_here
                if status is S and node.post:
                    out.extend(
                        (S, active, join_, st)
                        for c in self._conds(node, "post", True)
                        if (join_ := join(j, c)) is not None
                    )
                    out.extend(
                        (F, active, join_, st)
                        for c in self._conds(node, "post", False)
                        if (join_ := join(j, c)) is not None
                    )
                else:
                    out.append((status, active, j, st))
        return _dedupe(out)

    def _body(self, node: Node, *, fresh: bool) -> list[Outcome]:
        if node.kind == "primitive":
            active = frozenset({node.path}) if node.path in self.motion else EMPTY_SET
            return [
                (s, active if s is not F else EMPTY_SET, EMPTY_CONJ, False)
                for s in sorted(tick_statuses_of(node), key=lambda s: s.value)
            ]
        if node.kind == "procedure":
            return self._procedure(node, fresh)
        proc = getattr(node, "processor", None)
        kids = node.children
        if isinstance(proc, d.Decorator):
            return self._decorator(proc, kids[0], fresh)
        if isinstance(proc, p.SerialStar | p.Sequence):
            return self._sequential(kids, fresh, go_on=S, memory=isinstance(proc, p.SerialStar))
        if isinstance(proc, p.SelectorStar | p.Selector):
            return self._sequential(kids, fresh, go_on=F, memory=isinstance(proc, p.SelectorStar))
        if isinstance(proc, p.ParallelFs):
            lists = [self.fresh(c) if fresh else self.cont(c) for c in kids]
            return self._parallel(lists, first_decides=True, where=node.path)
        if isinstance(proc, p.ParallelFfStar):
            if fresh:
                return self._parallel(
                    [self.fresh(c) for c in kids], first_decides=False, where=node.path
                )
            # a child that succeeded earlier in this activation is skipped (done); the others
            # all answered RUNNING last tick
            skip: Outcome = (S, EMPTY_SET, EMPTY_CONJ, False)
            lists = [([skip] if self.can(c, S) else []) + self.cont(c) for c in kids]
            return self._parallel(lists, first_decides=False, where=node.path)
        if isinstance(proc, p.ParallelFf):
            lists = [
                self.fresh(c) if fresh else _dedupe([*self.fresh(c), *self.cont(c)]) for c in kids
            ]
            return self._parallel(lists, first_decides=False, where=node.path)
        return self._unknown(kids)

    # ------------------------------------------------------------------ processors
    def _sequential(
        self, kids: Sequence[Node], fresh: bool, *, go_on: Status, memory: bool
    ) -> list[Outcome]:
        end = S if go_on is S else F
        if fresh:
            return self._fold_seq([self.fresh(c) for c in kids], go_on, end)
        out: list[Outcome] = []
        # exactly one child was RUNNING at the end of the last tick: child j
        for j, c in enumerate(kids):
            cj = self.cont(c)
            # child j can only have been left RUNNING if the tick reached it: every child
            # before it answered go_on (SUCCESS for sequences, FAILURE for selectors)
            if not cj or not all(self.can(k, go_on) for k in kids[:j]):
                continue
            before = [] if memory else [self.fresh(k) for k in kids[:j]]
            lists = [*before, cj, *(self.fresh(k) for k in kids[j + 1 :])]
            out.extend(self._fold_seq(lists, go_on, end))
        return _dedupe(out)

    def _fold_seq(self, lists: list[list[Outcome]], go_on: Status, end: Status) -> list[Outcome]:
        out: list[Outcome] = []
        states: list[tuple[frozenset[str], Conj, bool]] = [(EMPTY_SET, EMPTY_CONJ, False)]
        for lst in lists:
            nxt = []
            for active, conj, stale in states:
                for s, a, c, st in lst:
                    j = join(conj, c)
                    if j is None:
                        continue
                    item = (active | a, j, stale or st)
                    if s is go_on:
                        nxt.append(item)
                    else:
                        out.append((s, *item))
            states = _dedupe(nxt)
            if not states:
                break
        out.extend((end, *st) for st in states)
        return _dedupe(out)

    def _parallel(
        self, lists: list[list[Outcome]], *, first_decides: bool, where: str = ""
    ) -> list[Outcome]:
        """ParallelFf (fail on the first failure, SUCCESS when all succeeded) or ParallelFs
        (the first child that finishes decides); children are folded left to right and
        every partial combination is pruned as soon as its conditions contradict."""
        out: list[Outcome] = []
        states: list[State] = [(EMPTY_SET, EMPTY_CONJ, False, True)]
        for lst in lists:
            nxt: list[State] = []
            for active, conj, stale, all_done in states:
                for s, a, c, st in lst:
                    j = join(conj, c)
                    if j is None:
                        continue
                    act, stl = active | a, stale or st
                    if first_decides:
                        if s is R:
                            nxt.append((act, j, stl, False))
                        else:
                            out.append((s, act, j, stl))
                    elif s is F:
                        out.append((F, act, j, stl))
                    else:
                        nxt.append((act, j, stl, all_done and s is S))
            states = _dedupe(nxt)
            if len(states) > self.max_outcomes:
                raise AnalysisError(
                    f"more than {self.max_outcomes} partial combinations in a parallel: its "
                    "branches' conditions do not prune enough to enumerate them (branches "
                    "that keep running are unconstrained: give them hold conditions, or "
                    "declare tick_statuses on their primitives)",
                    file=self.tree.file,
                    node_path=where,
                )
            if not states:
                break
        for active, conj, stale, all_done in states:
            out.append((R if first_decides or not all_done else S, active, conj, stale))
        return _dedupe(out)

    def _decorator(self, proc: d.Decorator, child: Node, fresh: bool) -> list[Outcome]:
        f, c = self.fresh(child), self.cont(child)
        out: list[Outcome] = []
        if isinstance(proc, d.Inverter):
            swap = {S: F, F: S, R: R}
            return _dedupe((swap[s], a, cj, st) for s, a, cj, st in (f if fresh else c))
        if isinstance(proc, d.ForceSuccess):
            return _dedupe((S if s is F else s, a, cj, st) for s, a, cj, st in (f if fresh else c))
        if isinstance(proc, d.Timeout):
            if fresh:
                return list(f)
            # the window may have passed: the child is halted, FAILURE, nothing active
            return _dedupe([*c, (F, EMPTY_SET, EMPTY_CONJ, False)])
        if isinstance(proc, d.Retry | d.Repeat):
            # Retry restarts its child fresh on the next tick after a FAILURE, Repeat after a
            # SUCCESS; the last allowed run (or a continuing one) answers that status itself
            again, runs = (F, proc.attempts) if isinstance(proc, d.Retry) else (S, proc.count)
            src = f if fresh else _dedupe([*f, *c])
            for s, a, cj, st in src:
                if s is again:
                    if runs > 1:
                        out.append((R, a, cj, st))
                    if runs == 1 or not fresh:
                        out.append((again, a, cj, st))
                else:
                    out.append((s, a, cj, st))
            return _dedupe(out)
        return self._unknown([child])

    def _procedure(self, node: Node, fresh: bool) -> list[Outcome]:
        impls = node.children
        if not fresh:
            # only an implementation that can be chosen at activation can be running
            self.fresh(node)
            chosen = self._chosen.get(node.path, set())
            return _dedupe(o for impl in impls if impl.path in chosen for o in self.cont(impl))
        out: list[Outcome] = []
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
                    out.extend(
                        (s, a, jj, st)
                        for s, a, c, st in self.fresh(impl)
                        if (jj := join(j, c)) is not None
                    )
            if not impl.pre:
                prefix = []
                break
            prefix = _dedupe(
                jj
                for pc in prefix
                for n in self._conds(impl, "pre", False)
                if (jj := join(pc, n)) is not None
            )
        out.extend((F, EMPTY_SET, pc, False) for pc in prefix)
        return _dedupe(out)

    def _unknown(self, kids: Sequence[Node]) -> list[Outcome]:
        """A processor we do not know: any child may or may not run, any status (sound)."""
        none: Outcome = (S, EMPTY_SET, EMPTY_CONJ, False)
        lists = [[none, *self.fresh(c), *self.cont(c)] for c in kids]
        folded = self._parallel(lists, first_decides=False)
        return _dedupe((s, a, c, st) for _, a, c, st in folded for s in (S, F, R))


def _grounder(tree: Tree) -> Grounder:
    """Static values of blackboard keys; keys a primitive may push, or that compound skills
    publish with different values, are unknown."""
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


__all__ = ["TRUE", "Enumerator", "Outcome"]

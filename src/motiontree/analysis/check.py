"""``check_tree``: every reachable motion combination of a tree, superposed and judged.

For each reachable set of simultaneously active motion primitives (see
:mod:`motiontree.analysis.enumerate`) the static contributions are superposed in tree order
(the rightmost wins, as on the blackboard) over the base config and screened with the motion
generator's own :func:`~motiontree.motion.check_config`.
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Literal

from motiontree.analysis.enumerate import Enumerator
from motiontree.analysis.errors import AnalysisError
from motiontree.analysis.literals import Conj
from motiontree.analysis.protocol import contributions_of, is_motion_primitive
from motiontree.motion import (
    Issue,
    MotionConfig,
    MotionContribution,
    Platform,
    Superposition,
    check_config,
    superpose,
)
from motiontree.tree import Tree

Verdict = Literal["safe", "warning", "unsafe"]


@dataclass(frozen=True)
class Finding:
    """One safety issue of a combination and the primitives that set the fields behind it
    (``("<base>",)`` when only the base config does)."""

    issue: Issue
    skills: tuple[str, ...]

    def describe(self) -> str:
        i = self.issue
        where = f" on axis {i.axis}" if i.axis is not None else ""
        bound = f" (bound {i.bound:.6g})" if i.bound is not None else ""
        return f"{i.code} {i.field}{where}{bound} set by {', '.join(self.skills)}: {i.message}"


@dataclass(frozen=True)
class Combination:
    """One reachable set of active motion primitives and what the MG would get from it.

    ``primitives`` are node paths in tree order. ``simultaneous`` is False when the set is
    reachable only because some skill keeps running after the tick its pre-conditions were
    checked (so its pre-conditions need not hold together with the others').
    ``conditions`` are the literals of one witness tick.
    """

    primitives: tuple[str, ...]
    superposition: Superposition
    findings: tuple[Finding, ...]
    simultaneous: bool
    conditions: tuple[str, ...]
    #: per primitive, its name prefixed by the conditional skill it belongs to
    #: (``CheckCollision/Lift``); what the table shows
    display: tuple[str, ...] = ()

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(p.rsplit("/", 1)[-1] for p in self.primitives)

    @property
    def verdict(self) -> Verdict:
        severities = {f.issue.severity for f in self.findings}
        if "error" in severities:
            return "unsafe"
        return "warning" if severities else "safe"

    def label(self) -> str:
        """``Push+Shake``, ``Align+CheckCollision/Lift``; ``(none)`` for the empty set."""
        return "+".join(self.display or self.names) if self.primitives else "(none)"


@dataclass(frozen=True)
class CheckReport:
    """The result of :func:`check_tree`; ``unsafe`` counts combinations with an error."""

    file: str
    combinations: tuple[Combination, ...]
    base: MotionConfig
    platform: Platform
    elapsed_s: float = 0.0
    motion_primitives: tuple[str, ...] = field(default=())

    @property
    def unsafe(self) -> int:
        return sum(1 for c in self.combinations if c.verdict == "unsafe")

    def by_label(self) -> dict[str, Combination]:
        return {c.label(): c for c in self.combinations}


def _base_hook(node: Any) -> Any:
    """``motion_base(params)`` if the node declares it, else MotionCtrl's convention: a
    primitive param ``base`` declared as a ``mapping`` of Table I fields."""
    hook = getattr(node, "motion_base", None)
    if callable(hook):
        return hook
    spec = node.specs.get("base") if node.kind == "primitive" else None
    if spec is not None and spec.type == "mapping":
        return lambda params: params.get("base") or None
    return None


def base_config_of(tree: Tree, default: MotionConfig, *, file: str) -> MotionConfig:
    """The base config the contributions are superposed on: ``default``, overridden by the
    first node declaring ``motion_base(params) -> MotionConfig | Mapping | None`` or, failing
    that, by the first primitive with a ``base`` mapping param (MotionCtrl's ``base``)."""
    for node in tree.nodes():
        hook = _base_hook(node)
        if hook is None:
            continue
        try:
            got = hook({**node.consts, **node.effective_params()})
            if got is None:
                continue
            if isinstance(got, MotionConfig):
                return got
            if isinstance(got, Mapping):
                fields = {k: tuple(v) if isinstance(v, list) else v for k, v in got.items()}
                return superpose([MotionContribution(node.path, fields)], default).config
        except Exception as e:
            sub = str(getattr(e, "field", "") or "")
            raise AnalysisError(
                str(getattr(e, "reason", e)),
                file=file,
                node_path=node.path,
                field=f"base.{sub}" if sub else "base",
            ) from None
        raise AnalysisError(
            f"motion_base returned {type(got).__name__}",
            file=file,
            node_path=node.path,
            field="base",
        )
    return default


def check_tree(
    tree: Tree,
    *,
    platform: Platform | None = None,
    base: MotionConfig | None = None,
    max_outcomes: int | None = None,
) -> CheckReport:
    """Enumerate, superpose and screen every reachable motion combination of ``tree``.

    Raises :class:`AnalysisError` when a motion primitive's static contribution is invalid.
    """
    t0 = time.perf_counter()
    platform = platform or Platform()
    file = tree.file
    base_cfg = base_config_of(tree, base or MotionConfig(), file=file)
    order = {n.path: i for i, n in enumerate(tree.nodes())}
    contribs: dict[str, tuple[MotionContribution, ...]] = {}
    for node in tree.nodes():
        if is_motion_primitive(node):
            cs = contributions_of(node, file=file)
            if cs:
                contribs[node.path] = cs
    display = {p: _display(tree.node(p)) for p in contribs}
    kw: dict[str, Any] = {} if max_outcomes is None else {"max_outcomes": max_outcomes}
    sets = Enumerator(tree, motion_paths=contribs, **kw).active_sets()
    combos = [
        _combination(
            sorted(active, key=order.__getitem__),
            contribs,
            base_cfg,
            platform,
            simultaneous,
            witness,
            display,
        )
        for active, (simultaneous, witness) in sets.items()
    ]
    combos.sort(key=lambda c: (len(c.primitives), [order[p] for p in c.primitives]))
    return CheckReport(
        file,
        tuple(combos),
        base_cfg,
        platform,
        time.perf_counter() - t0,
        tuple(sorted(contribs, key=order.__getitem__)),
    )


def _combination(
    paths: list[str],
    contribs: Mapping[str, tuple[MotionContribution, ...]],
    base: MotionConfig,
    platform: Platform,
    simultaneous: bool,
    witness: Conj,
    display: Mapping[str, str],
) -> Combination:
    used = [c for p in paths for c in contribs[p]]
    sup = superpose(used, base)
    findings = tuple(Finding(i, _setters(i, used)) for i in check_config(sup.config, platform))
    return Combination(
        tuple(paths),
        sup,
        findings,
        simultaneous,
        tuple(sorted(str(lit) for lit in witness)),
        tuple(display[p] for p in paths),
    )


def _display(node: Any) -> str:
    """A primitive inside a conditional compound skill is shown as ``Skill/Primitive``
    (the paper's CheckCollision is a ParallelFs of Lift and Wait)."""
    parent = node.parent
    if parent is not None and parent.kind == "skill" and (parent.pre or parent.hold):
        return f"{parent.name}/{node.name}"
    return str(node.name)


def _setters(issue: Issue, used: list[MotionContribution]) -> tuple[str, ...]:
    """The contributions that set the fields an issue is about (rightmost last)."""
    f = issue.field
    if f.startswith(("A_F", "A_T")):
        kind, axis = f[2], f[3:]
        prefixes = tuple(f"{p}_{kind}{axis}" for p in ("A", "c"))
    elif f.startswith(("k_", "kappa_")) and issue.code == "drift":
        kind = "F" if f.startswith("k_") else "T"
        prefixes = (f, f"c_{kind}{f.rsplit('_', 1)[1]}")
    else:
        prefixes = (f,)
    who = tuple(c.source for c in used if any(k.startswith(prefixes) for k in c.fields))
    if issue.code == "underdamped" and who:
        who = who[-1:]  # the rightmost stiffness wins the superposition
    return who or ("<base>",)

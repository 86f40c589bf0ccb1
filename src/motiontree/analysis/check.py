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
    (``("<base>",)`` when only the base config does); ``where`` locates each of them in the
    tree file (``insert.yaml:31 params.fields.v_max``) when the tree was loaded from one."""

    issue: Issue
    skills: tuple[str, ...]
    where: tuple[str, ...] = ()

    def describe(self) -> str:
        i = self.issue
        axis = f" on axis {i.axis}" if i.axis is not None else ""
        bound = f" (bound {i.bound:.6g})" if i.bound is not None else ""
        at = f" at {', '.join(self.where)}" if self.where else ""
        return f"{i.code} {i.field}{axis}{bound} set by {', '.join(self.skills)}{at}: {i.message}"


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
    locate = _Locator(tree)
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
            locate,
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
    locate: _Locator,
) -> Combination:
    used = [c for p in paths for c in contribs[p]]
    sup = superpose(used, base)
    findings = []
    for i in check_config(sup.config, platform):
        who = _setters(i, used)
        findings.append(Finding(i, who, locate(i.field, who)))
    return Combination(
        tuple(paths),
        sup,
        tuple(findings),
        simultaneous,
        tuple(sorted(str(lit) for lit in witness)),
        tuple(display[p] for p in paths),
    )


class _Locator:
    """``file:line field`` of the value behind a finding's field, per setter: the node's
    param that holds it (``params.fields.k_3``), or for ``<base>`` the base mapping of the
    node that gives it (its own ``base`` param, or the default of the tree param it reads)."""

    def __init__(self, tree: Tree) -> None:
        self.file = tree.file
        self.locations = tree.locations
        self.base: list[tuple[str, str]] = []  # (locations key, field prefix) to look in
        for node in tree.nodes():
            if _base_hook(node) is not None and "base" in node.specs:
                if "base" in node.consts:
                    self.base = [(node.path, "params.base")]
                else:
                    key = node.blackboard_key("base")
                    self.base = [("<tree>", f"params.{key}.default"), ("<tree>", f"params.{key}")]
                break

    def __call__(self, field: str, setters: tuple[str, ...]) -> tuple[str, ...]:
        if not self.locations:
            return ()
        out = []
        names = _field_names(field)
        for who in setters:
            spots = self.base if who == "<base>" else [(who, "params")]
            found = self._find(spots, names)
            if found is not None:
                out.append(found)
        return tuple(out)

    def _find(self, spots: list[tuple[str, str]], names: tuple[str, ...]) -> str | None:
        for key, prefix in spots:
            lines = self.locations.get(key, {})
            for f, line in lines.items():
                if f.startswith(prefix) and f.rsplit(".", 1)[-1] in names:
                    return f"{self.file}:{line} {f}"
            if key in self.locations and "<node>" in lines:
                return f"{self.file}:{lines['<node>']}"
        return None


def _field_names(field: str) -> tuple[str, ...]:
    """The keys a tree file may write for an issue's field: ``k_3`` for k_3; ``A_F1``:
    the sinusoid's A/f/phi; ``c_F3``; a degree alias."""
    if field.startswith(("A_F", "A_T")) and len(field) == 4:
        kind, axis = field[2], field[3]
        return (*(f"{p}_{kind}{axis}" for p in ("A", "f", "phi", "c")), f"phi_{kind}{axis}_deg")
    return (field,)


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

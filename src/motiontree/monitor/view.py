"""What the monitor page is told: once, the run's *view* (the tree in the paper's notation,
the charts and their limits); then, every tick, one *frame* (statuses, active skills, the
superposed MotionConfig, the chart values, the new events).

Plain data, built from a :class:`~motiontree.tree.Tree` and
:class:`~motiontree.record.trace.TickSample` s only, so a live run and a recording
(``motiontree view``) give the page the same thing. The charts are the task's plot
(``report.plot``): ``fig8`` — error to the true target (ground truth, mm) and the sensed
force norm with the task's threshold and the safety limit — or ``press`` — the normal force
(sensed F_z, the true contact force, the asked force) and the error. The active-skill
timeline is drawn from each frame's active skills.

Example::

    view = View(describe_nodes(tree), tree_svg(tree), charts_for("fig8"), "fig8")
    frame = tick_frame(view, 0, sample)   # what the page gets of one tick
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from motiontree.record.render import label_rows, tree_graph
from motiontree.record.trace import TRUTH_ERROR_KEY, TickSample
from motiontree.runtime.task import PLOTS
from motiontree.tree import Tree


@dataclass(frozen=True)
class Chart:
    """One chart of the page: ``series`` labels (one value each per frame), its unit, and
    horizontal ``limits`` (label -> value, drawn dashed; an off-scale one is named in the
    legend instead)."""

    id: str
    title: str
    unit: str
    series: tuple[str, ...]
    limits: Mapping[str, float] = field(default_factory=dict)

    def as_json(self) -> dict[str, Any]:
        return {
            "id": self.id,
            "title": self.title,
            "unit": self.unit,
            "series": list(self.series),
            "limits": [{"label": k, "value": v} for k, v in self.limits.items()],
        }


@dataclass(frozen=True)
class View:
    """The page's static part: the nodes (depth first, as ``tree.nodes()``), the tree as
    SVG (None without Graphviz ``dot``: the page draws an outline from the nodes), the
    charts, and what is running (``info``: task, robot, ...)."""

    nodes: tuple[dict[str, Any], ...]
    svg: str | None
    charts: tuple[Chart, ...]
    plot: str
    truth_force: str | None = None
    info: Mapping[str, Any] = field(default_factory=dict)

    @functools.cached_property
    def paths(self) -> tuple[str, ...]:
        """The node paths in the order of ``nodes`` (computed once: every frame uses them)."""
        return tuple(n["path"] for n in self.nodes)

    def as_json(self) -> dict[str, Any]:
        return {
            "nodes": list(self.nodes),
            "svg": self.svg,
            "charts": [c.as_json() for c in self.charts],
            "info": dict(self.info),
        }


def describe_nodes(tree: Tree) -> tuple[dict[str, Any], ...]:
    """Every node of ``tree`` as the page draws it: path, name, kind, parent, depth, and the
    label rows of the paper's notation (:func:`~motiontree.record.render.label_rows`)."""
    out = []
    for node in tree.nodes():
        parent = node.parent.path if node.parent is not None else None
        rows = [{"role": r, "text": t, "args": a} for r, t, a in label_rows(node)]
        out.append(
            {
                "path": node.path,
                "name": node.name,
                "kind": node.kind,
                "parent": parent,
                "depth": node.path.count("/"),
                "rows": rows,
            }
        )
    return tuple(out)


def nodes_from_paths(paths: Sequence[str]) -> tuple[dict[str, Any], ...]:
    """A bare outline when the tree itself cannot be loaded (a recording whose task file is
    gone): every recorded path, named by its last part, without labels."""
    out = []
    for p in paths:
        parent = p.rsplit("/", 1)[0] if "/" in p else None
        name = p.rsplit("/", 1)[-1]
        out.append(
            {
                "path": p,
                "name": name,
                "kind": "node",
                "parent": parent,
                "depth": p.count("/"),
                "rows": [{"role": "name", "text": name, "args": ""}],
            }
        )
    return tuple(out)


def tree_svg(tree: Tree) -> str | None:
    """The tree in the paper's notation as SVG (node ``i`` is the element ``node-i``), or
    None when Graphviz's ``dot`` is missing or fails (the page then draws an outline)."""
    import graphviz

    try:
        data: bytes = tree_graph(tree, element_ids=True).pipe(format="svg")
    except (graphviz.ExecutableNotFound, graphviz.CalledProcessError, OSError):
        return None
    text = data.decode("utf-8")
    start = text.find("<svg")  # drop the XML prolog and doctype: the page inlines it
    return text[start:] if start >= 0 else None


def charts_for(
    plot: str,
    *,
    threshold: tuple[str, float] | None = None,
    asked_n: float | None = None,
    truth_force: str | None = None,
    safety_limit_n: float | None = None,
) -> tuple[Chart, ...]:
    """The charts of a task's plot kind (``fig8`` or ``press``, as ``motiontree run
    --plot`` draws it): ``threshold`` the force threshold of a fig8 (label, N), ``asked_n``
    the press force asked, ``truth_force`` the truth key of the true contact force, and
    ``safety_limit_n`` the supervisor's force limit (drawn on the force chart)."""
    if plot not in PLOTS:
        raise ValueError(f"unknown plot kind {plot!r}; expected one of {PLOTS}")
    error = Chart("error", "error to the true target (ground truth)", "mm", ("x", "y", "z"))
    limits: dict[str, float] = {}
    if plot == "fig8":
        if threshold is not None:
            limits[threshold[0]] = threshold[1]
        if safety_limit_n is not None:
            limits["safety limit"] = safety_limit_n
        force = Chart("force", "sensed force |F|", "N", ("|F| sensed",), limits)
        return (error, force)
    if asked_n is not None:
        limits["asked"] = asked_n
    if safety_limit_n is not None:
        limits["safety limit"] = safety_limit_n
    series = ("F_z sensed", "true contact (ground truth)") if truth_force else ("F_z sensed",)
    return (Chart("force", "normal force", "N", series, limits), error)


def _num(v: Any) -> float | None:
    try:
        x = float(v)  # also "NaN"/"Infinity" as read back from a recording
    except (TypeError, ValueError):
        return None
    return x if math.isfinite(x) else None  # JSON has no NaN: a gap in the chart


def chart_values(view: View, sample: TickSample) -> dict[str, list[float | None]]:
    """The value of every series of ``view.charts`` at ``sample``."""
    err = sample.truth.get(TRUTH_ERROR_KEY)
    error: list[float | None] = (
        [None if (x := _num(v)) is None else x * 1e3 for v in err]
        if isinstance(err, list | tuple) and len(err) == 3
        else [None, None, None]
    )
    fx, fy, fz = (_num(v) for v in sample.wrench[:3])
    norm = None
    if fx is not None and fy is not None and fz is not None:
        norm = math.sqrt(fx * fx + fy * fy + fz * fz)
    if view.plot == "fig8":
        return {"error": error, "force": [norm]}
    force: list[float | None] = [fz]
    if view.truth_force is not None:
        force.append(_num(sample.truth.get(view.truth_force)))
    return {"force": force, "error": error}


def tick_frame(
    view: View,
    index: int,
    sample: TickSample,
    *,
    safety_events: Sequence[Mapping[str, Any]] = (),
    events: Sequence[Mapping[str, Any]] = (),
) -> dict[str, Any]:
    """The page's frame of tick ``index``: ``statuses`` aligned with ``view.nodes`` (None:
    not in the sample), the active skills, the superposed MotionConfig and its conflicts,
    the chart values, and the safety and run events new at this tick."""
    st = sample.statuses
    return {
        "type": "tick",
        "i": index,
        "t_s": sample.t_s,
        "statuses": [st.get(p) for p in view.paths],
        "active": list(sample.active),
        "motion_config": dict(sample.motion_config),
        "conflicts": list(sample.conflicts),
        "values": chart_values(view, sample),
        "safety_events": [dict(e) for e in safety_events],
        "events": [dict(e) for e in events],
    }


def parse_params(text: str) -> dict[str, Any]:
    """A recording's ``params`` metadata (``"a=1.0, b=None"``) back to values, numbers as
    floats; what does not read as a number stays a string."""
    out: dict[str, Any] = {}
    for item in text.split(", ") if text else []:
        name, sep, raw = item.partition("=")
        if not sep:
            continue
        try:
            out[name] = float(raw)
        except ValueError:
            out[name] = None if raw == "None" else raw
    return out

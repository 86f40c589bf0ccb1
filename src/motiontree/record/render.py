"""Draw a tree in the paper's notation (Fig. 4 / Fig. 6) with Graphviz, optionally coloured
by the node statuses of one tick of a recording.

Compound skills show their processor's symbol (``Processor.symbol``: ``->`` Sequence,
``->*`` SerialStar, ``?`` Selector, ... ; a user's control node its name) under their name,
decorators their name and arguments, and every skill lists its pre-, hold- and post-conditions;
motion primitives list the Table I fields they contribute. ``.dot`` output needs only the
``graphviz`` Python package; ``.svg``/``.png``/``.pdf`` need the Graphviz ``dot`` program
and raise :class:`RenderError` saying so when it is missing.
"""

from __future__ import annotations

import html
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import graphviz

from motiontree.tree import Node, Tree

#: fill colour per status name (IDLE: white; a node missing from the recording: grey)
STATUS_COLOURS: dict[str, str] = {
    "RUNNING": "#f7dc6f",
    "SUCCESS": "#82e0aa",
    "FAILURE": "#f1948a",
    "IDLE": "#ffffff",
}
UNKNOWN_COLOUR = "#d5d8dc"
FORMATS = ("dot", "gv", "svg", "png", "pdf")


class RenderError(Exception):
    """The picture cannot be produced: unknown output format or no ``dot`` program."""


def _esc(text: str) -> str:
    return html.escape(text, quote=True)


def _conditions(node: Node) -> list[str]:
    out: list[str] = []
    for field in ("pre", "hold", "post"):
        for c in getattr(node, field):
            # a list of conditions ("all of") reads better one per line, as in Fig. 6
            parts = getattr(c, "children", None) if type(c).__name__ == "All" else None
            out.extend(f"{field}: {p}" for p in (parts or (c,)))
    return out


def _fields(node: Node) -> list[str]:
    hook = getattr(node, "motion_contributions", None)
    if node.kind != "primitive" or not callable(hook):
        return []
    try:
        contributions = hook({**node.consts, **node.effective_params()})
    except Exception:  # drawing never fails on a malformed contribution; check reports it
        return ["(invalid motion fields)"]
    return [" ".join(f"{k}={_short(v)}" for k, v in c.fields.items()) for c in contributions]


def _short(v: Any) -> str:
    if isinstance(v, tuple | list):
        return "(" + ",".join(_short(x) for x in v) + ")"
    return f"{v:.4g}" if isinstance(v, float) else str(v)


def label_rows(node: Node) -> list[tuple[str, str, str]]:
    """The rows of a node's label in the paper's notation, as plain ``(role, text, args)``:
    ``name``; ``symbol`` (a compound skill's processor symbol, ``args`` its arguments);
    ``decorator`` (a decorator's symbol and arguments, first) and ``decorated`` (its own
    name when it differs); ``procedure``; ``impl`` (a primitive's class when it differs from
    its name); ``fields`` (the Table I fields a primitive contributes); ``condition``
    (``pre: ...``). The Graphviz label and the live monitor's outline
    (:mod:`motiontree.monitor`) are both drawn from these."""
    rows = [("name", node.name, "")]
    proc = getattr(node, "processor", None)
    args = ", ".join(f"{k}={v}" for k, v in proc.args().items()) if proc is not None else ""
    if node.kind == "skill" and proc is not None:
        rows.append(("symbol", proc.symbol, args))
    elif node.kind == "decorator" and proc is not None:
        rows = [("decorator", proc.symbol, args)]
        if node.name != proc.name:
            rows.append(("decorated", node.name, ""))
    elif node.kind == "procedure":
        rows.append(("procedure", f"procedure {node.skill_type}", ""))
    else:
        impl = type(node).__name__
        if impl != node.name:
            rows.append(("impl", impl, ""))
        rows.extend(("fields", f, "") for f in _fields(node))
    rows.extend(("condition", c, "") for c in _conditions(node))
    return rows


def _label(node: Node) -> str:
    out = []
    for role, text, args in label_rows(node):
        t = _esc(text)
        with_args = f" ({_esc(args)})" if args else ""
        if role == "name":
            out.append(f"<B>{t}</B>")
        elif role == "symbol":
            out.append(f'<FONT POINT-SIZE="18">{t}</FONT>{with_args}')
        elif role == "decorator":
            out.append(f"<B>{t}</B>{with_args}")
        elif role == "procedure":
            out.append(f"<I>{t}</I>")
        elif role == "impl":
            out.append(f'<FONT POINT-SIZE="10"><I>{t}</I></FONT>')
        elif role in ("fields", "condition"):
            out.append(f'<FONT POINT-SIZE="9">{t}</FONT>')
        else:  # decorated
            out.append(t)
    return "<" + "<BR/>".join(out) + ">"


def tree_graph(
    tree: Tree,
    *,
    statuses: Mapping[str, str] | None = None,
    title: str | None = None,
    element_ids: bool = False,
) -> graphviz.Digraph:
    """The :class:`graphviz.Digraph` of ``tree``; ``statuses`` maps node paths to status
    names (``RUNNING``/``SUCCESS``/``FAILURE``/``IDLE``) and colours the nodes.
    ``element_ids``: the i-th node of ``tree.nodes()`` is the SVG element ``id="node-i"``
    (the live monitor colours it by that id)."""
    g = graphviz.Digraph(name=tree.root.name)
    g.attr(rankdir="TB", nodesep="0.25", ranksep="0.45", fontname="Helvetica")
    g.attr("node", fontname="Helvetica", fontsize="12")
    if title:
        g.attr(label=title, labelloc="t", fontsize="14")
    ids: dict[str, str] = {}
    for i, node in enumerate(tree.nodes()):
        nid = f"n{i}"
        ids[node.path] = nid
        shape, style = {
            "skill": ("box", "rounded,filled"),
            "decorator": ("hexagon", "filled"),
            "procedure": ("box", "rounded,dashed,filled"),
        }.get(node.kind, ("box", "filled"))
        fill = "#ffffff"
        if statuses is not None:
            status = statuses.get(node.path)
            fill = (
                STATUS_COLOURS.get(str(status).upper(), UNKNOWN_COLOUR)
                if status
                else UNKNOWN_COLOUR
            )
        extra = {"id": f"node-{i}"} if element_ids else {}
        g.node(
            nid,
            label=_label(node),
            shape=shape,
            style=style,
            fillcolor=fill,
            tooltip=node.path,
            **extra,
        )
        if node.parent is not None:
            g.edge(ids[node.parent.path], nid, arrowhead="none")
    if statuses is not None:
        with g.subgraph(name="cluster_legend") as lg:
            lg.attr(label="status", fontsize="10", style="dashed")
            for name, colour in (*STATUS_COLOURS.items(), ("not recorded", UNKNOWN_COLOUR)):
                lg.node(
                    f"legend_{name}",
                    label=name.lower(),
                    shape="box",
                    style="filled",
                    fillcolor=colour,
                    fontsize="9",
                )
    return g


def render_tree(
    tree: Tree,
    out: str | Path,
    *,
    statuses: Mapping[str, str] | None = None,
    title: str | None = None,
) -> Path:
    """Write the picture to ``out``; the format is its suffix (``.dot``/``.gv`` source,
    ``.svg``/``.png``/``.pdf`` through the ``dot`` program). :class:`RenderError` when the
    format is unknown, ``dot`` is missing or fails, or ``out`` cannot be written."""
    path = Path(out)
    fmt = path.suffix.lstrip(".").lower()
    if fmt not in FORMATS:
        raise RenderError(
            f"{path}: unknown output format {path.suffix!r}; use one of "
            f"{', '.join('.' + f for f in FORMATS)}"
        )
    g = tree_graph(tree, statuses=statuses, title=title)
    if fmt in ("dot", "gv"):
        _write(path, g.source.encode("utf-8"))
        return path
    try:
        data = g.pipe(format=fmt)
    except graphviz.ExecutableNotFound:
        raise RenderError(
            f"{path}: writing .{fmt} needs the Graphviz 'dot' program, which is not "
            "installed (apt-get install graphviz, or brew install graphviz); "
            "-o FILE.dot works without it"
        ) from None
    except graphviz.CalledProcessError as e:
        raise RenderError(f"{path}: dot failed: {e.stderr!r}") from None
    _write(path, data)
    return path


def _write(path: Path, data: bytes) -> None:
    # a missing folder or a read-only file is bad input, reported like the others
    try:
        path.write_bytes(data)
    except OSError as e:
        raise RenderError(f"{path}: cannot write: {e.strerror or e}") from None

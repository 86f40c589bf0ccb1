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


def _label(node: Node) -> str:
    rows = [f"<B>{_esc(node.name)}</B>"]
    proc = getattr(node, "processor", None)
    args = ", ".join(f"{k}={v}" for k, v in proc.args().items()) if proc is not None else ""
    if node.kind == "skill" and proc is not None:
        symbol = f'<FONT POINT-SIZE="18">{_esc(proc.symbol)}</FONT>'
        rows.append(symbol + (f" ({_esc(args)})" if args else ""))
    elif node.kind == "decorator" and proc is not None:
        rows = [f"<B>{_esc(proc.symbol)}</B>" + (f" ({_esc(args)})" if args else "")]
        if node.name != proc.name:
            rows.append(_esc(node.name))
    elif node.kind == "procedure":
        rows.append(f"<I>procedure {_esc(node.skill_type)}</I>")
    else:
        impl = type(node).__name__
        if impl != node.name:
            rows.append(f'<FONT POINT-SIZE="10"><I>{_esc(impl)}</I></FONT>')
        rows.extend(f'<FONT POINT-SIZE="9">{_esc(f)}</FONT>' for f in _fields(node))
    rows.extend(f'<FONT POINT-SIZE="9">{_esc(c)}</FONT>' for c in _conditions(node))
    return "<" + "<BR/>".join(rows) + ">"


def tree_graph(
    tree: Tree, *, statuses: Mapping[str, str] | None = None, title: str | None = None
) -> graphviz.Digraph:
    """The :class:`graphviz.Digraph` of ``tree``; ``statuses`` maps node paths to status
    names (``RUNNING``/``SUCCESS``/``FAILURE``/``IDLE``) and colours the nodes."""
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
        g.node(nid, label=_label(node), shape=shape, style=style, fillcolor=fill, tooltip=node.path)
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

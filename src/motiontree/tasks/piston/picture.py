"""Pictures of a tree: Graphviz DOT source, an indented text picture, and a PNG.

The PNG is drawn by Graphviz's ``dot`` when it is installed, else by matplotlib with a
simple layered layout (each leaf gets a column, a parent sits over its children), so the
demo always produces a picture.
"""

from __future__ import annotations

import shutil
from pathlib import Path

from motiontree.tree import Tree
from motiontree.tree.node import Node


def _conditions(node: Node) -> list[str]:
    """One line per elementary pre-condition ("all of" lists are flattened)."""
    lines: list[str] = []
    for c in node.pre:
        parts = getattr(c, "children", None)
        for part in parts if parts else [c]:
            lines.append(str(part).replace("distance_", "dist_"))
    return lines


def _label(node: Node) -> str:
    proc = node.processor_name
    head = node.name if proc is None or proc == node.name else f"{node.name}\n[{proc}]"
    if node.kind == "primitive" and node.skill_type != node.name:
        head = f"{node.name}\n({node.skill_type})"
    pre = _conditions(node)
    return head + "".join(f"\n{line}" for line in pre)


def tree_dot(tree: Tree) -> str:
    """Graphviz DOT source of the tree (top-down; pre-conditions under the names)."""
    lines = ["digraph Insert {", '  node [shape=box, fontname="Helvetica", fontsize=10];']
    ids = {n.path: f"n{i}" for i, n in enumerate(tree.nodes())}
    for n in tree.nodes():
        label = _label(n).replace('"', r"\"").replace("\n", r"\n")
        shape = "ellipse" if n.kind == "primitive" else "box"
        lines.append(f'  {ids[n.path]} [label="{label}", shape={shape}];')
    for n in tree.nodes():
        for c in n.children:
            lines.append(f"  {ids[n.path]} -> {ids[c.path]};")
    lines.append("}")
    return "\n".join(lines) + "\n"


def tree_text(tree: Tree) -> str:
    """An indented text picture, one node per line, with pre-conditions."""
    out: list[str] = []

    def walk(n: Node, prefix: str, last: bool, root: bool) -> None:
        branch = "" if root else ("└── " if last else "├── ")
        proc = f" [{n.processor_name}]" if n.processor_name else ""
        pre = f"   pre: {' and '.join(_conditions(n))}" if n.pre else ""
        out.append(f"{prefix}{branch}{n.name}{proc}{pre}")
        child_prefix = prefix if root else prefix + ("    " if last else "│   ")
        for i, c in enumerate(n.children):
            walk(c, child_prefix, i == len(n.children) - 1, False)

    walk(tree.root, "", True, True)
    return "\n".join(out) + "\n"


def render_tree_png(tree: Tree, path: str | Path) -> Path:
    """Write a PNG picture of the tree (Graphviz ``dot`` if present, else matplotlib)."""
    out = Path(path)
    if shutil.which("dot") is not None:
        import graphviz

        try:
            graphviz.Source(tree_dot(tree)).render(outfile=str(out), format="png", cleanup=True)
            return out
        except (graphviz.ExecutableNotFound, graphviz.CalledProcessError):
            pass  # a broken Graphviz install: draw it ourselves
    return _render_matplotlib(tree, out)


def _render_matplotlib(tree: Tree, out: Path) -> Path:
    from matplotlib.figure import Figure

    xs: dict[str, float] = {}
    depth: dict[str, int] = {}
    next_leaf = [0.0]

    def place(n: Node, d: int) -> float:
        depth[n.path] = d
        if not n.children:
            xs[n.path] = next_leaf[0]
            next_leaf[0] += 1.0
        else:
            kids = [place(c, d + 1) for c in n.children]
            xs[n.path] = (kids[0] + kids[-1]) / 2
        return xs[n.path]

    place(tree.root, 0)
    width = max(next_leaf[0], 1.0)
    levels = max(depth.values()) + 1
    fig = Figure(figsize=(max(6.0, 2.8 * width), 1.6 * levels + 0.5), dpi=150)
    ax = fig.subplots()
    ax.set_axis_off()
    for n in tree.nodes():
        for c in n.children:
            ax.plot(
                [xs[n.path], xs[c.path]],
                [-depth[n.path], -depth[c.path]],
                color="0.5",
                linewidth=0.8,
                zorder=1,
            )
    for n in tree.nodes():
        style = "round,pad=0.3" if n.kind == "primitive" else "square,pad=0.3"
        face = {"primitive": "#E8F0FA", "decorator": "#F2F2F2"}.get(n.kind, "#FFF4E0")
        # "$name" thresholds must not switch matplotlib into math mode
        ax.text(
            xs[n.path],
            -depth[n.path],
            _label(n).replace("$", r"\$"),
            ha="center",
            va="center",
            fontsize=6.5,
            zorder=2,
            bbox={"boxstyle": style, "facecolor": face, "edgecolor": "0.3"},
        )
    ax.set_xlim(-0.7, width - 0.3)
    ax.set_ylim(-levels + 0.4, 0.6)
    fig.savefig(out, bbox_inches="tight")
    return out

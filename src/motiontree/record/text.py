"""An indented text picture of a tree, with pre-conditions (for terminals and Markdown).

The graphical picture in the paper's notation is :func:`motiontree.record.render.render_tree`.
"""

from __future__ import annotations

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

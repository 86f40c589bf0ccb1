"""Import BehaviorTree.CPP v4 XML onto motiontree nodes (parsed with defusedxml).

Control nodes and decorators are mapped onto ours (``docs/interop.md``), leaves onto the
registered primitive of the same ID, ``{key}`` ports onto blackboard remaps, literal ports
onto param values (typed by the primitive's ParamSpec). Every problem — unknown ID, unknown
port, a value that does not fit, an unsupported construct (scripts, SubTree ports) — is an
:class:`InteropError` naming the file, line, element and attribute.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from motiontree.interop.btcpp_ids import (
    BTCPP_BUILTINS,
    EXPLICIT,
    PROCEDURE,
    processor_ids,
    supported_ids,
)
from motiontree.interop.btcpp_nodes import NodeMapper
from motiontree.interop.errors import InteropError
from motiontree.interop.xml import MAX_XML_FILE_BYTES, Elem, parse_xml
from motiontree.tree import Node, Registry, Tree, TreeDefinitionError
from motiontree.tree.loader import paused_gc
from motiontree.tree.yaml_marks import MAX_EXPANDED_NODES, decode_error_line


def load_btcpp(
    path: str | Path,
    registry: Registry,
    *,
    world: Any = None,
    max_bytes: int = MAX_XML_FILE_BYTES,
    max_nodes: int = MAX_EXPANDED_NODES,
) -> Tree:
    """Load a BT.CPP v4 XML file; see :func:`load_btcpp_text`. A file larger than
    ``max_bytes`` is refused unread."""
    p = Path(path)
    try:
        size = p.stat().st_size
        if size > max_bytes:  # bounded memory and time: never parse a huge file
            raise InteropError(
                f"XML file is {size} bytes, more than {max_bytes} (max_bytes)", file=str(p)
            )
        text = p.read_text(encoding="utf-8")
    except OSError as e:
        raise InteropError(f"cannot read XML file: {e.strerror}", file=str(p)) from None
    except UnicodeDecodeError as e:
        raise InteropError(
            f"not UTF-8 text (byte {e.start}): BT.CPP XML files must be UTF-8",
            file=str(p),
            line=decode_error_line(e),
        ) from None
    return load_btcpp_text(
        text, registry, file=str(p), world=world, max_bytes=max_bytes, max_nodes=max_nodes
    )


def load_btcpp_text(
    text: str,
    registry: Registry,
    *,
    file: str = "<string>",
    world: Any = None,
    max_bytes: int = MAX_XML_FILE_BYTES,
    max_nodes: int = MAX_EXPANDED_NODES,
) -> Tree:
    """Build a :class:`~motiontree.tree.Tree` from BT.CPP v4 XML text. Refused: a text of
    more than ``max_bytes`` (UTF-8), and a tree whose SubTrees expand to more than
    ``max_nodes`` nodes (a few KB of SubTrees referencing SubTrees 10 times each reach
    billions) — counted before any node is built."""
    if len(text) > max_bytes:
        raise InteropError(f"XML text is more than {max_bytes} bytes (max_bytes)", file=file)
    with paused_gc():
        return _Importer(file, registry, max_nodes).run(parse_xml(text, file), world)


class _Importer(NodeMapper):
    """One import of a document: the ``<root>`` level, node dispatch and SubTrees."""

    def __init__(self, file: str, registry: Registry, max_nodes: int = MAX_EXPANDED_NODES) -> None:
        super().__init__(file, registry)
        #: BT.CPP ID -> the registered processors (built-in and the user's) it names
        self.processors = processor_ids(registry)
        self.max_nodes = max_nodes

    # ------------------------------------------------------------------ document
    def run(self, root: Elem, world: Any) -> Tree:
        main, bt = self.main_tree(root)
        self.check_expansion(main)
        tree_params = self.specs(bt, "")
        keys = {s.name for s in tree_params}
        root_node = self.node(bt.children[0], "", keys, (main,))
        try:
            return Tree(
                root_node, world=world, params={s.name: s for s in tree_params}, file=self.file
            )
        except TreeDefinitionError as e:
            raise InteropError(
                e.reason,
                file=self.file,
                line=bt.children[0].line,
                node_path=e.node_path,
                field=e.field,
            ) from None

    def main_tree(self, root: Elem) -> tuple[str, Elem]:
        """Check the ``<root>`` level, index its BehaviorTrees; the main one's ID and element."""
        if root.tag != "root":
            raise self.err(root, "the document element must be <root>")
        fmt = root.attrs.get("BTCPP_format")
        if fmt != "4":
            raise self.err(
                root, f'only BTCPP_format="4" is supported, got {fmt!r}', field="BTCPP_format"
            )
        for el in root.children:
            if el.tag == "BehaviorTree":
                tid = el.attrs.get("ID")
                if not tid:
                    raise self.err(el, "a BehaviorTree needs an ID", field="ID")
                if tid in self.trees:
                    raise self.err(el, f"duplicate BehaviorTree ID {tid!r}", field="ID")
                self.trees[tid] = el
            elif el.tag not in ("TreeNodesModel", "include"):
                raise self.err(el, "unexpected element under <root>")
            elif el.tag == "include":
                raise self.err(el, "<include> is not supported: merge the files first")
        if not self.trees:
            raise self.err(root, "no <BehaviorTree> in the document")
        main = root.attrs.get("main_tree_to_execute") or next(iter(self.trees))
        if main not in self.trees:
            raise self.err(
                root,
                f"main_tree_to_execute {main!r} is not a BehaviorTree ID",
                field="main_tree_to_execute",
            )
        bt = self.trees[main]
        if len(bt.children) != 1:
            raise self.err(bt, f"a BehaviorTree has exactly one root node, got {len(bt.children)}")
        return main, bt

    def check_expansion(self, main: str) -> None:
        """Refuse a main tree whose SubTrees expand to more than ``max_nodes`` nodes: the
        expanded size of every BehaviorTree, computed once each over the element tree (a
        recursive or unknown SubTree is left to :meth:`subtree`, which names it)."""
        sizes: dict[str, int] = {}
        active: set[str] = set()

        def size(tid: str) -> int:  # recursion depth: the SubTree nesting, not the nodes
            if tid in sizes:
                return sizes[tid]
            if tid in active or tid not in self.trees:
                return 1
            active.add(tid)
            total = 0
            stack = list(self.trees[tid].children)
            while stack:
                el = stack.pop()
                if el.tag == "SubTree" or (el.tag in EXPLICIT and el.attrs.get("ID") == "SubTree"):
                    sub = el.attrs.get("ID", "") if el.tag == "SubTree" else ""
                    total += size(sub)
                else:
                    total += 1
                    stack.extend(el.children)
                if total > self.max_nodes:
                    raise self.err(
                        el,
                        f"the SubTrees of {main!r} expand to more than {self.max_nodes} "
                        f"nodes (here, in {tid!r}); a tree of SubTrees that reference "
                        "SubTrees grows exponentially (load_btcpp's max_nodes raises the limit)",
                        "",
                        "ID",
                    )
            active.discard(tid)
            sizes[tid] = total
            return total

        size(main)

    # ------------------------------------------------------------------ nodes
    def node(self, el: Elem, prefix: str, keys: set[str], stack: tuple[str, ...]) -> Node:
        tag = el.tag
        if tag in EXPLICIT:
            tag = el.attrs.get("ID", "")
            if not tag:
                raise self.err(el, f"<{el.tag}> needs an ID", prefix, "ID")
        name = el.attrs.get("name") or tag
        path = f"{prefix}/{name}" if prefix else name
        if tag == "SubTree":
            return self.subtree(el, prefix, keys, stack)
        if tag == PROCEDURE:
            return self.procedure(el, name, path, keys, stack)
        classes = self.processors.get(tag)
        if classes:
            return self.control(el, tag, name, path, keys, stack, classes)
        if tag in self.registry:
            return self.leaf(el, tag, name, path, keys)
        if tag in BTCPP_BUILTINS:
            raise self.err(
                el,
                f"BT.CPP node {tag!r} has no motiontree equivalent (supported: "
                f"{', '.join(supported_ids(self.registry))})",
                path,
                "ID",
            )
        raise self.err(
            el,
            f"unknown node ID {tag!r}; registered primitives: {self.registry.names()} "
            "(a control node of your own: register its Processor)",
            path,
            "ID",
        )

    def subtree(self, el: Elem, prefix: str, keys: set[str], stack: tuple[str, ...]) -> Node:
        tid = el.attrs.get("ID", "")
        ports = [a for a in el.attrs if a not in ("ID", "name", "_autoremap")]
        if ports:
            raise self.err(
                el,
                f"SubTree port remapping is not supported (ports {ports}); "
                'use _autoremap="true" or inline the tree',
                prefix,
                ports[0],
            )
        if tid not in self.trees:
            raise self.err(el, f"unknown SubTree ID {tid!r}", prefix, "ID")
        if tid in stack:
            raise self.err(el, f"recursive SubTree {' -> '.join((*stack, tid))}", prefix, "ID")
        body = self.trees[tid]
        if len(body.children) != 1:
            raise self.err(body, "a BehaviorTree has exactly one root node", prefix)
        return self.node(body.children[0], prefix, keys, (*stack, tid))

"""Import BehaviorTree.CPP v4 XML onto motiontree nodes (parsed with defusedxml).

Control nodes and decorators are mapped onto ours (``docs/interop.md``), leaves onto the
registered primitive of the same ID, ``{key}`` ports onto blackboard remaps, literal ports
onto param values (typed by the primitive's ParamSpec). Every problem — unknown ID, unknown
port, a value that does not fit, an unsupported construct (scripts, SubTree ports) — is an
:class:`InteropError` naming the file, line, element and attribute.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from motiontree.interop.btcpp_hooks import BtcppHooks
from motiontree.interop.btcpp_ids import (
    BTCPP_BUILTINS,
    EXPLICIT,
    PROCEDURE,
    SCRIPT_ATTRS,
    element_id,
    processor_ids,
    supported_ids,
)
from motiontree.interop.btcpp_nodes import NodeMapper
from motiontree.interop.btcpp_runtime import Scoped, pointer
from motiontree.interop.btcpp_script import ScriptSyntaxError, parse_script
from motiontree.interop.errors import InteropError
from motiontree.interop.xml import MAX_XML_FILE_BYTES, Elem, parse_xml
from motiontree.tree import Node, Registry, Tree, TreeDefinitionError
from motiontree.tree.loader import paused_gc
from motiontree.tree.processor import Processor
from motiontree.tree.yaml_marks import MAX_EXPANDED_NODES, decode_error_line


def builtin_registry(registry: Registry) -> Registry:
    """``registry`` with BehaviorTree.CPP's built-in leaves, control nodes and decorators
    added (those it does not define itself): what the importer resolves IDs in."""
    from motiontree.interop.btcpp_controls import CONTROLS
    from motiontree.interop.btcpp_decorators import DECORATORS
    from motiontree.interop.btcpp_leaves import LEAVES

    extra = Registry()
    for leaf in LEAVES:
        if leaf.__name__ not in registry:
            extra.register(leaf, name=leaf.__name__)
    have = {cls for cls in registry.processors()}
    for proc in (*CONTROLS, *DECORATORS):
        if proc not in have and registry.processor(proc.name) is None:
            extra.register(proc)
    return registry.merged(extra)


def load_btcpp(
    path: str | Path,
    registry: Registry,
    *,
    world: Any = None,
    tree: str | None = None,
    include_root: str | Path | None = None,
    enums: Mapping[str, int] | None = None,
    max_bytes: int = MAX_XML_FILE_BYTES,
    max_nodes: int = MAX_EXPANDED_NODES,
) -> Tree:
    """Load a BT.CPP v4 XML file; see :func:`load_btcpp_text`. A file larger than
    ``max_bytes`` is refused unread. ``<include path="...">`` is read relative to the
    including file and must stay inside ``include_root`` (default: this file's folder)."""
    p = Path(path)
    text = read_xml(p, max_bytes)
    return load_btcpp_text(
        text,
        registry,
        file=str(p),
        world=world,
        tree=tree,
        include_root=include_root if include_root is not None else p.parent,
        enums=enums,
        max_bytes=max_bytes,
        max_nodes=max_nodes,
    )


def read_xml(p: Path, max_bytes: int = MAX_XML_FILE_BYTES) -> str:
    """The text of an XML file (InteropError when too large, unreadable or not UTF-8)."""
    try:
        size = p.stat().st_size
        if size > max_bytes:  # bounded memory and time: never parse a huge file
            raise InteropError(
                f"XML file is {size} bytes, more than {max_bytes} (max_bytes)", file=str(p)
            )
        return p.read_text(encoding="utf-8")
    except OSError as e:
        raise InteropError(f"cannot read XML file: {e.strerror}", file=str(p)) from None
    except UnicodeDecodeError as e:
        raise InteropError(
            f"not UTF-8 text (byte {e.start}): BT.CPP XML files must be UTF-8",
            file=str(p),
            line=decode_error_line(e),
        ) from None


_ATTR_VALUE = re.compile(r"""(=\s*)("[^"]*"|'[^']*')""")
_BARE_AMP = re.compile(r"&(?!(?:amp|lt|gt|quot|apos|#[0-9]+|#x[0-9a-fA-F]+);)")


def lenient(text: str) -> str:
    """BT.CPP's XML parser (tinyxml2) accepts a bare ``&`` and ``<`` inside attribute
    values (``_skipIf="a && b"``, ``code="x < 3"``), which XML forbids: they are escaped
    before parsing, lines kept (docs/interop.md, "Documents")."""

    def fix(m: re.Match[str]) -> str:
        v = m.group(2)
        return m.group(1) + _BARE_AMP.sub("&amp;", v).replace("<", "&lt;")

    return _ATTR_VALUE.sub(fix, text)


def load_btcpp_text(
    text: str,
    registry: Registry,
    *,
    file: str = "<string>",
    world: Any = None,
    tree: str | None = None,
    include_root: str | Path | None = None,
    enums: Mapping[str, int] | None = None,
    max_bytes: int = MAX_XML_FILE_BYTES,
    max_nodes: int = MAX_EXPANDED_NODES,
) -> Tree:
    """Build a :class:`~motiontree.tree.Tree` from BT.CPP v4 XML text: the BehaviorTree
    ``tree`` names, else the document's ``main_tree_to_execute``, else its only one.
    Refused: a text of more than ``max_bytes`` (UTF-8), and a tree whose SubTrees expand
    to more than ``max_nodes`` nodes (a few KB of SubTrees referencing SubTrees 10 times
    each reach billions) — counted before any node is built. ``include_root``: the folder
    ``<include>`` paths must stay in (None: includes are refused). ``enums``: the
    scripting enums of the application (BT.CPP's ``registerScriptingEnum``), name ->
    integer value; a name that is not an identifier, or a value that is not an int, is a
    ``ValueError``."""
    if len(text) > max_bytes:
        raise InteropError(f"XML text is more than {max_bytes} bytes (max_bytes)", file=file)
    root_dir = Path(include_root).resolve() if include_root is not None else None
    with paused_gc():
        imp = _Importer(file, registry, max_nodes, root_dir, max_bytes)
        imp.enums.update(_checked_enums(enums or {}))
        return imp.run(parse_xml(lenient(text), file), world, tree)


class _Importer(NodeMapper):
    """One import of a document: the ``<root>`` level, node dispatch and SubTrees."""

    def __init__(
        self,
        file: str,
        registry: Registry,
        max_nodes: int = MAX_EXPANDED_NODES,
        include_root: Path | None = None,
        max_bytes: int = MAX_XML_FILE_BYTES,
    ) -> None:
        super().__init__(file, builtin_registry(registry))
        #: BT.CPP ID -> the registered processors (built-in and the user's) it names
        self.processors = _bt_first(processor_ids(self.registry))
        self.max_nodes = max_nodes
        self.include_root = include_root
        self.max_bytes = max_bytes
        self.tree_files: dict[str, str] = {}
        self.included: set[Path] = set()
        self.enums: dict[str, int] = {}
        self.subtree_defaults: dict[str, dict[str, str]] = {}
        """BehaviorTree ID -> port -> default text, from the models' <SubTree> entries."""
        self.marks: list[tuple[Node, str, dict[str, str]]] = []
        """(root node, BehaviorTree ID, the SubTree element's attributes) per instance."""
        self.initial: dict[str, str] = {}
        """Keys a SubTree port gives a literal text."""

    def hooks(self, el: Elem, path: str) -> BtcppHooks | None:
        """The element's pre/post scripts, parsed in the current scope (a syntax error
        refuses the file, naming the attribute)."""
        attrs = [a for a in SCRIPT_ATTRS if a in el.attrs]
        if not attrs:
            return None
        scripts = {}
        for a in attrs:
            try:
                scripts[a] = parse_script(el.attrs[a], self.scope.key)
            except ScriptSyntaxError as e:
                raise self.err(el, f"script: {e}", path, a) from None
            self.entries.update(scripts[a].keys)
        return BtcppHooks(scripts, self.enums)

    # ------------------------------------------------------------------ document
    def run(self, root: Elem, world: Any, tree: str | None = None) -> Tree:
        main, bt = self.main_tree(root, tree)
        self.check_expansion(main)
        tree_params = self.specs(bt, "")
        keys = {s.name for s in tree_params}
        root_node = self.node(bt.children[0], "", keys, (main,))
        params = {s.name: s for s in tree_params}
        try:
            out = Tree(root_node, world=world, params=params, file=self.file)
        except TreeDefinitionError as e:
            raise InteropError(
                e.reason,
                file=self.file,
                line=bt.children[0].line,
                node_path=e.node_path,
                field=e.field,
            ) from None
        out.origin["btcpp"] = {
            "main": main,
            "subtrees": {n.path: (tid, attrs) for n, tid, attrs in self.marks},
            "ports": {n.path: texts for n, texts in self.port_texts},
        }
        board = out.blackboard
        for key in sorted(self.entries):  # the entries BT.CPP nodes and scripts name
            if key not in board.types:
                # a SubTree's literal port is a string-typed entry in BT.CPP
                kind = "str" if key in self.initial else "any"
                board.declare(key, kind, self.initial.get(key))
            elif key in self.initial:
                board.write(key, self.initial[key])
        return out

    def main_tree(self, root: Elem, wanted: str | None = None) -> tuple[str, Elem]:
        """Check the ``<root>`` level, index its BehaviorTrees (and those of the files it
        includes); the main one's ID and element, by BT.CPP's rules."""
        main = self.index(root, self.file)
        if wanted is not None:
            if wanted not in self.trees:
                raise self.err(
                    root, f"no BehaviorTree {wanted!r} (have {sorted(self.trees)})", "", "tree"
                )
            main = wanted
        elif main is None:
            if len(self.trees) != 1:
                raise self.err(
                    root,
                    f"{len(self.trees)} BehaviorTrees ({', '.join(sorted(self.trees))}) and no "
                    "main_tree_to_execute: name the one to run (tree=..., --tree ID)",
                    "",
                    "main_tree_to_execute",
                )
            main = next(iter(self.trees))
        elif main not in self.trees:
            raise self.err(
                root,
                f"main_tree_to_execute {main!r} is not a BehaviorTree ID",
                field="main_tree_to_execute",
            )
        bt = self.trees[main]
        if len(bt.children) != 1:
            raise self.err(bt, f"a BehaviorTree has exactly one root node, got {len(bt.children)}")
        return main, bt

    def index(self, root: Elem, file: str) -> str | None:
        """Index the BehaviorTrees of one document (following its includes); its
        ``main_tree_to_execute`` (None when it names none)."""
        if root.tag != "root":
            raise self.err(root, "the document element must be <root>")
        fmt = root.attrs.get("BTCPP_format")
        if fmt is None:
            self.warn(root, "has no BTCPP_format: read as format 4 (BT.CPP warns the same)")
        elif fmt == "3":
            raise self.err(
                root,
                'BTCPP_format="3" is BT.CPP 3 XML, which BT.CPP 4 reads differently (ports, '
                "SequenceStar, SubTreePlus): convert it with BT.CPP's convert_v3_to_v4.py",
                field="BTCPP_format",
            )
        elif fmt != "4":
            raise self.err(
                root, f'only BTCPP_format="4" is supported, got {fmt!r}', field="BTCPP_format"
            )
        ids = [el for el in root.children if el.tag == "BehaviorTree"]
        for el in root.children:
            if el.tag == "BehaviorTree":
                tid = el.attrs.get("ID")
                if not tid:
                    if len(ids) != 1:
                        raise self.err(el, "a BehaviorTree needs an ID", field="ID")
                    tid = "MainTree"  # BT.CPP's name for a document's only, ID-less tree
                if tid in self.trees:
                    raise self.err(el, f"duplicate BehaviorTree ID {tid!r}", field="ID")
                if tid in self.registry or tid in self.processors:
                    raise self.err(
                        el,
                        f"the BehaviorTree ID {tid!r} is the name of a registered node "
                        "(BT.CPP refuses it too)",
                        field="ID",
                    )
                self.trees[tid] = el
                self.tree_files[tid] = file
            elif el.tag == "include":
                self.include(el, file)
            elif el.tag == "TreeNodesModel":
                self.subtree_models(el)
            else:
                raise self.err(el, "unexpected element under <root>")
        if not self.trees:
            raise self.err(root, "no <BehaviorTree> in the document")
        return root.attrs.get("main_tree_to_execute") or None

    def subtree_models(self, model: Elem) -> None:
        """A model's ``<SubTree ID>`` entries: the defaults of their ports, which BT.CPP
        gives a SubTree instance that does not write them."""
        for decl in model.children:
            if decl.tag != "SubTree":
                continue
            if not decl.attrs.get("ID"):  # BT.CPP fails on it (a null string)
                raise self.err(decl, "a <SubTree> of the model needs an ID", field="ID")
            defaults = self.subtree_defaults.setdefault(decl.attrs["ID"], {})
            for port in decl.children:
                name, default = port.attrs.get("name"), port.attrs.get("default")
                if port.tag.endswith("_port") and name and default is not None:
                    defaults[name] = default

    def include(self, el: Elem, file: str) -> None:
        """``<include path="...">``: relative to the including file, inside the root."""
        rel = el.attrs.get("path", "")
        if not rel:
            raise self.err(el, "an <include> needs a path", field="path")
        if "ros_pkg" in el.attrs:
            raise self.err(el, "ros_pkg includes need ROS: not supported", field="ros_pkg")
        if self.include_root is None:
            raise self.err(
                el, "<include> in a text without include_root: nowhere to read it", field="path"
            )
        base = Path(file).parent if file != "<string>" else self.include_root
        target = (base / rel).resolve()
        if Path(rel).is_absolute() or not target.is_relative_to(self.include_root):
            raise InteropError(
                f"include {rel!r} is outside {self.include_root} (include_root allows more)",
                file=file,
                line=el.line,
                element="include",
                field="path",
            )
        if target in self.included:
            return  # BT.CPP reads a file once; its trees are already here
        self.included.add(target)
        sub = str(target)
        try:
            text = read_xml(target, self.max_bytes)
        except InteropError as e:  # named at the <include> of the file that includes it
            raise InteropError(
                f"include {rel!r}: {e.reason}",
                file=file,
                line=el.line,
                element="include",
                field="path",
            ) from None
        self.index(parse_xml(lenient(text), sub), sub)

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
        if tag == "ManualSelector":
            raise self.err(
                el,
                "ManualSelector asks a person at a terminal which child to tick (ncurses): "
                "an interactive node, not imported",
                path,
                "ID",
            )
        classes = self.processors.get(tag)
        if (
            tag == "ReactiveSequence"
            and sum(element_id(c) == "AsyncSequence" for c in el.children) > 1
        ):
            raise self.err(
                el, "A ReactiveSequence cannot have more than one async child (BT.CPP)", path
            )
        if classes:
            node: Node = self.control(el, tag, name, path, keys, stack, classes)
        elif tag in self.registry:
            node = self.leaf(el, tag, name, path, keys)
        else:
            return self.unknown(el, tag, path)
        scoped = getattr(node, "processor", node)
        if isinstance(scoped, Scoped):
            scoped.btcpp_scope(self.scope, self.enums)
            self.entries.update(scoped.keys_named())
        hooks = self.hooks(el, path)
        if hooks is not None:
            node.hooks = hooks
        return node

    def unknown(self, el: Elem, tag: str, path: str) -> Node:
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
        """A SubTree instance: its BehaviorTree inlined under its own blackboard scope
        (:mod:`motiontree.interop.btcpp_scope`): ``port="{key}"`` remaps to the parent's
        entry, ``port="text"`` is an entry of its own holding the text, ``_autoremap``."""
        tid = el.attrs.get("ID", "")
        if tid not in self.trees:
            raise self.err(el, f"unknown SubTree ID {tid!r}", prefix, "ID")
        if tid in stack:
            raise self.err(el, f"recursive SubTree {' -> '.join((*stack, tid))}", prefix, "ID")
        body = self.trees[tid]
        if len(body.children) != 1:
            raise self.err(body, "a BehaviorTree has exactly one root node", prefix)
        auto_text = el.attrs.get("_autoremap", "false")
        if auto_text not in ("true", "false", "1", "0"):
            raise self.err(el, f"_autoremap must be true or false, got {auto_text!r}", prefix)
        remaps: dict[str, str] = {}
        constants: dict[str, str] = {}
        written = {**self.subtree_defaults.get(tid, {}), **el.attrs}
        for port, text in written.items():
            if port in ("ID", "name") or port.startswith("_"):
                continue  # _autoremap, the scripts, _description, _uid, ...: not ports
            name = pointer(text, port)
            if name is None:
                constants[port] = text
            else:
                remaps[port] = name
        name = el.attrs.get("name") or tid
        path = f"{prefix}/{name}" if prefix else name
        outer, outer_file = self.scope, self.file
        inner = outer.child(path + "/", remaps, constants, auto_text in ("true", "1"))
        for port, text in constants.items():
            self.initial[inner.key(port)] = text
            self.entries.add(inner.key(port))
        hooks = self.hooks(el, prefix)  # the SubTree element's scripts, in the parent scope
        self.scope, self.file = inner, self.tree_files.get(tid, self.file)
        try:
            node = self.node(body.children[0], prefix, keys, (*stack, tid))
        finally:
            self.scope, self.file = outer, outer_file
        self.marks.append((node, tid, written))
        if hooks is not None:  # checked before the root's own, its post scripts run after
            inner_hooks = node.hooks
            if isinstance(inner_hooks, BtcppHooks):
                while inner_hooks.outer is not None:
                    inner_hooks = inner_hooks.outer
                inner_hooks.outer = hooks
            else:
                node.hooks = hooks
        return node


def _checked_enums(enums: Mapping[str, int]) -> dict[str, int]:
    out = {}
    for name, value in enums.items():
        if not (isinstance(name, str) and name.isidentifier()):
            raise ValueError(f"an enum name is an identifier, got {name!r}")
        if isinstance(value, bool) or not isinstance(value, int):
            raise ValueError(f"enum {name}: the value is an int, got {value!r}")
        out[name] = value
    return out


def _bt_first(ids: dict[str, list[type[Processor]]]) -> dict[str, list[type[Processor]]]:
    """Per ID, the processors that tick as BT.CPP's node first: one that declares a
    difference for the ID (SerialStar for SequenceWithMemory) is asked last."""
    return {
        tag: sorted(classes, key=lambda c: tag in c.btcpp.differs) for tag, classes in ids.items()
    }

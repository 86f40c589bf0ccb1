"""Stub nodes for a BehaviorTree.CPP file whose real nodes do not exist here yet, so that
any file can be loaded, checked and rendered (``motiontree btcpp stubs FILE.xml``).

:func:`stub_registry` reads the node IDs a document uses and declares one stub per ID the
registry does not know: from the file's ``<TreeNodesModel>`` where it declares the node
(its kind and ports), else from the ports the file writes on it. A leaf becomes a
:class:`StubLeaf` primitive (its ports are ``str`` params, every one optional), an element
with children a :class:`StubDecorator` (always one child) or a :class:`StubControl`.
"""

from __future__ import annotations

from collections.abc import Sequence as Seq
from pathlib import Path
from typing import TYPE_CHECKING, Any, ClassVar

from motiontree.interop.btcpp_ids import (
    BTCPP_BUILTINS,
    PROCEDURE,
    element_id,
    processor_ids,
)
from motiontree.interop.xml import Elem, parse_xml
from motiontree.tree import ParamSpec, Primitive, Registry, Status
from motiontree.tree.processor import Btcpp, Processor
from motiontree.tree.processors import Sequence
from motiontree.tree.status import RUNNING, SKIPPED

if TYPE_CHECKING:
    from motiontree.tree import Node, TickContext

_MODEL_KINDS = {
    "Action": "leaf",
    "Condition": "leaf",
    "Control": "control",
    "Decorator": "decorator",
}
_NOT_PORTS = frozenset({"name", "ID", "_description", "_uid", "_fullpath", "_autoremap"})


class StubLeaf(Primitive):
    """A stand-in for a user's BT.CPP action or condition: answers ``answer`` (SUCCESS)
    every tick; its ports are accepted and ignored."""

    answer: ClassVar[Status] = Status.SUCCESS
    btcpp_stateful: ClassVar[bool] = True

    def on_tick(self, ctx: TickContext) -> Status:
        return type(self).answer


class _Stub(Processor):
    """Its ports: the texts as written, exported back as they are."""

    __slots__ = ("texts",)
    btcpp_raw = True  # its ports are texts, {key} included

    def __init__(self, **texts: Any) -> None:
        self.texts = {k: str(v) for k, v in texts.items() if v is not None}

    def configure(self, **arguments: Any) -> None:
        pass

    def args(self) -> dict[str, object]:
        return dict(self.texts)

    def btcpp_attrs(self) -> dict[str, str]:
        return dict(self.texts)


class StubDecorator(_Stub):
    """A stand-in for a user's BT.CPP decorator: its child's status, as BT.CPP's
    ``SimpleDecoratorNode`` with a callback returning it."""

    __slots__ = ()
    is_decorator = True

    def check_children(self, n: int) -> None:
        if n != 1:
            raise ValueError(f"{self.name} is a decorator: exactly one child, got {n}")

    def tick(self, children: Seq[Node], ctx: TickContext) -> Status:
        s = children[0].tick(ctx)
        if s is not RUNNING and s is not SKIPPED:
            children[0].forget()
        return s


class StubControl(_Stub):
    """A stand-in for a user's BT.CPP control node: ticks like BT.CPP's ReactiveSequence
    (motiontree's Sequence; it has to do something, the real node decides what)."""

    __slots__ = ()

    def tick(self, children: Seq[Node], ctx: TickContext) -> Status:
        return _REACTIVE.tick(children, ctx)


_REACTIVE = Sequence()  # no state of its own: one serves every stub


def _walk(el: Elem) -> list[Elem]:
    out, stack = [], [el]
    while stack:
        e = stack.pop()
        out.append(e)
        stack.extend(e.children)
    return out


def _model(root: Elem) -> dict[str, tuple[str, list[str]]]:
    """ID -> (kind, port names) declared in the document's ``<TreeNodesModel>``."""
    out: dict[str, tuple[str, list[str]]] = {}
    for el in root.children:
        if el.tag != "TreeNodesModel":
            continue
        for decl in el.children:
            kind = _MODEL_KINDS.get(decl.tag)
            nid = decl.attrs.get("ID")
            if kind is None or not nid:
                continue
            ports = [
                p.attrs["name"]
                for p in decl.children
                if p.tag.endswith("_port") and p.attrs.get("name")
            ]
            out[nid] = (kind, ports)
    return out


def used_ids(root: Elem) -> dict[str, tuple[str, list[str]]]:
    """ID -> (kind, port names) of every node a document's BehaviorTrees use that is not a
    SubTree: the kind ``leaf``, ``decorator`` or ``control`` by its children (one child in
    every use: a decorator), the ports as written, in order of first use."""
    trees = {el.attrs.get("ID", "") for el in root.children if el.tag == "BehaviorTree"}
    kinds: dict[str, set[int]] = {}
    ports: dict[str, dict[str, None]] = {}
    for bt in root.children:
        if bt.tag != "BehaviorTree":
            continue
        for el in _walk(bt)[1:]:
            nid = element_id(el)
            if not nid or nid in ("SubTree", "SubTreePlus") or (el.tag == "SubTree"):
                continue
            if nid in trees and not el.children:
                continue  # BT.CPP 4: a tree ID used as an element is that SubTree
            kinds.setdefault(nid, set()).add(len(el.children))
            got = ports.setdefault(nid, {})
            for a in el.attrs:
                if a not in _NOT_PORTS and not (a.startswith("_") and not a.startswith("__")):
                    got[a] = None
    out = {}
    for nid, counts in kinds.items():
        kind = "leaf" if counts == {0} else "decorator" if counts == {1} else "control"
        out[nid] = (kind, list(ports[nid]))
    return out


def _documents(path: Path) -> list[Elem]:
    """The document at ``path`` and those it includes (inside its folder)."""
    root_dir = path.resolve().parent
    out, todo, seen = [], [path.resolve()], set()
    while todo:
        p = todo.pop()
        if p in seen or not p.is_relative_to(root_dir) or not p.is_file():
            continue
        seen.add(p)
        from motiontree.interop.btcpp_import import lenient, read_xml

        doc = parse_xml(lenient(read_xml(p)), str(p))
        out.append(doc)
        todo.extend(
            (p.parent / el.attrs["path"]).resolve()
            for el in doc.children
            if el.tag == "include" and el.attrs.get("path")
        )
    return out


def stub_specs(
    source: str | Path | Elem, registry: Registry | None = None, *, file: str = "<string>"
) -> dict[str, tuple[str, list[str]]]:
    """ID -> (kind, ports) of the stubs :func:`stub_registry` makes for ``source``."""
    if isinstance(source, Path):
        docs = _documents(source)
    else:
        docs = [source if isinstance(source, Elem) else parse_xml(source, file)]
    base = Registry().merged(registry) if registry is not None else Registry()
    from motiontree.interop.btcpp_import import builtin_registry

    full = builtin_registry(base)
    known = set(processor_ids(full)) | set(full.names()) | {PROCEDURE} | set(BTCPP_BUILTINS)
    out: dict[str, tuple[str, list[str]]] = {}
    for root in docs:
        used, model = used_ids(root), _model(root)
        for nid in {**used, **model}:
            if nid in known:
                continue
            kind = model[nid][0] if nid in model else used[nid][0]
            ports = [*model.get(nid, ("", []))[1], *used.get(nid, ("", []))[1]]
            old = out.get(nid, (kind, []))
            out[nid] = (kind, list(dict.fromkeys([*old[1], *ports])))
    return out


def stub_registry(
    source: str | Path | Elem,
    registry: Registry | None = None,
    *,
    leaf: type[Primitive] = StubLeaf,
    file: str = "<string>",
) -> Registry:
    """A registry holding ``registry``'s entries (none by default) and a stub for every node
    ID the document uses or its ``<TreeNodesModel>`` declares that neither it nor
    BT.CPP's built-ins provide (a built-in motiontree lacks is left to the importer, which
    names it). ``source`` is XML text, a path (its includes are read too) or a parsed
    document; ``leaf`` the base class of the leaf stubs (a test gives one answering
    scripted statuses). A model's declaration of a node wins over its use (a declared
    Control with one child stays a control)."""
    out = Registry().merged(registry) if registry is not None else Registry()
    for nid, (kind, ports) in stub_specs(source, registry, file=file).items():
        specs = tuple(ParamSpec(p, "str", description="stub port") for p in ports)
        if kind == "leaf":
            cls: type = type(nid, (leaf,), {"params": specs, "__module__": __name__})
            out.register(cls, name=nid)
        else:
            base = StubDecorator if kind == "decorator" else StubControl
            cls = type(
                f"Stub_{nid}",
                (base,),
                {
                    "__slots__": (),
                    "__module__": __name__,
                    "name": nid,
                    "arguments": specs,
                    "btcpp": Btcpp(nid, ports={p: p for p in ports}, custom=f"stub {nid}"),
                },
            )
            out.register(cls)
    return out

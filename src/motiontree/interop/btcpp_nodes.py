"""Mapping BT.CPP elements onto motiontree nodes, per kind: control nodes and decorators
onto the registered processor that claims their ID (``Processor.btcpp``; ``Parallel`` by
its counts), ``Procedure`` onto a procedure, leaves onto the registered primitive of the
same ID with ``{key}`` ports as remaps and literal ports as typed param values."""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import Any

from motiontree.interop.btcpp_ports import PortReader
from motiontree.interop.btcpp_runtime import Scoped, pointer
from motiontree.interop.btcpp_scope import ROOT, Scope
from motiontree.interop.values import decode, is_remap
from motiontree.interop.xml import Elem
from motiontree.tree import Node, ParamSpec, Primitive, Procedure, Registry, Skill
from motiontree.tree.processor import Processor

_SPECS: dict[type, dict[str, ParamSpec]] = {}


def _specs(cls: type[Primitive]) -> dict[str, ParamSpec]:
    """A primitive class's params by name, once per class (an import may have 100,000
    leaves of a few classes); read only."""
    got = _SPECS.get(cls)
    if got is None:
        got = _SPECS[cls] = {s.name: s for s in cls.params}
    return got


class NodeMapper(PortReader, ABC):
    """The importer's part that builds compound, parallel, decorator and leaf nodes."""

    def __init__(self, file: str, registry: Registry) -> None:
        super().__init__(file, registry)
        self.scope: Scope = ROOT
        """The BT.CPP blackboard scope of the element being mapped (its SubTree's)."""
        self.entries: set[str] = set()
        """Blackboard keys BT.CPP nodes, scripts and remaps name: declared "any"."""
        self.port_texts: list[tuple[Node, dict[str, str]]] = []
        """A leaf's ``{key}`` ports as written, where a SubTree scope resolved them."""

    @abstractmethod
    def node(self, el: Elem, prefix: str, keys: set[str], stack: tuple[str, ...]) -> Node:
        """Map element ``el`` (any node kind) under path ``prefix``."""

    def children(
        self, el: Elem, path: str, keys: set[str], stack: tuple[str, ...], exactly_one: bool = False
    ) -> list[Node]:
        if not el.children:
            raise self.err(el, "needs at least one child", path)
        if exactly_one and len(el.children) != 1:
            raise self.err(el, f"a decorator needs exactly one child, got {len(el.children)}", path)
        return [self.node(c, path, keys, stack) for c in el.children]

    def compound_parts(self, el: Elem, path: str, keys: set[str]) -> dict[str, Any]:
        specs = self.specs(el, path)
        spec_map = {s.name: s for s in specs}
        values = self.json_attr(el, "_mt_values", path) if "_mt_values" in el.attrs else {}
        remap = self.json_attr(el, "_mt_remap", path) if "_mt_remap" in el.attrs else {}
        for field, got in (("_mt_values", values), ("_mt_remap", remap)):
            if not isinstance(got, dict) or set(got) - set(spec_map):
                raise self.err(el, f"must map declared params {sorted(spec_map)}", path, field)
        for k, v in values.items():
            if not spec_map[k].check(v):
                raise self.err(
                    el, f"expected {spec_map[k].type}, got {v!r}", path, f"_mt_values.{k}"
                )
        visible = keys | set(spec_map)
        conds = self.conditions(el, path, visible)
        return {
            "specs": specs,
            "params": values,
            "remap": remap,
            **conds,
            "skill_type": el.attrs.get("_mt_type"),
            "keys": keys | {remap.get(n, n) for n in spec_map},
        }

    def procedure(
        self, el: Elem, name: str, path: str, keys: set[str], stack: tuple[str, ...]
    ) -> Node:
        self.check_attrs(el, path, set())
        parts = self.compound_parts(el, path, keys)
        kids = self.children(el, path, parts.pop("keys"), stack)
        return Procedure(name, kids, skill_type=parts["skill_type"] or name)

    def control(
        self,
        el: Elem,
        tag: str,
        name: str,
        path: str,
        keys: set[str],
        stack: tuple[str, ...],
        classes: list[type[Processor]],
    ) -> Node:
        """A control node or decorator: the first of ``classes`` (the processors that
        claim ``tag``) that accepts the element's attributes, with its ports as
        arguments; a warning when it ticks differently from BT.CPP's node."""
        proc = self.processor(el, tag, path, classes)
        parts = self.compound_parts(el, path, keys)
        kids = self.children(el, path, parts.pop("keys"), stack, exactly_one=proc.is_decorator)
        try:
            return Skill(name, proc, children=kids, **parts)
        except ValueError as e:  # the processor's check of its children (IfThenElse: 2 or 3)
            raise self.err(el, str(e), path, "children") from None

    def processor(self, el: Elem, tag: str, path: str, classes: list[type[Processor]]) -> Processor:
        """The processor of element ``el`` (see :meth:`control`): BT.CPP's own node where
        motiontree has one that ticks like it, else the nearest eBT processor (with a
        warning); ``_mt_processor`` (our export writes it) names the processor."""
        wanted = el.attrs.get("_mt_processor")
        if wanted is not None:
            named = [c for c in classes if c.name == wanted]
            if not named:
                raise self.err(
                    el,
                    f"_mt_processor {wanted!r} is none of {[c.name for c in classes]}",
                    path,
                    "_mt_processor",
                )
            classes = named
        fixed = list(dict.fromkeys(a for cls in classes for a in cls.btcpp.fixed))
        self.check_attrs(el, path, {*fixed, *(p for c in classes for p in c.btcpp.ports.values())})
        n = len(el.children)
        try:
            chosen = next((c for c in classes if c.btcpp_accepts(el.attrs, n)), None)
        except ValueError as e:
            attr, reason = e.args if len(e.args) == 2 else ("", str(e))
            raise self.err(el, reason, path, attr) from None
        if chosen is None:
            written = ", ".join(f"{a}={el.attrs.get(a, '(default)')}" for a in fixed)
            forms = "; ".join(c.btcpp.form or c.name for c in classes)
            raise self.err(
                el,
                f"{tag} with {written} (of {n} children) has no motiontree processor; "
                f"supported: {forms}",
                path,
                fixed[0] if fixed else "",
            )
        ports = chosen.btcpp.ports
        optional = {a.name for a in chosen.arguments if not a.required}
        # BT.CPP's own nodes and stubs: ports kept as written, read as BT.CPP reads them
        raw = issubclass(chosen, Scoped) or getattr(chosen, "btcpp_raw", False)
        args: dict[str, Any] = {}
        for arg, port in ports.items():
            text = el.attrs.get(port)
            if text is None:
                if arg in optional:
                    continue
                raise self.err(el, f"{tag} needs {port}", path, port)
            if is_remap(text) and not raw:
                raise self.err(el, f"{port} from the blackboard is not supported", path, port)
            try:
                args[arg] = chosen.port_value(arg, text)
            except ValueError as e:
                raise self.err(el, f"bad {port} {text!r}: {e}", path, port) from None
        try:
            proc = chosen(**args)
        except (TypeError, ValueError) as e:
            where = ",".join(ports.values())
            texts = ", ".join(repr(el.attrs.get(p, "(not written)")) for p in ports.values())
            raise self.err(el, f"bad {where} {texts}: {e}", path, where) from None
        note = proc.btcpp_difference(tag)
        if note:
            self.warn(el, note, path)
        return proc

    def leaf(self, el: Elem, tag: str, name: str, path: str, keys: set[str]) -> Node:
        cls = self.registry.get(tag)
        if el.children:  # never dropped silently: a control node is a Processor
            raise self.err(
                el,
                f"{tag} is a primitive (a leaf) and is given {len(el.children)} children; a "
                "control node or decorator of your own is a registered Processor subclass",
                path,
                "children",
            )
        specs = _specs(cls)
        self.check_attrs(el, path, set(specs))
        values: dict[str, Any] = {}
        remap: dict[str, str] = {}
        raw = getattr(cls, "btcpp_raw", False)  # BT.CPP's own leaves: ports as written
        for port, text in el.attrs.items():
            if port not in specs:
                continue
            if raw:
                values[port] = text
                continue
            if is_remap(text) or text.strip(" ") == "{=}":
                key = self.scope.key(pointer(text, port) or port)
                if key != port:
                    remap[port] = key
                continue
            try:
                values[port] = decode(text, specs[port])
            except ValueError as e:
                raise self.err(el, str(e), path, port) from None
        for pname, spec in specs.items():
            if (
                spec.required
                and pname not in values
                and pname not in el.attrs
                and pname not in keys
            ):
                raise self.err(el, f"missing required port {pname!r} ({spec.type})", path, pname)
        self.validate(cls, specs, values, remap, el, path)
        conds = self.conditions(el, path, keys | set(specs))
        try:
            node = cls(
                name, params=values, remap=remap, skill_type=el.attrs.get("_mt_type"), **conds
            )
        except Exception as e:
            raise self.err(el, f"{tag}: {e}", path) from None
        if self.scope.parent is not None:
            written = {
                p: t for p, t in el.attrs.items() if p in specs and pointer(t, p) is not None
            }
            if written:
                self.port_texts.append((node, written))
        return node

    def validate(
        self,
        cls: type[Primitive],
        specs: dict[str, ParamSpec],
        values: dict[str, Any],
        remap: dict[str, str],
        el: Elem,
        path: str,
    ) -> None:
        """The primitive's own check of its values (``validate_params``, as the YAML loader
        runs it): parameter validity is a load error in XML too (``duration_s="-5"``,
        ``v_max`` 0). A port bound to the blackboard is checked when ticked."""
        hook = getattr(cls, "validate_params", None)
        if hook is None:
            return
        probe = {
            k: None
            if (k in remap or (k not in values and k in el.attrs))
            else values.get(k, s.default)
            for k, s in specs.items()
        }
        try:
            problems = list(hook(probe) or ())
        except Exception as e:  # the hook itself failed: report, never crash the importer
            raise self.err(el, f"validate_params raised {type(e).__name__}: {e}", path) from None
        if problems:
            fld, reason = problems[0]
            raise self.err(el, reason, path, str(fld))

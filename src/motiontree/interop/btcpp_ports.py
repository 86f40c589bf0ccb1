"""Reading a BT.CPP element's attributes for the importer: ``json:`` values, the
``_mt_params`` declarations, the ``_mt_pre`` / ``_mt_post`` / ``_mt_hold`` conditions and
the check that every other attribute is a known port; each problem is an
:class:`InteropError` naming the file, line, element and attribute."""

from __future__ import annotations

import warnings
from typing import Any

from motiontree.interop.btcpp_ids import IGNORED, MT_ATTRS, SCRIPT_ATTRS
from motiontree.interop.errors import InteropError, InteropWarning
from motiontree.interop.values import NonFiniteJsonError, json_value
from motiontree.interop.xml import Elem
from motiontree.tree import ParamSpec, Registry

_COND_ATTRS = frozenset({"_mt_pre", "_mt_post", "_mt_hold"})


class PortReader:
    """The importer's state (file, registry, the document's trees) and attribute reading."""

    def __init__(self, file: str, registry: Registry) -> None:
        self.file = file
        self.registry = registry
        self.trees: dict[str, Elem] = {}

    def err(self, el: Elem, reason: str, path: str = "", field: str = "") -> InteropError:
        return InteropError(
            reason, file=self.file, line=el.line, element=el.tag, node_path=path, field=field
        )

    def warn(self, el: Elem, reason: str, path: str = "") -> None:
        """Warn (:class:`InteropWarning`) that ``el`` was mapped onto a processor that
        ticks differently from BT.CPP's node; the message locates it like an error."""
        where = f"{self.file}:{el.line}: " + (f"node {path}: " if path else "")
        # filename / lineno of the user's XML element: the warning points at their file
        warnings.warn_explicit(
            f"{where}<{el.tag}> {reason}",
            InteropWarning,
            filename=self.file,
            lineno=el.line,
            module="motiontree.interop",
        )

    def json_attr(self, el: Elem, name: str, path: str) -> Any:
        text = el.attrs[name]
        if not text.startswith("json:"):
            raise self.err(el, "expected a 'json:' value", path, name)
        try:
            return json_value(text[5:])
        except NonFiniteJsonError as e:
            raise self.err(el, str(e), path, f"{name}{e.where}") from None
        except ValueError as e:
            raise self.err(el, str(e), path, name) from None

    def specs(self, el: Elem, path: str) -> list[ParamSpec]:
        if "_mt_params" not in el.attrs:
            return []
        decls = self.json_attr(el, "_mt_params", path)
        if not isinstance(decls, dict):
            raise self.err(el, "expected a mapping name -> declaration", path, "_mt_params")
        out = []
        for name, decl in decls.items():
            try:
                if not isinstance(decl, dict):
                    raise ValueError("a declaration is a mapping")
                out.append(
                    ParamSpec(
                        str(name),
                        str(decl.get("type", "any")),
                        default=decl.get("default"),
                        required=bool(decl.get("required", False)),
                        description=str(decl.get("description", "")),
                        object_class=decl.get("class"),
                    )
                )
            except ValueError as e:
                raise self.err(el, str(e), path, f"_mt_params.{name}") from None
        return out

    def conditions(self, el: Elem, path: str, visible: set[str]) -> dict[str, list[Any]]:
        out: dict[str, list[Any]] = {"pre": [], "post": [], "hold": []}
        if _COND_ATTRS.isdisjoint(el.attrs):
            return out  # most elements: no import, no parsing (100,000-leaf imports)
        from motiontree.world.condition_spec import condition_from_spec

        for f in out:
            attr = f"_mt_{f}"
            if attr not in el.attrs:
                continue
            specs = self.json_attr(el, attr, path)
            if not isinstance(specs, list):
                specs = [specs]
            for spec in specs:
                try:
                    cond = condition_from_spec(spec)
                except Exception as e:
                    raise self.err(el, str(getattr(e, "reason", e)), path, attr) from None
                unknown = sorted(cond.param_names() - visible)
                if unknown:
                    raise self.err(el, f"condition names unknown param(s) {unknown}", path, attr)
                out[f].append(cond)
        return out

    def check_attrs(self, el: Elem, path: str, allowed: set[str]) -> None:
        for a in el.attrs:
            if a in SCRIPT_ATTRS:
                continue  # BT.CPP's pre/post scripts: btcpp_hooks
            if a.startswith("_") and not a.startswith("_mt_"):
                continue  # BT.CPP ignores attributes beginning with _ (reserved, never ports)
            if a not in allowed and a not in IGNORED and a not in MT_ATTRS:
                raise self.err(
                    el, f"unknown port {a!r}; expected one of {sorted(allowed)}", path, a
                )

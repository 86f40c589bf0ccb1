"""Skill definitions and param declarations of a tree file: the ``skills:`` entries are
collected (and checked) before any node is built, so a node can name a definition that
comes later in the file, and ``params:`` declarations become :class:`ParamSpec` scopes."""

from __future__ import annotations

from typing import Any

from motiontree.tree.build_state import (
    DEF_KEYS,
    PARAM_DECL_KEYS,
    BuildState,
    key_line,
    plain,
)
from motiontree.tree.params import ParamSpec


class Definitions(BuildState):
    """The builder's part that reads ``params:`` declarations and ``skills:`` definitions."""

    def _collect_def(self, name: str, d: Any, line: int) -> None:
        path = f"skills/{name}"
        if not isinstance(d, dict):
            self.err("a skill definition is a mapping", line=line, path=path)
            return
        self._check_keys(d, DEF_KEYS, path)
        if "primitive" in d and ("processor" in d or "children" in d):
            self.err(
                "a primitive has no processor or children",
                line=line,
                path=path,
                field="children" if "children" in d else "processor",
            )
        if "primitive" not in d and "processor" not in d:
            self.err("a skill definition needs 'primitive' or 'processor'", line=line, path=path)
        self.defs[name] = d
        stype = d.get("type", name)
        self.by_type.setdefault(str(stype), []).append(name)
        if "primitive" not in d:
            self.def_specs[name] = self._param_decls(
                d.get("params") or {}, path, key_line(d, "params")
            )

    def _param_decls(self, decls: Any, path: str, line: int) -> list[ParamSpec]:
        if not isinstance(decls, dict):
            self.err(
                "params must be a mapping name -> type or {type, default, ...}",
                line=line,
                path=path,
                field="params",
            )
            return []
        out = []
        for name, decl in decls.items():
            field = f"params.{name}"
            ln = key_line(decls, name)
            if isinstance(decl, str):
                decl = {"type": decl}
            if not isinstance(decl, dict):
                self.err(
                    "a param declaration is a type name or a mapping",
                    line=ln,
                    path=path,
                    field=field,
                )
                continue
            bad = set(decl) - PARAM_DECL_KEYS
            if bad:
                self.err(
                    f"unknown keys {sorted(map(str, bad))}; expected {sorted(PARAM_DECL_KEYS)}",
                    line=ln,
                    path=path,
                    field=field,
                )
            try:
                out.append(
                    ParamSpec(
                        str(name),
                        str(decl.get("type", "any")),
                        default=plain(decl.get("default")),
                        required=bool(decl.get("required", False)),
                        description=str(decl.get("description", "")),
                        object_class=decl.get("class"),
                    )
                )
            except ValueError as e:
                self.err(str(e), line=ln, path=path, field=field)
        return out

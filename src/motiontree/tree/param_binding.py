"""Binding a node's declared params at its call site: literal values (type-checked against
the :class:`ParamSpec`), remaps onto blackboard keys, required params, and one type per
blackboard key across the whole tree."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from motiontree.tree.build_state import BuildState, Spec, key_line, plain
from motiontree.tree.params import ParamSpec


class ParamBinding(BuildState):
    """The builder's part that checks ``params:`` values and ``remap:`` of a node."""

    def _values(
        self, specs: Mapping[str, ParamSpec], given: Any, path: str, line: int, field: str
    ) -> dict[str, Any]:
        if given is None:
            return {}
        if not isinstance(given, dict):
            self.err(f"{field} must be a mapping", line=line, path=path, field=field)
            return {}
        out = {}
        for name, v in given.items():
            ln = key_line(given, name)
            if name not in specs:
                self.err(
                    f"unknown param {name!r}; declared: {sorted(specs)}",
                    line=ln,
                    path=path,
                    field=f"{field}.{name}",
                )
                continue
            v = plain(v)
            if not specs[name].check(v):
                self.err(
                    f"expected {specs[name].type}, got {type(v).__name__} {v!r}",
                    line=ln,
                    path=path,
                    field=f"{field}.{name}",
                )
                continue
            out[str(name)] = v
        return out

    def _remap(self, specs: Mapping[str, ParamSpec], spec: Spec, path: str) -> dict[str, str]:
        given = spec.get("remap")
        if given is None:
            return {}
        if not isinstance(given, dict):
            self.err(
                "remap must be a mapping param -> blackboard key",
                line=key_line(spec, "remap"),
                path=path,
                field="remap",
            )
            return {}
        out = {}
        for name, key in given.items():
            if name not in specs:
                self.err(
                    f"unknown param {name!r}; declared: {sorted(specs)}",
                    line=key_line(given, name),
                    path=path,
                    field=f"remap.{name}",
                )
            elif not isinstance(key, str) or not key:
                self.err(
                    "a blackboard key is a non-empty string",
                    line=key_line(given, name),
                    path=path,
                    field=f"remap.{name}",
                )
            else:
                out[str(name)] = key
        return out

    def _finish_params(
        self,
        specs: Mapping[str, ParamSpec],
        values: dict[str, Any],
        remap: dict[str, str],
        path: str,
        line: int,
        keys: frozenset[str],
    ) -> None:
        for name, s in specs.items():
            key = remap.get(name, name)
            if s.required and name not in values and key not in keys:
                self.err(
                    f"missing required param {name!r} ({s.type})",
                    line=line,
                    path=path,
                    field=f"params.{name}",
                )
            if name in values:
                continue
            prev = self.key_types.get(key)
            if prev is not None and "any" not in (prev[0], s.type) and prev[0] != s.type:
                self.err(
                    f"blackboard key {key!r} is {prev[0]} at {prev[1]} but {s.type} here",
                    line=line,
                    path=path,
                    field=f"params.{name}",
                )
            elif prev is None or prev[0] == "any":
                self.key_types[key] = (s.type, path)
                self.key_specs[key] = s

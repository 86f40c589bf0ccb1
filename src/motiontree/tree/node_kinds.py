"""Node construction per kind: a primitive leaf (a registered :class:`Primitive` class), a
compound skill (a processor over children: a definition or an inline ``processor:`` node)
and a decorator (one child under a processor that takes numeric arguments)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from motiontree.tree.build_state import COND_FIELDS, INSTANCE_KEYS, Spec, key_line
from motiontree.tree.catalog import DECORATORS, PROCESSORS
from motiontree.tree.condition_builder import ConditionBuilding
from motiontree.tree.node import Node
from motiontree.tree.param_binding import ParamBinding
from motiontree.tree.params import ParamSpec
from motiontree.tree.processors import Processor
from motiontree.tree.skill import Skill
from motiontree.tree.yaml_marks import LocList


class NodeKinds(ParamBinding, ConditionBuilding):
    """The builder's part that builds primitive, compound and decorator nodes."""

    def _primitive(
        self,
        impl: str,
        d: Spec,
        spec: Spec,
        path: str,
        keys: frozenset[str],
        line: int,
        label: str,
    ) -> Node | None:
        if impl not in self.registry:
            self.err(
                f"unknown primitive {impl!r}; registered: {self.registry.names()}",
                line=key_line(d, "primitive"),
                path=path,
                field="primitive",
            )
            return None
        cls = self.registry.get(impl)
        specs = {s.name: s for s in cls.params}
        values = self._values(specs, d.get("params"), path, key_line(d, "params"), "params")
        values.update(
            self._values(specs, spec.get("params"), path, key_line(spec, "params"), "params")
        )
        remap = self._remap(specs, spec, path)
        self._finish_params(specs, values, remap, path, line, keys)
        conds = self._conds([d, spec] if d is not spec else [d], specs, values, path, keys)
        try:
            return cls(
                str(spec.get("name") or label),
                params=values,
                remap=remap,
                pre=conds["pre"],
                post=conds["post"],
                hold=conds["hold"],
                skill_type=str(d.get("type", label)),
            )
        except Exception as e:  # a user primitive's constructor rejected its arguments
            self.err(f"{impl}: {e}", line=line, path=path)
            return None

    def _processor_factory(self, d: Spec, path: str) -> tuple[str, Callable[[], Processor] | None]:
        """The ``processor:`` name of ``d`` and its factory (``None``: reported unknown)."""
        if "processor" not in d:  # neither primitive nor processor: reported where collected
            return "", None
        pname = d.get("processor")
        if not isinstance(pname, str):
            pname = repr(pname)  # the fuzzer found lists here; report them, never crash
        factory = PROCESSORS.get(pname)
        if factory is None:
            self.err(
                f"unknown processor {pname!r}; known: {sorted(PROCESSORS)}"
                + (" (decorators use 'decorator:')" if pname in DECORATORS else ""),
                line=key_line(d, "processor"),
                path=path,
                field="processor",
            )
        return pname, factory

    def _compound(
        self,
        d: Spec,
        spec: Spec,
        path: str,
        stack: tuple[str, ...],
        keys: frozenset[str],
        line: int,
        spec_list: list[ParamSpec],
        label: str | None,
    ) -> Node | None:
        if d is spec:  # inline anonymous compound
            self._check_keys(spec, frozenset({"processor", "name", "children", *COND_FIELDS}), path)
        else:
            self._check_keys(spec, INSTANCE_KEYS | {"skill"}, path)
        pname, factory = self._processor_factory(d, path)
        specs = {s.name: s for s in spec_list}
        values, remap = self._compound_params(d, spec, specs, path, line, keys)
        conds = self._conds([d, spec] if d is not spec else [d], specs, values, path, keys)
        children = self._children(
            d.get("children"),
            path,
            stack,
            keys | set(specs) | set(remap.values()),
            key_line(d, "children"),
        )
        if children is None or factory is None:
            return None
        if not children:
            self.err(f"{pname} needs at least one child", line=line, path=path, field="children")
            return None
        name = str(spec.get("name") or label or pname)
        return Skill(
            name,
            factory(),
            children=children,
            params=values,
            remap=remap,
            pre=conds["pre"],
            post=conds["post"],
            hold=conds["hold"],
            specs=spec_list,
            skill_type=str(d.get("type", name)),
        )

    def _compound_params(
        self,
        d: Spec,
        spec: Spec,
        specs: dict[str, ParamSpec],
        path: str,
        line: int,
        keys: frozenset[str],
    ) -> tuple[dict[str, Any], dict[str, str]]:
        """The values and remap of a compound's call site (an inline compound has none)."""
        values = self._values(
            specs,
            spec.get("params") if d is not spec else None,
            path,
            key_line(spec, "params"),
            "params",
        )
        remap = self._remap(specs, spec, path) if d is not spec else {}
        self._finish_params(specs, values, remap, path, line, keys)
        return values, remap

    def _children(
        self, items: Any, path: str, stack: tuple[str, ...], keys: frozenset[str], line: int
    ) -> list[Node] | None:
        if items is None:
            items = []
        if not isinstance(items, list):
            self.err("children must be a list", line=line, path=path, field="children")
            return None
        lines = items.item_lines if isinstance(items, LocList) else [line] * len(items)
        built = [self.node(c, path, stack, keys, ln) for c, ln in zip(items, lines, strict=True)]
        if any(b is None for b in built):
            return None
        return [b for b in built if b is not None]

    def _decorator_args(
        self, dname: str, spec: Spec, path: str, argtypes: dict[str, type]
    ) -> dict[str, Any]:
        """The decorator's numeric arguments that fit their type (the others are reported)."""
        args: dict[str, Any] = {}
        for a, t in argtypes.items():
            v = spec.get(a)
            ok = isinstance(v, int | float) and not isinstance(v, bool)
            if not ok or (t is int and not isinstance(v, int)):
                self.err(
                    f"{dname} needs {a} ({t.__name__}), got {v!r}",
                    line=key_line(spec, a),
                    path=path,
                    field=a,
                )
                continue
            args[a] = t(v)
        return args

    def _decorator(
        self,
        dname: str,
        spec: Spec,
        path: str,
        stack: tuple[str, ...],
        keys: frozenset[str],
        line: int,
    ) -> Node | None:
        entry = DECORATORS.get(dname)
        if entry is None:
            self.err(
                f"unknown decorator {dname!r}; known: {sorted(DECORATORS)}",
                line=line,
                path=path,
                field="decorator",
            )
            return None
        cls, argtypes = entry
        self._check_keys(
            spec, frozenset({"decorator", "name", "child", "children", *argtypes}), path
        )
        args = self._decorator_args(dname, spec, path, argtypes)
        items = [spec["child"]] if "child" in spec else spec.get("children")
        n = len(items) if isinstance(items, list) else 0
        if n != 1 or ("child" in spec and "children" in spec):
            self.err(
                f"decorator {dname} needs exactly one child, got {n}",
                line=line,
                path=path,
                field="child",
            )
            return None
        child = self._children(items, path, stack, keys, key_line(spec, "child"))
        if child is None or len(args) != len(argtypes):
            return None
        try:
            proc = cls(**args)
        except ValueError as e:
            self.err(str(e), line=line, path=path, field=",".join(argtypes))
            return None
        return Skill(str(spec.get("name") or dname), proc, children=child)

"""The tree-file builder: one pass over a parsed document that builds nodes and collects
every definition error (file, line, node path, field) instead of stopping at the first."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from motiontree.tree.catalog import DECORATORS, PROCESSORS
from motiontree.tree.errors import TreeDefinitionError
from motiontree.tree.node import Node
from motiontree.tree.params import ParamSpec
from motiontree.tree.registry import Registry
from motiontree.tree.skill import Procedure, Skill
from motiontree.tree.yaml_marks import LocDict, LocList, line_of

TOP_KEYS = frozenset({"params", "skills", "tree"})
COND_FIELDS = ("pre", "post", "hold")
Spec = dict[str, Any]  # a node / definition mapping from YAML (a LocDict when from a file)
INSTANCE_KEYS = frozenset({"name", "params", "remap", *COND_FIELDS})
DEF_KEYS = frozenset({"type", "primitive", "params", "processor", "children", *COND_FIELDS})
PARAM_DECL_KEYS = frozenset({"type", "default", "required", "description", "class"})


class Builder:
    """One pass over a document; collects errors instead of stopping at the first."""

    def __init__(self, file: str, registry: Registry, world: Any, cond: Any) -> None:
        self.file = file
        self.registry = registry
        self.world = world
        self.cond = cond
        self.errors: list[TreeDefinitionError] = []
        self.tree_params: dict[str, ParamSpec] = {}
        self.defs: dict[str, Spec] = {}
        self.def_specs: dict[str, list[ParamSpec]] = {}
        self.by_type: dict[str, list[str]] = {}
        self.key_types: dict[str, tuple[str, str]] = {}
        self.key_specs: dict[str, ParamSpec] = {}
        self.used: set[str] = set()

    def err(self, reason: str, *, line: int = 0, path: str = "", field: str = "") -> None:
        self.errors.append(
            TreeDefinitionError(reason, file=self.file, line=line, node_path=path, field=field)
        )

    # ------------------------------------------------------------------ document
    def build(self, doc: Any) -> Node | None:
        if not isinstance(doc, dict):
            self.err("a tree file is a mapping with 'skills' and 'tree'", line=line_of(doc, 1))
            return None
        for k in doc:
            if k not in TOP_KEYS:
                self.err(
                    f"unknown top-level key; expected {sorted(TOP_KEYS)}",
                    line=_kline(doc, k),
                    field=str(k),
                )
        if "params" in doc:
            for spec in self._param_decls(doc["params"], "<tree>", _kline(doc, "params")):
                self.tree_params[spec.name] = spec
                self.key_types[spec.name] = (spec.type, "<tree>")
                self.key_specs[spec.name] = spec
        skills = doc.get("skills") or {}
        if not isinstance(skills, dict):
            self.err(
                "'skills' must be a mapping name -> definition",
                line=_kline(doc, "skills"),
                field="skills",
            )
            skills = {}
        for name, d in skills.items():
            self._collect_def(str(name), d, _kline(skills, name))
        if "tree" not in doc:
            self.err("missing 'tree' (the root node)", line=line_of(doc, 1), field="tree")
            return None
        root = self.node(doc["tree"], "", (), frozenset(self.tree_params), _kline(doc, "tree"))
        # definitions the tree never instantiates are still checked, so errors do not wait
        # until someone uses them: as if instantiated at the root, so the tree-level params
        # are in scope (their conditions may read them); required params cannot be judged
        # there (no call site), so every other key counts as provided
        unused_scope = _AnyKey(self.tree_params)
        unused = [n for n in self.defs if n not in self.used]
        nested: set[str] = set()
        for n in unused:
            _skill_refs(self.defs[n], nested)
        # outermost first: a definition used only inside another unused one is then checked
        # in its place, with the enclosing definition's params in scope too
        for name in [n for n in unused if n not in nested] + [n for n in unused if n in nested]:
            if name not in self.used:
                self._skill(
                    name,
                    _as_loc({"skill": name}, _kline(skills, name)),
                    f"skills/{name}",
                    (),
                    unused_scope,
                    _kline(skills, name),
                )
        return root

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
                d.get("params") or {}, path, _kline(d, "params")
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
            ln = _kline(decls, name)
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
                        default=_plain(decl.get("default")),
                        required=bool(decl.get("required", False)),
                        description=str(decl.get("description", "")),
                        object_class=decl.get("class"),
                    )
                )
            except ValueError as e:
                self.err(str(e), line=ln, path=path, field=field)
        return out

    # ------------------------------------------------------------------ nodes
    def node(
        self, spec: Any, prefix: str, stack: tuple[str, ...], keys: frozenset[str], line: int
    ) -> Node | None:
        if isinstance(spec, str):
            spec = _as_loc({"skill": spec}, line)
        if not isinstance(spec, dict):
            self.err("a node is a skill name or a mapping", line=line, path=prefix or "<root>")
            return None
        line = line_of(spec, line)
        forms = [k for k in ("skill", "procedure", "processor", "decorator") if k in spec]
        if len(forms) != 1:
            self.err(
                "a node needs exactly one of skill / procedure / processor / decorator",
                line=line,
                path=prefix or "<root>",
                field=",".join(forms),
            )
            return None
        form = forms[0]
        label = spec.get(form)
        given = spec.get("name")
        if given is not None and not (isinstance(given, str) and given):
            self.err(
                f"a node name is a non-empty string, got {type(given).__name__} {given!r}",
                line=_kline(spec, "name"),
                path=f"{prefix}/{label}" if prefix else str(label),
                field="name",
            )
            return None
        name = str(given or label)
        path = f"{prefix}/{name}" if prefix else name
        if form == "skill":
            return self._skill(str(label), spec, path, stack, keys, line)
        if form == "procedure":
            return self._procedure(str(label), spec, path, stack, keys, line)
        if form == "processor":
            return self._compound(spec, spec, path, stack, keys, line, [], None)
        return self._decorator(str(label), spec, path, stack, keys, line)

    def _check_keys(self, spec: Spec, allowed: frozenset[str], path: str) -> None:
        for k in spec:
            if k not in allowed:
                self.err(
                    f"unknown key; expected one of {sorted(allowed)}",
                    line=_kline(spec, k),
                    path=path,
                    field=str(k),
                )

    def _skill(
        self,
        label: str,
        spec: Spec,
        path: str,
        stack: tuple[str, ...],
        keys: frozenset[str],
        line: int,
    ) -> Node | None:
        self._check_keys(spec, INSTANCE_KEYS | {"skill"}, path)
        if label in stack:
            self.err(
                f"cyclic skill reference: {' -> '.join((*stack, label))}",
                line=line,
                path=path,
                field="skill",
            )
            return None
        d = self.defs.get(label)
        self.used.add(label)
        if d is None:
            if label in self.registry:
                return self._primitive(label, _as_loc({}, line), spec, path, keys, line, label)
            known = sorted(set(self.defs) | set(self.registry))
            self.err(
                f"unknown skill {label!r}; known: {known}", line=line, path=path, field="skill"
            )
            return None
        if "primitive" in d:
            return self._primitive(str(d["primitive"]), d, spec, path, keys, line, label)
        return self._compound(
            d, spec, path, (*stack, label), keys, line, self.def_specs.get(label, []), label
        )

    def _procedure(
        self,
        ptype: str,
        spec: Spec,
        path: str,
        stack: tuple[str, ...],
        keys: frozenset[str],
        line: int,
    ) -> Node | None:
        self._check_keys(spec, frozenset({"procedure", "name"}), path)
        impls = self.by_type.get(ptype, [])
        if not impls:
            self.err(
                f"no skill implements procedure type {ptype!r}",
                line=line,
                path=path,
                field="procedure",
            )
            return None
        nodes = [
            self._skill(n, _as_loc({"skill": n}, line), f"{path}/{n}", stack, keys, line)
            for n in impls
        ]
        ok = [n for n in nodes if n is not None]
        if len(ok) != len(nodes):
            return None
        return Procedure(str(spec.get("name") or ptype), ok, skill_type=ptype)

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
            ln = _kline(given, name)
            if name not in specs:
                self.err(
                    f"unknown param {name!r}; declared: {sorted(specs)}",
                    line=ln,
                    path=path,
                    field=f"{field}.{name}",
                )
                continue
            v = _plain(v)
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
                line=_kline(spec, "remap"),
                path=path,
                field="remap",
            )
            return {}
        out = {}
        for name, key in given.items():
            if name not in specs:
                self.err(
                    f"unknown param {name!r}; declared: {sorted(specs)}",
                    line=_kline(given, name),
                    path=path,
                    field=f"remap.{name}",
                )
            elif not isinstance(key, str) or not key:
                self.err(
                    "a blackboard key is a non-empty string",
                    line=_kline(given, name),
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

    def _conds(
        self,
        sources: list[Spec],
        specs: Mapping[str, ParamSpec],
        values: Mapping[str, Any],
        path: str,
        keys: frozenset[str],
    ) -> dict[str, list[Any]]:
        """Parse and validate conditions. They may read the node's params and, through the
        blackboard, tree-level params and params declared by enclosing compound skills."""
        out: dict[str, list[Any]] = {f: [] for f in COND_FIELDS}
        visible = {k: self.key_specs[k] for k in keys if k in self.key_specs}
        visible.update(specs)
        types = {n: (s.object_class or s.type) for n, s in visible.items()}
        defaults = {
            n: v
            for n, v in ((n, values.get(n, s.default)) for n, s in visible.items())
            if visible[n].type == "object" and isinstance(v, str)
        }
        for src in sources:
            for f in COND_FIELDS:
                if src.get(f) is None:
                    continue
                ln = _kline(src, f)
                try:
                    c = self.cond.condition_from_spec(_plain(src[f]))
                    unknown = sorted(c.param_names() - set(types))
                    if unknown:
                        self.err(
                            f"condition names unknown param(s) {unknown}; declared: "
                            f"{sorted(types)}",
                            line=ln,
                            path=path,
                            field=f,
                        )
                        continue
                    self.cond.validate_condition(c, types, self.world, defaults=defaults)
                except Exception as e:  # ConditionSpecError of the world package
                    where = str(getattr(e, "path", "") or "")
                    sep = "" if not where or where.startswith("[") else "."
                    self.err(
                        getattr(e, "reason", str(e)), line=ln, path=path, field=f"{f}{sep}{where}"
                    )
                    continue
                out[f].append(c)
        return out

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
                line=_kline(d, "primitive"),
                path=path,
                field="primitive",
            )
            return None
        cls = self.registry.get(impl)
        specs = {s.name: s for s in cls.params}
        values = self._values(specs, d.get("params"), path, _kline(d, "params"), "params")
        values.update(
            self._values(specs, spec.get("params"), path, _kline(spec, "params"), "params")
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
        pname = d.get("processor")
        if not isinstance(pname, str):
            pname = repr(pname)  # the fuzzer found lists here; report them, never crash
        factory = PROCESSORS.get(pname)
        if factory is None:
            self.err(
                f"unknown processor {pname!r}; known: {sorted(PROCESSORS)}"
                + (" (decorators use 'decorator:')" if pname in DECORATORS else ""),
                line=_kline(d, "processor"),
                path=path,
                field="processor",
            )
        specs = {s.name: s for s in spec_list}
        values = self._values(
            specs,
            spec.get("params") if d is not spec else None,
            path,
            _kline(spec, "params"),
            "params",
        )
        remap = self._remap(specs, spec, path) if d is not spec else {}
        self._finish_params(specs, values, remap, path, line, keys)
        conds = self._conds([d, spec] if d is not spec else [d], specs, values, path, keys)
        children = self._children(
            d.get("children"),
            path,
            stack,
            keys | set(specs) | set(remap.values()),
            _kline(d, "children"),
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
        args: dict[str, Any] = {}
        for a, t in argtypes.items():
            v = spec.get(a)
            ok = isinstance(v, int | float) and not isinstance(v, bool)
            if not ok or (t is int and not isinstance(v, int)):
                self.err(
                    f"{dname} needs {a} ({t.__name__}), got {v!r}",
                    line=_kline(spec, a),
                    path=path,
                    field=a,
                )
                continue
            args[a] = t(v)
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
        child = self._children(items, path, stack, keys, _kline(spec, "child"))
        if child is None or len(args) != len(argtypes):
            return None
        try:
            proc = cls(**args)
        except ValueError as e:
            self.err(str(e), line=line, path=path, field=",".join(argtypes))
            return None
        return Skill(str(spec.get("name") or dname), proc, children=child)


class _AnyKey(frozenset[str]):
    """The scope of a definition checked without a call site: iterating it gives the keys
    known to be in scope (the tree-level params, plus what enclosing definitions declare),
    whose types conditions are checked against; membership says "every blackboard key may
    be provided", so a required param is not reported missing."""

    def __contains__(self, key: object) -> bool:
        return True

    def __or__(self, other: Any) -> _AnyKey:
        return _AnyKey(frozenset(self).union(other))


def _skill_refs(spec: Any, out: set[str]) -> None:
    """Collect the skill names a definition's subtree instantiates by name."""
    if isinstance(spec, str):
        out.add(spec)
    elif isinstance(spec, dict):
        if isinstance(spec.get("skill"), str):
            out.add(spec["skill"])
        kids = spec.get("children")
        for kid in kids if isinstance(kids, list) else []:
            _skill_refs(kid, out)
        if spec.get("child") is not None:
            _skill_refs(spec["child"], out)


def _kline(m: Any, key: Any) -> int:
    if isinstance(m, LocDict):
        return m.line_of(str(key))
    return line_of(m)


def _as_loc(d: dict[str, Any], line: int) -> LocDict:
    out = LocDict(d)
    out.line = line
    out.key_lines = {}
    return out


def _plain(v: Any) -> Any:
    """LocDict/LocList -> plain dict/list (values kept in the tree must not carry marks)."""
    if isinstance(v, dict):
        return {k: _plain(x) for k, x in v.items()}
    if isinstance(v, list):
        return [_plain(x) for x in v]
    return v

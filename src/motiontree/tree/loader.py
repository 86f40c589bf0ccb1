"""Loading tree files (YAML, docs/tree-format.md), validated before anything ticks.

One pass over the parsed document collects the definitions, then builds the nodes from the
root down, checking every name, param, ``$param`` reference, remap and condition against
what is in scope where it is used. Every problem becomes a :class:`TreeDefinitionError`
naming file, line, node path and field; all problems of a file are collected and raised
together (:class:`TreeValidationError`), so one run of ``motiontree check`` lists them all.

Scope: the blackboard keys a node may read are the tree-level ``params``, the params
declared by the compound skills enclosing it and the keys their remaps name. A ``$name``
written as a param value, inside a mapping or list value, or as a decorator argument refers
to such a key and is read from the blackboard when the node ticks (a whole-value reference
is a remap: ``{duration_s: $wait_s}`` is ``remap: {duration_s: wait_s}``).

Example::

    tree = load_tree("insert.yaml", registry, world=world, params={"force_threshold_n": 12.0})
"""

from __future__ import annotations

import functools
import gc
import math
import re
from collections.abc import Iterable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from types import ModuleType
from typing import Any

import yaml

from motiontree.tree.errors import BlackboardTypeError, TreeDefinitionError, TreeValidationError
from motiontree.tree.expansion import MAX_TREE_NODES, ExpansionError, check_expansion
from motiontree.tree.node import Node, Ref, find_refs
from motiontree.tree.params import ParamSpec, make_checker
from motiontree.tree.processor import Processor
from motiontree.tree.registry import Registry
from motiontree.tree.skill import Procedure, Skill
from motiontree.tree.tree import Tree
from motiontree.tree.yaml_marks import (
    DuplicateKeyError,
    LocDict,
    LocList,
    as_loc,
    bad_numbers,
    line_of,
    load_yaml,
    plain,
    read_text_file,
    yaml_error_line,
    yaml_error_reason,
)

MAX_TREE_FILE_BYTES = 16 * 1024 * 1024
"""Tree files above this size are refused before reading (a 10 000-node tree is ~0.5 MB)."""
MAX_TREE_DEPTH = 128
"""Nodes nested deeper than this are refused at the line of the first one too deep: the
builder recurses a few frames per level (Python's default limit is 1000 frames), and no
real tree comes near it."""

TOP_KEYS = frozenset({"params", "skills", "tree"})
COND_FIELDS = ("pre", "post", "hold")
INSTANCE_KEYS = frozenset({"name", "params", "remap", *COND_FIELDS})
DEF_KEYS = frozenset(
    {"type", "primitive", "processor", "decorator", "params", "children", "child", "remap"}
    | set(COND_FIELDS)
)
PARAM_DECL_KEYS = frozenset({"type", "default", "required", "description", "class"})
REF = re.compile(r"^\$([A-Za-z_][A-Za-z0-9_]*)$")
"""A ``$name`` reference to a param in scope (conditions use the same form)."""

Spec = dict[str, Any]  # a node / definition mapping from YAML (a LocDict when from a file)


# --------------------------------------------------------------------------- entry points
def load_tree(
    path: str | Path,
    registry: Registry,
    *,
    world: Any = None,
    conditions: ModuleType | Any = None,
    params: Mapping[str, Any] | None = None,
    max_nodes: int = MAX_TREE_NODES,
) -> Tree:
    """Load and validate a YAML tree file; the tree is bound to ``world`` for its conditions.

    ``params`` overrides the defaults of tree-level params (checked like the file's own
    values). ``conditions`` provides ``condition_from_spec`` and ``validate_condition``
    (default: :mod:`motiontree.world.condition_spec`). A file that expands (skills naming
    skills) to more than ``max_nodes`` nodes is refused before it is built.
    """
    p = Path(path)
    text = read_tree_file(p)
    return load_tree_text(
        text,
        registry,
        file=str(p),
        world=world,
        conditions=conditions,
        params=params,
        max_nodes=max_nodes,
    )


def read_tree_file(p: Path) -> str:
    """The text of a tree file, or :class:`TreeDefinitionError` saying why it cannot be read."""
    return read_text_file(
        p, MAX_TREE_FILE_BYTES, "tree file", functools.partial(TreeDefinitionError, file=str(p))
    )


def parse_tree_text(text: str, *, file: str = "<string>") -> Any:
    """The YAML document of a tree file (line numbers kept), or a located error."""
    if len(text) > MAX_TREE_FILE_BYTES:  # text handed in directly: the file cap, too
        raise TreeDefinitionError(
            f"tree text is more than {MAX_TREE_FILE_BYTES} characters", file=file
        )
    try:
        # NaN / inf / overlong integers are kept (BadNumber) so that the builder reports
        # them at their node and field; TreeBuilder refuses every one
        return load_yaml(text, bad_numbers="keep")
    except DuplicateKeyError as e:
        raise TreeDefinitionError(str(e), file=file, line=e.line, field=e.key) from None
    except yaml.YAMLError as e:
        raise TreeDefinitionError(
            f"YAML syntax: {yaml_error_reason(e)}", file=file, line=yaml_error_line(e, text)
        ) from None


def load_tree_text(
    text: str,
    registry: Registry,
    *,
    file: str = "<string>",
    world: Any = None,
    conditions: ModuleType | Any = None,
    params: Mapping[str, Any] | None = None,
    max_nodes: int = MAX_TREE_NODES,
) -> Tree:
    """Like :func:`load_tree` for YAML text already in memory."""
    with paused_gc():  # the YAML document is all kept until the tree is built (nested: one)
        doc = parse_tree_text(text, file=file)
        return build_tree(
            doc,
            registry,
            file=file,
            world=world,
            conditions=conditions,
            params=params,
            max_nodes=max_nodes,
        )


def build_tree(
    doc: Any,
    registry: Registry,
    *,
    file: str = "<python>",
    world: Any = None,
    conditions: ModuleType | Any = None,
    params: Mapping[str, Any] | None = None,
    max_nodes: int = MAX_TREE_NODES,
) -> Tree:
    """Build a tree from an already parsed document (a mapping with ``skills``/``tree``)."""
    with paused_gc():
        return _build_tree(doc, registry, file, world, conditions, params, max_nodes)


@contextmanager
def paused_gc() -> Iterator[None]:
    """No cyclic garbage collection while a loader builds a tree: every object it makes
    lives on in the tree, yet each gen-2 pass walks all of them again — ~45 % of a 100,000-
    leaf BT.CPP import (benchmarks/loaders.py). Collection resumes (if it was on) after."""
    was = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was:
            gc.enable()


def _build_tree(
    doc: Any,
    registry: Registry,
    file: str,
    world: Any,
    conditions: ModuleType | Any,
    params: Mapping[str, Any] | None,
    max_nodes: int,
) -> Tree:
    cond = conditions or _default_conditions()
    b = TreeBuilder(file, registry, world, cond, params, max_nodes)
    try:
        root = b.build(doc)
    except RecursionError:  # the builder recurses once per nesting level
        raise TreeDefinitionError(
            "tree nested too deeply for the loader (hundreds of levels)",
            file=file,
            line=line_of(doc, 1) if isinstance(doc, dict) else 0,
        ) from None
    if b.errors:
        raise b.errors[0] if len(b.errors) == 1 else TreeValidationError(b.errors)
    if root is None:  # no errors means a root was built
        raise TreeDefinitionError("the tree file gave no root", file=file)
    try:
        tree = Tree(root, world=world, params=b.tree_params, file=file)
    except BlackboardTypeError as e:
        raise TreeDefinitionError(str(e), file=file, node_path=e.skill, field=e.param) from None
    tree.locations = {n.path: b.locations[id(n)] for n in tree.nodes() if id(n) in b.locations}
    if b.tree_lines:
        tree.locations["<tree>"] = b.tree_lines
    return tree


def _default_conditions() -> ModuleType:
    from motiontree.world import condition_spec

    return condition_spec


# --------------------------------------------------------------------------- helpers
def key_line(m: Any, key: Any) -> int:
    """The line of ``key`` in a mapping from YAML (its own line for plain mappings)."""
    if isinstance(m, LocDict):
        return m.line_of(str(key))
    return line_of(m)


def path_line(m: Any, dotted: str, default: int) -> int:
    """The line of a dotted path (``fields.c_F3``) inside a value from YAML."""
    line = default
    for part in dotted.split("."):
        if not isinstance(m, dict) or part not in m:
            break
        line = key_line(m, part) or line
        m = m[part]
    return line


def ref_name(v: Any) -> str | None:
    """``name`` when ``v`` is the string ``$name``, else None."""
    if isinstance(v, str):
        m = REF.match(v)
        if m:
            return m.group(1)
    return None


def _with_refs(v: Any) -> Any:
    """``v`` (plain) with every ``$name`` string inside a mapping or list made a :class:`Ref`."""
    if isinstance(v, dict):
        return {k: _with_refs(x) for k, x in v.items()}
    if isinstance(v, list):
        return [_with_refs(x) for x in v]
    name = ref_name(v)
    return Ref(name) if name is not None else v


def _probe(v: Any, scope: Scope) -> Any:
    """``v`` with each :class:`Ref` replaced by the default of the param it names, to
    type-check a templated value at load time (None where there is no default)."""
    if isinstance(v, dict):
        return {k: _probe(x, scope) for k, x in v.items()}
    if isinstance(v, list):
        return [_probe(x, scope) for x in v]
    if isinstance(v, Ref):
        spec = scope.specs.get(v.name)
        return spec.default if spec is not None else None
    return v


_COMPATIBLE = {("int", "float")}
"""(referenced key type, param type) pairs that fit besides equal types and ``any``."""


def _argument_fits(spec: ParamSpec, v: Any) -> bool:
    """A literal processor argument of ``spec``'s type (a number is no bool, an int no
    float: the processors validate the range themselves)."""
    if spec.type in ("int", "float"):
        number = isinstance(v, int | float) and not isinstance(v, bool)
        return number and (spec.type == "float" or isinstance(v, int))
    return spec.check(plain(v))


def _fits(key_type: str, param_type: str) -> bool:
    return (
        key_type == param_type
        or "any" in (key_type, param_type)
        or (key_type, param_type) in _COMPATIBLE
        or (key_type.startswith("vector") and param_type == "vector")
    )


@dataclass(frozen=True)
class Scope:
    """The params a node may read through the blackboard: name -> declaration.

    ``open`` marks the scope of a definition checked without a call site (the tree never
    instantiates it): any further key may be provided there, so a required param is not
    reported missing and an unknown ``$name`` is not an error, but the declared ones are
    still type-checked."""

    specs: Mapping[str, ParamSpec] = field(default_factory=dict)
    open: bool = False

    def has(self, name: str) -> bool:
        return name in self.specs or self.open

    def plus(self, more: Mapping[str, ParamSpec]) -> Scope:
        return Scope({**self.specs, **more}, self.open) if more else self


# --------------------------------------------------------------------------- the builder
class TreeBuilder:
    """One pass over a document: definitions first, then the nodes from the root down.

    Errors are collected in :attr:`errors` instead of raised. The state of the pass:
    ``tree_params`` (tree-level declarations), ``defs`` (skill definitions by name),
    ``key_types`` (one type per blackboard key across the tree, and who declared it).
    """

    def __init__(
        self,
        file: str,
        registry: Registry,
        world: Any,
        cond: Any,
        overrides: Mapping[str, Any] | None = None,
        max_nodes: int = MAX_TREE_NODES,
    ) -> None:
        self.file = file
        self.registry = registry
        self.world = world
        self.cond = cond
        self.overrides = dict(overrides or {})
        self.errors: list[TreeDefinitionError] = []
        self.tree_params: dict[str, ParamSpec] = {}
        self.defs: dict[str, Spec] = {}
        self.def_lines: dict[str, int] = {}
        self.def_specs: dict[str, list[ParamSpec]] = {}
        self.by_type: dict[str, list[str]] = {}
        self.key_types: dict[str, tuple[str, str]] = {}
        self.used: set[str] = set()
        self.depth = 0
        self.max_nodes = max_nodes
        self.built = 0  # nodes made so far (the net under check_expansion)
        self._bad_seen: set[int] = set()
        self._bad_in_doc = True  # until build() has looked
        #: id(ParamSpec) -> (declaring node path, its declaration from YAML, line, overridden)
        self.decl_at: dict[int, tuple[str, Any, int, bool]] = {}
        #: id(node) -> {"<node>": its line, "params.fields.k_3": the line of that value, ...}
        self.locations: dict[int, dict[str, int]] = {}
        #: the tree-level declarations' lines: {"params.base.default.v_max": 26, ...}
        self.tree_lines: dict[str, int] = {}

    def err(self, reason: str, *, line: int = 0, path: str = "", field: str = "") -> None:
        self.errors.append(
            TreeDefinitionError(reason, file=self.file, line=line, node_path=path, field=field)
        )

    def bad_value(self, value: Any, path: str, fld: str) -> bool:
        """Report every NaN / inf / overlong number (:class:`BadNumber`) inside ``value``,
        given for field ``fld`` of node ``path``, at its own line; True if there was one."""
        if not self._bad_in_doc:
            return False  # the common case: one walk of the document found none
        found = False
        for where, bad in bad_numbers(value, fld):
            found = True
            if id(bad) not in self._bad_seen:
                self._bad_seen.add(id(bad))
                self.err(bad.message(), line=bad.line, path=path, field=where)
        return found

    def claim(self, value: Any) -> None:
        """Mark the NaN / inf numbers inside ``value`` reported: an error about the field
        that holds them (an unknown key, an unknown param) already refuses them."""
        if self._bad_in_doc:
            self._bad_seen.update(id(b) for _, b in bad_numbers(value))

    def check_keys(self, spec: Spec, allowed: Iterable[str], path: str) -> None:
        allowed = frozenset(allowed)
        for k in spec:
            if k not in allowed:
                self.claim(spec[k])
                self.err(
                    f"unknown key; expected one of {sorted(allowed)}",
                    line=key_line(spec, k),
                    path=path,
                    field=str(k),
                )

    # ------------------------------------------------------------------ document
    def build(self, doc: Any) -> Node | None:
        if not isinstance(doc, dict):
            self.err("a tree file is a mapping with 'skills' and 'tree'", line=line_of(doc, 1))
            return None
        bad_in_doc = list(bad_numbers(doc))
        self._bad_in_doc = bool(bad_in_doc)
        skills = self._declarations(doc)
        if "tree" not in doc:
            self.err("missing 'tree' (the root node)", line=line_of(doc, 1), field="tree")
            return None
        try:
            check_expansion(doc["tree"], self.defs, self.by_type, self.max_nodes)
        except ExpansionError as e:
            self.err(
                f"{e.where} expands to more than {self.max_nodes} nodes: skills naming "
                "skills many times each grow exponentially (load_tree's max_nodes raises "
                "the limit)",
                line=self.def_lines.get(e.skill or "") or line_of(e.spec, key_line(doc, "tree")),
                path=f"skills/{e.skill}" if e.skill else "",
                field="children",
            )
            return None
        root = self.node(doc["tree"], "", (), Scope(self.tree_params), key_line(doc, "tree"))
        self._check_unused(skills)
        # the net under bad_value: a NaN where no field reads it (an unknown key, say) is
        # still an error, located by its place in the document
        for where, bad in bad_in_doc:
            if id(bad) not in self._bad_seen:
                self._bad_seen.add(id(bad))
                self.err(bad.message(), line=bad.line, field=where)
        return root

    def _declarations(self, doc: dict[str, Any]) -> dict[Any, Any]:
        """Check the top-level keys, declare the tree params (with the caller's overrides),
        collect the definitions; returns the ``skills`` mapping (empty if it is not one)."""
        self.check_keys(doc, TOP_KEYS, "")
        if "params" in doc:
            for spec in self._param_decls(doc["params"], "<tree>", key_line(doc, "params")):
                self.tree_params[spec.name] = spec
                self.key_types[spec.name] = (spec.type, "<tree>")
                _, decl, line, _ = self.decl_at[id(spec)]
                _field_lines(self.tree_lines, f"params.{spec.name}", decl, line)
        self._apply_overrides(doc)
        skills = doc.get("skills") or {}
        if not isinstance(skills, dict):
            self.err(
                "'skills' must be a mapping name -> definition",
                line=key_line(doc, "skills"),
                field="skills",
            )
            skills = {}
        for name, d in skills.items():
            line = key_line(skills, name)
            if not (isinstance(name, str) and name):  # YAML reads `1:` as an int key
                self.err(
                    f"a skill name is a non-empty string, got {type(name).__name__} {name!r}",
                    line=line,
                    path="skills",
                    field=str(name),
                )
                continue
            if "/" in name:
                self.err(
                    "a skill name may not contain '/' (it separates node paths)",
                    line=line,
                    path="skills",
                    field=name,
                )
                continue
            self._collect_def(name, d, line)
        return skills

    def _apply_overrides(self, doc: dict[str, Any]) -> None:
        """Replace tree-param defaults by the caller's ``params`` (type and finiteness
        checked; a name the file does not declare is an error)."""
        decls = doc.get("params") if isinstance(doc.get("params"), dict) else {}
        for name, value in self.overrides.items():
            line = key_line(decls, name) if name in (decls or {}) else 0
            spec = self.tree_params.get(name)
            if spec is None:
                self.err(
                    f"unknown tree param {name!r}; declared: {sorted(self.tree_params)}",
                    line=line,
                    path="<tree>",
                    field=f"params.{name}",
                )
                continue
            if not spec.check(value):
                fld, why = _misfit(spec, value)
                self.err(f"override: {why}", line=line, path="<tree>", field=f"params.{name}{fld}")
                continue
            self.tree_params[name] = new = _replace_default(spec, value)
            if id(spec) in self.decl_at:
                self.decl_at[id(new)] = (*self.decl_at[id(spec)][:3], True)

    def _collect_def(self, name: str, d: Any, line: int) -> None:
        path = f"skills/{name}"
        if not isinstance(d, dict):
            self.err("a skill definition is a mapping", line=line, path=path)
            return
        forms = [k for k in ("primitive", "processor", "decorator") if k in d]
        extra: set[str] = set()
        form = "decorator" if "decorator" in d else "processor" if "processor" in d else None
        if form is not None:
            cls = self._processor_class(d, form, path)
            extra = {a.name for a in cls.arguments} if cls is not None else set(d) - DEF_KEYS
        self.check_keys(d, DEF_KEYS | extra, path)
        if "primitive" in d and ("processor" in d or "children" in d or "child" in d):
            self.err(
                "a primitive has no processor or children",
                line=line,
                path=path,
                field="children" if "children" in d else "processor",
            )
        elif len(forms) > 1:
            self.err(
                f"a skill definition has one of primitive / processor / decorator, got {forms}",
                line=line,
                path=path,
                field=",".join(forms),
            )
        if not forms:
            self.err(
                "a skill definition needs 'primitive' or 'processor' (or 'decorator')",
                line=line,
                path=path,
            )
        self.defs[name] = d
        self.def_lines[name] = line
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
            fld = f"params.{name}"
            ln = key_line(decls, name)
            if isinstance(decl, str):
                decl = {"type": decl}
            if not isinstance(decl, dict):
                self.err(
                    "a param declaration is a type name or a mapping", line=ln, path=path, field=fld
                )
                continue
            if self.bad_value(decl, path, fld):
                continue
            bad = set(decl) - PARAM_DECL_KEYS
            if bad:
                self.err(
                    f"unknown keys {sorted(map(str, bad))}; expected {sorted(PARAM_DECL_KEYS)}",
                    line=ln,
                    path=path,
                    field=fld,
                )
            try:
                spec = ParamSpec(
                    str(name),
                    str(decl.get("type", "any")),
                    default=plain(decl.get("default")),
                    required=bool(decl.get("required", False)),
                    description=str(decl.get("description", "")),
                    object_class=decl.get("class"),
                )
                out.append(spec)
                self.decl_at[id(spec)] = (path, decl, ln, False)
            except ValueError as e:
                self.err(str(e), line=key_line(decl, "default") or ln, path=path, field=fld)
        return out

    def _check_unused(self, skills: dict[Any, Any]) -> None:
        # definitions the tree never instantiates are still checked, so errors do not wait
        # until someone uses them: as if instantiated at the root (the tree-level params are
        # in scope), in an open scope (no call site: required params cannot be judged there)
        unused = [n for n in self.defs if n not in self.used]
        nested: set[str] = set()
        for n in unused:
            _skill_refs(self.defs[n], nested)
        scope = Scope(self.tree_params, open=True)
        # outermost first: a definition used only inside another unused one is then checked
        # in its place, with the enclosing definition's params in scope too
        for name in [n for n in unused if n not in nested] + [n for n in unused if n in nested]:
            if name not in self.used:
                line = key_line(skills, name)
                self._skill(name, as_loc({"skill": name}, line), f"skills/{name}", (), scope, line)

    # ------------------------------------------------------------------ nodes
    def node(
        self, spec: Any, prefix: str, stack: tuple[str, ...], scope: Scope, line: int
    ) -> Node | None:
        """Build the node ``spec`` (a skill name or a mapping) under path ``prefix``."""
        self.built += 1
        if self.built > self.max_nodes:  # several definitions each within the budget
            if self.built == self.max_nodes + 1:
                self.err(
                    f"the file builds more than {self.max_nodes} nodes (load_tree's max_nodes)",
                    line=line_of(spec, line),
                    path=prefix or "<root>",
                )
            return None
        if self.depth >= MAX_TREE_DEPTH:
            parts = prefix.split("/")
            short = "/".join([*parts[:2], "...", *parts[-2:]]) if len(parts) > 6 else prefix
            self.err(
                f"nodes nested deeper than {MAX_TREE_DEPTH} levels",
                line=line_of(spec, line),
                path=short or "<root>",
            )
            self.claim(spec)
            return None
        self.depth += 1
        try:
            return self._node(spec, prefix, stack, scope, line)
        finally:
            self.depth -= 1

    def _node(
        self, spec: Any, prefix: str, stack: tuple[str, ...], scope: Scope, line: int
    ) -> Node | None:
        if isinstance(spec, str):
            spec = as_loc({"skill": spec}, line)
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
        here = f"{prefix}/{label}" if prefix else str(label)
        if self.bad_value(label, prefix or "<root>", form) or self.bad_value(given, here, "name"):
            return None
        if given is not None and not (isinstance(given, str) and given):
            self.err(
                f"a node name is a non-empty string, got {type(given).__name__} {given!r}",
                line=key_line(spec, "name"),
                path=here,
                field="name",
            )
            return None
        if isinstance(given, str) and "/" in given:
            self.err(
                "a node name may not contain '/' (it separates node paths)",
                line=key_line(spec, "name"),
                path=here,
                field="name",
            )
            return None
        name = str(given or label)
        path = f"{prefix}/{name}" if prefix else name
        if form == "skill":
            return self._skill(str(label), spec, path, stack, scope, line)
        if form == "procedure":
            return self._procedure(str(label), spec, path, stack, scope, line)
        if form == "processor":
            return self._compound(spec, spec, path, stack, scope, line, [], None)
        return self._decorator(spec, spec, path, stack, scope, line, None)

    def _skill(
        self, label: str, spec: Spec, path: str, stack: tuple[str, ...], scope: Scope, line: int
    ) -> Node | None:
        self.check_keys(spec, INSTANCE_KEYS | {"skill"}, path)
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
                return self._primitive(label, as_loc({}, line), spec, path, scope, line, label)
            known = sorted(set(self.defs) | set(self.registry))
            self.err(
                f"unknown skill {label!r}; known: {known}", line=line, path=path, field="skill"
            )
            return None
        if "primitive" in d:
            return self._primitive(str(d["primitive"]), d, spec, path, scope, line, label)
        if "decorator" in d and "processor" not in d:
            return self._decorator(d, spec, path, (*stack, label), scope, line, label)
        return self._compound(
            d, spec, path, (*stack, label), scope, line, self.def_specs.get(label, []), label
        )

    def _procedure(
        self, ptype: str, spec: Spec, path: str, stack: tuple[str, ...], scope: Scope, line: int
    ) -> Node | None:
        self.check_keys(spec, frozenset({"procedure", "name"}), path)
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
            self._skill(n, as_loc({"skill": n}, line), f"{path}/{n}", stack, scope, line)
            for n in impls
        ]
        ok = [n for n in nodes if n is not None]
        if len(ok) != len(nodes):
            return None
        return Procedure(str(spec.get("name") or ptype), ok, skill_type=ptype)

    def _primitive(
        self, impl: str, d: Spec, spec: Spec, path: str, scope: Scope, line: int, label: str
    ) -> Node | None:
        if impl not in self.registry:
            hint = " (a processor: use 'processor:')" if self.registry.processor(impl) else ""
            self.err(
                f"unknown primitive {impl!r}; registered: {self.registry.names()}{hint}",
                line=key_line(d, "primitive"),
                path=path,
                field="primitive",
            )
            return None
        cls = self.registry.get(impl)
        specs = {s.name: s for s in cls.params}
        remap = self._remap(specs, d, path, scope) if d is not spec else {}
        remap.update(self._remap(specs, spec, path, scope))
        values: dict[str, Any] = {}
        seen: set[str] = set()
        raws: dict[str, tuple[Any, int]] = {}  # param -> (its value from YAML, its line)
        for src in [d, spec] if d is not spec else [spec]:
            given = src.get("params")
            got = self._values(specs, given, path, key_line(src, "params"), scope, remap, seen)
            values.update(got)
            if isinstance(given, dict):
                raws.update({k: (given[k], key_line(given, k)) for k in got})
        self._finish_params(specs, values, remap, path, line, scope, seen)
        self._validate_hook(cls, specs, values, raws, remap, path, line, scope)
        conds = self._conds([d, spec] if d is not spec else [d], specs, values, path, scope)
        try:
            node = cls(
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
        where = self.locations[id(node)] = {"<node>": line}
        for k, (raw, ln) in raws.items():
            _field_lines(where, f"params.{k}", raw, ln)
        return node

    def _validate_hook(
        self,
        cls: type,
        specs: Mapping[str, ParamSpec],
        values: Mapping[str, Any],
        raws: Mapping[str, tuple[Any, int]],
        remap: Mapping[str, str],
        path: str,
        line: int,
        scope: Scope,
    ) -> None:
        """A primitive's own check of its params (``validate_params(values)`` yielding
        ``(field, reason)``, e.g. ``("fields.k_1", "must be >= 0")``), with each ``$name``
        standing for the default of the param it names; reported at the field's line."""
        hook = getattr(cls, "validate_params", None)
        if hook is None:
            return
        probe = {k: _probe(v, scope) for k, v in values.items()}
        bound_to: dict[str, ParamSpec] = {}  # param -> the declaration whose default it reads
        for k, s in specs.items():
            bound = scope.specs.get(remap.get(k, k)) if k not in values else None
            probe.setdefault(k, bound.default if bound is not None else s.default)
            if bound is not None:
                bound_to[k] = bound
        try:
            problems = list(hook(probe) or ())
        except Exception as e:  # the hook itself failed: report, never crash the loader
            self.err(f"validate_params raised {type(e).__name__}: {e}", line=line, path=path)
            return
        for fld, reason in problems:
            top, _, rest = str(fld).partition(".")
            decl = self.decl_at.get(id(bound_to[top])) if top in bound_to else None
            if decl is not None:  # the value is the default of a declaration: blame it there
                self._blame_declaration(bound_to[top], decl, rest, f"{reason} (read by {path})")
                continue
            raw, ln = raws.get(top, (None, line))
            self.err(
                reason,
                line=path_line(raw, rest, ln) if rest else ln,
                path=path,
                field=f"params.{fld}",
            )

    def _blame_declaration(
        self, spec: ParamSpec, decl: tuple[str, Any, int, bool], rest: str, reason: str
    ) -> None:
        """Report ``reason`` at the declaration of ``spec`` whose default (or the value the
        caller gave for it, ``load_tree(params=...)`` / ``--param``) is wrong."""
        owner, raw, line, overridden = decl
        sub = f".{rest}" if rest else ""
        if overridden:
            reason += f"; the value is the one given for {spec.name!r} when loading"
            self.err(reason, line=line, path=owner, field=f"params.{spec.name}{sub}")
            return
        ln = path_line(raw, f"default{sub}", line)
        self.err(reason, line=ln, path=owner, field=f"params.{spec.name}.default{sub}")

    def _processor_class(self, d: Spec, form: str, path: str) -> type[Processor] | None:
        """The class named by ``d[form]`` (``processor`` or ``decorator``) or None, reported."""
        pname = d.get(form)
        if not isinstance(pname, str):
            pname = repr(pname)  # the fuzzer found lists here; report them, never crash
        cls = self.registry.processor(pname)
        wants_decorator = form == "decorator"
        if cls is None or cls.is_decorator is not wants_decorator:
            names = self.registry.processor_names(decorators=wants_decorator)
            hint = ""
            if cls is not None:
                hint = (
                    " (decorators use 'decorator:')"
                    if cls.is_decorator
                    else (" (processors use 'processor:')")
                )
            self.err(
                f"unknown {form} {pname!r}; known: {names}{hint}",
                line=key_line(d, form),
                path=path,
                field=form,
            )
            return None
        return cls

    def _compound(
        self,
        d: Spec,
        spec: Spec,
        path: str,
        stack: tuple[str, ...],
        scope: Scope,
        line: int,
        spec_list: list[ParamSpec],
        label: str | None,
    ) -> Node | None:
        cls = self._processor_class(d, "processor", path) if "processor" in d else None
        argnames = {a.name for a in cls.arguments} if cls is not None else set()
        if d is spec:  # inline anonymous compound
            keys = {"processor", "name", "children", *COND_FIELDS, *argnames}
            self.check_keys(spec, frozenset(keys), path)
        else:
            self.check_keys(spec, INSTANCE_KEYS | {"skill"}, path)
        specs = {s.name: s for s in spec_list}
        remap: dict[str, str] = {}
        values: dict[str, Any] = {}
        seen: set[str] = set()
        if d is not spec:
            remap = self._remap(specs, d, path, scope)
            remap.update(self._remap(specs, spec, path, scope))
            values = self._values(
                specs, spec.get("params"), path, key_line(spec, "params"), scope, remap, seen
            )
        self._finish_params(specs, values, remap, path, line, scope, seen)
        inner = scope.plus(specs).plus({k: specs[p] for p, k in remap.items() if p in specs})
        conds = self._conds([d, spec] if d is not spec else [d], specs, values, path, inner)
        children = self._children(d.get("children"), path, stack, inner, key_line(d, "children"))
        if children is None or cls is None:
            return None
        pname = cls.name
        if not children:
            ln = key_line(d, "children") if "children" in d else line
            self.err(f"{pname} needs at least one child", line=ln, path=path, field="children")
            return None
        made = self._processor(cls, d, path, scope, line)
        if made is None:
            return None
        proc, literal, refs = made
        try:
            proc.check_children(len(children))
        except ValueError as e:
            self.err(str(e), line=line, path=path, field="children")
            return None
        name = str(spec.get("name") or label or pname)
        node = Skill(
            name,
            proc,
            children=children,
            params=values,
            remap=remap,
            pre=conds["pre"],
            post=conds["post"],
            hold=conds["hold"],
            specs=spec_list,
            skill_type=str(d.get("type", name)),
        )
        node.arg_values, node.arg_refs = literal, refs
        self.locations[id(node)] = {"<node>": line, **{a: key_line(d, a) for a in literal}}
        return node

    def _processor(
        self, cls: type[Processor], d: Spec, path: str, scope: Scope, line: int
    ) -> tuple[Processor, dict[str, Any], dict[str, str]] | None:
        """The processor ``cls`` with the arguments ``d`` gives (or None, reported), its
        literal arguments and those written as ``$param`` (argument -> param name); it is
        built with the defaults of the params it reads, and configured again with their
        values at every activation (``Skill._start``)."""
        argspecs = {a.name: a for a in cls.arguments}
        before = len(self.errors)
        literal, refs = self._processor_args(cls, argspecs, d, path, scope)
        if len(self.errors) != before:
            return None
        probe = dict(literal)
        for a, name in refs.items():
            ref = scope.specs[name]
            if ref.default is None:
                self.err(
                    f"{cls.name} {a}: ${name} has no default; a processor argument needs one",
                    line=key_line(d, a),
                    path=path,
                    field=a,
                )
                return None
            probe[a] = ref.default
        proc = self._make_processor(cls, probe, path, line, ",".join(argspecs))
        return None if proc is None else (proc, literal, refs)

    def _make_processor(
        self, cls: type[Processor], args: Mapping[str, Any], path: str, line: int, fields: str = ""
    ) -> Processor | None:
        try:
            return cls(**args)
        except (TypeError, ValueError) as e:
            self.err(str(e), line=line, path=path, field=fields)
            return None

    def _decorator(
        self,
        d: Spec,
        spec: Spec,
        path: str,
        stack: tuple[str, ...],
        scope: Scope,
        line: int,
        label: str | None,
    ) -> Node | None:
        cls = self._processor_class(d, "decorator", path)
        if cls is None:
            return None
        argspecs = {a.name: a for a in cls.arguments}
        if d is spec:
            self.check_keys(
                spec, frozenset({"decorator", "name", "child", "children", *argspecs}), path
            )
        else:
            self.check_keys(spec, frozenset({"skill", "name", *COND_FIELDS}), path)
        made = self._processor(cls, d, path, scope, line)
        has_child, has_children = "child" in d, "children" in d
        items = [d["child"]] if has_child else d.get("children")
        if has_child and has_children:
            self.err(
                f"decorator {cls.name}: give its child as 'child' or 'children', not both",
                line=key_line(d, "children"),
                path=path,
                field="children",
            )
            return None
        if has_child and isinstance(d["child"], list):
            self.err(
                f"decorator {cls.name}: 'child' is one node; a list goes under 'children'",
                line=key_line(d, "child"),
                path=path,
                field="child",
            )
            return None
        n = len(items) if isinstance(items, list) else 0
        if n != 1:
            self.err(
                f"decorator {cls.name} needs exactly one child, got {n}",
                line=key_line(d, "children") if has_children else line,
                path=path,
                field="children" if has_children else "child",
            )
            return None
        ln = key_line(d, "child" if has_child else "children")
        child = self._children(items, path, stack, scope, ln)
        if child is None or made is None:
            return None
        proc, literal, refs = made
        conds = self._conds([d] if d is spec else [d, spec], {}, {}, path, scope)
        node = Skill(
            str(spec.get("name") or label or cls.name),
            proc,
            children=child,
            pre=conds["pre"],
            post=conds["post"],
            hold=conds["hold"],
            skill_type=str(d["type"]) if "type" in d else label,
        )
        node.arg_values, node.arg_refs = literal, refs
        self.locations[id(node)] = {"<node>": line, **{a: key_line(d, a) for a in literal}}
        return node

    def _processor_args(
        self,
        cls: type[Processor],
        argspecs: Mapping[str, ParamSpec],
        d: Spec,
        path: str,
        scope: Scope,
    ) -> tuple[dict[str, Any], dict[str, str]]:
        """The processor's literal arguments that fit their type, and those written as
        ``$param`` (argument -> param name); the others are reported. An optional argument
        left out gets the constructor's default."""
        literal: dict[str, Any] = {}
        refs: dict[str, str] = {}
        for a, s in argspecs.items():
            if a not in d and not s.required:
                continue
            v: Any = d.get(a)
            ln = key_line(d, a)
            if self.bad_value(v, path, a):
                continue
            name = ref_name(v)
            if name is not None:
                ref = scope.specs.get(name)
                if ref is None:
                    self.err(
                        f"{cls.name} {a}: unknown param ${name}; in scope: {sorted(scope.specs)}",
                        line=ln,
                        path=path,
                        field=a,
                    )
                elif ref is not None and not _fits(ref.type, s.type):
                    self.err(
                        f"{cls.name} {a} needs {s.type}, but ${name} is {ref.type}",
                        line=ln,
                        path=path,
                        field=a,
                    )
                else:
                    refs[a] = name
                continue
            if not _argument_fits(s, v):
                self.err(f"{cls.name} needs {a} ({s.type}), got {v!r}", line=ln, path=path, field=a)
                continue
            literal[a] = float(v) if s.type == "float" else plain(v)
        return literal, refs

    def _children(
        self, items: Any, path: str, stack: tuple[str, ...], scope: Scope, line: int
    ) -> list[Node] | None:
        if items is None:
            items = []
        if not isinstance(items, list):
            self.err("children must be a list", line=line, path=path, field="children")
            return None
        lines = items.item_lines if isinstance(items, LocList) else [line] * len(items)
        built = [self.node(c, path, stack, scope, ln) for c, ln in zip(items, lines, strict=True)]
        if any(b is None for b in built):
            return None
        return [b for b in built if b is not None]

    # ------------------------------------------------------------------ params
    def _values(
        self,
        specs: Mapping[str, ParamSpec],
        given: Any,
        path: str,
        line: int,
        scope: Scope,
        remap: dict[str, str],
        seen: set[str] | None = None,
    ) -> dict[str, Any]:
        """The literal values of ``given`` that fit their declaration. A whole-value
        ``$name`` becomes a remap onto ``name`` (added to ``remap``); ``$name`` inside a
        mapping or list stays a :class:`Ref`, read from the blackboard at every tick."""
        if given is None:
            return {}
        if not isinstance(given, dict):
            self.err("params must be a mapping", line=line, path=path, field="params")
            return {}
        out: dict[str, Any] = {}
        for name, v in given.items():
            ln = key_line(given, name)
            fld = f"params.{name}"
            spec = specs.get(name)
            if seen is not None:
                seen.add(str(name))  # given (even if refused): not also "missing"
            if spec is None:
                self.claim(v)
                self.err(
                    f"unknown param {name!r}; declared: {sorted(specs)}",
                    line=ln,
                    path=path,
                    field=fld,
                )
                continue
            if self.bad_value(v, path, fld):
                continue
            ref = ref_name(v)
            if ref is not None and spec.type != "condition":
                self._whole_ref(spec, ref, path, ln, fld, scope, remap)
                continue
            if spec.type == "condition":
                cond = self._condition(v, ln, path, fld, specs, {}, scope)
                if cond is not None:
                    out[str(name)] = cond
                continue
            v_raw = v
            v = _with_refs(plain(v))
            refs = find_refs(v)
            for r in refs:
                if r.name not in scope.specs:
                    self.err(
                        f"${r.name} names no param in scope; in scope: {sorted(scope.specs)}",
                        line=ln,
                        path=path,
                        field=fld,
                    )
            probe = _probe(v, scope) if refs else v
            if refs and None in _leaves(probe):
                out[str(name)] = v  # a reference without a default: checked when ticked
                continue
            if not spec.check(probe):
                entry = _bad_entry(spec, probe)
                if entry is not None:  # name the entry of the mapping that does not fit
                    key, why = entry
                    eln = key_line(v_raw, key) if isinstance(v_raw, dict) else ln
                    self.err(why, line=eln or ln, path=path, field=f"{fld}.{key}")
                    continue
                what = f"{type(probe).__name__} {probe!r}"
                if isinstance(probe, float) and not math.isfinite(probe):
                    what = f"non-finite {probe!r}"
                self.err(f"expected {spec.type}, got {what}", line=ln, path=path, field=fld)
                continue
            out[str(name)] = v
        return out

    def _whole_ref(
        self,
        spec: ParamSpec,
        ref: str,
        path: str,
        line: int,
        fld: str,
        scope: Scope,
        remap: dict[str, str],
    ) -> None:
        """``param: $ref`` — the param reads (and, if it writes, writes) key ``ref``."""
        target = scope.specs.get(ref)
        if target is None:
            self.err(
                f"${ref} names no param in scope; in scope: {sorted(scope.specs)}",
                line=line,
                path=path,
                field=fld,
            )
        elif target.type != spec.type and "any" not in (target.type, spec.type):
            self.err(
                f"${ref} is {target.type}, but {spec.name} needs {spec.type}",
                line=line,
                path=path,
                field=fld,
            )
        elif spec.name in remap and remap[spec.name] != ref:
            self.err(
                f"param {spec.name!r} is remapped to {remap[spec.name]!r} and given as ${ref}",
                line=line,
                path=path,
                field=fld,
            )
        else:
            remap[spec.name] = ref

    def _remap(
        self, specs: Mapping[str, ParamSpec], spec: Spec, path: str, scope: Scope
    ) -> dict[str, str]:
        """The ``remap`` of ``spec``: param -> blackboard key, each key declared in scope (a
        tree param, a param of an enclosing compound skill or a key its remap names)."""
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
            ln = key_line(given, name)
            if self.bad_value(key, path, f"remap.{name}"):
                continue
            if name not in specs:
                self.err(
                    f"unknown param {name!r}; declared: {sorted(specs)}",
                    line=ln,
                    path=path,
                    field=f"remap.{name}",
                )
            elif not isinstance(key, str) or not key or not key.isidentifier():
                self.err(
                    f"a blackboard key is an identifier, got {key!r}",
                    line=ln,
                    path=path,
                    field=f"remap.{name}",
                )
            elif not scope.has(key):
                self.err(
                    f"remap target {key!r} is no declared blackboard key (declare it under "
                    f"params:); in scope: {sorted(scope.specs)}",
                    line=ln,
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
        scope: Scope,
        seen: set[str] | None = None,
    ) -> None:
        """Required params given, and one type per blackboard key across the tree."""
        for name, s in specs.items():
            key = remap.get(name, name)
            given = name in values or (seen is not None and name in seen)
            if s.required and not given and not scope.has(key):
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

    # ------------------------------------------------------------------ conditions
    def _conds(
        self,
        sources: Sequence[Spec],
        specs: Mapping[str, ParamSpec],
        values: Mapping[str, Any],
        path: str,
        scope: Scope,
    ) -> dict[str, list[Any]]:
        """Parse and validate the pre / post / hold conditions of a node. They may read the
        node's params and, through the blackboard, every param in scope."""
        out: dict[str, list[Any]] = {f: [] for f in COND_FIELDS}
        for src in sources:
            for f in COND_FIELDS:
                if src.get(f) is None:
                    continue
                c = self._condition(src[f], key_line(src, f), path, f, specs, values, scope)
                if c is not None:
                    out[f].append(c)
        return out

    def _condition(
        self,
        spec: Any,
        line: int,
        path: str,
        fld: str,
        specs: Mapping[str, ParamSpec],
        values: Mapping[str, Any],
        scope: Scope,
    ) -> Any:
        """One condition spec, parsed and checked in scope (None: reported)."""
        if self.bad_value(spec, path, fld):
            return None
        visible = {**scope.specs, **specs}
        types = {n: (s.object_class or s.type) for n, s in visible.items()}
        defaults = {
            n: v
            for n, v in ((n, values.get(n, s.default)) for n, s in visible.items())
            if visible[n].type == "object" and isinstance(v, str)
        }
        try:
            c = self.cond.condition_from_spec(plain(spec))
            unknown = sorted(c.param_names() - set(types))
            if unknown:
                self.err(
                    f"condition names unknown param(s) {unknown}; declared: {sorted(types)}",
                    line=_cond_line(spec, "", line, f"${unknown[0]}"),
                    path=path,
                    field=fld,
                )
                return None
            self.cond.validate_condition(c, types, self.world, defaults=defaults)
        except Exception as e:  # ConditionSpecError of the world package
            where = str(getattr(e, "path", "") or "")
            sep = "" if not where or where.startswith("[") else "."
            self.err(
                getattr(e, "reason", str(e)),
                line=_cond_line(spec, where, line),
                path=path,
                field=f"{fld}{sep}{where}",
            )
            return None
        return c


def _cond_line(spec: Any, where: str, line: int, needle: str = "") -> int:
    """The line of the condition an error is about: the list item its path starts with
    (``[1].distance[4]``), or the item naming ``needle``; else the spec's own line."""
    if isinstance(spec, LocList):
        m = re.match(r"^\[(\d+)\]", where)
        if m:
            return spec.line_of(int(m.group(1)))
        for i, item in enumerate(spec):
            if needle and needle in repr(plain(item)):
                return spec.line_of(i)
    return line_of(spec, line) if isinstance(spec, dict) else line


def _field_lines(out: dict[str, int], prefix: str, raw: Any, line: int) -> None:
    """``out[prefix] = line`` and, for a mapping from YAML, the line of every key inside it
    (``params.fields.k_3``): what ``motiontree check`` quotes for a field it judges."""
    stack = [(prefix, raw, line)]
    while stack:
        where, v, ln = stack.pop()
        out[where] = ln
        if isinstance(v, dict):
            stack.extend((f"{where}.{k}", x, key_line(v, k) or ln) for k, x in v.items())


def _shown(v: Any) -> str:
    """``repr(v)`` for a message, cut after 40 characters when longer than 60."""
    text = repr(v)
    return text if len(text) <= 60 else text[:40] + "..."


def _bad_entry(spec: ParamSpec, value: Any) -> tuple[str, str] | None:
    """The first entry of a ``mapping`` value that does not fit one (a number, a string, a
    bool or a list of numbers) and why, or None."""
    if spec.type != "mapping" or not isinstance(value, dict):
        return None
    for k, x in value.items():
        if not make_checker("mapping", finite=spec.finite)({k: x}):
            shown = _shown(x)
            kind = "list" if isinstance(x, list) else "mapping" if isinstance(x, dict) else None
            return str(k), (
                "a mapping entry is a number, a string, a bool or a list of numbers; got "
                f"{kind or type(x).__name__} {shown}"
            )
    return None


def _misfit(spec: ParamSpec, value: Any) -> tuple[str, str]:
    """Where inside ``value`` (``""`` or ``.v_max``) and why it does not fit ``spec``,
    quoting it: a non-finite number is named so, and a word given for a number is "not a
    number" (a ``--param x=ten``)."""
    shown = _shown(value)
    for where, x in _numbers(value):
        if not math.isfinite(x):
            what = f"for {spec.type} " if not where else ""
            return where, f"non-finite number {x!r} {what}(NaN and inf are not allowed)"
    if spec.type in ("float", "int") and isinstance(value, str):
        return "", f"expected {spec.type}, got the string {shown}: not a number"
    return "", f"expected {spec.type}, got {type(value).__name__} {shown}"


def _numbers(v: Any, where: str = "") -> Iterator[tuple[str, float]]:
    """The floats inside ``v`` with their place (``""``, ``.v_max``, ``[2]``)."""
    if isinstance(v, float):
        yield where, v
    elif isinstance(v, dict):
        for k, x in v.items():
            yield from _numbers(x, f"{where}.{k}")
    elif isinstance(v, list | tuple):
        for i, x in enumerate(v):
            yield from _numbers(x, f"{where}[{i}]")


def _leaves(v: Any) -> list[Any]:
    if isinstance(v, dict):
        return [x for y in v.values() for x in _leaves(y)]
    if isinstance(v, list):
        return [x for y in v for x in _leaves(y)]
    return [v]


def _replace_default(spec: ParamSpec, value: Any) -> ParamSpec:
    from dataclasses import replace

    return replace(spec, default=value)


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


__all__ = [
    "MAX_TREE_FILE_BYTES",
    "Scope",
    "TreeBuilder",
    "build_tree",
    "load_tree",
    "load_tree_text",
    "parse_tree_text",
]

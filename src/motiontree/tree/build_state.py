"""What every part of the tree-file builder shares: the document's keys, the state one pass
collects (definitions, the blackboard keys' types, the errors), and where a value came from
in the file (its line), so each part reports errors the same way."""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import Any

from motiontree.tree.errors import TreeDefinitionError
from motiontree.tree.node import Node
from motiontree.tree.params import ParamSpec
from motiontree.tree.registry import Registry
from motiontree.tree.yaml_marks import LocDict, line_of

TOP_KEYS = frozenset({"params", "skills", "tree"})
COND_FIELDS = ("pre", "post", "hold")
Spec = dict[str, Any]  # a node / definition mapping from YAML (a LocDict when from a file)
INSTANCE_KEYS = frozenset({"name", "params", "remap", *COND_FIELDS})
DEF_KEYS = frozenset({"type", "primitive", "params", "processor", "children", *COND_FIELDS})
PARAM_DECL_KEYS = frozenset({"type", "default", "required", "description", "class"})


class BuildState(ABC):
    """The state of one pass over a document; collects errors instead of stopping at the first.

    The builder's parts (definitions, param binding, conditions, node kinds) are mixins of
    this class; :class:`motiontree.tree.builder.Builder` combines them and provides
    :meth:`node`, the recursive entry point every part may call for a child.
    """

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

    @abstractmethod
    def node(
        self, spec: Any, prefix: str, stack: tuple[str, ...], keys: frozenset[str], line: int
    ) -> Node | None:
        """Build the node ``spec`` (a skill name or a mapping) under path ``prefix``."""

    def _check_keys(self, spec: Spec, allowed: frozenset[str], path: str) -> None:
        for k in spec:
            if k not in allowed:
                self.err(
                    f"unknown key; expected one of {sorted(allowed)}",
                    line=key_line(spec, k),
                    path=path,
                    field=str(k),
                )


def key_line(m: Any, key: Any) -> int:
    if isinstance(m, LocDict):
        return m.line_of(str(key))
    return line_of(m)


def as_loc(d: dict[str, Any], line: int) -> LocDict:
    out = LocDict(d)
    out.line = line
    out.key_lines = {}
    return out


def plain(v: Any) -> Any:
    """LocDict/LocList -> plain dict/list (values kept in the tree must not carry marks)."""
    if isinstance(v, dict):
        return {k: plain(x) for k, x in v.items()}
    if isinstance(v, list):
        return [plain(x) for x in v]
    return v

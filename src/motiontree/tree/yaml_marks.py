"""Safe YAML loading that keeps line numbers for error messages.

Hardened against hostile files (docs/safety.md, "bad input"): only YAML's plain tags are
constructed (SafeLoader), an alias graph that would expand beyond
:data:`MAX_EXPANDED_NODES` ("billion laughs") is rejected before anything is built, and
numbers that are not finite (``.nan``, ``.inf``, ``1e400``) or too long to convert are
errors at their line: a NaN threshold would make every comparison false and silently
disable the guard it configures.
"""

from __future__ import annotations

import math
from typing import Any

import yaml

from motiontree._errors import TransportableError

MAX_EXPANDED_NODES = 200_000
"""Upper bound on the node count of a document with its aliases expanded; a 10 000-node
tree file has ~100 000."""

_Base: type[yaml.SafeLoader] = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


class LocDict(dict[str, Any]):
    """A mapping from YAML that knows its line (1-based) and the line of each key."""

    line: int = 0
    key_lines: dict[str, int]

    def line_of(self, key: str) -> int:
        return self.key_lines.get(key, self.line)


class LocList(list[Any]):
    """A sequence from YAML that knows its line and the line of each item."""

    line: int = 0
    item_lines: list[int]

    def line_of(self, i: int) -> int:
        return self.item_lines[i] if 0 <= i < len(self.item_lines) else self.line


class DuplicateKeyError(TransportableError, yaml.YAMLError):
    def __init__(self, key: str, line: int) -> None:
        self.key = key
        self.line = line
        super().__init__(f"duplicate key {key!r}")


class _MarkLoader(_Base):  # type: ignore[misc, valid-type]
    """SafeLoader (libyaml when available) building LocDict/LocList; rejects duplicate keys."""


def _construct_map(loader: yaml.SafeLoader, node: yaml.MappingNode) -> LocDict:
    out = LocDict()
    out.line = node.start_mark.line + 1
    out.key_lines = {}
    loader.flatten_mapping(node)
    for k_node, v_node in node.value:
        key = loader.construct_object(k_node, deep=True)
        if not isinstance(key, str | int | float | bool) and key is not None:
            raise yaml.constructor.ConstructorError(
                None, None, "mapping keys must be scalars", k_node.start_mark
            )
        if key in out:
            raise DuplicateKeyError(str(key), k_node.start_mark.line + 1)
        out[key] = loader.construct_object(v_node, deep=True)  # type: ignore[index]
        out.key_lines[str(key)] = k_node.start_mark.line + 1
    return out


def _construct_seq(loader: yaml.SafeLoader, node: yaml.SequenceNode) -> LocList:
    out = LocList(loader.construct_object(v, deep=True) for v in node.value)
    out.line = node.start_mark.line + 1
    out.item_lines = [v.start_mark.line + 1 for v in node.value]
    return out


def _construct_float(loader: yaml.SafeLoader, node: yaml.ScalarNode) -> float:
    value = loader.construct_yaml_float(node)
    if not math.isfinite(value):
        raise yaml.constructor.ConstructorError(
            None,
            None,
            f"non-finite number {node.value!r} (NaN/inf are not allowed)",
            node.start_mark,
        )
    return value


def _construct_int(loader: yaml.SafeLoader, node: yaml.ScalarNode) -> int:
    try:
        return loader.construct_yaml_int(node)
    except ValueError as e:  # Python refuses int strings of > 4300 digits
        raise yaml.constructor.ConstructorError(
            None, None, f"integer too large: {e}", node.start_mark
        ) from None


_MarkLoader.add_constructor("tag:yaml.org,2002:map", _construct_map)
_MarkLoader.add_constructor("tag:yaml.org,2002:seq", _construct_seq)
_MarkLoader.add_constructor("tag:yaml.org,2002:float", _construct_float)
_MarkLoader.add_constructor("tag:yaml.org,2002:int", _construct_int)


class YamlLimitError(TransportableError, yaml.MarkedYAMLError):
    """A document that is well-formed YAML but beyond what we load (alias bomb, recursion,
    nesting too deep for the constructor)."""

    def __init__(self, problem: str, mark: Any = None) -> None:
        super().__init__(problem=problem, problem_mark=mark)


def _children(node: yaml.Node) -> list[yaml.Node]:
    if isinstance(node, yaml.SequenceNode):
        return list(node.value)
    if isinstance(node, yaml.MappingNode):
        return [x for kv in node.value for x in kv]
    return []


def check_expansion(root: yaml.Node, limit: int = MAX_EXPANDED_NODES) -> int:
    """Node count of ``root`` with every alias expanded, computed on the shared node graph
    (linear in its distinct nodes); raises :class:`YamlLimitError` past ``limit`` or for a
    recursive alias."""
    size: dict[int, int] = {}
    open_: set[int] = set()
    stack: list[tuple[yaml.Node, bool]] = [(root, False)]
    while stack:
        node, done = stack.pop()
        key = id(node)
        if done:
            open_.discard(key)
            total = 1 + sum(size[id(c)] for c in _children(node))
            if total > limit:
                raise YamlLimitError(
                    f"expands to more than {limit} nodes through aliases (alias bomb?)",
                    node.start_mark,
                )
            size[key] = total
            continue
        if key in size:
            continue
        if key in open_:
            raise YamlLimitError("recursive alias (a node contains itself)", node.start_mark)
        open_.add(key)
        stack.append((node, True))
        stack.extend((c, False) for c in _children(node) if id(c) not in size)
    return size[id(root)]


def load_yaml(text: str) -> Any:
    """Parse one YAML document safely (no arbitrary tags) keeping line numbers."""
    loader = _MarkLoader(text)
    try:
        node = loader.get_single_node()
        if node is None:
            return None
        if "*" in text:  # without an alias the node count is bounded by the text length
            check_expansion(node)
        return loader.construct_document(node)
    except RecursionError:
        raise YamlLimitError("nesting too deep") from None
    finally:
        loader.dispose()


def line_of(value: Any, default: int = 0) -> int:
    return int(getattr(value, "line", default) or default)

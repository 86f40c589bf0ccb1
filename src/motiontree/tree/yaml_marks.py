"""Safe YAML loading that keeps line numbers for error messages."""

from __future__ import annotations

from typing import Any

import yaml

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


class DuplicateKeyError(yaml.YAMLError):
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


_MarkLoader.add_constructor("tag:yaml.org,2002:map", _construct_map)
_MarkLoader.add_constructor("tag:yaml.org,2002:seq", _construct_seq)


def load_yaml(text: str) -> Any:
    """Parse one YAML document safely (no arbitrary tags) keeping line numbers."""
    loader = _MarkLoader(text)
    try:
        return loader.get_single_data()
    finally:
        loader.dispose()


def line_of(value: Any, default: int = 0) -> int:
    return int(getattr(value, "line", default) or default)

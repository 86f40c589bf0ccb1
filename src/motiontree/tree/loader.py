"""Loading tree files (YAML, see docs/tree-format.md) with validation before anything ticks.

Every problem becomes a :class:`TreeDefinitionError` naming file, line, node path and field;
all problems of a file are collected and raised together as :class:`TreeValidationError`.
"""

from __future__ import annotations

from pathlib import Path
from types import ModuleType
from typing import Any

import yaml

from motiontree.tree.builder import Builder
from motiontree.tree.errors import BlackboardTypeError, TreeDefinitionError, TreeValidationError
from motiontree.tree.registry import Registry
from motiontree.tree.tree import Tree
from motiontree.tree.yaml_marks import DuplicateKeyError, load_yaml

MAX_TREE_FILE_BYTES = 16 * 1024 * 1024
"""Tree files above this size are refused before reading (a 10 000-node tree is ~0.5 MB)."""


def _default_conditions() -> ModuleType:
    from motiontree.world import conditions

    return conditions


def load_tree(
    path: str | Path,
    registry: Registry,
    *,
    world: Any = None,
    conditions: ModuleType | Any = None,
) -> Tree:
    """Load and validate a YAML tree file; the tree is bound to ``world`` for its conditions.

    ``conditions`` provides ``condition_from_spec`` and ``validate_condition`` (default:
    :mod:`motiontree.world.conditions`).
    """
    p = Path(path)
    try:
        size = p.stat().st_size
        if size > MAX_TREE_FILE_BYTES:  # bounded memory: never read a huge file whole
            raise TreeDefinitionError(
                f"tree file is {size} bytes, more than {MAX_TREE_FILE_BYTES}", file=str(p)
            )
        text = p.read_text(encoding="utf-8")
    except OSError as e:
        raise TreeDefinitionError(f"cannot read tree file: {e.strerror}", file=str(p)) from None
    except UnicodeDecodeError as e:  # UTF-16 / Latin-1 / binary files
        raise TreeDefinitionError(
            f"not UTF-8 text: {e.reason} at byte {e.start}", file=str(p)
        ) from None
    return load_tree_text(text, registry, file=str(p), world=world, conditions=conditions)


def load_tree_text(
    text: str,
    registry: Registry,
    *,
    file: str = "<string>",
    world: Any = None,
    conditions: ModuleType | Any = None,
) -> Tree:
    """Like :func:`load_tree` for YAML text already in memory."""
    try:
        doc = load_yaml(text)
    except DuplicateKeyError as e:
        raise TreeDefinitionError(str(e), file=file, line=e.line, field=e.key) from None
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None) or getattr(e, "context_mark", None)
        line = mark.line + 1 if mark is not None else 0
        reason = getattr(e, "problem", None) or str(e)
        raise TreeDefinitionError(f"YAML syntax: {reason}", file=file, line=line) from None
    return build_tree(doc, registry, file=file, world=world, conditions=conditions)


def build_tree(
    doc: Any,
    registry: Registry,
    *,
    file: str = "<python>",
    world: Any = None,
    conditions: ModuleType | Any = None,
) -> Tree:
    """Build a tree from an already parsed document (a mapping with ``skills``/``tree``)."""
    b = Builder(file, registry, world, conditions or _default_conditions())
    try:
        root = b.build(doc)
    except RecursionError:  # the builder recurses once per nesting level
        raise TreeDefinitionError(
            "tree nested too deeply for the loader (hundreds of levels)", file=file
        ) from None
    if b.errors:
        raise b.errors[0] if len(b.errors) == 1 else TreeValidationError(b.errors)
    assert root is not None  # no errors means a root was built
    try:
        return Tree(root, world=world, params=b.tree_params, file=file)
    except BlackboardTypeError as e:
        raise TreeDefinitionError(str(e), file=file, node_path=e.skill, field=e.param) from None


__all__ = ["build_tree", "load_tree", "load_tree_text"]

"""Resolving the primitive libraries and world model the CLI tools load tree files with.

``--library MODULE[:ATTR]`` names a :class:`~motiontree.tree.Registry`, or a function
returning one (default attribute: ``registry``). Without ``--library`` the tools use the
libraries in :data:`DEFAULT_LIBRARIES` (the standard skill library) in order and take the
first one under which the file validates.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from motiontree.analysis.errors import LibraryError
from motiontree.tree import Registry, Tree, TreeDefinitionError, TreeValidationError, load_tree

DEFAULT_LIBRARIES: tuple[str, ...] = ("motiontree.skills:standard_registry",)


def registry_from(spec: str) -> Registry:
    """The registry named by ``MODULE[:ATTR]``; :class:`LibraryError` says why not."""
    module_name, _, attr = spec.partition(":")
    try:
        module = importlib.import_module(module_name)
    except Exception as e:
        raise LibraryError(f"--library {spec}: cannot import {module_name!r}: {e}") from None
    obj = getattr(module, attr or "registry", None)
    if obj is None:
        raise LibraryError(
            f"--library {spec}: {module_name} has no attribute {attr or 'registry'!r}"
        )
    if callable(obj) and not isinstance(obj, Registry):
        obj = obj()
    if not isinstance(obj, Registry):
        raise LibraryError(f"--library {spec}: {type(obj).__name__} is not a Registry")
    return obj


def merge(registries: Sequence[Registry]) -> Registry:
    """One registry holding every primitive of ``registries`` (a name clash is an error)."""
    out = Registry()
    for reg in registries:
        for name in reg:
            try:
                out.register(reg.get(name), name=name)
            except ValueError as e:
                raise LibraryError(f"--library: {e}") from None
    return out


def world_from(spec: str | None) -> Any:
    """``None``/``"none"`` (no world) or a Turtle scene file (a task's world is resolved
    above this layer, by the commands)."""
    if spec is None or spec == "none":
        return None
    path = Path(spec)
    if path.suffix in (".ttl", ".turtle"):
        from motiontree.world.turtle import load_scene

        try:
            return load_scene(path)
        except Exception as e:
            raise LibraryError(f"--world {spec}: {e}") from None
    raise LibraryError(f"--world {spec}: expected 'none' or a .ttl scene file")


def _count(e: TreeDefinitionError) -> int:
    return len(e.errors) if isinstance(e, TreeValidationError) else 1


def load_with_libraries(
    path: str | Path,
    libraries: Sequence[str] | None = None,
    *,
    world: Any = None,
    loader: Callable[..., Tree] = load_tree,
) -> Tree:
    """Load a tree file with the named libraries (merged), or with the first default
    library under which it validates. Raises the loader's :class:`TreeDefinitionError`
    (with the fewest errors when no default library fits) or :class:`LibraryError`."""
    if libraries:
        return loader(path, merge([registry_from(s) for s in libraries]), world=world)
    failures: list[TreeDefinitionError] = []
    for spec in DEFAULT_LIBRARIES:
        try:
            reg = registry_from(spec)
        except LibraryError:
            continue  # a default library that is not installed (yet)
        try:
            return loader(path, reg, world=world)
        except TreeDefinitionError as e:
            failures.append(e)
    if not failures:
        raise LibraryError("no primitive library available; pass --library MODULE[:ATTR]")
    raise min(failures, key=_count)

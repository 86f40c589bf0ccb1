"""The library of node implementations a tree file's names resolve through.

One per application (never process-global), passed to
:func:`~motiontree.tree.loader.load_tree`. It holds the user's :class:`Primitive` leaves and
the processors (control nodes and decorators); a fresh registry already holds the built-in
processors of docs/semantics.md, and a user registers their own control node the same way
as a primitive (a :class:`~motiontree.tree.processors.Processor` subclass)::

    lib = Registry()

    @lib.register
    class Wait(Primitive): ...

    lib.register(MotionCtrl, name="MotionCtrl")
    lib.register(RecoveryNode)          # a Processor subclass: a custom control node
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import TypeVar

from motiontree.tree.decorators import ForceSuccess, Inverter, Repeat, Retry, Timeout
from motiontree.tree.primitive import Primitive
from motiontree.tree.processors import (
    ParallelFf,
    ParallelFfStar,
    ParallelFs,
    Processor,
    Selector,
    SelectorStar,
    Sequence,
    SerialStar,
)

T = TypeVar("T", bound=type)

BUILTIN_PROCESSORS: tuple[type[Processor], ...] = (
    Sequence,
    SerialStar,
    Selector,
    SelectorStar,
    ParallelFf,
    ParallelFs,
    ParallelFfStar,
    Inverter,
    ForceSuccess,
    Retry,
    Repeat,
    Timeout,
)
"""The processors and decorators every registry starts with (docs/semantics.md)."""


class Registry:
    """Maps the names a tree file uses to :class:`Primitive` and :class:`Processor` classes.

    ``register`` works as a call and as a class decorator; a name registered twice for
    different classes is a ``ValueError``. Processors are found under their ``name`` and
    their ``aliases``.
    """

    def __init__(self) -> None:
        self._classes: dict[str, type[Primitive]] = {}
        self._processors: dict[str, type[Processor]] = {}
        for cls in BUILTIN_PROCESSORS:
            self.register(cls)

    def register(self, cls: T, *, name: str | None = None) -> T:
        if isinstance(cls, type) and issubclass(cls, Processor):
            for key in (name or cls.name, *cls.aliases):
                self._add(self._processors, key, cls, "processor")
            return cls
        if not (isinstance(cls, type) and issubclass(cls, Primitive)):
            raise TypeError(f"{cls!r} is not a Primitive or Processor subclass")
        self._add(self._classes, name or cls.__name__, cls, "primitive")
        return cls

    def _add(self, table: dict[str, type], key: str, cls: type, what: str) -> None:
        if not (isinstance(key, str) and key):
            raise ValueError(f"a {what} name is a non-empty string, got {key!r}")
        clash = self._classes.get(key) or self._processors.get(key)
        if clash is not None and clash is not cls:
            raise ValueError(f"{what} name {key!r} is already registered (as {clash.__name__})")
        table[key] = cls

    # --- primitives -------------------------------------------------------------------------
    def get(self, name: str) -> type[Primitive]:
        """The primitive class registered as ``name`` (``KeyError`` if none)."""
        return self._classes[name]

    def __contains__(self, name: object) -> bool:
        return name in self._classes

    def __iter__(self) -> Iterator[str]:
        return iter(self._classes)

    def names(self) -> list[str]:
        """The registered primitive names, sorted."""
        return sorted(self._classes)

    # --- processors -------------------------------------------------------------------------
    def processor(self, name: str) -> type[Processor] | None:
        """The processor (or decorator) class registered as ``name`` or alias, or None."""
        return self._processors.get(name)

    def processor_names(self, *, decorators: bool) -> list[str]:
        """Registered processor names (aliases included), decorators or the others."""
        return sorted(n for n, c in self._processors.items() if c.is_decorator is decorators)

    def processors(self) -> list[type[Processor]]:
        """Every registered processor class once, in registration order."""
        return list(dict.fromkeys(self._processors.values()))

    def merged(self, other: Registry) -> Registry:
        """A new registry with the entries of both (a name clash is a ``ValueError``)."""
        out = Registry()
        for reg in (self, other):
            for key, prim in reg._classes.items():
                out.register(prim, name=key)
            for key, proc in reg._processors.items():
                out._add(out._processors, key, proc, "processor")
        return out

"""The library of primitive implementations the loader resolves names through."""

from __future__ import annotations

from collections.abc import Iterator
from typing import TypeVar

from motiontree.tree.primitive import Primitive

P = TypeVar("P", bound=type[Primitive])


class Registry:
    """Maps implementation names to :class:`Primitive` classes. One per application (not
    global); pass it to :func:`~motiontree.tree.loader.load_tree`. Usable as a decorator::

        lib = Registry()

        @lib.register
        class Wait(Primitive): ...

        lib.register(MotionCtrl, name="MotionCtrl")
    """

    def __init__(self) -> None:
        self._classes: dict[str, type[Primitive]] = {}

    def register(self, cls: P, *, name: str | None = None) -> P:
        if not (isinstance(cls, type) and issubclass(cls, Primitive)):
            raise TypeError(f"{cls!r} is not a Primitive subclass")
        key = name or cls.__name__
        if key in self._classes and self._classes[key] is not cls:
            raise ValueError(f"primitive name {key!r} is already registered")
        self._classes[key] = cls
        return cls

    def get(self, name: str) -> type[Primitive]:
        return self._classes[name]

    def __contains__(self, name: object) -> bool:
        return name in self._classes

    def __iter__(self) -> Iterator[str]:
        return iter(self._classes)

    def names(self) -> list[str]:
        return sorted(self._classes)


SkillLibrary = Registry

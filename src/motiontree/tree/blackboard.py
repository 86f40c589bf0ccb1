"""The blackboard of one tree execution (§III-C): typed (key, value) entries."""

from __future__ import annotations

import copy
from collections.abc import Iterator
from typing import Any

from motiontree.tree.errors import BlackboardKeyError, BlackboardTypeError
from motiontree.tree.params import Checker, make_checker


class Blackboard:
    """Typed key/value store shared by the skills of *one* tree execution.

    Never process-global: each :class:`~motiontree.tree.tree.Tree` owns one. Skills pull their
    params from it before they tick and push them back right after (so the rightmost skill
    ticked last wins, §III-C). Keys are declared with a param type; :meth:`set` type-checks.

    Example::

        bb = Blackboard()
        bb.declare("force_threshold_n", "float", 10.0)
        bb["force_threshold_n"]  # 10.0
    """

    __slots__ = ("_checkers", "_unset", "data", "types")

    def __init__(self) -> None:
        # ``data`` is public for the tick path, which reads it without a method call.
        self.data: dict[str, Any] = {}
        self.types: dict[str, str] = {}
        self._checkers: dict[str, Checker] = {}
        self._unset: set[str] = set()

    def declare(
        self, key: str, type_name: str = "any", value: Any = None, *, finite: bool = True
    ) -> None:
        """Create ``key`` with a type and an initial value (kept if the key already exists).

        ``finite`` (default): a number stored under a ``float``/``vector``/``mapping`` key
        must be finite (docs/semantics.md, "Blackboard")."""
        if (
            key in self.types
            and self.types[key] != type_name
            and "any" not in (self.types[key], type_name)
        ):
            raise BlackboardTypeError(
                skill="<blackboard>",
                param=key,
                key=key,
                expected=self.types[key],
                value=f"redeclared as {type_name}",
            )
        if key not in self.types or self.types[key] == "any":
            checker = make_checker(type_name, finite=finite)
            # narrowing an ``any`` key: what is already stored must fit the new type
            if not checker(self.data.get(key)):
                raise BlackboardTypeError(
                    skill="<blackboard>",
                    param=key,
                    key=key,
                    expected=type_name,
                    value=self.data[key],
                )
            self.types[key] = type_name
            self._checkers[key] = checker
        if key not in self.data or self.data[key] is None:
            # defaults come from shared ParamSpecs: copy mutable ones so trees never share them
            self.set(key, copy.deepcopy(value) if isinstance(value, list | dict) else value)

    def checker(self, key: str) -> Checker:
        """The type predicate of ``key``.

        For a key still typed ``any`` it is a late-bound predicate, so a node bound before
        another node narrows the key (``any`` → ``float``) checks against the narrowed type.
        """
        if self.types[key] == "any":
            checkers = self._checkers
            return lambda value: checkers[key](value)
        return self._checkers[key]

    def set(self, key: str, value: Any, *, skill: str = "<user>") -> None:
        """Write a declared key, checking its type."""
        if key not in self._checkers:
            raise BlackboardKeyError(f"blackboard key {key!r} was never declared")
        if not self._checkers[key](value):
            raise BlackboardTypeError(
                skill=skill, param=key, key=key, expected=self.types[key], value=value
            )
        self.data[key] = value
        self._unset.discard(key)

    def write(self, key: str, value: Any) -> None:
        """Write a declared key *without* the type check: for a writer whose own typing
        rules decided the value (a BehaviorTree.CPP script, motiontree.interop)."""
        if key not in self._checkers:
            raise BlackboardKeyError(f"blackboard key {key!r} was never declared")
        self.data[key] = value
        self._unset.discard(key)

    def unset(self, key: str) -> None:
        """Remove the value of ``key`` (BT.CPP's ``UnsetBlackboard``): it reads as None and
        ``key in blackboard`` is False until something writes it again. The key stays
        declared, so the nodes bound to it still tick."""
        if key in self.data:
            self.data[key] = None
            self._unset.add(key)

    def __getitem__(self, key: str) -> Any:
        try:
            return self.data[key]
        except KeyError:
            raise BlackboardKeyError(f"blackboard key {key!r} was never declared") from None

    def __setitem__(self, key: str, value: Any) -> None:
        self.set(key, value)

    def __contains__(self, key: object) -> bool:
        # an unset key that a node pushed a value to since exists again
        return key in self.data and not (key in self._unset and self.data[key] is None)

    def __iter__(self) -> Iterator[str]:
        return iter(self.data)

    def __len__(self) -> int:
        return len(self.data)

    def snapshot(self) -> dict[str, Any]:
        """A shallow copy of all entries (for recording)."""
        return dict(self.data)

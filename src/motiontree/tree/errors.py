"""Exceptions of the tree package; each carries the file, node and field it is about."""

from __future__ import annotations

from collections.abc import Sequence

from motiontree._errors import TransportableError


class TreeError(TransportableError):
    """Base class of every error raised by :mod:`motiontree.tree`."""


class TreeDefinitionError(TreeError):
    """A tree or skill definition is wrong; raised at load/build time, before anything ticks.

    ``str()`` gives ``file:line: node_path: field: reason`` on one line so editors can jump to
    the spot. ``file`` is ``"<python>"`` for trees built in code; ``line`` is 0 when unknown.
    """

    def __init__(
        self,
        reason: str,
        *,
        file: str = "<python>",
        line: int = 0,
        node_path: str = "",
        field: str = "",
    ) -> None:
        self.file = file
        self.line = line
        self.node_path = node_path
        self.field = field
        self.reason = reason
        super().__init__(self._one_line())

    def _one_line(self) -> str:
        return (
            f"{self.file}:{self.line}: node {self.node_path or '<root>'}: "
            f"field {self.field or '-'}: {self.reason}"
        )


class TreeValidationError(TreeDefinitionError):
    """Several definition errors of one file, reported at once.

    Its own ``file``/``line``/``node_path``/``field``/``reason`` are those of the first error;
    ``errors`` holds them all and ``str()`` lists one per line.
    """

    def __init__(self, errors: Sequence[TreeDefinitionError]) -> None:
        if not errors:
            raise ValueError("TreeValidationError needs at least one error")
        self.errors = list(errors)
        first = self.errors[0]
        super().__init__(
            first.reason,
            file=first.file,
            line=first.line,
            node_path=first.node_path,
            field=first.field,
        )
        self.args = ("\n".join(e._one_line() for e in self.errors),)

    def __str__(self) -> str:
        return f"{len(self.errors)} error(s):\n" + "\n".join(e._one_line() for e in self.errors)


class BlackboardTypeError(TreeError, TypeError):
    """A skill pushed (or code set) a blackboard value of the wrong type."""

    def __init__(self, *, skill: str, param: str, key: str, expected: str, value: object) -> None:
        self.skill = skill
        self.param = param
        self.key = key
        self.expected = expected
        self.value = value
        super().__init__(
            f"skill {skill!r} param {param!r} (blackboard key {key!r}): expected {expected}, "
            f"got {type(value).__name__} {value!r}"
        )


class BlackboardKeyError(TreeError, KeyError):
    """A blackboard key that was never declared was read or written."""

    def __str__(self) -> str:
        return str(self.args[0]) if self.args else "unknown blackboard key"


class ParamAccessError(TreeError, AttributeError):
    """A primitive assigned a param it did not declare, or one declared as an input
    (``direction="in"``, the default): only ``out`` / ``inout`` params are written back."""

    def __init__(self, node_path: str, param: str, undeclared: bool) -> None:
        self.node_path = node_path
        self.param = param
        why = (
            "is not a declared param"
            if undeclared
            else "is an input (direction 'in'); declare it direction='out' or 'inout' to write it"
        )
        super().__init__(f"skill {node_path}: param {param!r} {why}")


class SkillExecutionError(TreeError):
    """A primitive's hook (``on_start``/``on_tick``/``on_end``) raised; names the node path.

    The original exception is ``__cause__``; the tree is left as it was at the failure.
    """

    def __init__(self, node_path: str, error: BaseException) -> None:
        self.node_path = node_path
        self.error = error
        super().__init__(f"skill {node_path}: {type(error).__name__}: {error}")

"""The base of motiontree's exceptions: they survive a process boundary.

Python rebuilds an exception in the receiving process by calling ``cls(*exc.args)``. Ours
take structured arguments (file, node, field, reason, ...) and hand one formatted message to
``Exception``, so that call fails — ``TypeError: __init__() missing 1 required positional
argument: 'reason'`` — and a process pool (``motiontree table2``, ``motiontree faults``)
reports ``BrokenProcessPool`` instead of the error that names the field. ``__reduce__``
below rebuilds the instance without calling ``__init__``: same type, same message, same
attributes.
"""

from __future__ import annotations

from typing import Any


def reduce_without_init(self: BaseException) -> tuple[Any, ...]:
    """``__reduce__`` for an exception with a structured ``__init__`` (any base class)."""
    return (_rebuild, (type(self), self.args, dict(self.__dict__)))


class TransportableError(Exception):
    """An exception that a worker process can hand back intact (see the module docstring)."""

    __reduce__ = reduce_without_init


def _rebuild(cls: type[BaseException], args: tuple[Any, ...], state: dict[str, Any]) -> Any:
    err = cls.__new__(cls)
    err.args = args
    err.__dict__.update(state)
    return err

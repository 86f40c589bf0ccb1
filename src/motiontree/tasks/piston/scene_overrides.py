"""Scene overrides of a trial (``TrialSpec.scene``, ``--scene NAME=JSON``): checked and applied.

An override replaces one :class:`~motiontree.sim.params.PistonSceneParams` field with a
plain JSON value of the field's type: a number for a float field (an int is a number), an
integer for ``n_segments``, a list of as many numbers for a tuple field
(``deck_center_m``), and for ``contact`` a mapping of the
:class:`~motiontree.sim.params.ContactParams` fields to change (the others keep their
values). A name that is no field is left to the replace, which reports it.

Example::

    bad_scene_override("contact", {"friction": "x"})   # 'friction: must be a number, ...'
    apply_scene_overrides(default_params("gantry"), {"contact": {"friction": 0.1}})
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any

from motiontree.sim.params import PistonSceneParams


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _default(owner: type, name: str) -> Any:
    """The default of dataclass field ``name`` of ``owner`` (``MISSING`` if none)."""
    for f in dataclasses.fields(owner):
        if f.name == name:
            if f.default_factory is not dataclasses.MISSING:
                return f.default_factory()
            return f.default
    return dataclasses.MISSING


def _bad_value(default: Any, value: Any) -> str | None:
    """Why ``value`` cannot replace a field whose default is ``default`` (None: it can)."""
    if dataclasses.is_dataclass(default):
        cls = type(default)
        if not isinstance(value, Mapping):
            return f"must be a mapping of {cls.__name__} fields, got {value!r}"
        for key, item in value.items():
            sub = _default(cls, key)
            if sub is dataclasses.MISSING:
                return f"unknown {cls.__name__} field {key!r}"
            bad = _bad_value(sub, item)
            if bad is not None:
                return f"{key}: {bad}"
        return None
    if isinstance(default, bool):
        ok, kind = isinstance(value, bool), "true or false"
    elif isinstance(default, int):
        ok, kind = isinstance(value, int) and not isinstance(value, bool), "an integer"
    elif isinstance(default, float):
        ok, kind = _is_number(value), "a number"
    elif isinstance(default, tuple):
        ok = isinstance(value, list | tuple) and len(value) == len(default)
        ok = ok and all(_is_number(v) for v in value)
        kind = f"a list of {len(default)} numbers"
    else:
        return None
    return None if ok else f"must be {kind}, got {value!r}"


def bad_scene_override(name: str, value: Any) -> str | None:
    """Why ``value`` cannot be the override of scene field ``name`` (None: it can, or
    ``name`` is no field, which :func:`apply_scene_overrides` reports)."""
    default = _default(PistonSceneParams, name)
    if default is dataclasses.MISSING:
        return None
    return _bad_value(default, value)


def apply_scene_overrides(
    params: PistonSceneParams, overrides: Mapping[str, Any]
) -> PistonSceneParams:
    """``params`` with ``overrides`` in place (lists become tuples; a ``contact`` mapping
    changes only the ContactParams fields it names). An unknown name raises the replace's
    ``TypeError``; values are checked by :func:`bad_scene_override` beforehand."""
    values: dict[str, Any] = {}
    for name, value in overrides.items():
        current = getattr(params, name, None)
        if dataclasses.is_dataclass(current) and isinstance(value, Mapping):
            value = dataclasses.replace(current, **_tuples(value))  # type: ignore[type-var]
        elif isinstance(value, list):
            value = tuple(value)
        values[name] = value
    return dataclasses.replace(params, **values)


def _tuples(values: Mapping[str, Any]) -> dict[str, Any]:
    return {k: tuple(v) if isinstance(v, list) else v for k, v in values.items()}

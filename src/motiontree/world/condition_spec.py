"""The YAML form of conditions: parsing (:func:`condition_from_spec`) and checking
(:func:`validate_condition`).

A spec is one mapping with exactly one key, or a list meaning "all of". Errors carry the
path inside the spec (``"[1].property[2]"``) so a tree loader can prefix file and node.
Nothing is evaluated: values are plain YAML scalars, ``"$name"`` is a parameter reference.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Mapping
from typing import Any

from motiontree.world import conditions as c
from motiontree.world.allen import ALLEN_TOLERANCE_M, AXES, AllenRelation
from motiontree.world.errors import ConditionSpecError
from motiontree.world.model import SIZE, WorldModel

_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
# The paper writes "=" for equality; accept it and store the canonical "==".
_OP_ALIASES = {"=": "=="}


def _key(path: str, key: str) -> str:
    return f"{path}.{key}" if path else key


def _name(x: object, path: str, what: str) -> str:
    if not isinstance(x, str) or not _NAME.match(x):
        raise ConditionSpecError(path, f"{what} must be an identifier, got {x!r}")
    return x


def _text(x: object, path: str, what: str) -> str:
    if not isinstance(x, str) or not x:
        raise ConditionSpecError(path, f"{what} must be a non-empty string, got {x!r}")
    return x


def _args(x: object, path: str, n: int, form: str, optional: int = 0) -> list[Any]:
    if not isinstance(x, list) or not n <= len(x) <= n + optional:
        count = f"{n}" if not optional else f"{n} to {n + optional}"
        raise ConditionSpecError(path, f"expected a list of {count} items {form}, got {x!r}")
    return x


def _op(x: object, path: str) -> str:
    op = _OP_ALIASES.get(x, x) if isinstance(x, str) else x
    if op not in c.OPERATORS:
        ops = " ".join(c.OPERATORS)
        raise ConditionSpecError(
            path, f"operator must be one of {ops} (quote '>' in YAML), got {x!r}"
        )
    return str(op)


def _axis(x: object, path: str) -> str:
    if x not in AXES:
        raise ConditionSpecError(path, f"axis must be x, y or z, got {x!r}")
    return str(x)


def _value(x: object, path: str, op: str) -> c.Value:
    if isinstance(x, str) and x.startswith("$"):
        return c.ParamRef(_name(x[1:], path, "parameter reference"))
    if not isinstance(x, bool | int | float | str):
        raise ConditionSpecError(
            path, f"value must be a number, string, bool or '$param', got {x!r}"
        )
    if op in c.ORDERING_OPERATORS and (isinstance(x, bool) or not isinstance(x, int | float)):
        raise ConditionSpecError(path, f"operator {op} needs a number or '$param', got {x!r}")
    if isinstance(x, float) and not math.isfinite(x):
        raise ConditionSpecError(path, f"value must be finite, got {x!r}")
    return x


def _children(x: object, path: str, kind: str) -> tuple[c.Condition, ...]:
    if not isinstance(x, list) or not x:
        raise ConditionSpecError(path, f"'{kind}' needs a non-empty list of conditions, got {x!r}")
    return tuple(_parse(item, f"{path}[{i}]") for i, item in enumerate(x))


def _p_is_type(a: object, p: str) -> c.Condition:
    x = _args(a, p, 2, "[param, TypeName]")
    return c.IsType(_name(x[0], f"{p}[0]", "param"), _name(x[1], f"{p}[1]", "type name"))


def _p_is_grounded(a: object, p: str) -> c.Condition:
    return c.IsGrounded(_name(a, p, "param"))


def _p_has_property(a: object, p: str) -> c.Condition:
    x = _args(a, p, 2, "[param, Key]")
    return c.HasProperty(_name(x[0], f"{p}[0]", "param"), _text(x[1], f"{p}[1]", "property key"))


def _p_property(a: object, p: str) -> c.Condition:
    x = _args(a, p, 4, "[param, Key, OP, value]")
    op = _op(x[2], f"{p}[2]")
    return c.PropertyCompare(
        _name(x[0], f"{p}[0]", "param"),
        _text(x[1], f"{p}[1]", "property key"),
        op,
        _value(x[3], f"{p}[3]", op),
    )


def _p_relation(a: object, p: str) -> c.Condition:
    x = _args(a, p, 3, "[param_s, predicate, param_o]")
    return c.RelationCondition(
        _name(x[0], f"{p}[0]", "param"),
        _text(x[1], f"{p}[1]", "predicate"),
        _name(x[2], f"{p}[2]", "param"),
    )


def _p_allen(a: object, p: str) -> c.Condition:
    x = _args(a, p, 4, "[param_a, RELATION, AXIS, param_b] (+ optional tolerance_m)", optional=1)
    try:
        rel = AllenRelation.from_name(x[1]) if isinstance(x[1], str) else None
    except ValueError as exc:
        raise ConditionSpecError(f"{p}[1]", str(exc)) from None
    if rel is None:
        raise ConditionSpecError(f"{p}[1]", f"Allen relation must be a name, got {x[1]!r}")
    tol = ALLEN_TOLERANCE_M
    if len(x) == 5:
        t = x[4]
        if isinstance(t, bool) or not isinstance(t, int | float) or not 0 <= t < math.inf:
            raise ConditionSpecError(f"{p}[4]", f"tolerance_m must be a number >= 0, got {t!r}")
        tol = float(t)
    # The documented form is [a, RELATION, AXIS, b]; the contract's example writes
    # [a, RELATION, b, AXIS] ("gripper during target on x"). Accept both; when both
    # slots are axis names the documented order wins, so to_spec() always round-trips.
    if x[2] not in AXES and x[3] in AXES:
        axis_i, b_i = 3, 2
    else:
        axis_i, b_i = 2, 3
    return c.AllenCondition(
        _name(x[0], f"{p}[0]", "param"),
        rel,
        _axis(x[axis_i], f"{p}[{axis_i}]"),
        _name(x[b_i], f"{p}[{b_i}]", "param"),
        tol,
    )


def _distance(absolute: bool) -> Callable[[object, str], c.Condition]:
    def parse(a: object, p: str) -> c.Condition:
        x = _args(a, p, 5, "[param_a, param_b, AXIS, OP, value_m]")
        op = _op(x[3], f"{p}[3]")
        value = _value(x[4], f"{p}[4]", op)
        if not isinstance(value, c.ParamRef) and (isinstance(value, bool | str)):
            raise ConditionSpecError(
                f"{p}[4]", f"distance threshold must be a number, got {value!r}"
            )
        return c.DistanceCompare(
            _name(x[0], f"{p}[0]", "param"),
            _name(x[1], f"{p}[1]", "param"),
            _axis(x[2], f"{p}[2]"),
            op,
            value,
            absolute,
        )

    return parse


_PARSERS: dict[str, Callable[[object, str], c.Condition]] = {
    "is_type": _p_is_type,
    "is_grounded": _p_is_grounded,
    "has_property": _p_has_property,
    "property": _p_property,
    "relation": _p_relation,
    "allen": _p_allen,
    "distance": _distance(False),
    "abs_distance": _distance(True),
    "not": lambda a, p: c.Not(_parse(a, p)),
    "all": lambda a, p: c.All(_children(a, p, "all")),
    "any": lambda a, p: c.AnyOf(_children(a, p, "any")),
}


def _parse(spec: object, path: str) -> c.Condition:
    if isinstance(spec, list):
        return c.All(_children(spec, path, "all"))
    if not isinstance(spec, dict) or len(spec) != 1:
        raise ConditionSpecError(
            path, f"a condition is a mapping with exactly one key or a list, got {spec!r}"
        )
    ((kind, args),) = spec.items()
    parser = _PARSERS.get(kind) if isinstance(kind, str) else None
    if parser is None:
        raise ConditionSpecError(
            path, f"unknown condition {kind!r}; expected one of {', '.join(_PARSERS)}"
        )
    return parser(args, _key(path, kind))


def condition_from_spec(spec: object) -> c.Condition:
    """Parse the YAML form of a condition.

    >>> condition_from_spec({"property": ["src", "WrenchNorm", ">", 10]})
    PropertyCompare(param='src', key='WrenchNorm', op='>', value=10)
    """
    return _parse(spec, "")


def validate_condition(
    cond: c.Condition,
    params: Mapping[str, str],
    world: WorldModel | None = None,
    *,
    defaults: Mapping[str, str] | None = None,
) -> None:
    """Check a parsed condition against a skill's parameters and, optionally, a world.

    ``params`` maps each declared parameter to its declared type. Checks: every parameter
    the condition reads is declared; with a world that has an ontology, ``is_type`` names a
    class and object parameters are declared with an ontology class. ``defaults`` (param ->
    default object label) enables checks on the default objects: they exist, ``property``
    keys exist on them, Allen operands have a ``size``. Raises :class:`ConditionSpecError`
    whose path follows the :meth:`Condition.to_spec` form.
    """
    _validate(cond, "", params, world, defaults or {})


def _validate(
    cond: c.Condition,
    path: str,
    params: Mapping[str, str],
    world: WorldModel | None,
    defaults: Mapping[str, str],
) -> None:
    spec = cond.to_spec()
    if not isinstance(spec, dict):
        raise ConditionSpecError("", f"not a condition spec: {spec!r}")
    (kind,) = spec
    here = _key(path, kind)
    if isinstance(cond, c.Not):
        _validate(cond.child, here, params, world, defaults)
        return
    if isinstance(cond, c.All | c.AnyOf):
        for i, child in enumerate(cond.children):
            _validate(child, f"{here}[{i}]", params, world, defaults)
        return
    listed = isinstance(spec[kind], list)
    args = spec[kind] if listed else [spec[kind]]
    onto = world.ontology if world is not None else None
    _check_thresholds(cond, here, params)
    for i in _object_slots(cond):
        where = f"{here}[{i}]" if listed else here
        _check_object_param(cond, args[i], where, here, params, world, defaults)
    if isinstance(cond, c.IsType) and onto is not None and not onto.has_class(cond.type_name):
        raise ConditionSpecError(f"{here}[1]", f"unknown ontology class {cond.type_name!r}")


def _check_thresholds(cond: c.Condition, here: str, params: Mapping[str, str]) -> None:
    """A ``$param`` threshold of ``property`` / ``distance`` must be a declared parameter."""
    thresholds = {3: cond.value} if isinstance(cond, c.PropertyCompare) else {}
    if isinstance(cond, c.DistanceCompare):
        thresholds = {4: cond.value}
    for i, value in thresholds.items():
        if isinstance(value, c.ParamRef) and value.name not in params:
            raise ConditionSpecError(
                f"{here}[{i}]", f"unknown parameter {value.name!r} in threshold"
            )


def _check_object_param(
    cond: c.Condition,
    name: str,
    where: str,
    here: str,
    params: Mapping[str, str],
    world: WorldModel | None,
    defaults: Mapping[str, str],
) -> None:
    """An object parameter is declared, with an ontology class, and its default fits."""
    if name not in params:
        raise ConditionSpecError(where, f"unknown parameter {name!r}; declared: {sorted(params)}")
    onto = world.ontology if world is not None else None
    if onto is not None and not onto.has_class(params[name]):
        raise ConditionSpecError(
            where, f"parameter {name!r} is declared {params[name]!r}, not an ontology class"
        )
    if world is None or name not in defaults:
        return
    label = defaults[name]
    if not world.has_label(label):
        raise ConditionSpecError(where, f"default object {label!r} of {name!r} is not in the world")
    obj = world.by_label(label)
    if isinstance(cond, c.PropertyCompare) and cond.key not in obj.properties:
        raise ConditionSpecError(f"{here}[1]", f"object {label!r} has no property {cond.key!r}")
    if isinstance(cond, c.AllenCondition) and SIZE not in obj.properties:
        raise ConditionSpecError(where, f"object {label!r} has no 'size' for an Allen relation")


def _object_slots(cond: c.Condition) -> tuple[int, ...]:
    """Positions in the spec list that hold object parameters."""
    if isinstance(cond, c.IsGrounded):
        return (0,)
    if isinstance(cond, c.IsType | c.HasProperty | c.PropertyCompare):
        return (0,)
    if isinstance(cond, c.RelationCondition):
        return (0, 2)
    if isinstance(cond, c.AllenCondition):
        return (0, 3)
    if isinstance(cond, c.DistanceCompare):
        return (0, 1)
    raise ConditionSpecError("", f"cannot validate condition type {type(cond).__name__}")

"""Conditions over world objects (paper §III-A.3): the pre-/post-conditions of skills.

Each condition is a small frozen dataclass whose fields are the whole meaning, so a static
analyser can read them (and prune contradicting branches) without evaluating anything.
:meth:`Condition.evaluate` reads the world through a :class:`ConditionContext` that maps
skill parameter names to the world objects they are bound to right now.

A condition about a parameter that is unbound (``resolve`` returns ``None``) is false,
so ``Not`` of it is true; a missing property makes a comparison false. Values that cannot
be compared raise :class:`ConditionEvaluationError` — that is a bug, not a world state.

The YAML form is parsed by :func:`condition_from_spec` and checked by
:func:`validate_condition` (both in :mod:`motiontree.world.condition_spec`, re-exported).

This is the module to import conditions from; the kinds live next to it and are
re-exported here: the base and shared pieces in :mod:`~motiontree.world.condition_base`,
the contexts in :mod:`~motiontree.world.condition_context`, one-object conditions in
:mod:`~motiontree.world.object_conditions`, two-object (relation, Allen, distance) ones in
:mod:`~motiontree.world.spatial_conditions` and not/all/any in
:mod:`~motiontree.world.logic_conditions`.
"""

from __future__ import annotations

from collections.abc import Mapping

from motiontree.world.condition_base import OPERATORS, Condition, ParamRef, Value
from motiontree.world.condition_base import ORDERING_OPERATORS as ORDERING_OPERATORS
from motiontree.world.condition_context import ConditionContext, StaticContext
from motiontree.world.logic_conditions import All, Any_, AnyOf, Not
from motiontree.world.model import WorldModel
from motiontree.world.object_conditions import HasProperty, IsGrounded, IsType, PropertyCompare
from motiontree.world.spatial_conditions import AllenCondition, DistanceCompare, RelationCondition


def condition_from_spec(spec: object) -> Condition:
    """Parse the YAML form of a condition; see :mod:`motiontree.world.condition_spec`.

    Raises :class:`~motiontree.world.errors.ConditionSpecError` with the path of the problem.
    """
    from motiontree.world import condition_spec  # deferred: it imports this module

    return condition_spec.condition_from_spec(spec)


def validate_condition(
    cond: Condition,
    params: Mapping[str, str],
    world: WorldModel | None = None,
    *,
    defaults: Mapping[str, str] | None = None,
) -> None:
    """Check ``cond`` against declared params (and a world); see
    :func:`motiontree.world.condition_spec.validate_condition`."""
    from motiontree.world import condition_spec

    condition_spec.validate_condition(cond, params, world, defaults=defaults)


__all__ = [
    "OPERATORS",
    "All",
    "AllenCondition",
    "AnyOf",
    "Any_",
    "Condition",
    "ConditionContext",
    "DistanceCompare",
    "HasProperty",
    "IsGrounded",
    "IsType",
    "Not",
    "ParamRef",
    "PropertyCompare",
    "RelationCondition",
    "StaticContext",
    "Value",
    "condition_from_spec",
    "validate_condition",
]

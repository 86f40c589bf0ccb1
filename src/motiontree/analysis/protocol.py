"""The contract between primitives and the static analyser.

A **motion primitive** is any primitive whose instances have a method
``motion_contribution(params) -> MotionContribution | None``: given the node's effective
params (the literal values of the tree file, or the blackboard defaults) it returns the
partial Table I parameter set it adds to the superposition every tick it is ticked, without
a robot, a world or a tick. ``None`` means "contributes nothing with these params".

The analyser assumes (and ``docs/analysis.md`` states) that a motion primitive contributes
in exactly the ticks in which its execution function answers RUNNING or SUCCESS.

Optionally any primitive may declare ``tick_statuses``, the statuses its ``on_tick`` can
answer (a class attribute, a frozenset of :class:`~motiontree.tree.status.Status`).
Undeclared means "any of the three", which is always sound but prunes less. Likewise
``writes_params``, the params its hooks may assign (and so push to the blackboard);
undeclared means every param bound to the blackboard, so conditions elsewhere that read
those keys are not reasoned about together::

    class ConfigMotion(Primitive):
        tick_statuses = frozenset({Status.RUNNING})     # never finishes by itself
        writes_params = frozenset({"contributions"})     # reads everything else

        def motion_contribution(self, params):
            return MotionContribution(self.path, params["fields"])
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Protocol, runtime_checkable

from motiontree.analysis.errors import AnalysisError
from motiontree.motion import MotionContribution
from motiontree.tree import Node, Status

ALL_STATUSES: frozenset[Status] = frozenset({Status.SUCCESS, Status.FAILURE, Status.RUNNING})


@runtime_checkable
class MotionPrimitive(Protocol):
    """What ``motiontree check`` needs of a primitive that moves the robot."""

    def motion_contribution(
        self, params: Mapping[str, Any]
    ) -> MotionContribution | None:  # pragma: no cover - protocol
        ...


def is_motion_primitive(node: Node) -> bool:
    """True when ``node`` is a primitive that declares a motion contribution."""
    return node.kind == "primitive" and callable(getattr(node, "motion_contribution", None))


def contribution_of(node: Node, *, file: str = "<python>") -> MotionContribution | None:
    """The static contribution of ``node`` from its effective params (``None``: no motion).

    Any exception of the primitive's hook becomes an :class:`AnalysisError` naming the file,
    the node and (when the exception carries one) the field.
    """
    if not is_motion_primitive(node):
        return None
    hook = node.motion_contribution  # type: ignore[attr-defined]
    try:
        # the values of the last bind (literals and blackboard defaults); literals if unbound
        result = hook({**node.consts, **node.effective_params()})
    except Exception as e:  # the primitive's own validation (MotionConfigError, ...)
        raise AnalysisError(
            str(getattr(e, "reason", e)),
            file=file,
            node_path=node.path,
            field=str(getattr(e, "field", "") or ""),
        ) from None
    if result is not None and not isinstance(result, MotionContribution):
        raise AnalysisError(
            f"motion_contribution returned {type(result).__name__}, not a MotionContribution",
            file=file,
            node_path=node.path,
        )
    return result


def tick_statuses_of(node: Node) -> frozenset[Status]:
    """The statuses a primitive's execution function may answer (declared or all three)."""
    declared = getattr(type(node), "tick_statuses", None)
    if declared is None:
        return ALL_STATUSES
    out = frozenset(declared)
    if not out or not out <= ALL_STATUSES:
        raise AnalysisError(
            f"tick_statuses must be a non-empty set of SUCCESS/FAILURE/RUNNING, got {declared!r}",
            node_path=node.path,
            field="tick_statuses",
        )
    return out


def writes_params_of(node: Node) -> frozenset[str] | None:
    """The params a primitive declares it may assign (``None``: undeclared, i.e. all)."""
    declared = getattr(type(node), "writes_params", None)
    if declared is None:
        return None
    out = frozenset(declared)
    unknown = out - set(node.specs)
    if unknown:
        raise AnalysisError(
            f"writes_params names undeclared param(s) {sorted(unknown)}",
            node_path=node.path,
            field="writes_params",
        )
    return out

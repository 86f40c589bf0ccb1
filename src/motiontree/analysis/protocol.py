"""The contract between primitives and the static analyser.

A **motion primitive** is any primitive whose instances have a method
``motion_contributions(params) -> Sequence[MotionContribution]``: given the node's
effective params (the literal values of the tree file, or the blackboard defaults) it
returns the partial Table I parameter sets it adds to the tick's motion channel every tick
it is ticked, without a robot, a world or a tick (empty: contributes nothing with these
params). Every :class:`~motiontree.skills.MotionSkill` is one.

The analyser assumes (and ``docs/analysis.md`` states) that a motion primitive contributes
in exactly the ticks in which its execution function answers RUNNING or SUCCESS, and that
the contributions of one tick live one tick (the per-tick channel, docs/semantics.md).

Optionally any primitive may declare ``tick_statuses``, the statuses its ``on_tick`` can
answer (a class attribute, a frozenset of :class:`~motiontree.tree.status.Status`).
Undeclared means "any of the three", which is always sound but prunes less. The params a
primitive may write (and so push to the blackboard) are those its ParamSpecs declare
``direction="out"`` or ``"inout"``; conditions elsewhere that read those keys are not
reasoned about together::

    class Approach(MotionSkill):
        tick_statuses = frozenset({Status.RUNNING})     # never finishes by itself
        params = (ParamSpec("force_n", "float"),)       # an input: never written back

        @classmethod
        def contributions_for(cls, source, values):
            return (MotionContribution(source, {"k_3": 0.0, "c_F3": values["force_n"]}),)
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any, Protocol, runtime_checkable

from motiontree.analysis.errors import AnalysisError
from motiontree.motion import MotionContribution
from motiontree.tree import Node, Status

ALL_STATUSES: frozenset[Status] = frozenset({Status.SUCCESS, Status.FAILURE, Status.RUNNING})


@runtime_checkable
class MotionPrimitive(Protocol):
    """What ``motiontree check`` needs of a primitive that moves the robot."""

    def motion_contributions(
        self, params: Mapping[str, Any]
    ) -> Sequence[MotionContribution]:  # pragma: no cover - protocol
        ...


def is_motion_primitive(node: Node) -> bool:
    """True when ``node`` is a primitive that declares motion contributions."""
    return node.kind == "primitive" and callable(getattr(node, "motion_contributions", None))


def contributions_of(node: Node, *, file: str = "<python>") -> tuple[MotionContribution, ...]:
    """The static contributions of ``node`` from its effective params (empty: no motion).

    Any exception of the primitive's hook becomes an :class:`AnalysisError` naming the file,
    the node and (when the exception carries one) the field.
    """
    if not is_motion_primitive(node):
        return ()
    hook = node.motion_contributions  # type: ignore[attr-defined]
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
    out = tuple(result or ())
    bad = [type(c).__name__ for c in out if not isinstance(c, MotionContribution)]
    if bad:
        raise AnalysisError(
            f"motion_contributions returned {', '.join(bad)}, not MotionContributions",
            file=file,
            node_path=node.path,
        )
    return out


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


def written_params_of(node: Node) -> frozenset[str]:
    """The params a primitive may assign and push: those declared ``out`` / ``inout``."""
    return frozenset(name for name, spec in node.specs.items() if spec.writes)

"""Per-tick :class:`~motiontree.record.trace.TickSample`s of a run (recording, plots).

The tree side (statuses, active skills, blackboard, superposed config, conflicts) and the
robot side (sensed pose and wrench, MG reference, target estimate) are what the controller
had; ``truth`` is the judge's ground truth of the tick, kept apart and never fed back.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

from motiontree.motion import Conflict, MotionContribution
from motiontree.record.trace import TickSample

if TYPE_CHECKING:
    from motiontree.robot.interface import RobotState
    from motiontree.runtime.run import Run


def _json_value(v: Any) -> Any:
    if isinstance(v, MotionContribution):
        return {"source": v.source, "fields": _json_value(dict(v.fields))}
    if isinstance(v, dict):
        return {str(k): _json_value(x) for k, x in v.items()}
    if isinstance(v, list | tuple):
        return [_json_value(x) for x in v]
    if isinstance(v, bool | int | str) or v is None:
        return v
    if isinstance(v, float):
        return v if math.isfinite(v) else None
    return None  # not JSON-able (the controller handle): left out of the record


def blackboard_json(data: dict[str, Any]) -> dict[str, Any]:
    """The blackboard as JSON: objects that are not plain data are dropped."""
    return {k: _json_value(v) for k, v in data.items() if k != "sink"}


def conflict_text(c: Conflict) -> str:
    verdict = "agrees" if c.agrees else f"{c.winner} wins"
    return f"{c.field}: {', '.join(c.sources)} ({verdict})"


def _t3(v: Any) -> tuple[float, float, float]:
    a, b, c = (float(x) for x in v)
    return (a, b, c)


def make_sample(run: Run, state: RobotState, truth: dict[str, Any]) -> TickSample:
    """The sample of the tick just done (``truth``: the judge's truth of this tick)."""
    sup, tree = run.supervisor, run.tree
    link = sup.link
    out = sup.last_output
    ref = out.position if out is not None else state.position.tolist()
    w = state.wrench.tolist()
    q = state.quaternion.tolist()
    sp = link.superposition
    estimate = next(iter(run.estimates.values()), (0.0, 0.0, 0.0))
    return TickSample(
        t_s=float(state.time_s),
        statuses={p: s.name for p, s in tree.status_snapshot().items()},
        active=run.active_skills(),
        blackboard=blackboard_json(tree.blackboard.data),
        motion_config=link.config.as_dict() if link.config is not None else {},
        conflicts=tuple(conflict_text(c) for c in sp.conflicts) if sp is not None else (),
        position=_t3(state.position.tolist()),
        quaternion=(float(q[0]), float(q[1]), float(q[2]), float(q[3])),
        wrench=(w[0], w[1], w[2], w[3], w[4], w[5]),
        reference_position=_t3(ref),
        target_estimate=_t3(estimate),
        truth={k: _json_value(v) for k, v in truth.items()},
        signals=run.world.signal_snapshot(),
    )

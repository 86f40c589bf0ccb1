"""Every piston fault injected into one real insertion run, measured from the simulator.

The run is experiment A at 2.5 mm (30°, seed 0): the head lands on the deck at ~1.75 s and
presses the full 80 N push from ~2.1 s on, unable to enter; each fault of
:data:`~motiontree.safety.faults.FAULTS` is injected at 2.2 s, mid-push. The
result says whether the supervisor stopped with the right kind, how fast, and — from the
simulator's truth, which the controller never sees — whether the push was relieved and the
tool at rest at the end of the hold. ``motiontree faults --piston`` prints one line each.

Example::

    r = run_piston_fault("wrench_nan", robot="gantry")
    print(r.line())    # piston:wrench_nan robot=gantry outcome=stopped(non_finite_wrench) ...
    assert r.survived
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass
from typing import Final

import numpy as np

from motiontree.runtime import Run, RunSpec
from motiontree.runtime.run import RunSpecError
from motiontree.safety.faults import FAULTS

FAULT_AT_S: Final = 2.2
PUSH_RUN: Final = RunSpec(
    task="piston",
    variant="A",
    params={"misalignment_mm": 2.5, "direction_deg": 30.0},
    seed=0,
    time_limit_s=4.0,
)
DETECT_WITHIN_S: Final[dict[str, float]] = {
    "tree_stall": 0.30,
    "force_spike": 0.10,
    "dropout": 0.02,
    "tree_death": 0.0525,
}
"""Detection bounds: the watchdog's 0.2 s deadline after the last completed tick; the mis-set
push must first build up past 120 N, then the 10 ms debounce; the 10 ms stale deadline; the
tree dies in its first tick at or after the fault time (ticks come every 50 ms), and the
dead thread is seen in the next control period. Every other fault: 2.5 ms (caught in the
first or second control period)."""
DEFAULT_DETECT_S: Final = 0.0025
RELIEVED_N: Final = 10.0
"""At the end of the hold the true contact force must be below this (the 80 N push gone)."""
HELD_WITHIN_M: Final = 0.002
"""... and the tool within this distance of the hold anchor (the pose measured at the
fault). Not a speed bound: with the preload gone the head rests on the chamfer edge and may
chatter there (sub-millimetre, peaks of a few mm/s; docs/safety.md), which is physics of
the released part, not motion the hold commands."""


@dataclass(frozen=True)
class PistonFaultResult:
    """One injected fault in the piston run: what the supervisor said, what physics did."""

    kind: str
    robot: str
    expected: str
    outcome: str
    logged: bool
    cause: str
    detect_delay_s: float
    detect_bound_s: float
    final_force_n: float
    final_speed_m_per_s: float
    drift_m: float
    """Distance of the tool from the hold anchor at the end (simulator), m."""

    @property
    def survived(self) -> bool:
        """The right stop, logged, in time; push relieved and tool held where it was."""
        return (
            self.outcome == f"stopped({self.expected})"
            and self.logged
            and 0.0 <= self.detect_delay_s <= self.detect_bound_s
            and self.final_force_n < RELIEVED_N
            and self.drift_m < HELD_WITHIN_M
        )

    def line(self) -> str:
        return (
            f"{'piston:' + self.kind:<22} robot={self.robot:<6} outcome={self.outcome:<26} "
            f"detect={self.detect_delay_s * 1e3:6.1f}ms (bound {self.detect_bound_s * 1e3:5.1f}ms) "
            f"final_force={self.final_force_n:5.1f}N drift={self.drift_m * 1e3:4.2f}mm "
            f"final_speed={self.final_speed_m_per_s * 1e3:4.1f}mm/s "
            f"logged={'yes' if self.logged else 'NO'} survived={'yes' if self.survived else 'NO'}"
        )


def run_piston_fault(
    kind: str, *, robot: str = "gantry", fault_at_s: float = FAULT_AT_S
) -> PistonFaultResult:
    """Inject ``kind`` into the piston push run on ``robot`` and measure it (module doc)."""
    if kind not in FAULTS:
        raise RunSpecError(f"unknown {kind!r}; known: {', '.join(FAULTS)}", field="fault")
    from dataclasses import replace

    spec = replace(PUSH_RUN, robot=robot, fault=kind, fault_at_s=fault_at_s)
    run = Run(spec)
    logger = logging.getLogger("motiontree.safety")
    level = logger.level
    logger.setLevel(logging.CRITICAL)  # the result line says it
    try:
        r = run.run()
    finally:
        logger.setLevel(level)
    expected = FAULTS[kind]
    events = [e for e in r.safety_events if e["kind"] == expected]
    first_t = r.safety_events[0]["t_s"] if r.safety_events else math.inf
    end = run.sim_robot.state()
    anchor = run.supervisor.hold_anchor
    drift = float(np.linalg.norm(end.position - np.asarray(anchor))) if anchor else math.inf
    return PistonFaultResult(
        kind=kind,
        robot=robot,
        expected=expected,
        outcome=r.outcome,
        logged=bool(events),
        cause=str(events[0]["cause"]) if events else "",
        detect_delay_s=first_t - fault_at_s,
        detect_bound_s=DETECT_WITHIN_S.get(kind, DEFAULT_DETECT_S),
        final_force_n=run.scene.tool_contact_force_n(),
        final_speed_m_per_s=float(np.linalg.norm(end.linear_velocity)),
        drift_m=drift,
    )

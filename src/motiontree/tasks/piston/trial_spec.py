"""What one piston trial runs: :class:`TrialSpec` (experiment, misalignment, seed, robot, …).

Plain, frozen data; :meth:`TrialSpec.validate` names the first bad field in an
:class:`~motiontree.tasks.piston.errors.ExperimentSpecError`. The trial that runs it is
:class:`motiontree.tasks.piston.experiment.Trial` (where both names are also importable).

Example::

    spec = TrialSpec(experiment="C", misalignment_mm=3.0, direction_deg=45.0, seed=1,
                     robot="gantry")
    spec.validate()
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from motiontree.tasks.piston.errors import ExperimentSpecError
from motiontree.tasks.piston.faults import check_fault
from motiontree.tasks.piston.scene_overrides import bad_scene_override
from motiontree.tasks.piston.tree import check_experiment

ROBOTS = ("iiwa", "gantry")


@dataclass(frozen=True)
class TrialSpec:
    """What to run. ``direction_deg`` None draws the direction from ``seed``.

    The start pose is random (seeded): the tool starts ``start_height_m`` (a range) above
    the estimated deck, offset horizontally by up to ``start_radius_m`` from it, so the
    Align motion differs per trial and so does the rod swing it excites.
    """

    experiment: str = "C"
    misalignment_mm: float = 0.0
    direction_deg: float | None = None
    seed: int = 0
    robot: str = "iiwa"
    time_limit_s: float = 60.0
    tick_hz: float = 20.0
    start_radius_m: float = 0.05
    start_height_m: tuple[float, float] = (0.20, 0.24)
    tree_params: Mapping[str, Any] = field(default_factory=dict)
    scene: Mapping[str, Any] = field(default_factory=dict)
    """Overrides of :class:`motiontree.sim.params.PistonSceneParams` fields (documented
    dimensions, e.g. ``{"chamfer_width_m": 0.0005}``) on top of the robot's defaults."""
    torque_feedback: bool = False
    fault: str | None = None
    """A fault to inject (:data:`motiontree.tasks.piston.faults.PISTON_FAULTS`), or None."""
    fault_at_s: float = 1.0
    """Simulated time of the injected fault, s."""

    def validate(self) -> None:
        check_experiment(self.experiment)
        if self.robot not in ROBOTS:
            raise ExperimentSpecError("robot", f"must be one of {ROBOTS}; got {self.robot!r}")
        checks = [
            ("misalignment_mm", 0.0 <= self.misalignment_mm <= 20.0, "must be in [0, 20] mm"),
            ("time_limit_s", 0.0 < self.time_limit_s <= 600.0, "must be in (0, 600] s"),
            ("tick_hz", 0.0 < self.tick_hz <= 1000.0, "must be in (0, 1000] Hz"),
            ("start_radius_m", 0.0 <= self.start_radius_m <= 0.2, "must be in [0, 0.2] m"),
            (
                "start_height_m",
                0.17 <= self.start_height_m[0] <= self.start_height_m[1] <= 0.4,
                "needs 0.17 <= low <= high <= 0.4 m (the rod must start clear of the deck)",
            ),
        ]
        if self.direction_deg is not None and not math.isfinite(self.direction_deg):
            checks.append(("direction_deg", False, "must be finite"))
        for name, value in self.scene.items():
            bad_scene = bad_scene_override(name, value)
            if bad_scene is not None:
                checks.append((f"scene.{name}", False, bad_scene))
        bad_fault = check_fault(self.fault, self.fault_at_s)
        if bad_fault is not None:
            checks.append((bad_fault[0], False, bad_fault[1]))
        for name, ok, reason in checks:
            if not ok:
                raise ExperimentSpecError(name, reason)

"""What one piston trial measured: :class:`TrialResult` and its JSON :meth:`~TrialResult.summary`.

Built by :class:`motiontree.tasks.piston.experiment.Trial` (where the name is also
importable); ``motiontree run --json`` prints the summary.

Example::

    result = run_trial(TrialSpec(experiment="C", misalignment_mm=3.0, robot="gantry"))
    result.summary()["success"], result.summary()["time_s"]
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any


@dataclass
class TrialResult:
    """What happened. ``skills`` lists the Fig. 6 skills activated, in order of first
    activation; ``activations`` counts activations per skill."""

    spec: dict[str, Any]
    success: bool
    time_s: float | None
    """Simulated time to success (None on failure)."""
    max_force_n: float
    """Largest sensed force norm at the 1 kHz control rate (impact peaks included), N."""
    max_force_tick_n: float
    """Largest sensed force norm at the tree ticks (what a 20 Hz recording shows), N."""
    max_contact_force_n: float
    """Largest true contact force on the payload (ground truth), N."""
    skills: list[str]
    activations: dict[str, int]
    sim_time_s: float
    wall_time_s: float
    real_time_factor: float
    raw_step_ratio: float
    loop_steps_per_s: float
    raw_steps_per_s: float
    misalignment_m: tuple[float, float]
    final_head_depth_m: float
    rod_block_contact: bool
    """The rod or big end touched the block at some tick."""
    outcome: str = "ok"
    """The safety layer's verdict: ``ok``, or ``stopped(<kind>)`` of the first fault."""
    safety_events: list[dict[str, Any]] = field(default_factory=list)
    """Every logged fault: ``{"t_s", "kind", "cause"}`` (controller clock)."""
    max_over_force_periods: int = 0
    """Longest run of consecutive 1 kHz periods over the force limit (the stop needs
    :data:`~motiontree.tasks.piston.limits.DEBOUNCE_PERIODS`)."""

    def summary(self) -> dict[str, Any]:
        """The JSON object ``motiontree run --json`` prints."""
        d = asdict(self)
        for k in (
            "time_s",
            "max_force_n",
            "max_force_tick_n",
            "max_contact_force_n",
            "sim_time_s",
            "wall_time_s",
            "real_time_factor",
            "raw_step_ratio",
            "loop_steps_per_s",
            "raw_steps_per_s",
            "final_head_depth_m",
        ):
            if d[k] is not None:
                d[k] = round(float(d[k]), 4)
        d["misalignment_m"] = [round(v, 6) for v in self.misalignment_m]
        for e in d["safety_events"]:
            e["t_s"] = round(float(e["t_s"]), 4)
        return d

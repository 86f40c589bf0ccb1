"""SafetyLimits: the numbers the supervisor enforces, validated once at construction."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

from motiontree.safety.errors import SafetyConfigError


@dataclass(frozen=True)
class SafetyLimits:
    """Thresholds and deadlines of the controller-side guards (SI units; see docs/safety.md).

    * ``force_limit_n`` — stop when the sensed contact force norm exceeds it for
      ``force_limit_samples`` consecutive control periods (KUKA's "max control force with
      stop"); the default leaves 40 N over the piston task's 80 N push and stays below the
      MG's F_max = 150 N so a saturated MG can trip it.
    * ``torque_limit_nm`` — the same for the sensed torque norm.
    * ``stale_after_s`` — a sensor sample whose timestamp has not advanced for this long
      is a dropout: stop.
    * ``tree_deadline_s`` — the tree must beat its heartbeat at least this often; past it
      the watchdog holds (4 missed ticks at the paper's 20 Hz).
    * ``relief_time_constant_s`` — in hold the reference slides from where the MG left it
      to the last trusted measured pose with this time constant, so a pressing force
      decays exponentially instead of jumping to zero or staying forever.
    * ``rest_speed_m_per_s`` — below this measured tool speed the robot counts as at rest.
    """

    force_limit_n: float = 120.0
    torque_limit_nm: float = 15.0
    force_limit_samples: int = 3
    stale_after_s: float = 0.010
    tree_deadline_s: float = 0.200
    relief_time_constant_s: float = 0.050
    rest_speed_m_per_s: float = 0.002

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, bool) or not isinstance(value, int | float):
                raise SafetyConfigError("SafetyLimits", f.name, f"expected a number, got {value!r}")
            if not math.isfinite(value) or value <= 0:
                raise SafetyConfigError(
                    "SafetyLimits", f.name, f"must be finite and > 0, got {value!r}"
                )
        if not isinstance(self.force_limit_samples, int):
            raise SafetyConfigError("SafetyLimits", "force_limit_samples", "must be an integer")

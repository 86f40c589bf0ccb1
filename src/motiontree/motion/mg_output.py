"""What the motion generator hands out: its per-step output, its faults, and the quaternion
maths it shares with the rest of motiontree (kept apart from the 1 kHz step itself)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, NamedTuple

from motiontree.motion.config import Quat, Vec3

Wrench = tuple[float, float, float, float, float, float]
ZERO6: Wrench = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


def show_value(value: Any) -> str:
    """``repr(value)`` for a fault message, even where repr itself would raise.

    Python refuses to print an int of more than 4300 digits (ValueError); a fault
    message must never raise, so such an int reads ``<int with N digits>``.
    """
    try:
        return repr(value)
    except ValueError:
        pass
    if isinstance(value, list | tuple):
        inner = ", ".join(show_value(v) for v in value)
        if isinstance(value, list):
            return f"[{inner}]"
        return f"({inner},)" if len(value) == 1 else f"({inner})"
    if isinstance(value, int):
        n = abs(value)
        digits = math.floor(math.log10(n)) + 1
        if n < 10 ** (digits - 1):  # log10 rounds up just below a power of ten
            digits -= 1
        return f"<int with {digits} digits>"
    return f"<{type(value).__name__}>"


@dataclass(frozen=True, slots=True)
class Fault:
    """Why the MG went to hold: ``reason`` for people, ``code`` for programs."""

    code: str
    reason: str
    t_s: float


class MGOutput(NamedTuple):
    """One step's reference for the low-level controller (task frame, SI units).

    ``wrench_cmd`` is the saturated control wrench (F̄_c, T̄_c) of eq. (3); ``fault`` is
    set while the MG holds because of a fault; ``holding`` is True in any hold.
    """

    position: Vec3
    quaternion: Quat
    velocity: Vec3
    angular_velocity: Vec3
    wrench_cmd: Wrench
    fault: Fault | None
    holding: bool
    t_s: float


def quat_multiply(a: Sequence[float], b: Sequence[float]) -> Quat:
    """Hamilton product a ⊗ b of (w, x, y, z) quaternions."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    )


def attitude_error(q: Sequence[float], q_target: Sequence[float]) -> Vec3:
    """Rotation vector (rad, task frame) of q ⊗ q_target⁻¹ along the shortest path (log map)."""
    w, x, y, z = quat_multiply(q, (q_target[0], -q_target[1], -q_target[2], -q_target[3]))
    if w < 0.0:  # q and -q are one attitude: take the short way round
        w, x, y, z = -w, -x, -y, -z
    s = math.sqrt(x * x + y * y + z * z)
    if s < 1e-12:
        return (2.0 * x, 2.0 * y, 2.0 * z)
    scale = 2.0 * math.atan2(s, w) / s
    return (scale * x, scale * y, scale * z)

"""Synthetic tick samples shaped like the paper's experiment B (head stuck, Shake frees it)."""

from __future__ import annotations

import math

from motiontree.record.trace import TickSample

TICK_S = 0.05  # 20 Hz, as in the paper


def experiment_b(n_ticks: int = 160) -> list[TickSample]:
    """Align (0-3 s), Push (3 s on), Shake superposed on Push (5-7 s), Done (7.5 s on)."""
    samples = []
    for k in range(n_ticks):
        t = k * TICK_S
        align = t < 3.0
        shake = 5.0 <= t < 7.0
        done = t >= 7.5
        push = 3.0 <= t < 7.5
        active = tuple(
            name
            for name, on in (("Align", align), ("Push", push), ("Shake", shake), ("Done", done))
            if on
        )
        decay = math.exp(-t / 0.8)
        ex = 0.004 * decay + (0.0015 * math.sin(2 * math.pi * 1.5 * t) if shake else 0.0)
        ey = -0.003 * decay + (0.0015 * math.cos(2 * math.pi * 1.5 * t) if shake else 0.0)
        if t < 3.0:
            ez = 0.030
        elif t < 4.0:
            ez = 0.030 - 0.028 * (t - 3.0)
        elif t < 6.5:
            ez = 0.002
        else:
            ez = max(0.0, 0.002 - 0.004 * (t - 6.5))
        fz = 18.0 if 4.0 <= t < 6.6 else (1.0 if push else 0.0)
        statuses = {"root": "SUCCESS" if done else "RUNNING"}
        statuses.update({f"root/{s}": "RUNNING" for s in active})
        samples.append(
            TickSample(
                t_s=t,
                statuses=statuses,
                active=active,
                blackboard={"tick": k, "stuck": 4.0 <= t < 6.6},
                motion_config={"stiffness_n_per_m": [800.0, 800.0, 800.0]},
                conflicts=(),
                position=(0.5 + ex, ey, 0.2 + ez),
                quaternion=(1.0, 0.0, 0.0, 0.0),
                wrench=(0.2, -0.1, fz, 0.0, 0.0, 0.01),
                reference_position=(0.5, 0.0, 0.2 + ez - 0.001),
                target_estimate=(0.5, 0.0, 0.2),
                truth={
                    "error_to_true_target": [ex, ey, ez],
                    "head_depth_m": max(0.0, 0.002 - ez),
                    "contact_force_n": fz,
                },
            )
        )
    return samples

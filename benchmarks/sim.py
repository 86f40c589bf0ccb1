"""Speed of the simulated robots: real-time factor and loop cost against raw ``mj_step``.

For each robot and each phase (free motion; head pressed on the deck), it runs the 1 kHz
loop a controller runs — build a :class:`Reference` (a stand-in for the MG: a 5 cm circle
at 0.5 Hz), ``command``, ``step``, ``state`` — and compares the physics steps per second
of that loop with raw ``mj_step`` calls replaying the same trajectory. ``--fast`` runs the
same loop through the float fast path the supervisor uses (``state_floats`` and
``command_floats``: no RobotState, no Reference; the same values bit for bit).

Targets (issue 4): iiwa loop >= 10x real time, gantry >= 30x, ratio >= 0.5. The MG step
adds ~10 µs per period on top of what is measured here.

Run: ``.venv/bin/python benchmarks/sim.py [--fast]``; the last line is ``iiwa_rtf=<float>``.
"""

from __future__ import annotations

import argparse
import math

import numpy as np
from motiontree.sim.piston_sim import PistonSim
from motiontree.sim.profiling import RawStepProbe

from motiontree.robot.interface import Reference
from motiontree.sim.scene import RobotKind

STEPS = 4000


def _loop(
    sim: PistonSim, centre: np.ndarray, radius_m: float, steps: int, fast: bool = False
) -> float | None:
    """Run the full state/command/step loop for ``steps`` periods; return raw_step_ratio."""
    robot = sim.robot
    dt = robot.control_dt_s
    w = 2.0 * math.pi * 0.5
    probe = RawStepProbe(sim, window_steps=steps)
    cx, cy, cz = centre.tolist()
    upright, still = (1.0, 0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
    for k in range(steps):
        if fast:
            robot.state_floats()
        else:
            robot.state()
        t = k * dt
        c, s = math.cos(w * t), math.sin(w * t)
        # the stand-in MG emits plain floats, as the real one does
        p = (cx + radius_m * (c - 1.0), cy + radius_m * s, cz)
        v = (-radius_m * w * s, radius_m * w * c, 0.0)
        if fast:
            robot.command_floats(p, upright, v, still)
        else:
            robot.command(Reference.from_floats(p, linear_velocity=v))
        robot.step(1)
        probe.log()
    global _LAST_PROBE
    _LAST_PROBE = probe
    return probe.ratio()


_LAST_PROBE: RawStepProbe | None = None


def measure(kind: RobotKind, phase: str, fast: bool = False) -> dict[str, float]:
    if phase == "free":
        sim = PistonSim(kind)
        centre = sim.robot.state().position
        radius = 0.05
    else:  # head pressed on the deck beside the bore (3 mm misalignment), ~80 N
        sim = PistonSim(kind, misalignment_m=(0.003, 0.0))
        half = sim.scene.params.head_height_m / 2
        start = sim.target_estimate() + np.array([0.0, 0.0, half + 0.001])
        sim.reset(start_position=start)
        centre = start - np.array([0.0, 0.0, 0.021])
        sim.robot.command(Reference(position=centre))
        sim.robot.step(300)
        radius = 0.0
    ratio = _loop(sim, centre, radius, STEPS, fast)
    assert _LAST_PROBE is not None and ratio is not None
    wall = float(_LAST_PROBE.loop_wall_s or 0.0)
    sub = sim.physics_steps_per_control_step
    return {
        "rtf": STEPS * sim.robot.control_dt_s / wall,
        "us_per_control_step": wall / STEPS * 1e6,
        "raw_step_per_s": STEPS * sub / wall / ratio,
        "ratio": ratio,
        "contacts": float(sim.scene.data.ncon),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--fast", action="store_true", help="state_floats / command_floats")
    fast = ap.parse_args().fast
    results: dict[tuple[str, str], dict[str, float]] = {}
    kinds: tuple[RobotKind, ...] = ("iiwa", "gantry")
    for kind in kinds:
        for phase in ("free", "contact"):
            r = measure(kind, phase, fast)
            results[(kind, phase)] = r
            print(
                f"{kind:6s} {phase:7s}: rtf {r['rtf']:6.1f}x  "
                f"{r['us_per_control_step']:6.1f} us/control step  "
                f"raw mj_step {r['raw_step_per_s']:8.0f}/s  "
                f"raw_step_ratio {r['ratio']:.2f}  (contacts {r['contacts']:.0f})"
            )
    print(f"gantry_rtf={results[('gantry', 'free')]['rtf']:.1f}")
    print(f"iiwa_raw_step_ratio={results[('iiwa', 'free')]['ratio']:.2f}")
    print(f"iiwa_rtf={results[('iiwa', 'free')]['rtf']:.1f}")


if __name__ == "__main__":
    main()

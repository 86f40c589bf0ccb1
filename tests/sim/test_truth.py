"""The truth probe's contact forces: solved on a scratch copy past the stages ``mj_step1``
has computed, they are exactly those of a whole ``mj_forward`` of that copy (the way they
were first measured), and nothing is solved when no probe touches."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from motiontree.runtime import Run, RunSpec


def _forward_forces(probe: object, scene: object) -> dict[str, tuple[bool, float]]:
    """The probe's forces from a whole mj_forward of a copy, contact by contact."""
    m, data = scene.model, scene.data  # type: ignore[attr-defined]
    d = mujoco.MjData(m)
    mujoco.mj_copyData(d, m, data)
    mujoco.mj_forward(m, d)
    out = dict.fromkeys(probe._contacts, (False, 0.0))  # type: ignore[attr-defined]
    f6 = np.zeros(6)
    for k in range(d.ncon):
        c = d.contact[k]
        if c.dist > 0.0:
            continue
        g1, g2 = int(c.geom1), int(c.geom2)
        for name, (a, b) in probe._contacts.items():  # type: ignore[attr-defined]
            if (g1 in a and (b is None or g2 in b)) or (g2 in a and (b is None or g1 in b)):
                mujoco.mj_contactForce(m, d, k, f6)
                out[name] = (True, out[name][1] + abs(float(f6[0])))
    return out


@pytest.mark.parametrize("robot", ["gantry", "iiwa"])
def test_contact_forces_are_those_of_a_whole_forward(robot: str) -> None:
    # A at 2.5 mm: the head lands on the deck beside the bore and presses there
    spec = RunSpec(
        task="piston", robot=robot, variant="A",
        params={"misalignment_mm": 2.5, "direction_deg": 30.0}, seed=0, time_limit_s=3.0,
    )  # fmt: skip
    run = Run(spec, compiled=False)
    probe = run.judge.probe
    seen = {"touching": 0, "free": 0}

    def check(t_s: float) -> None:
        got, want = probe.contact_forces(), _forward_forces(probe, run.scene)
        assert got == want, f"t = {t_s}"
        seen["touching" if any(v[0] for v in got.values()) else "free"] += 1

    run.run(on_period=check)
    assert seen["touching"] > 500 and seen["free"] > 500  # both branches, many states

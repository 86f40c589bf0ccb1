"""The compiled MG step (``mt_mg_step``) is :meth:`MotionGenerator.step` bit for bit, over
random (safe) configs and sensed wrenches — every saturation of eqs. (3)-(4) included:
control force and torque over F_max / T_max, accelerations over a_max / α_max, speeds over
v_max / ω_max (and the braking down to a lowered limit), excitations on the clock."""

from __future__ import annotations

from typing import Any

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from motiontree.motion import MotionConfig, MotionGenerator, Platform
from motiontree.runtime.compiled import layout
from tests.runtime.compiled_helpers import NATIVE, START, configs, exact, needs_compiled, ptr

pytestmark = needs_compiled


def _commit(st_: np.ndarray, out: np.ndarray) -> None:
    # what the supervisor kernel does with an ordinary step (mg_commit in _kernels.c)
    st_[:13] = out[:13]
    st_[layout.MG_STEPS] += 1.0
    st_[layout.MG_T] = st_[layout.MG_T0] + st_[layout.MG_STEPS] * st_[layout.MG_DT]


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(cfg=configs(), seed=st.integers(0, 2**32 - 1), scale=st.sampled_from([1.0, 50.0, 400.0]))
def test_compiled_mg_step_equals_the_reference(cfg: MotionConfig, seed: int, scale: float) -> None:
    assert NATIVE is not None
    mg = MotionGenerator(Platform(), 0.001)
    mg.reset(START, (1.0, 0.0, 0.0, 0.0), t_s=0.25)
    mg.step(cfg, (0.0,) * 6)  # load the config (and step once)
    if mg.holding:  # the MG refused the config: that step is the reference's business
        return
    cfg_arr = layout.pack_config(mg, cfg)
    state = np.zeros(layout.MG_SIZE)
    layout.pack_mg(mg, state)
    out, wrench = np.zeros(layout.OUT_SIZE), np.zeros(6)
    rng = np.random.default_rng(seed)
    for _ in range(200):
        w = (rng.standard_normal(6) * scale).tolist()
        wrench[:] = w
        NATIVE.lib.mt_mg_step(ptr(cfg_arr), ptr(state), ptr(wrench), ptr(out))
        ref = mg.step(cfg, w)
        got: Any = (
            tuple(out[0:3]), tuple(out[3:7]), tuple(out[7:10]), tuple(out[10:13]),
            tuple(out[13:19]), out[19],
        )  # fmt: skip
        assert exact(got) == exact(
            (ref.position, ref.quaternion, ref.velocity, ref.angular_velocity, ref.wrench_cmd,
             ref.t_s)
        )  # fmt: skip
        _commit(state, out)
        assert exact(state[: layout.MG_T + 1]) == exact((*mg._p, *mg._q, *mg._v, *mg._w, mg._t))

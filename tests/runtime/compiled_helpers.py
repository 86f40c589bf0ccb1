"""Shared pieces of the compiled-path tests (not a test module): the library, a robot that
reports scripted samples, a compiled supervisor period driven as the runtime drives it,
and exact snapshots to compare the two paths with."""

from __future__ import annotations

import ctypes
import math
from typing import Any

import numpy as np
import pytest
from hypothesis import strategies as st

from motiontree.motion import MotionConfig, Sinusoid
from motiontree.robot.interface import RobotState, reference_floats
from motiontree.runtime.compiled import layout, native_path
from motiontree.safety import Supervisor

NATIVE, WHY = native_path()
START = (0.5, 0.0, 0.3)
floats = st.floats
needs_compiled = pytest.mark.skipif(NATIVE is None, reason=f"compiled path unavailable: {WHY}")


def ptr(a: np.ndarray) -> int:
    return int(a.ctypes.data)


def exact(value: Any) -> Any:
    """``value`` with every float as its repr (NaN equals NaN, -0.0 differs from 0.0):
    two snapshots compare equal only when every float is the same bit pattern."""
    if isinstance(value, float | np.floating):
        return repr(float(value))
    if isinstance(value, np.ndarray):
        return tuple(exact(v) for v in value.tolist())
    if isinstance(value, dict):
        return tuple(sorted((k, exact(v)) for k, v in value.items()))
    if isinstance(value, list | tuple):
        return tuple(exact(v) for v in value)
    if isinstance(value, RobotState):
        return exact(
            (
                value.time_s, value.position, value.quaternion, value.linear_velocity,
                value.angular_velocity, value.wrench,
            )
        )  # fmt: skip
    return value


class SampleRobot:
    """A robot reporting whatever sample the test sets (``sample``: time, position[3],
    quaternion[4], twist[6], wrench[6]) through the supervisor's float fast path, and
    recording the references it is commanded (the 13 floats ``command_floats`` keeps)."""

    control_dt_s = 0.001

    def __init__(self, position: tuple[float, float, float]) -> None:
        self.sample: list[float] = [0.0, *position, 1.0, 0.0, 0.0, 0.0, *([0.0] * 12)]
        self.references: list[tuple[float, ...]] = []

    def state(self) -> RobotState:
        s = self.sample
        return RobotState(
            s[0], np.array(s[1:4]), np.array(s[4:8]), np.array(s[8:11]), np.array(s[11:14]),
            np.array(s[14:20]),
        )  # fmt: skip

    def state_floats(self) -> tuple[float, list[float], list[float], list[float], list[float]]:
        s = self.sample
        return (s[0], s[1:4], s[4:8], s[8:14], s[14:20])

    def command(self, ref: Any) -> None:  # pragma: no cover - the fast path is used
        raise AssertionError("the supervisor commands through command_floats")

    def command_floats(self, p: Any, q: Any, v: Any, w: Any) -> None:
        self.references.append(reference_floats(p, q, v, w))

    def reset(self) -> None:
        pass

    def step(self, n: int = 1) -> None:
        pass


class CompiledSupervisorPeriod:
    """One supervisor period on the compiled kernel (``mt_sup_period``), as the runtime's
    compiled loop runs it: load the config, pack, call; on OK unpack and command the
    reference; on SPECIAL the reference supervisor runs the period (``step_fast``)."""

    def __init__(self, sup: Supervisor, robot: SampleRobot) -> None:
        assert NATIVE is not None
        self.sup, self.robot = sup, robot
        self.fn = NATIVE.lib.mt_sup_period
        self.ss = np.zeros(layout.SS_SIZE)
        self.lim = layout.limits_of(sup)
        self.mgst = np.zeros(layout.MG_SIZE)
        self.out = np.zeros(layout.OUT_SIZE)
        self.wr = np.zeros(6)
        self.smp = np.zeros(layout.SAMPLE_SIZE)
        self.ref = np.zeros(13)
        self.compiled_periods = 0

    def step(self) -> None:
        sup = self.sup
        cfg = layout.load_config(sup)
        special = cfg is None
        if cfg is None:
            cfg = np.zeros(layout.CFG_TERMS)
        layout.pack_supervisor(sup, self.ss, special=special)
        layout.pack_mg(sup.mg, self.mgst)
        self.smp[:] = self.robot.sample
        args = (self.ss, self.lim, self.smp, self.mgst, cfg, self.out, self.wr, self.ref)
        code = self.fn(*(ctypes.c_void_p(ptr(a)) for a in args))
        if code == layout.OK:
            layout.unpack_supervisor(sup, self.ss)
            if self.ss[layout.SS_STEPPED]:
                layout.unpack_mg(sup.mg, self.mgst)
            self.robot.references.append(tuple(self.ref.tolist()))
            self.compiled_periods += 1
        else:
            sup.step_fast()


def supervisor_snapshot(sup: Supervisor) -> Any:
    """Everything a period may change in a supervisor and its MG, exactly."""
    mg = sup.mg
    return exact(
        (
            sup._steps, str(sup.outcome), sup.fault_t_s, sup.holding, sup._hold_t_s,
            [(e.t_s, e.kind, e.cause, e.detail) for e in sup.events],
            sup._last_sample_t, sup._last_fresh_s, sup.last_force, sup._trusted_p,
            sup._trusted_q, sup.max_force_n, sup._over_force, sup._over_torque,
            sup.max_over_force_periods, sup._wrench, sup._anchor, sup._from, sup._hold_q,
            sup._last_state, None if sup.last_output is None else tuple(sup.last_output),
            mg._p, mg._q, mg._v, mg._w, mg._t, mg._steps, mg._holding,
            None if mg._fault is None else (mg._fault.code, mg._fault.reason),
        )
    )  # fmt: skip


@st.composite
def configs(draw: Any) -> MotionConfig:
    """A config the tree could publish: over-damped and within the saturation, at random
    limits (the MG then saturates forces, accelerations and speeds) — and now and then one
    the MG refuses (stiffness over the bound, a constant force over F_max, a zero limit)."""

    def vec(lo: float, hi: float) -> tuple[float, float, float]:
        return (draw(floats(lo, hi)), draw(floats(lo, hi)), draw(floats(lo, hi)))

    v_max, a_max = draw(floats(0.01, 0.5)), draw(floats(1, 60))
    omega_max, alpha_max = draw(floats(0.05, 2)), draw(floats(5, 80))
    f_max, t_max = 10.0 * a_max / 2, 0.5 * alpha_max / 2  # the default Platform's m, I
    k_bound = (f_max / v_max) ** 2 / 40.0
    kappa_bound = (t_max / omega_max) ** 2 / 2.0
    unsafe = draw(st.integers(0, 9)) == 0
    if unsafe:
        k_bound *= 3.0
        v_max = draw(st.sampled_from([v_max, 0.0]))

    def terms(n: int, amp: float) -> tuple[Sinusoid, ...]:
        out = []
        for _ in range(draw(st.integers(0, n))):
            axis, a, f = draw(st.integers(1, 3)), draw(floats(0, amp)), draw(floats(0, 5))
            out.append(Sinusoid(axis, a, f, draw(floats(-math.pi, math.pi))))
        return tuple(out)

    w, x, y, z = draw(floats(0.5, 1)), *vec(-0.3, 0.3)
    n = math.sqrt(w * w + x * x + y * y + z * z)
    return MotionConfig(
        x_g=tuple(s + d for s, d in zip(START, vec(-0.1, 0.1), strict=True)),
        q_g=(w / n, x / n, y / n, z / n),
        x_off=vec(-0.02, 0.02),
        k=vec(0, 0.95 * k_bound),
        kappa=vec(0, 0.95 * kappa_bound),
        F_w=vec(-0.3 * f_max, 0.3 * f_max),
        c_F=vec(-0.9 * f_max, 0.9 * f_max),
        c_T=vec(-0.9 * t_max, 0.9 * t_max),
        force_excitation=terms(3, 0.5 * f_max),
        torque_excitation=terms(2, 0.5 * t_max),
        v_max=v_max,
        omega_max=omega_max,
        a_max=a_max,
        alpha_max=alpha_max,
    )

"""The arrays the compiled kernels (``_kernels.c``) read and write, and the packing of the
Python objects into them: the MG's state and output, a config, the supervisor's state and
limits, a sample. The offsets are mirrored in ``_kernels.c``; :func:`check` compares them
with the library's own (``mt_layout``) before it is used.

An *ordinary* supervisor period is one the supervisor ends without logging anything: the
sample is fresh and finite (or stale within ``stale_after_s``), no force/torque limit is
reached, no e-stop is pending, the tree is alive and within its deadline, the MG steps
without a fault — or the robot is in the safe hold (after a fault or
:meth:`Supervisor.finish`). The kernels run ordinary periods only; anything else — every
fault and NaN path — is detected before any state changes and the period runs through the
reference :class:`Supervisor` (events, messages and latched state are its own).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from motiontree.motion import MGOutput, MotionConfig, MotionGenerator
from motiontree.safety import Supervisor
from motiontree.safety.events import ESTOP

OK, SPECIAL, LINALG = 0, 1, 2
"""The kernels' answers: done; the reference must run the next period (nothing of it
changed); the arm's refresh of Λ failed where numpy's ``inv`` raises ``LinAlgError``."""

# MG state: p (3), q (4), v (3), w (3), t, t0, steps, dt
MG_P, MG_Q, MG_V, MG_W, MG_T, MG_T0, MG_STEPS, MG_DT, MG_SIZE = 0, 3, 7, 10, 13, 14, 15, 16, 17
# MG output: p (3), q (4), v (3), w (3), wrench_cmd (6), t (the clock the step used)
OUT_P, OUT_Q, OUT_V, OUT_W, OUT_CMD, OUT_T, OUT_SIZE = 0, 3, 7, 10, 13, 19, 20
# config: k, kappa, c_F, c_T, F_w, target (3 each), q_t (4), F_max, b, T_max, b_r, φ/m, φ/I,
# a_max, v_max, α_max, ω_max, #force terms, #torque terms, then (axis, amp, ω, φ) per term
CFG_INVM, CFG_OMEGAMAX, CFG_NF, CFG_NT, CFG_TERMS = 26, 31, 32, 33, 34
# supervisor state
SS_STEPS, SS_DT, SS_LAST_T, SS_LAST_FRESH = 0, 1, 2, 3
SS_OVER_F, SS_OVER_T, SS_MAX_OVER, SS_MAX_F = 4, 5, 6, 7
SS_FORCE, SS_TRUSTED_P, SS_TRUSTED_Q, SS_WRENCH = 8, 11, 14, 18
SS_HOLD, SS_HOLD_T0, SS_FROM, SS_ANCHOR, SS_HOLD_Q = 24, 25, 26, 29, 32
SS_CHECKS, SS_SPECIAL, SS_WATCH_TREE, SS_LAST_BEAT = 36, 37, 38, 39
SS_FRESH, SS_STEPPED, SS_SAMPLE, SS_OUT = 40, 41, 42, 62
SS_SIZE = SS_OUT + OUT_SIZE
# limits
LIM_FORCE, LIM_TORQUE, LIM_SAMPLES, LIM_STALE, LIM_DEADLINE, LIM_TAU, LIM_TORQUE_FB = range(7)
LIM_SIZE = 7
SAMPLE_SIZE = 20
"""A sample: ``(t, p[3], q[4], twist[6], wrench[6])``."""
# signal accumulators (WrenchSignals): count, sums, low-pass (has, fx, fy, fz, |F|), alpha
SG_N, SG_SX, SG_SY, SG_SZ, SG_SN, SG_HAS_LP, SG_LP, SG_ALPHA, SG_SIZE = 0, 1, 2, 3, 4, 5, 6, 10, 11

PYTHON_LAYOUT = (
    MG_SIZE, OUT_SIZE, CFG_TERMS, SS_SIZE, LIM_SIZE, SAMPLE_SIZE, SG_SIZE,
    MG_T, MG_T0, MG_STEPS, MG_DT, OUT_CMD, OUT_T, CFG_NF, CFG_NT, CFG_INVM, CFG_OMEGAMAX,
    SS_WRENCH, SS_HOLD_Q, SS_LAST_BEAT, SS_SAMPLE, SS_OUT, LIM_TORQUE_FB, SG_ALPHA,
)  # fmt: skip
"""The constants ``mt_layout`` reports first, in its order (then the loop struct's)."""


# --- the motion generator ------------------------------------------------------------------
def pack_config(mg: MotionGenerator, config: MotionConfig) -> np.ndarray:
    """``config`` as the kernels read it, for ``mg`` (which has loaded it: ``mg._d``); built
    once per config object and kept in its ``_derived`` cache, so an unchanged config (the
    superposition returns the same object tick after tick) costs nothing."""
    d = mg._d
    cached = config._derived.get("mg_kernel")
    if cached is not None and cached[0] is d[0] and cached[1] == d[9]:
        return cached[2]
    _, _, der, gain_m, gain_i, target, qt, fterms, tterms, dt = d
    values = [
        *config.k, *config.kappa, *config.c_F, *config.c_T, *config.F_w, *target, *qt,
        der[0], der[1], der[3], der[4], gain_m, gain_i,
        config.a_max, config.v_max, config.alpha_max, config.omega_max,
        float(len(fterms)), float(len(tterms)),
    ]  # fmt: skip
    for axis, amp, omega, phase in (*fterms, *tterms):
        values += [float(axis), amp, omega, phase]
    arr = np.array(values, dtype=np.float64)
    config._derived["mg_kernel"] = (d[0], dt, arr)
    return arr


def load_config(sup: Supervisor) -> np.ndarray | None:
    """The config the supervisor's MG steps on next, loaded as ``MotionGenerator._load``
    loads it on its next step, as the kernels read it; None when no period may run
    compiled (the MG holds on its own, or the config is unsafe: the reference step holds
    and reports it). In the safe hold (the MG is not stepped) an empty array."""
    mg = sup.mg
    if sup.outcome.stopped or sup.holding:
        return _NO_CONFIG
    if mg._holding:
        return None
    cfg = sup.link.config if sup._config is None else sup._config
    cfg = cfg or sup.base_config
    if cfg is not mg._cfg:
        d = cfg._derived.get("mg")
        if d is None or d[0] is not mg.platform or d[9] != mg.dt_s:
            d = mg._prepare(cfg)
            cfg._derived["mg"] = d
        if d[1]:
            return None
        mg._cfg, mg._d = cfg, d
    return pack_config(mg, cfg)


_NO_CONFIG = np.zeros(CFG_TERMS)


def pack_mg(mg: MotionGenerator, st: np.ndarray) -> None:
    st[MG_P : MG_P + 3] = mg._p
    st[MG_Q : MG_Q + 4] = mg._q
    st[MG_V : MG_V + 3] = mg._v
    st[MG_W : MG_W + 3] = mg._w
    st[MG_T] = mg._t
    st[MG_T0] = mg._t0
    st[MG_STEPS] = mg._steps
    st[MG_DT] = mg.dt_s


def unpack_mg(mg: MotionGenerator, st: np.ndarray) -> None:
    v = st.tolist()
    mg._p = (v[0], v[1], v[2])
    mg._q = (v[3], v[4], v[5], v[6])
    mg._v = (v[7], v[8], v[9])
    mg._w = (v[10], v[11], v[12])
    mg._t = v[MG_T]
    mg._steps = int(v[MG_STEPS])


# --- the supervisor --------------------------------------------------------------------------
def limits_of(sup: Supervisor) -> np.ndarray:
    lim = sup.limits
    return np.array(
        [
            lim.force_limit_n,
            lim.torque_limit_nm,
            float(lim.force_limit_samples),
            lim.stale_after_s,
            lim.tree_deadline_s,
            lim.relief_time_constant_s,
            1.0 if sup.torque_feedback else 0.0,
        ]
    )


def pack_supervisor(sup: Supervisor, ss: np.ndarray, *, special: bool) -> None:
    """``sup``'s state into ``ss``; ``special``: the caller found a reason why no period may
    run compiled (see :func:`load_config`)."""
    stopped = sup.outcome.stopped
    link = sup.link
    estop = sup._estop is not None and (not stopped or ESTOP not in sup._kinds_logged)
    tree = sup.watch_tree and not stopped and (link.problem is not None or not link.alive())
    t0 = sup.fault_t_s if sup.fault_t_s is not None else sup._hold_t_s
    ss[SS_STEPS] = sup._steps
    ss[SS_DT] = sup.dt_s
    ss[SS_LAST_T] = sup._last_sample_t
    ss[SS_LAST_FRESH] = sup._last_fresh_s
    ss[SS_OVER_F] = sup._over_force
    ss[SS_OVER_T] = sup._over_torque
    ss[SS_MAX_OVER] = sup.max_over_force_periods
    ss[SS_MAX_F] = sup.max_force_n
    ss[SS_FORCE : SS_FORCE + 3] = sup.last_force
    ss[SS_TRUSTED_P : SS_TRUSTED_P + 3] = sup._trusted_p
    ss[SS_TRUSTED_Q : SS_TRUSTED_Q + 4] = sup._trusted_q
    ss[SS_WRENCH : SS_WRENCH + 6] = sup._wrench
    ss[SS_HOLD] = 1.0 if (stopped or sup.holding) else 0.0
    ss[SS_HOLD_T0] = math.nan if t0 is None else t0  # NaN: the hold starts now
    ss[SS_FROM : SS_FROM + 3] = sup._from
    ss[SS_ANCHOR : SS_ANCHOR + 3] = sup._anchor
    ss[SS_HOLD_Q : SS_HOLD_Q + 4] = sup._hold_q
    ss[SS_CHECKS] = 0.0 if stopped else 1.0
    ss[SS_SPECIAL] = 1.0 if (special or estop or tree) else 0.0
    ss[SS_WATCH_TREE] = 1.0 if sup.watch_tree else 0.0
    ss[SS_LAST_BEAT] = link.last_beat_s
    ss[SS_FRESH] = 0.0
    ss[SS_STEPPED] = 0.0


def unpack_supervisor(sup: Supervisor, ss: np.ndarray) -> None:
    """The committed periods' state back into ``sup`` (after at least one period)."""
    v = ss.tolist()
    sup._steps = int(v[SS_STEPS])
    sup._last_sample_t = v[SS_LAST_T]
    sup._last_fresh_s = v[SS_LAST_FRESH]
    sup._over_force = int(v[SS_OVER_F])
    sup._over_torque = int(v[SS_OVER_T])
    sup.max_over_force_periods = int(v[SS_MAX_OVER])
    sup.max_force_n = v[SS_MAX_F]
    sup.last_force = (v[SS_FORCE], v[SS_FORCE + 1], v[SS_FORCE + 2])
    sup._trusted_p = (v[SS_TRUSTED_P], v[SS_TRUSTED_P + 1], v[SS_TRUSTED_P + 2])
    q = SS_TRUSTED_Q
    sup._trusted_q = (v[q], v[q + 1], v[q + 2], v[q + 3])
    s = SS_SAMPLE
    w = v[s + 14 : s + 20]
    if v[SS_FRESH]:  # the sample became the MG's wrench: one list, as in the reference
        w = v[SS_WRENCH : SS_WRENCH + 6]
        sup._wrench = w
    sup._last_state = (v[s], v[s + 1 : s + 4], v[s + 4 : s + 8], v[s + 8 : s + 14], w)
    if v[SS_STEPPED]:
        o = SS_OUT
        sup.last_output = MGOutput(
            (v[o + OUT_P], v[o + OUT_P + 1], v[o + OUT_P + 2]),
            (v[o + OUT_Q], v[o + OUT_Q + 1], v[o + OUT_Q + 2], v[o + OUT_Q + 3]),
            (v[o + OUT_V], v[o + OUT_V + 1], v[o + OUT_V + 2]),
            (v[o + OUT_W], v[o + OUT_W + 1], v[o + OUT_W + 2]),
            (v[o + 13], v[o + 14], v[o + 15], v[o + 16], v[o + 17], v[o + 18]),
            None,
            False,
            v[o + OUT_T],
        )


def check(reported: Any) -> None:
    """Raise :class:`OSError` unless the library's layout is this module's."""
    got = tuple(int(x) for x in reported[: len(PYTHON_LAYOUT)])
    if got != PYTHON_LAYOUT:
        raise OSError(f"_kernels layout {got} differs from layout.py's {PYTHON_LAYOUT}")

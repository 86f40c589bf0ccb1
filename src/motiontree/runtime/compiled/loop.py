"""The runtime's 1 kHz loop on the compiled kernels: :meth:`CompiledLoop.control` does what
``Run._control``'s reference loop does (supervisor step, robot step, signal filters, the
torque log, an ``on_period`` hook), bit for bit.

Between two tree ticks the periods run in one call of ``mt_periods``; the Python objects
(supervisor, MG, signals, truth statistics, torque log) are packed into arrays before it
and unpacked after it, the robot's own arrays and MuJoCo's data are shared. A period the
kernels hand back (a fault, an e-stop, a NaN: :data:`~.layout.SPECIAL`) runs through the
reference objects, then the compiled periods go on. One period per call (the hook and the
wrappers run between periods) when there is an ``on_period`` hook, a stepper wrapper (the
``estop`` fault's :class:`~motiontree.safety.faults.EStopAt`), a sensor-fault wrapper
(:class:`~motiontree.safety.faults.FaultyRobot`: the sample is read through it) or a
liveness probe on the link (a threaded tree).
"""

from __future__ import annotations

import ctypes
from collections.abc import Callable
from typing import Any

import numpy as np

from motiontree.motion import MotionGenerator
from motiontree.robot.interface import RobotState
from motiontree.runtime.compiled import layout
from motiontree.runtime.compiled.native import Native
from motiontree.runtime.signals import WrenchSignals
from motiontree.safety import Supervisor
from motiontree.safety.faults import EStopAt, FaultyRobot
from motiontree.sim import ArmSim, GantrySim

Hook = Callable[[float], None]
_P, _L, _D = ctypes.c_void_p, ctypes.c_int64, ctypes.c_double
_FUNCTIONS = (
    "mj_step1",
    "mj_step2",
    "mj_jac_site",
    "mj_solve_m",
    "mju_sub_quat",
    "mju_rot_vec_quat",
    "dgemv",
    "dgemm",
    "dgesv",
)
_INTS = (
    "site",
    "substeps",
    "countdown",
    "refresh",
    "d0",
    "n",
    "arm",
    "nv",
    "nu",
    "n_rigid",
    "n_hanging",
    "n_ext",
    "log_steps",
    "log_cap",
)
_FLOATS = ("time", "timestep", "max_contact_sq", "m_sum", "g", "kq", "dq", "two_zeta")
_POINTERS = (
    "ss", "lim", "mgst", "cfg", "out", "wr", "sample", "ref", "sig",
    "state13", "ft", "ft_xmat", "ft_xpos", "tool_xpos", "tool_xmat", "xipos", "rigid",
    "m_rigid", "hanging",
    "k", "dvec", "twist", "err", "rotvec", "f", "kerr", "tau", "tau0", "dqv", "tau_null",
    "qvel", "bias", "quat", "q_home", "qpos_arm", "qvel_arm", "ctrl", "lo", "hi",
    "jac", "minv_jt", "lam", "null_t", "jmj", "lm", "nt", "work", "ipiv", "ints",
    "ext", "log", "dctrl",
)  # fmt: skip
_ARM_ONLY = (
    "tau0",
    "dqv",
    "tau_null",
    "q_home",
    "qpos_arm",
    "qvel_arm",
    "minv_jt",
    "lam",
    "null_t",
)


class MtLoop(ctypes.Structure):
    """``MtLoop`` of ``_kernels.c``, field for field."""

    _fields_ = [
        *((n, _P) for n in (*_FUNCTIONS, "model", "data")),
        *((n, _L) for n in _INTS),
        *((n, _D) for n in _FLOATS),
        *((n, _P) for n in _POINTERS),
    ]


def struct_mismatch(reported: tuple[int, ...]) -> str | None:
    """Why :class:`MtLoop` is not the library's struct (None: it is): its size and the
    offsets ``mt_layout`` reports after the array layout."""
    mine = (
        ctypes.sizeof(MtLoop), MtLoop.time.offset, MtLoop.ss.offset, MtLoop.ipiv.offset,
        MtLoop.dctrl.offset,
    )  # fmt: skip
    theirs = tuple(reported[len(layout.PYTHON_LAYOUT) :])
    if theirs != mine:
        return f"_kernels' MtLoop (size, offsets) {theirs} differs from loop.py's {mine}"
    return None


def ineligible(run: Any) -> str | None:
    """Why ``run``'s loop cannot run compiled (None: it can)."""
    sup, robot = run.supervisor, run.sim_robot
    if type(sup) is not Supervisor or sup._clock is not None:
        return "the supervisor is not the plain Supervisor on the period clock"
    if type(sup.mg) is not MotionGenerator:
        return "the motion generator is not the plain MotionGenerator"
    if type(robot) not in (ArmSim, GantrySim):
        return f"the robot backend {type(robot).__name__} has no compiled law"
    if not (run.robot is robot or (type(run.robot) is FaultyRobot and run.robot.inner is robot)):
        return "the controller reads the robot through an unknown wrapper"
    if not (
        run.stepper is run.robot
        or (type(run.stepper) is EStopAt and run.stepper.inner is run.robot)
    ):
        return "the loop steps the robot through an unknown wrapper"
    if type(run.signals) is not WrenchSignals:
        return "the signal filters are not WrenchSignals"
    return None


class CompiledLoop:
    """The compiled form of one run's 1 kHz loop (see the module docstring)."""

    def __init__(self, run: Any, native: Native) -> None:
        self.sup: Supervisor = run.supervisor
        self.mg: MotionGenerator = self.sup.mg
        self.robot: Any = run.sim_robot  # an ArmSim or a GantrySim (ineligible() says)
        self.scene = run.scene
        self.signals: WrenchSignals = run.signals
        self.faulty: FaultyRobot | None = run.robot if run.robot is not self.robot else None
        self.stepper = run.stepper
        self.wrapped_stepper = run.stepper is not run.robot
        self._periods = native.lib.mt_periods
        self._ran = ctypes.c_int64(0)
        self._ran_ref = ctypes.byref(self._ran)
        r = self.robot
        m, d = self.scene.model, self.scene.data
        self.ss = np.zeros(layout.SS_SIZE)
        self.lim = layout.limits_of(self.sup)
        self._limits, self._feedback = self.sup.limits, self.sup.torque_feedback
        self.mgst = np.zeros(layout.MG_SIZE)
        self.sample = np.zeros(layout.SAMPLE_SIZE)
        self.sig = np.zeros(layout.SG_SIZE)
        self.sig[layout.SG_ALPHA] = self.signals._alpha
        nv, nu = int(m.nv), int(m.nu)
        hanging = np.zeros((max(1, len(r._hanging)), 8))
        for i, (weight, pivot) in enumerate(r._hanging):
            hanging[i, 0], hanging[i, 1] = weight, len(pivot)
            for j, (k, o) in enumerate(pivot):
                hanging[i, 2 + 2 * j], hanging[i, 3 + 2 * j] = k, o
        arrays: dict[str, np.ndarray] = {
            "ss": self.ss, "lim": self.lim, "mgst": self.mgst, "cfg": layout._NO_CONFIG,
            "out": np.zeros(layout.OUT_SIZE), "wr": np.zeros(6), "sample": self.sample,
            "ref": r._ref_all, "sig": self.sig,
            "state13": r._v_state, "ft": r._v_ft, "ft_xmat": r._v_ft_xmat,
            "ft_xpos": r._v_ft_xpos, "tool_xpos": r._v_tool_xpos, "tool_xmat": r._v_tool_xmat,
            "xipos": d.xipos, "rigid": np.array(r._rigid, dtype=np.int64),
            "m_rigid": np.array(r._m_rigid), "hanging": hanging,
            "k": r._k, "twist": r._twist, "err": r._err, "rotvec": r._rotvec,
            "f": r._f, "kerr": r._kerr, "tau": r._tau,
            "qvel": r._v_qvel, "bias": r._v_bias, "quat": r._v_quat,
            "ctrl": r._v_ctrl, "lo": r._lo, "hi": r._hi, "jac": r._jac,
            "ext": self.scene._v_ext, "dctrl": d.ctrl, "log": np.zeros((1, nu)),
            # the refresh's scratch: J M⁻¹ Jᵀ, Λ J M⁻¹, Jᵀ Λ J M⁻¹, dgesv's buffers
            "jmj": np.zeros((6, 6)), "lm": np.zeros((6, nv)), "nt": np.zeros((nv, nv)),
            "work": np.zeros(72), "ipiv": np.zeros(6, dtype=np.int64),
            "ints": np.zeros(4, dtype=np.int64),
        }  # fmt: skip
        self.arm = type(r) is ArmSim
        if self.arm:
            a = r
            arrays.update(
                dvec=a._dvec, tau0=a._tau0, dqv=a._dqv, tau_null=a._tau_null,
                q_home=a._q_home, qpos_arm=a._v_qpos_arm, qvel_arm=a._v_qvel_arm,
                minv_jt=a._minv_jt, lam=a._lam, null_t=a._null_t,
            )  # fmt: skip
            d0, n = a._d0, a._n
        else:  # the gantry: six controlled dofs, no refresh, no null-space task
            empty = np.zeros(1)
            arrays.update(dvec=r._d)
            for name in _ARM_ONLY:
                arrays[name] = empty
            d0, n = int(r.scene.robot_dofs[0]), 6
        for name, arr in arrays.items():
            if arr.dtype not in (np.float64, np.int64) or not arr.flags.c_contiguous:
                raise TypeError(f"compiled loop: {name} is no contiguous 64-bit array")
        self._arrays = arrays  # keeps them alive while the struct points at them
        self.L = L = MtLoop()
        for fn in _FUNCTIONS:
            setattr(L, fn, getattr(native, fn))
        L.model, L.data = m._address, d._address
        L.site, L.substeps, L.d0, L.n, L.nv, L.nu = r._tool, r._substeps, d0, n, nv, nu
        L.arm = 1 if self.arm else 0
        if self.arm:
            L.refresh = a._refresh
            L.kq, L.dq, L.two_zeta = a._kq, a._dq, a._two_zeta
        L.n_rigid, L.n_hanging, L.n_ext = len(r._rigid), len(r._hanging), len(self.scene._v_ext)
        L.timestep, L.m_sum, L.g = float(m.opt.timestep), r._m_rigid_sum, r._g
        for name in _POINTERS:
            setattr(L, name, arrays[name].ctypes.data)
        self._cfg_array = layout._NO_CONFIG
        self._log_array: Any = None
        self._L_ref = ctypes.byref(L)

    # --- the loop --------------------------------------------------------------------------
    def control(self, n_steps: int, log: Any, on_period: Hook | None) -> None:
        """``n_steps`` control periods, as ``Run._control``'s reference loop runs them."""
        per_period = (
            on_period is not None
            or self.wrapped_stepper
            or self.faulty is not None
            or self.sup.link._liveness is not None
        )
        done = 0
        while done < n_steps:
            state: RobotState | None = None
            if self.faulty is not None:
                try:
                    state = self.faulty.state()
                except Exception:  # sensor_raise: the reference period logs it
                    self._reference_period(log, on_period)
                    done += 1
                    continue
                self._given(state)
            ran, code = self._call(1 if per_period else n_steps - done, log, state is not None)
            done += ran
            if ran:
                if state is not None:
                    self.sup._last_state = state
                if self.wrapped_stepper:
                    self.stepper.after_period()
                if on_period is not None:
                    on_period(self.sup.now())
            if code == layout.SPECIAL:
                self._reference_period(log, on_period)
                done += 1
            elif code == layout.LINALG:
                raise np.linalg.LinAlgError("Singular matrix")

    def _given(self, s: RobotState) -> None:
        """The sample read through the sensor-fault wrapper, as ``Supervisor._check``
        reads a :class:`RobotState`."""
        smp = self.sample
        smp[0] = s.time_s
        smp[1:4] = s.position.tolist()
        smp[4:8] = s.quaternion.tolist()
        smp[8:11] = s.linear_velocity.tolist()
        smp[11:14] = s.angular_velocity.tolist()
        smp[14:20] = s.wrench.tolist()

    def _reference_period(self, log: Any, on_period: Hook | None) -> None:
        """One period through the reference objects (``Run._control``'s loop body)."""
        sup = self.sup
        sup.step_fast()
        self.stepper.step(1)
        self.signals.add(*sup.last_force)
        if log is not None:
            log.log()
        if on_period is not None:
            on_period(sup.now())

    def _call(self, n: int, log: Any, given: bool) -> tuple[int, int]:
        cfg = layout.load_config(self.sup)
        special = cfg is None
        if cfg is None:
            cfg = layout._NO_CONFIG
        L = self.L
        if self.arm and self.robot._q_home is not self._arrays["q_home"]:
            self._arrays["q_home"] = q_home = self.robot._q_home
            L.q_home = q_home.ctypes.data  # a reset places the arm anew
        if cfg is not self._cfg_array:
            self._cfg_array = cfg  # kept in the config's cache: alive while in use
            L.cfg = cfg.ctypes.data
        self._pack(log, special)
        code = self._periods(self._L_ref, n, 1 if given else 0, self._ran_ref)
        ran = self._ran.value
        if ran:
            self._unpack(log)
        return ran, code

    def _pack(self, log: Any, special: bool) -> None:
        sup = self.sup
        if sup.limits is not self._limits or sup.torque_feedback is not self._feedback:
            self._limits, self._feedback = sup.limits, sup.torque_feedback
            self.lim[:] = layout.limits_of(sup)  # the limits in force, should they change
        layout.pack_supervisor(sup, self.ss, special=special)
        layout.pack_mg(self.mg, self.mgst)
        L, sg, sig = self.L, self.signals, self.sig
        L.time = self.scene.data.time
        L.max_contact_sq = self.scene._max_contact_sq
        if self.arm:
            L.countdown = self.robot._countdown
        sig[layout.SG_N], sig[layout.SG_SX], sig[layout.SG_SY], sig[layout.SG_SZ] = (
            sg._n,
            sg._sx,
            sg._sy,
            sg._sz,
        )
        sig[layout.SG_SN] = sg._sn
        lp = sg._lp
        sig[layout.SG_HAS_LP] = 0.0 if lp is None else 1.0
        if lp is not None:
            sig[layout.SG_LP : layout.SG_LP + 4] = lp
        if log is not None:
            buf = log._ctrl
            if buf is not self._log_array:
                if buf.dtype != np.float64 or not buf.flags.c_contiguous or buf.shape[1] != L.nu:
                    raise TypeError("compiled loop: the control log is no (n, nu) float array")
                self._log_array = buf
                L.log = buf.ctypes.data
            L.log_steps, L.log_cap = log.steps, len(buf)
        else:
            L.log_steps = L.log_cap = 0

    def _unpack(self, log: Any) -> None:
        layout.unpack_supervisor(self.sup, self.ss)
        if self.ss[layout.SS_STEPPED]:
            layout.unpack_mg(self.mg, self.mgst)
        L, scene = self.L, self.scene
        self.robot._ref = None  # command_floats' bookkeeping: last_reference rebuilds it
        if L.time != scene.data.time:  # the kernels' clock is MuJoCo's: it never drifts
            raise RuntimeError(
                f"compiled loop: simulated time {L.time!r} != MjData.time {scene.data.time!r}"
            )
        scene._max_contact_sq = L.max_contact_sq
        if self.arm:
            self.robot._countdown = L.countdown
        v = self.sig.tolist()
        sg = self.signals
        sg._n = int(v[layout.SG_N])
        sg._sx, sg._sy, sg._sz, sg._sn = (
            v[layout.SG_SX],
            v[layout.SG_SY],
            v[layout.SG_SZ],
            v[layout.SG_SN],
        )
        if v[layout.SG_HAS_LP]:
            lp = v[layout.SG_LP : layout.SG_LP + 4]
            if sg._lp is None:
                sg._lp = lp
            else:
                sg._lp[:] = lp
        if log is not None:
            log.steps = L.log_steps

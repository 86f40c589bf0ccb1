"""Supervisor: the controller-side guards between the motion generator and the robot.

Each control period :meth:`Supervisor.step` reads the robot state, checks it (finite pose
and wrench, fresh timestamp, force and torque limits), checks the e-stop flag and the tree
(its reported errors, its liveness, its heartbeat deadline), then either steps the MG on
the tree's latest config or — after the first fault — commands the safe hold. Plugging it
into a 1 kHz loop::

    sup = Supervisor(robot, limits=SafetyLimits(force_limit_n=120.0))
    tree.blackboard.set("sink", sup.link)       # MotionCtrl publishes here
    guard = TreeGuard(tree, sup.link)
    for n in range(steps):
        if n % 50 == 0:
            guard.tick(sup.now())                # 20 Hz tree (or a TreeRunner thread)
        sup.step()                               # checks + MG + robot.command
        robot.step(1)
    print(sup.outcome, sup.events)

The safe hold (docs/safety.md): the MG is put in hold (zero reference twist, excitation
off); the robot keeps its impedance and tracks a reference that slides from where the MG
left it to the last *trusted* measured pose, ``p(t) = p_a + (p_mg − p_a)·exp(−t/τ)``. A
pressing force therefore decays exponentially to ~0 and the robot comes to rest where it
was when the fault was detected.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable, Mapping

import numpy as np

from motiontree.motion import Fault, MGOutput, MotionConfig, MotionGenerator, Platform
from motiontree.robot.interface import Reference, Robot, RobotState, StateFloats
from motiontree.safety.errors import SafetyError
from motiontree.safety.events import (
    ESTOP,
    FORCE_LIMIT,
    MG_FAULT,
    NON_FINITE_POSE,
    NON_FINITE_WRENCH,
    OK,
    SENSOR_ERROR,
    STALE_SENSOR,
    TREE_DIED,
    TREE_STALL,
    Outcome,
    SafetyEvent,
)
from motiontree.safety.limits import SafetyLimits
from motiontree.safety.link import TreeLink

log = logging.getLogger("motiontree.safety")

Vec3 = tuple[float, float, float]
Quat = tuple[float, float, float, float]


_ZERO3: Vec3 = (0.0, 0.0, 0.0)


def _reference(p: Vec3, q: Quat, v: Vec3, w: Vec3) -> Reference:
    # the validated Reference straight from the MG's float tuples: one allocation instead
    # of four array copies on this 1 kHz path (robots.interface, benchmarks/sim.py)
    return Reference.from_floats(p, q, v, w)


def _finite(values: list[float]) -> bool:
    # one isfinite on the plain sum: NaN/inf anywhere, or an absurd magnitude whose sum
    # overflows, makes it non-finite (the MG screens its wrench the same way)
    return math.isfinite(sum(values))


class Supervisor:
    """MG + robot with every guard of docs/safety.md; the loop calls :meth:`step` at 1 kHz.

    ``clock`` is the controller clock (s); by default it counts control periods
    (``n·control_dt_s``), which is what a simulation wants and what a hard real-time loop
    is. ``watch_tree`` enables the heartbeat deadline (disable it for loops without a tree
    that set configs with :meth:`set_config`). ``torque_feedback`` feeds the sensed torque
    to the MG's rotational dynamics as well as the force.
    """

    def __init__(
        self,
        robot: Robot,
        platform: Platform | None = None,
        limits: SafetyLimits | None = None,
        *,
        mg: MotionGenerator | None = None,
        clock: Callable[[], float] | None = None,
        watch_tree: bool = True,
        torque_feedback: bool = True,
    ) -> None:
        self.robot = robot
        self.limits = limits if limits is not None else SafetyLimits()
        self.dt_s = float(robot.control_dt_s)
        self.mg = mg if mg is not None else MotionGenerator(platform or Platform(), self.dt_s)
        self.watch_tree = watch_tree
        self.torque_feedback = torque_feedback
        self._clock = clock
        self._steps = 0
        self.link = TreeLink(self.now)
        self.events: list[SafetyEvent] = []
        self.last_output: MGOutput | None = None
        self._last_state: RobotState | StateFloats | None = None
        # the backend's float fast paths (SimRobotBase); None: the Robot protocol only
        self._state_floats: Callable[[], StateFloats] | None = getattr(robot, "state_floats", None)
        self._command_floats: Callable[[Vec3, Quat, Vec3, Vec3], None] | None = getattr(
            robot, "command_floats", None
        )
        self.max_force_n = 0.0
        self._estop: str | None = None
        self.reset()
        self.last_force: tuple[float, float, float] = (0.0, 0.0, 0.0)
        """The force of the last fresh, finite sample (N, world frame): what the run's
        tick-filtered signals average."""

    # --- clock and state ------------------------------------------------------------------
    def now(self) -> float:
        """Controller time (s): the injected clock, or control periods × dt."""
        clock = self._clock
        return clock() if clock is not None else self._steps * self.dt_s

    def reset(self) -> None:
        """Start at rest at the robot's current pose, holding it, with no fault latched.

        The event log is kept; the outcome is ``ok`` again and the tree gets a fresh
        deadline. Raises :class:`SafetyError` for a non-finite pose (nothing to hold), the
        robot's own error if its state cannot be read.
        """
        s = self.robot.state()
        p = s.position.tolist()
        q = s.quaternion.tolist()
        if not _finite(p + q):
            raise SafetyError(f"Supervisor.reset: the robot reports a non-finite pose {p} {q}")
        self.mg.reset(p, q, t_s=self.now())
        self.base_config = MotionConfig(x_g=(p[0], p[1], p[2]), q_g=(q[0], q[1], q[2], q[3]))
        self._config: MotionConfig | None = None
        self.link.reset()
        self.outcome: Outcome = OK
        self.fault_t_s: float | None = None
        self._kinds_logged: set[str] = set()
        self._trusted_p: Vec3 = (p[0], p[1], p[2])
        self._trusted_q: Quat = (q[0], q[1], q[2], q[3])
        self._wrench: list[float] = [0.0] * 6
        self._last_sample_t = -math.inf  # the first sample of a run is always fresh
        self._last_fresh_s = self.now()
        self._over_force = 0
        self._over_torque = 0
        self.max_over_force_periods = 0
        """Longest run of consecutive periods over the force limit so far (how near the
        debounce window came to stopping: a run with a margin reads < force_limit_samples)."""
        self._anchor: Vec3 = self._trusted_p
        self._from: Vec3 = self._trusted_p
        self._hold_q: Quat = self._trusted_q
        self.holding = False
        """Holding after the tree finished (:meth:`finish`): the safe hold without a fault."""
        self._hold_t_s: float | None = None

    @property
    def last_state(self) -> RobotState | None:
        """The state read in the last period (None when reading it raised)."""
        s = self._last_state
        if s is not None and not isinstance(s, RobotState):
            # read through the fast path: build the state once, on demand
            t, p, q, v, w = s
            s = RobotState(
                time_s=t,
                position=np.array(p),
                quaternion=np.array(q),
                linear_velocity=np.array(v[0:3]),
                angular_velocity=np.array(v[3:6]),
                wrench=np.array(w),
            )
            self._last_state = s
        return s

    @property
    def stopped(self) -> bool:
        return self.outcome.stopped

    @property
    def hold_anchor(self) -> Vec3 | None:
        """Where the safe hold brings the robot to rest (the last trusted measured
        position at the fault), or None while nothing is stopped."""
        return self._anchor if self.stopped else None

    # --- inputs from outside ----------------------------------------------------------------
    def estop(self, cause: str = "emergency stop requested (API)") -> None:
        """Request an emergency stop; safe from any thread or a signal handler (one
        attribute write). Acted on at the next control period."""
        self._estop = cause

    def clear_estop(self) -> None:
        """The operator released the e-stop. The stop stays latched (the robot keeps
        holding) until :meth:`reset`, which does not clear a pending e-stop by itself: a
        released button and a restart are two deliberate acts, as on a robot controller."""
        self._estop = None

    def set_config(self, config: MotionConfig) -> None:
        """Use ``config`` (instead of the tree's) from the next period on; for tree-less loops."""
        self._config = config

    def finish(self, *, config: MotionConfig | None = None) -> None:
        """The tree finished (its root answered SUCCESS or FAILURE): no more heartbeats are
        due, so the watchdog stops; the robot then holds where it is with bounded force (the
        safe hold's relief, without a fault: the outcome stays as it is), or — with
        ``config`` — goes to that config. Every sensor and force guard stays armed."""
        self.watch_tree = False
        if config is not None:
            self._config = config
            return
        if self.stopped or self.holding:
            return
        self.holding = True
        self._hold_t_s = self.now()
        self.mg.hold(Fault("tree_finished", "the tree finished", self.mg.t_s))
        self._from = self.mg.position
        self._anchor = self._trusted_p
        self._hold_q = self.mg.quaternion

    # --- the control period -------------------------------------------------------------------
    def step(self) -> Reference:
        """One control period: read and check the state, step the MG or hold, command the
        robot. Returns the reference commanded. Never raises for a bad sensor sample."""
        ref = _reference(*self._period())
        self.robot.command(ref)
        return ref

    def step_fast(self) -> None:
        """:meth:`step` without returning the Reference: the same checks, MG step and
        command, but a robot offering ``command_floats`` gets the reference as floats
        (validated there as :meth:`Reference.from_floats` would). The 1 kHz loop's call."""
        p, q, v, w = self._period()
        cmd = self._command_floats
        if cmd is not None:
            cmd(p, q, v, w)
        else:
            self.robot.command(_reference(p, q, v, w))

    def _period(self) -> tuple[Vec3, Quat, Vec3, Vec3]:
        """Read, check, MG step or hold: the reference (p, q, v, ω) to command."""
        self._steps += 1
        now = self.now()
        read = self._state_floats
        try:
            s: RobotState | StateFloats | None = self.robot.state() if read is None else read()
        except Exception as e:  # a driver error is a missing sample
            s = None
            if not self.stopped:
                self._fault(
                    now,
                    SENSOR_ERROR,
                    f"reading the robot state raised {type(e).__name__}: {e}",
                    {"error": type(e).__name__},
                )
        self._last_state = s
        if not self.outcome.stopped:
            self._check(now, s)
        if self.outcome.stopped:
            if self._estop is not None and ESTOP not in self._kinds_logged:
                self._fault(now, ESTOP, self._estop, {})  # logged even during a hold
            return self._hold_floats(now)
        if self.holding:
            return self._hold_floats(now)
        cfg = self.link.config if self._config is None else self._config
        out = self.mg.step(cfg or self.base_config, self._wrench)
        self.last_output = out
        if out.fault is not None:  # the MG's own screen (unsafe config, bad wrench)
            self._fault(
                now,
                MG_FAULT,
                f"motion generator: {out.fault.code}: {out.fault.reason}",
                {"code": out.fault.code},
            )
            return self._hold_floats(now)
        return out.position, out.quaternion, out.velocity, out.angular_velocity

    # --- checks ------------------------------------------------------------------------------
    def _check(self, now: float, s: RobotState | StateFloats | None) -> None:
        # sensors first, so the trusted pose is this period's even when the e-stop or the
        # tree is what stops the robot
        if s is not None:
            if isinstance(s, RobotState):
                t_s, p, q = s.time_s, s.position.tolist(), s.quaternion.tolist()
                v = s.linear_velocity.tolist() + s.angular_velocity.tolist()
                w = s.wrench.tolist()
            else:  # the fast path's fresh lists
                t_s, p, q, v, w = s
            if self._check_state(now, t_s, p, q, v, w):
                return
        if self._estop is not None:
            self._fault(now, ESTOP, self._estop, {})
            return
        if self.watch_tree:
            self._check_tree(now)

    def _check_state(
        self,
        now: float,
        t_s: float,
        p: list[float],
        q: list[float],
        v: list[float],
        w: list[float],
    ) -> bool:
        """True if the sample caused a fault; a good sample becomes the trusted one.

        ``w`` becomes the MG's wrench input (it is a fresh list, modified in place)."""
        lim = self.limits
        if not t_s > self._last_sample_t:  # also catches a NaN timestamp
            age = now - self._last_fresh_s
            if age > lim.stale_after_s:
                self._fault(
                    now,
                    STALE_SENSOR,
                    f"no fresh robot state for {age * 1e3:.1f} ms "
                    f"(limit {lim.stale_after_s * 1e3:.1f} ms)",
                    {"age_s": age, "limit_s": lim.stale_after_s, "sample_time_s": float(t_s)},
                )
            return False  # run on the last good sample until the deadline
        if not _finite(p + q + v):
            self._fault(
                now,
                NON_FINITE_POSE,
                f"non-finite pose/twist: position {p}, quaternion {q}",
                {"position": p, "quaternion": q},
            )
            return True
        if not _finite(w):
            what = "NaN" if any(x != x for x in w) else "inf"
            self._fault(
                now,
                NON_FINITE_WRENCH,
                f"{what} in the sensed wrench {w}",
                {"wrench": w, "value": what},
            )
            return True
        self._last_sample_t = float(t_s)
        self._last_fresh_s = now
        self.last_force = (w[0], w[1], w[2])
        self._trusted_p = (p[0], p[1], p[2])
        self._trusted_q = (q[0], q[1], q[2], q[3])
        f = math.sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2])
        t = math.sqrt(w[3] * w[3] + w[4] * w[4] + w[5] * w[5])
        if f > self.max_force_n:
            self.max_force_n = f
        self._over_force = self._over_force + 1 if f > lim.force_limit_n else 0
        self._over_torque = self._over_torque + 1 if t > lim.torque_limit_nm else 0
        if self._over_force > self.max_over_force_periods:
            self.max_over_force_periods = self._over_force
        if self._over_force >= lim.force_limit_samples:
            self._fault(
                now,
                FORCE_LIMIT,
                f"|F| = {f:.1f} N > limit {lim.force_limit_n:g} N for {self._over_force} periods",
                {"force_n": f, "limit_n": lim.force_limit_n},
            )
            return True
        if self._over_torque >= lim.force_limit_samples:
            self._fault(
                now,
                FORCE_LIMIT,
                f"|T| = {t:.2f} N m > limit "
                f"{lim.torque_limit_nm:g} N m for {self._over_torque} periods",
                {"torque_nm": t, "limit_nm": lim.torque_limit_nm},
            )
            return True
        if not self.torque_feedback:
            w[3] = w[4] = w[5] = 0.0
        self._wrench = w
        return False

    def _check_tree(self, now: float) -> bool:
        link = self.link
        if link.problem is not None:
            kind, cause, detail = link.problem
            self._fault(now, kind, cause, detail)
            return True
        if not link.alive():
            self._fault(now, TREE_DIED, "the tree's thread or process is gone", {})
            return True
        age = link.heartbeat_age_s(now)
        if age > self.limits.tree_deadline_s:
            self._fault(
                now,
                TREE_STALL,
                f"no tree heartbeat for {age * 1e3:.0f} ms (deadline "
                f"{self.limits.tree_deadline_s * 1e3:.0f} ms); MG ran on the last "
                "config until now",
                {"age_s": age, "deadline_s": self.limits.tree_deadline_s},
            )
            return True
        return False

    # --- fault and hold ------------------------------------------------------------------------
    def _fault(self, now: float, kind: str, cause: str, detail: Mapping[str, object]) -> None:
        self._kinds_logged.add(kind)
        event = SafetyEvent(now, kind, cause, dict(detail))
        self.events.append(event)
        log.error("safety stop: %s", event)
        if self.stopped:
            return
        self.outcome = Outcome(kind)
        self.fault_t_s = now
        self.mg.hold(Fault(kind, cause, self.mg.t_s))
        # hold: slide from the MG's reference to the last trusted measured pose
        self._from = self.mg.position
        self._anchor = self._trusted_p
        self._hold_q = self.mg.quaternion

    def _hold_floats(self, now: float) -> tuple[Vec3, Quat, Vec3, Vec3]:
        t0 = self.fault_t_s if self.fault_t_s is not None else self._hold_t_s
        if t0 is None:
            t0 = now
        a = math.exp(-max(0.0, now - t0) / self.limits.relief_time_constant_s)
        fx, fy, fz = self._from
        ax, ay, az = self._anchor
        p = (ax + (fx - ax) * a, ay + (fy - ay) * a, az + (fz - az) * a)
        return p, self._hold_q, _ZERO3, _ZERO3

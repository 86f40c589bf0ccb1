"""MotionGenerator: integrates eqs. (1)–(5) and their rotational analogue at the control rate.

Pure-Python float math on 3-vectors: at these sizes it is several times faster than numpy
(see benchmarks/mg.py), and the MG runs at 1 kHz beside a MuJoCo controller.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from motiontree.motion.check import check_config, errors
from motiontree.motion.config import (
    MotionConfig,
    Quat,
    Vec3,
    as_float,
    as_quaternion,
    as_vector,
)
from motiontree.motion.mg_output import (
    ZERO6,
    Fault,
    MGOutput,
    Wrench,
    quat_multiply,
    show_value,
)
from motiontree.motion.platform import Platform


class MotionGenerator:
    """Turns the superposed MotionConfig and the sensed wrench into a reference pose/twist.

    Call :meth:`reset` with the robot's current pose, then :meth:`step` once per control
    period. The excitation clock ``t_s`` runs continuously from reset, whatever the config
    does (docs/motion.md, "time base"). NaN/inf in the wrench, or a config that fails its
    safety check, put the MG in hold and report a :class:`Fault`; it never outputs NaN.

    >>> mg = MotionGenerator(Platform())
    >>> mg.reset((0.5, 0.0, 0.3), (1.0, 0.0, 0.0, 0.0))
    >>> out = mg.step(MotionConfig(x_g=(0.5, 0.0, 0.3)), (0.0,) * 6)
    >>> out.velocity
    (0.0, 0.0, 0.0)
    """

    def __init__(self, platform: Platform, dt_s: float = 0.001) -> None:
        if not (isinstance(dt_s, int | float) and math.isfinite(dt_s) and dt_s > 0.0):
            raise ValueError(f"MotionGenerator: dt_s must be a finite positive number, got {dt_s}")
        self.platform = platform
        self.dt_s = float(dt_s)
        self._cfg: MotionConfig | None = None
        self._p: Vec3 = (0.0, 0.0, 0.0)
        self._q: Quat = (1.0, 0.0, 0.0, 0.0)
        self._v: Vec3 = (0.0, 0.0, 0.0)
        self._w: Vec3 = (0.0, 0.0, 0.0)
        self._t = 0.0
        self._steps = 0
        self._t0 = 0.0
        self._holding = False
        self._fault: Fault | None = None
        self._last_wrench: Wrench = ZERO6
        self._d: tuple[Any, ...] = ()  # per-config constants, see _load
        self._limit_cache: dict[tuple[float, ...], Any] = {}  # see _limits

    def _set_dt(self, dt_s: float) -> None:
        if not (isinstance(dt_s, int | float) and math.isfinite(dt_s) and dt_s > 0.0):
            raise ValueError(f"MotionGenerator: dt_s must be a finite positive number, got {dt_s}")
        self._t0 = self._t  # rebase the step-counted clock so t stays continuous
        self._steps = 0
        self.dt_s = float(dt_s)
        self._cfg = None  # the damper gains depend on dt: reload on the next step

    # ---- state -------------------------------------------------------------------------
    def reset(
        self, position: Sequence[float], quaternion: Sequence[float], t_s: float = 0.0
    ) -> None:
        """Start at rest at the given pose; the excitation clock restarts at ``t_s``."""
        p = as_vector("MotionGenerator.reset", "position", position, 3)
        self._p = (p[0], p[1], p[2])
        self._q = as_quaternion("MotionGenerator.reset", "quaternion", quaternion)
        self._v = (0.0, 0.0, 0.0)
        self._w = (0.0, 0.0, 0.0)
        # a NaN/inf clock would make every sinusoid NaN
        self._t0 = as_float("MotionGenerator.reset", "t_s", t_s)
        self._steps = 0
        self._t = self._t0
        self._holding = False
        self._fault = None
        self._last_wrench = ZERO6

    @property
    def t_s(self) -> float:
        """The continuous excitation clock (s)."""
        return self._t

    @property
    def position(self) -> Vec3:
        """Current reference position (m, task frame)."""
        return self._p

    @property
    def quaternion(self) -> Quat:
        """Current reference attitude (w, x, y, z)."""
        return self._q

    @property
    def holding(self) -> bool:
        return self._holding

    @property
    def fault(self) -> Fault | None:
        return self._fault

    def hold(self, fault: Fault | None = None) -> None:
        """Safe hold: reference frozen at the current pose, zero twist, excitation off.

        The stiffness stays in force on the robot side (the controller keeps tracking the
        frozen pose); the watchdog calls this when the tree stalls. Latched until
        :meth:`release`.
        """
        self._holding = True
        self._v = (0.0, 0.0, 0.0)
        self._w = (0.0, 0.0, 0.0)
        if fault is not None:
            self._fault = fault

    def release(self) -> None:
        """Leave hold (and clear the fault); motion restarts from rest at the held pose."""
        self._holding = False
        self._fault = None
        self._cfg = None  # re-check the config on the next step

    # ---- the step ----------------------------------------------------------------------
    def _load(self, config: MotionConfig) -> None:
        self._cfg = config
        d = config._derived.get("mg")
        if d is None or d[0] is not self.platform or d[9] != self.dt_s:
            d = self._prepare(config)
            config._derived["mg"] = d
        if d[1]:
            self.hold(Fault("unsafe_config", d[1], self._t))
        self._d = d

    def _prepare(self, config: MotionConfig) -> tuple[Any, ...]:
        """Per-config constants and the safety verdict, computed once per config object."""
        lim = self._limits(config.v_max, config.omega_max, config.a_max, config.alpha_max)
        ok, der, k_bound, r_bound, gain_m, gain_i = lim
        if ok:
            f_max, t_max = der[0], der[3]
            k1, k2, k3 = config.k
            r1, r2, r3 = config.kappa
            f1, f2, f3 = config.c_F
            t1, t2, t3 = config.c_T
            # fast numeric screen; the full (slower) check only runs to word a rejection
            ok = (
                k1 < k_bound and k2 < k_bound and k3 < k_bound
                and r1 < r_bound and r2 < r_bound and r3 < r_bound
                and abs(f1) <= f_max and abs(f2) <= f_max and abs(f3) <= f_max
                and abs(t1) <= t_max and abs(t2) <= t_max and abs(t3) <= t_max
            )  # fmt: skip
        reason = ""
        if not ok:
            reason = "; ".join(i.message for i in errors(check_config(config, self.platform)))
        # the attitude offset is applied in the task frame: q_t = q_off ⊗ q_g
        q_off = config.q_off
        qt = config.q_g if q_off == (1.0, 0.0, 0.0, 0.0) else quat_multiply(q_off, config.q_g)
        xg, xo = config.x_g, config.x_off
        target = (xg[0] + xo[0], xg[1] + xo[1], xg[2] + xo[2])
        fterms = tuple([t.compiled for t in config.force_excitation])
        tterms = tuple([t.compiled for t in config.torque_excitation])
        return (self.platform, reason, der, gain_m, gain_i, target, qt, fterms, tterms, self.dt_s)

    def _limits(self, v_max: float, omega_max: float, a_max: float, alpha_max: float) -> Any:
        """(limits valid, (F_max, b, 0, T_max, b_r), k bound, κ bound, φ/m, φ/I) for these
        limits at this dt — the same formulas as platform.derive, inlined and memoised: a tree
        builds a fresh config every tick, nearly always with the same limits."""
        key = (v_max, omega_max, a_max, alpha_max, self.dt_s)
        lim = self._limit_cache.get(key)
        if lim is not None:
            return lim
        m, inertia = self.platform.mass_kg, self.platform.inertia_kgm2
        ok = v_max > 0.0 and omega_max > 0.0 and a_max > 0.0 and alpha_max > 0.0
        f_max = b = t_max = b_r = k_bound = r_bound = 0.0
        if ok:
            f_max = m * a_max / 2.0
            b = f_max / v_max
            t_max = inertia * alpha_max / 2.0
            b_r = t_max / omega_max
            k_bound = b * b / (4.0 * m)
            r_bound = b_r * b_r / (4.0 * inertia)
            ok = b < math.inf and b_r < math.inf  # b = inf (F_max = inf too) gives inf·0
        # 1/m and 1/I scaled by φ(x) = (1 − e^(−x))/x, x = b·dt/m (b_r·dt/I): with them
        # ``v += a·dt`` is the exact step of the damper m·v̇ + b·v = F for F held over the
        # period (exponential Euler), stable for any b·dt/m; explicit Euler (φ = 1) flips
        # the velocity's sign every step once b·dt/m > 2, i.e. v_max < a_max·dt/4
        dt, inv_m, inv_i = self.dt_s, 1.0 / m, 1.0 / inertia
        x, xr = b * dt * inv_m, b_r * dt * inv_i
        gain_m = inv_m * (-math.expm1(-x) / x if 0.0 < x < math.inf else 1.0)
        gain_i = inv_i * (-math.expm1(-xr) / xr if 0.0 < xr < math.inf else 1.0)
        lim = (ok, (f_max, b, 0.0, t_max, b_r), k_bound, r_bound, gain_m, gain_i)
        if len(self._limit_cache) >= 64:
            self._limit_cache.clear()
        self._limit_cache[key] = lim
        return lim

    def step(
        self, config: MotionConfig, wrench_sensed: Sequence[float], dt_s: float | None = None
    ) -> MGOutput:
        """Advance one period with ``config`` and the sensed external wrench [F; T] (N, N·m).

        The returned ``t_s`` is the clock value the excitation was evaluated at. One long
        straight-line function on purpose: it is the 1 kHz hot path, and every call or
        tuple it avoids is measured in benchmarks/mg.py. ``dt_s`` overrides the period
        from this step on (a jittery or slower loop); the clock stays continuous.
        """
        if dt_s is not None and dt_s != self.dt_s:
            self._set_dt(dt_s)
        if config is not self._cfg:
            self._load(config)
        w = wrench_sensed
        if type(w) is not tuple and hasattr(w, "tolist"):  # numpy: floats, not np.float64
            w = w.tolist()
        try:
            fdx, fdy, fdz, tdx, tdy, tdz = w
            finite = math.isfinite(fdx + fdy + fdz + tdx + tdy + tdz)
        except OverflowError:  # an int beyond the float range: as non-finite as inf
            finite = False
        except (TypeError, ValueError):
            return self._faulted("bad_wrench", f"wrench must be 6 numbers, got {show_value(w)}")
        if not finite:  # NaN or inf anywhere (or an overflowing sum) makes the sum non-finite
            return self._faulted(
                "non_finite_wrench", f"non-finite sensed wrench {show_value(tuple(w))}"
            )
        self._steps += 1
        t = self._t
        self._t = self._t0 + self._steps * self.dt_s  # no drift from summing dt
        if self._holding:
            return MGOutput(self._p, self._q, self._v, self._w, ZERO6, self._fault, True, t)
        cfg = config
        _, _, der, inv_m, inv_i, target, qt, fterms, tterms, _ = self._d  # inv_*: φ/m, φ/I
        dt = self.dt_s
        sin = math.sin
        sqrt = math.sqrt
        # eq. (5): excitation on the continuous clock t, one term per sinusoid
        ef = list(cfg.c_F)
        for axis, amp, omega, phase in fterms:
            ef[axis] += amp * sin(omega * t + phase)
        et: Sequence[float] = cfg.c_T
        if tterms:
            et = list(et)
            for axis, amp, omega, phase in tterms:
                et[axis] += amp * sin(omega * t + phase)

        # ---- translation: eqs. (1)-(4)
        px, py, pz = self._p
        vx, vy, vz = self._v
        k1, k2, k3 = cfg.k
        fx = -k1 * (px - target[0]) + ef[0]
        fy = -k2 * (py - target[1]) + ef[1]
        fz = -k3 * (pz - target[2]) + ef[2]
        f_max = der[0]
        n = sqrt(fx * fx + fy * fy + fz * fz)
        if n > f_max:  # eq. (3): saturate the control force by its norm
            s = f_max / n
            fx, fy, fz = fx * s, fy * s, fz * s
        b = der[1]
        fw = cfg.F_w
        ax = (fx + fdx + fw[0] - b * vx) * inv_m
        ay = (fy + fdy + fw[1] - b * vy) * inv_m
        az = (fz + fdz + fw[2] - b * vz) * inv_m
        lim = cfg.a_max
        n = sqrt(ax * ax + ay * ay + az * az)
        if n > lim:  # only a disturbance beyond F_max can get here (§II worst case)
            s = lim / n
            ax, ay, az = ax * s, ay * s, az * s
        vx += ax * dt
        vy += ay * dt
        vz += az * dt
        lim = cfg.v_max
        n = sqrt(vx * vx + vy * vy + vz * vz)
        if n > lim:
            # a lowered v_max is reached braking at a_max, not by a velocity jump
            ox, oy, oz = self._v
            lim = max(lim, sqrt(ox * ox + oy * oy + oz * oz) - cfg.a_max * dt)
            s = lim / n if n > lim else 1.0
            vx, vy, vz = vx * s, vy * s, vz * s
        self._v = (vx, vy, vz)
        self._p = (px + vx * dt, py + vy * dt, pz + vz * dt)  # position: semi-implicit

        # ---- rotation: I·ω̇ + b_r·ω = T̄_c + T_d, T_c = -κ·log(q ⊗ q_t⁻¹) + T_e
        # attitude_error(q, q_t), inlined (hot path): Log(q ⊗ q_t⁻¹), shortest path
        qw, qx, qy, qz = self._q
        tw, tx_, ty_, tz_ = qt
        ew = qw * tw + qx * tx_ + qy * ty_ + qz * tz_
        ex = -qw * tx_ + qx * tw - qy * tz_ + qz * ty_
        ey = -qw * ty_ + qx * tz_ + qy * tw - qz * tx_
        ez = -qw * tz_ - qx * ty_ + qy * tx_ + qz * tw
        if ew < 0.0:
            ew, ex, ey, ez = -ew, -ex, -ey, -ez
        n = sqrt(ex * ex + ey * ey + ez * ez)
        if n > 1e-12:
            s = 2.0 * math.atan2(n, ew) / n
            ex, ey, ez = ex * s, ey * s, ez * s
        else:
            ex, ey, ez = 2.0 * ex, 2.0 * ey, 2.0 * ez
        c1, c2, c3 = cfg.kappa
        tx = -c1 * ex + et[0]
        ty = -c2 * ey + et[1]
        tz = -c3 * ez + et[2]
        t_max = der[3]
        n = sqrt(tx * tx + ty * ty + tz * tz)
        if n > t_max:
            s = t_max / n
            tx, ty, tz = tx * s, ty * s, tz * s
        br = der[4]
        wx, wy, wz = self._w
        alx = (tx + tdx - br * wx) * inv_i
        aly = (ty + tdy - br * wy) * inv_i
        alz = (tz + tdz - br * wz) * inv_i
        lim = cfg.alpha_max
        n = sqrt(alx * alx + aly * aly + alz * alz)
        if n > lim:
            s = lim / n
            alx, aly, alz = alx * s, aly * s, alz * s
        wx += alx * dt
        wy += aly * dt
        wz += alz * dt
        lim = cfg.omega_max
        n = sqrt(wx * wx + wy * wy + wz * wz)
        if n > lim:
            ox, oy, oz = self._w
            lim = max(lim, sqrt(ox * ox + oy * oy + oz * oz) - cfg.alpha_max * dt)
            s = lim / n if n > lim else 1.0
            wx, wy, wz = wx * s, wy * s, wz * s
        self._w = (wx, wy, wz)
        # q ← exp(ω·dt) ⊗ q: ω is in the task frame, so it multiplies from the left
        half = 0.5 * dt
        hx, hy, hz = wx * half, wy * half, wz * half
        hn = sqrt(hx * hx + hy * hy + hz * hz)
        if hn > 1e-15:
            sh = sin(hn) / hn
            dw, dx, dy, dz = math.cos(hn), hx * sh, hy * sh, hz * sh
            nw = dw * qw - dx * qx - dy * qy - dz * qz  # dq ⊗ q, inlined
            nx = dw * qx + dx * qw + dy * qz - dz * qy
            ny = dw * qy - dx * qz + dy * qw + dz * qx
            nz = dw * qz + dx * qy - dy * qx + dz * qw
            qn = 1.0 / sqrt(nw * nw + nx * nx + ny * ny + nz * nz)
            self._q = (nw * qn, nx * qn, ny * qn, nz * qn)
        return MGOutput(
            self._p, self._q, self._v, self._w, (fx, fy, fz, tx, ty, tz), None, False, t
        )

    def _faulted(self, code: str, reason: str) -> MGOutput:
        self.hold(Fault(code, reason, self._t))
        self._steps += 1
        t = self._t
        self._t = self._t0 + self._steps * self.dt_s
        return MGOutput(self._p, self._q, self._v, self._w, ZERO6, self._fault, True, t)

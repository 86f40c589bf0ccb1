"""Wrench signals the tree can use: the raw 1 kHz sample and tick-filtered forms of it.

The tree ticks at 20 Hz; between two ticks the sensed force is sampled 50 times. A contact
that micro-bounces (a sliding press on a stiff surface: 1 kHz F_z between 2 and 280 N around
15 N) makes any condition on one raw sample fail at random, so the tree may read instead the
mean over the tick (``…Mean``) or a first-order low-pass at the control rate (``…LowPass``,
when the task declares ``signals: {lowpass_hz: …}``). The properties of the sensor object
(docs/tasks.md, "Signals")::

    WrenchNorm            |F| of the sample read at the tick (the paper's WrenchNorm)
    ForceX/Y/Z            the force components of that sample, N, world frame
    TorqueNorm            |T| of that sample, N m
    WrenchNormMean        mean of |F| over the control periods since the previous tick
    ForceX/Y/ZMean        mean of each component over the same periods
    WrenchNormLowPass,    first-order low-pass of |F| and each component at 1 kHz
    ForceX/Y/ZLowPass

Example::

    sig = WrenchSignals(lowpass_hz=10.0, dt_s=0.001)
    for f in forces_between_ticks: sig.add(*f)
    props = sig.properties(state)   # and the window restarts
"""

from __future__ import annotations

import math

from motiontree.robot.interface import RobotState

RAW_KEYS = ("WrenchNorm", "ForceX", "ForceY", "ForceZ", "TorqueNorm")
MEAN_KEYS = ("WrenchNormMean", "ForceXMean", "ForceYMean", "ForceZMean")
LOWPASS_KEYS = ("WrenchNormLowPass", "ForceXLowPass", "ForceYLowPass", "ForceZLowPass")


def signal_keys(*, lowpass: bool) -> tuple[str, ...]:
    """The properties a sensor object carries (so conditions naming them load)."""
    return RAW_KEYS + MEAN_KEYS + (LOWPASS_KEYS if lowpass else ())


class WrenchSignals:
    """Accumulates the sensed force at the control rate and turns it into properties."""

    def __init__(self, *, lowpass_hz: float | None = None, dt_s: float = 0.001) -> None:
        self.lowpass_hz = lowpass_hz
        self._alpha = 1.0 - math.exp(-2.0 * math.pi * lowpass_hz * dt_s) if lowpass_hz else 0.0
        self._lp: list[float] | None = None
        self._reset()

    def _reset(self) -> None:
        self._n = 0
        self._sx = self._sy = self._sz = self._sn = 0.0

    def add(self, fx: float, fy: float, fz: float) -> None:
        """One control period's sensed force (a fresh, finite sample)."""
        n = math.sqrt(fx * fx + fy * fy + fz * fz)
        self._n += 1
        self._sx += fx
        self._sy += fy
        self._sz += fz
        self._sn += n
        if self._alpha:
            lp = self._lp
            if lp is None:
                self._lp = [fx, fy, fz, n]
            else:
                a = self._alpha
                lp[0] += a * (fx - lp[0])
                lp[1] += a * (fy - lp[1])
                lp[2] += a * (fz - lp[2])
                lp[3] += a * (n - lp[3])

    def properties(self, state: RobotState) -> dict[str, float]:
        """The signals at this tick (``state`` is the sample read at the tick); the mean
        window restarts. Without any sample since the last tick the means are the tick's
        sample itself."""
        fx, fy, fz, tx, ty, tz = state.wrench.tolist()
        out = {
            "ForceX": fx,
            "ForceY": fy,
            "ForceZ": fz,
            "TorqueNorm": math.sqrt(tx * tx + ty * ty + tz * tz),
        }
        if self._n:
            k = 1.0 / self._n
            out.update(
                WrenchNormMean=self._sn * k,
                ForceXMean=self._sx * k,
                ForceYMean=self._sy * k,
                ForceZMean=self._sz * k,
            )
        else:
            out.update(
                WrenchNormMean=math.sqrt(fx * fx + fy * fy + fz * fz),
                ForceXMean=fx,
                ForceYMean=fy,
                ForceZMean=fz,
            )
        if self._lp is not None:
            out.update(
                ForceXLowPass=self._lp[0],
                ForceYLowPass=self._lp[1],
                ForceZLowPass=self._lp[2],
                WrenchNormLowPass=self._lp[3],
            )
        for key, v in out.items():
            if not math.isfinite(v):
                out[key] = math.inf  # a broken sensor reads as "very large", never as calm
        self._reset()
        return out

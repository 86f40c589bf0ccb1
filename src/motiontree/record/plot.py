"""Fig. 8-style time series of a run: error to the true target, contact force, active skills
(:func:`plot_fig8`), and its counterpart for force-controlled contact tasks
(:func:`plot_press`: the normal force first).

The paper's Fig. 8 shows, per experiment, the x/y/z error of the piston to its target, the
measured force, and which skill was active when (Align, Push, Shake, CheckCollision ...).
:func:`plot_fig8` draws the same from recorded :class:`~motiontree.record.trace.TickSample` s:
errors in mm from the harness ground truth ``truth["error_to_true_target"]`` (so the plot shows
how far the piston really is, not what the controller believes), the sensed force norm in N,
and one shaded band per skill over the time it was RUNNING. The bottom axis is simulation time
in seconds; the top axis counts tree ticks, the paper's "timesteps".

Example::

    plot_fig8(read_samples("run.mcap"), "fig8.png", title="Experiment B: head collision")
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, Final

import numpy as np
from matplotlib import rc_context
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from motiontree.record.errors import SampleFormatError
from motiontree.record.trace import TickSample

# The paper's skills get fixed colours so figures of different runs compare at a glance.
SKILL_COLOURS: Final[Mapping[str, str]] = {
    "Align": "#4C72B0",
    "Push": "#DD8452",
    "Shake": "#8172B3",
    "CheckCollision": "#C44E52",
    "Wait": "#937860",
    "Done": "#55A868",
}
_EXTRA_COLOURS: Final = ("#DA8BC3", "#8C8C8C", "#CCB974", "#64B5CD", "#2F4B7C", "#A05195")
_AXIS_COLOURS: Final = ("#D62728", "#2CA02C", "#1F77B4")  # x red, y green, z blue (RGB = XYZ)
SUFFIXES: Final = (".png", ".svg", ".pdf")
TRUTH_ERROR_KEY: Final = "error_to_true_target"

_STYLE: Final[dict[Any, Any]] = {  # Any: matplotlib types keys as a Literal union
    "font.family": "serif",
    "font.size": 8.0,
    "axes.labelsize": 8.0,
    "axes.titlesize": 9.0,
    "legend.fontsize": 7.0,
    "xtick.labelsize": 7.0,
    "ytick.labelsize": 7.0,
    "axes.linewidth": 0.6,
    "lines.linewidth": 1.0,
    "xtick.direction": "in",
    "ytick.direction": "in",
    "grid.linewidth": 0.4,
    "grid.alpha": 0.5,
    "svg.fonttype": "none",
}


def active_intervals(samples: Sequence[TickSample]) -> dict[str, list[tuple[float, float]]]:
    """Each skill's RUNNING spans ``(start_s, end_s)``, in order of first activation.

    A tick is taken to last until the next tick, and the last tick as long as the median
    tick period, so a skill active for one tick still gets a visible band.
    """
    ordered = sorted(samples, key=lambda s: s.t_s)
    times = [s.t_s for s in ordered]
    # One tick alone gets the paper's 20 Hz period.
    last_dt = float(np.median(np.diff(times))) if len(times) > 1 else 0.05
    ends = [*times[1:], times[-1] + last_dt] if times else []
    spans: dict[str, list[tuple[float, float]]] = {}
    open_at: dict[str, float] = {}
    last_end = 0.0
    for sample, end in zip(ordered, ends, strict=True):
        now = set(sample.active)
        for skill in sample.active:
            if skill not in open_at:
                open_at[skill] = sample.t_s
                spans.setdefault(skill, [])
        for skill in [k for k in open_at if k not in now]:
            spans[skill].append((open_at.pop(skill), sample.t_s))
        last_end = end
    for skill, start in open_at.items():
        spans[skill].append((start, last_end))
    return spans


def skill_colours(skills: Sequence[str]) -> dict[str, str]:
    """Colour per skill: the paper's skills fixed, any other skill from a spare palette."""
    colours: dict[str, str] = {}
    spare = iter(_EXTRA_COLOURS * (1 + len(skills) // len(_EXTRA_COLOURS)))
    for skill in skills:
        colours[skill] = SKILL_COLOURS.get(skill) or next(spare)
    return colours


def build_fig8(
    samples: Sequence[TickSample],
    *,
    title: str | None = None,
    force_limit_n: float | None = None,
) -> Figure:
    """Return the Fig. 8-style figure (not saved); see :func:`plot_fig8`.

    The figure has three axes sharing time: ``fig.axes[0]`` error (mm), ``[1]`` force (N),
    ``[2]`` the skill bands, one ``broken_barh`` collection per skill labelled with its name.
    """
    if not samples:
        raise SampleFormatError("<samples>", "samples", "no samples to plot")
    ordered = sorted(samples, key=lambda s: s.t_s)
    t_s = np.array([s.t_s for s in ordered])
    error_mm = np.array([_error_m(s) for s in ordered]) * 1e3
    force_n = np.array([_force_norm_n(s) for s in ordered])
    spans = active_intervals(ordered)
    with rc_context(_STYLE):
        fig = Figure(figsize=(7.0, 4.6), dpi=200, layout="constrained")
        ax_err, ax_force, ax_skill = fig.subplots(
            3, 1, sharex=True, gridspec_kw={"height_ratios": [3.0, 2.0, 0.35 + 0.3 * len(spans)]}
        )
        for i, axis in enumerate("xyz"):
            ax_err.plot(t_s, error_mm[:, i], color=_AXIS_COLOURS[i], label=f"${axis}$")
        ax_err.axhline(0.0, color="black", linewidth=0.5)
        ax_err.set_ylabel("error to true\ntarget [mm]")
        ax_err.legend(loc="upper right", ncols=3, frameon=False)
        ax_force.plot(t_s, force_n, color="black", label=r"$\|F\|$ sensed")
        if force_limit_n is not None:
            ax_force.axhline(
                force_limit_n, color="#C44E52", linestyle="--", linewidth=0.8, label="limit"
            )
            ax_force.legend(loc="upper right", frameon=False, ncols=2)
        ax_force.set_ylabel("force [N]")
        ax_force.set_ylim(bottom=0.0)
        _draw_bands(ax_skill, spans)
        ax_skill.set_xlabel("time [s]")
        ax_skill.set_xlim(t_s[0], _end_of(spans, t_s))
        for ax in (ax_err, ax_force):
            ax.grid(True)
            _mark_onsets(ax, spans, float(t_s[0]))
        _tick_axis(ax_err, t_s)
        if title:
            fig.suptitle(title)
    return fig


def plot_fig8(
    samples: Sequence[TickSample],
    path: str | os.PathLike[str],
    *,
    title: str | None = None,
    force_limit_n: float | None = None,
) -> Path:
    """Draw the Fig. 8-style plot of ``samples`` and save it to ``path`` (.png, .svg or .pdf).

    ``force_limit_n`` draws a dashed threshold on the force axis (e.g. the 10 N that
    triggers CheckCollision). Returns the path written. Raises :class:`SampleFormatError` for
    no samples or an unsupported suffix.
    """
    out = Path(path)
    if out.suffix.lower() not in SUFFIXES:
        raise SampleFormatError(str(out), "suffix", f"expected one of {', '.join(SUFFIXES)}")
    fig = build_fig8(samples, title=title, force_limit_n=force_limit_n)
    with rc_context(_STYLE):
        fig.savefig(out)
    return out


def build_press(
    samples: Sequence[TickSample],
    *,
    title: str | None = None,
    force_target_n: float | None = None,
    truth_force: str | None = None,
    signal: Sequence[str] | None = None,
    path_skill: str | None = None,
) -> Figure:
    """Return the figure of a force-controlled contact task (not saved); see
    :func:`plot_press`. ``fig.axes[0]``: the normal force — the sensed F_z at each tick,
    with ``signal`` (``[sensor, property]`` of the recorded signals, e.g. ``[ft_sensor,
    ForceZMean]``) what the tree read, and with ``truth_force`` (a truth key, e.g. a contact
    probe's ``<probe>_n``) the true contact force; ``[1]``: the tool's error to the true
    target (mm); ``[2]``: the skills; ``[3]``: the tool's path in x–y over the true target
    (mm), the ticks ``path_skill`` was active drawn darker."""
    if not samples:
        raise SampleFormatError("<samples>", "samples", "no samples to plot")
    ordered = sorted(samples, key=lambda s: s.t_s)
    t_s = np.array([s.t_s for s in ordered])
    sensed = np.array([_as_float(s.wrench[2]) for s in ordered])
    error_mm = np.array([_error_m(s) for s in ordered]) * 1e3
    spans = active_intervals(ordered)
    with rc_context(_STYLE):
        fig = Figure(figsize=(9.0, 4.6), dpi=200, layout="constrained")
        grid = fig.add_gridspec(
            3, 2, height_ratios=[3.0, 2.0, 0.35 + 0.3 * len(spans)], width_ratios=[3.0, 1.25]
        )
        ax_force = fig.add_subplot(grid[0, 0])
        ax_err = fig.add_subplot(grid[1, 0], sharex=ax_force)
        ax_skill = fig.add_subplot(grid[2, 0], sharex=ax_force)
        ax_path = fig.add_subplot(grid[0:2, 1])
        ax_force.plot(t_s, sensed, color="#8C8C8C", linewidth=0.7, label=r"$F_z$ sample")
        if signal is not None:
            sensor, prop = signal[0], signal[1]
            read = np.array([_as_float(s.signals.get(sensor, {}).get(prop)) for s in ordered])
            ax_force.plot(t_s, read, color="#1F77B4", label=f"{prop} (tree)")
        if truth_force is not None:
            true_n = np.array([_as_float(s.truth.get(truth_force)) for s in ordered])
            ax_force.plot(t_s, true_n, color="black", linewidth=0.7, label="true contact")
        if force_target_n is not None:
            ax_force.axhline(
                force_target_n, color="#C44E52", linestyle="--", linewidth=0.8, label="asked"
            )
        ax_force.set_ylabel("normal force [N]")
        lo, hi = ax_force.get_ylim()
        ax_force.set_ylim(lo, hi + 0.3 * (hi - lo))  # room for the legend over the data
        ax_force.legend(loc="upper right", frameon=False, ncols=4)
        for i, axis in enumerate("xyz"):
            ax_err.plot(t_s, error_mm[:, i], color=_AXIS_COLOURS[i], label=f"${axis}$")
        ax_err.axhline(0.0, color="black", linewidth=0.5)
        ax_err.set_ylabel("tool to true\ntarget [mm]")
        ax_err.legend(loc="upper right", ncols=3, frameon=False)
        _draw_bands(ax_skill, spans)
        ax_skill.set_xlabel("time [s]")
        ax_skill.set_xlim(t_s[0], _end_of(spans, t_s))
        for ax in (ax_force, ax_err):
            ax.grid(True)
            ax.tick_params(labelbottom=False)
            _mark_onsets(ax, spans, float(t_s[0]))
        _tick_axis(ax_force, t_s)
        ax_path.plot(error_mm[:, 0], error_mm[:, 1], color="#CCCCCC", linewidth=0.7, label="run")
        if path_skill is not None:
            on = np.array([path_skill in s.active for s in ordered])
            xy = np.where(on[:, None], error_mm[:, :2], np.nan)
            ax_path.plot(xy[:, 0], xy[:, 1], color="#4C72B0", linewidth=1.0, label=path_skill)
            ax_path.legend(loc="upper right", frameon=False)
        ax_path.set_aspect("equal", adjustable="datalim")
        ax_path.set_xlabel("x [mm]")
        ax_path.set_ylabel("y [mm]")
        ax_path.set_title("path over the true target")
        ax_path.grid(True)
        if title:
            fig.suptitle(title)
    return fig


def plot_press(
    samples: Sequence[TickSample],
    path: str | os.PathLike[str],
    *,
    title: str | None = None,
    force_target_n: float | None = None,
    truth_force: str | None = None,
    signal: Sequence[str] | None = None,
    path_skill: str | None = None,
) -> Path:
    """Draw the force-task plot of ``samples`` (:func:`build_press`) and save it to
    ``path`` (.png, .svg or .pdf). Returns the path written."""
    out = Path(path)
    if out.suffix.lower() not in SUFFIXES:
        raise SampleFormatError(str(out), "suffix", f"expected one of {', '.join(SUFFIXES)}")
    fig = build_press(
        samples,
        title=title,
        force_target_n=force_target_n,
        truth_force=truth_force,
        signal=signal,
        path_skill=path_skill,
    )
    with rc_context(_STYLE):
        fig.savefig(out)
    return out


def _error_m(sample: TickSample) -> tuple[float, float, float]:
    value = sample.truth.get(TRUTH_ERROR_KEY)
    if isinstance(value, list | tuple) and len(value) == 3:
        return (_as_float(value[0]), _as_float(value[1]), _as_float(value[2]))
    return (math.nan, math.nan, math.nan)  # no ground truth this tick: a gap, not a zero


def _as_float(value: Any) -> float:
    try:
        return float(value)  # also "NaN"/"Infinity" as read back from a recording
    except (TypeError, ValueError):
        return math.nan


def _force_norm_n(sample: TickSample) -> float:
    fx, fy, fz = sample.wrench[:3]
    norm = math.sqrt(fx * fx + fy * fy + fz * fz)
    return norm if math.isfinite(norm) else math.nan


def _end_of(spans: Mapping[str, list[tuple[float, float]]], t_s: np.ndarray) -> float:
    ends = [end for spans_ in spans.values() for _, end in spans_]
    end = max([float(t_s[-1]), *ends])
    return end if end > t_s[0] else float(t_s[0]) + 1.0


def _draw_bands(ax: Axes, spans: Mapping[str, list[tuple[float, float]]]) -> None:
    colours = skill_colours(list(spans))
    names = list(spans)
    for row, skill in enumerate(names):
        ax.broken_barh(
            [(start, end - start) for start, end in spans[skill]],
            (row - 0.4, 0.8),
            facecolors=colours[skill],
            edgecolors="none",
            label=skill,
            gid=f"skill:{skill}",
        )
    ax.set_yticks(range(len(names)), names)
    ax.set_ylim(len(names) - 0.5, -0.5)  # first skill on top, like reading the tree
    ax.tick_params(axis="y", length=0)
    ax.grid(True, axis="x")
    ax.set_axisbelow(True)


def _mark_onsets(ax: Axes, spans: Mapping[str, list[tuple[float, float]]], t0_s: float) -> None:
    # A dotted line where each skill starts ties the data to the bands below, as the paper's
    # text does ("Shake ... 220 timesteps onwards"). Lines, not shading: skills nest and
    # superpose (Insert contains Push, Shake runs on top of Push), and stacked shades of
    # always-active parents would wash the whole plot.
    colours = skill_colours(list(spans))
    for skill, skill_spans in spans.items():
        for start, _ in skill_spans:
            if start > t0_s:
                ax.axvline(start, color=colours[skill], linestyle=":", linewidth=0.9, gid=skill)


def _tick_axis(ax: Axes, t_s: np.ndarray) -> None:
    if len(t_s) < 2 or not np.all(np.diff(t_s) > 0):
        return  # the tick index is not a function of time; leave the axis off
    # Ticks need not be evenly spaced in time (the paper's message rate fluctuated), so map
    # by interpolation inside the run and extrapolate at the median period outside it (the
    # tick locator asks for values past the ends; clamping would pile labels on the edge).
    dt = float(np.median(np.diff(t_s)))
    ticks = np.arange(len(t_s), dtype=float)
    t_first, t_last, k_last = float(t_s[0]), float(t_s[-1]), float(len(t_s) - 1)

    def to_ticks(t: Any) -> Any:
        t = np.asarray(t, dtype=float)
        inside = np.interp(t, t_s, ticks)
        return np.where(
            t < t_first,
            (t - t_first) / dt,
            np.where(t > t_last, k_last + (t - t_last) / dt, inside),
        )

    def to_time(k: Any) -> Any:
        k = np.asarray(k, dtype=float)
        inside = np.interp(k, ticks, t_s)
        return np.where(
            k < 0.0,
            t_first + k * dt,
            np.where(k > k_last, t_last + (k - k_last) * dt, inside),
        )

    top = ax.secondary_xaxis("top", functions=(to_ticks, to_time))
    top.set_xlabel("tree ticks")

"""The pictures of a sweep report: a regime map and a failure-mode breakdown (matplotlib).

The regime map (:func:`regime_map`) colours the success rate over two factors — binned; a
grid factor's bins are its values — one panel per level of a cell factor, and marks every
bin with failures by its most frequent failure mode (judged from the truth). With
``polar: true`` the second factor is a direction (deg) and the first the radius: the
piston's success over misalignment magnitude × direction, as the block really lies.

The breakdown (:func:`failure_modes`) stacks the share of every outcome (success and each
failure mode) per bin of the map's first factor, one panel per level, or per cell for a
sweep without a map.

Example::

    regime_map(read_results("out/sweeps/regime"), sweep, "regime_map.png")
"""

from __future__ import annotations

import itertools
from collections import Counter
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
from matplotlib import rc_context
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from motiontree.sweep.spec import MapDecl, SweepSpec

SUCCESS = "none"
"""The failure mode of a success."""
MODE_COLOURS = ("#C44E52", "#DD8452", "#8172B3", "#4C72B0", "#937860", "#8C8C8C", "#CCB974")
MODE_MARKERS = ("X", "o", "s", "^", "D", "v", "P")
SUCCESS_COLOUR = "#55A868"
ARC_STEPS = 12
"""Straight pieces per direction bin of a polar map."""
STYLE: dict[Any, Any] = {  # Any: matplotlib types keys as a Literal union
    "font.size": 8.0,
    "axes.titlesize": 9.0,
    "legend.fontsize": 7.0,
    "xtick.labelsize": 7.0,
    "ytick.labelsize": 7.0,
}


def _edges(sweep: SweepSpec, name: str, bins: int) -> np.ndarray:
    """Bin edges of a factor: ``bins`` equal bins over a drawn factor's range, one bin per
    value of a grid factor (edges half-way between the values)."""
    f = sweep.factor(name)
    if f.sampled:
        lo, hi = f.range()
        return np.linspace(lo, hi, bins + 1)
    v = np.array(sorted(float(x) for x in f.values))
    if len(v) == 1:
        return np.array([v[0] - 0.5, v[0] + 0.5])
    mid = (v[1:] + v[:-1]) / 2.0
    return np.concatenate([[v[0] - (mid[0] - v[0])], mid, [v[-1] + (v[-1] - mid[-1])]])


def _bin(values: Sequence[float], edges: np.ndarray) -> np.ndarray:
    return np.clip(np.digitize(np.asarray(values, dtype=float), edges[1:-1]), 0, len(edges) - 2)


def mode_order(table: pa.Table) -> list[str]:
    """The failure modes of a table, most frequent first (successes not counted)."""
    modes = Counter(m for m in table.column("failure_mode").to_pylist() if m != SUCCESS)
    return [m for m, _ in modes.most_common()]


def _panels(table: pa.Table, sweep: SweepSpec, m: MapDecl | None) -> list[tuple[str, pa.Table]]:
    if m is None or m.panels is None:
        return [("all", table)]
    col = table.column(f"cell.{m.panels}").to_pylist()
    out = []
    for level in sweep.factor(m.panels).levels():
        idx = [i for i, v in enumerate(col) if v == level]
        if idx:
            out.append((f"{m.panels}={level}", table.take(idx)))
    return out


def regime_map(table: pa.Table, sweep: SweepSpec, path: str | Path) -> Path:
    """Draw the spec's ``report.map`` of ``table`` into ``path`` (PNG, SVG or PDF)."""
    m = sweep.report.map
    if m is None:
        raise ValueError(f"sweep {sweep.name!r} has no report.map")
    xe, ye = _edges(sweep, m.x, m.x_bins), _edges(sweep, m.y, m.y_bins)
    if m.polar:
        xe = np.maximum(xe, 0.0)  # a radius
    modes = mode_order(table)
    panels = _panels(table, sweep, m)
    with rc_context(STYLE):
        fig = Figure(figsize=(3.6 * len(panels) + 1.2, 3.9), dpi=100, layout="constrained")
        mesh = None
        for j, (title, part) in enumerate(panels):
            kw: dict[str, Any] = {"projection": "polar"} if m.polar else {}
            ax = fig.add_subplot(1, len(panels), j + 1, **kw)
            n, k, top = _grid(part, m, xe, ye, modes)
            rate = np.where(n > 0, k / np.maximum(n, 1), np.nan)
            if m.polar:
                # quads have straight sides: split every direction bin so a bin is a sector
                fine = np.concatenate(
                    [
                        np.linspace(a, b, ARC_STEPS, endpoint=False)
                        for a, b in itertools.pairwise(ye)
                    ]
                    + [ye[-1:]]
                )
                c = np.repeat(rate.T, ARC_STEPS, axis=1)
                mesh = ax.pcolormesh(np.radians(fine), xe, c, cmap="RdYlGn", vmin=0, vmax=1)
                ax.set_ylim(0.0, xe[-1])
            else:
                mesh = ax.pcolormesh(xe, ye, rate, cmap="RdYlGn", vmin=0, vmax=1)
                ax.set_xlabel(m.x)
                ax.set_ylabel(m.y)
            xc, yc = (xe[1:] + xe[:-1]) / 2.0, (ye[1:] + ye[:-1]) / 2.0
            for (iy, ix), mode in np.ndenumerate(top):
                if mode < 0:
                    continue
                frac = 1.0 - k[iy, ix] / n[iy, ix]
                px, py = (np.radians(yc[iy]), xc[ix]) if m.polar else (xc[ix], yc[iy])
                ax.plot(
                    px, py, MODE_MARKERS[mode % len(MODE_MARKERS)], ms=2.0 + 4.0 * frac,
                    color="black", mfc=MODE_COLOURS[mode % len(MODE_COLOURS)], mew=0.3,
                )  # fmt: skip
            ax.set_title(f"{title}  ({part.num_rows} trials)")
        if mesh is not None:
            fig.colorbar(mesh, ax=fig.axes, label="success rate", shrink=0.8)
        handles = [
            Line2D([], [], ls="", marker=MODE_MARKERS[i % len(MODE_MARKERS)],
                   mfc=MODE_COLOURS[i % len(MODE_COLOURS)], color="black", mew=0.3, label=mode)
            for i, mode in enumerate(modes)
        ]  # fmt: skip
        if handles:
            fig.legend(handles=handles, loc="outside lower center", ncols=len(handles),
                       title="most frequent failure mode (marker size: failure share)")  # fmt: skip
        axes = f"{m.x} (radius) × {m.y} (angle, deg)" if m.polar else f"{m.x} × {m.y}"
        fig.suptitle(f"{sweep.name}: success rate over {axes}, {table.num_rows} trials")
        out = Path(path)
        out.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(out)
    return out


def _grid(
    part: pa.Table, m: MapDecl, xe: np.ndarray, ye: np.ndarray, modes: Sequence[str]
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Trials, successes and the most frequent failure mode (index, -1: none) per bin."""
    ix = _bin(part.column(f"spec.{m.x}").to_pylist(), xe)
    iy = _bin(part.column(f"spec.{m.y}").to_pylist(), ye)
    ok = np.array(part.column("success").to_pylist(), dtype=bool)
    fm = part.column("failure_mode").to_pylist()
    shape = (len(ye) - 1, len(xe) - 1)
    n, k = np.zeros(shape), np.zeros(shape)
    counts: dict[tuple[int, int], Counter[str]] = {}
    for a, b, s, f in zip(iy, ix, ok, fm, strict=True):
        n[a, b] += 1
        k[a, b] += s
        if not s:
            counts.setdefault((a, b), Counter())[f] += 1
    top = np.full(shape, -1)
    for (a, b), c in counts.items():
        top[a, b] = modes.index(c.most_common(1)[0][0])
    return n, k, top


def failure_modes(table: pa.Table, sweep: SweepSpec, path: str | Path) -> Path:
    """Draw the share of every outcome per bin of the map's first factor (per cell without
    a map) into ``path``."""
    m = sweep.report.map
    modes = [SUCCESS, *mode_order(table)]
    colours = {SUCCESS: SUCCESS_COLOUR}
    colours.update({md: MODE_COLOURS[i % len(MODE_COLOURS)] for i, md in enumerate(modes[1:])})
    panels = _panels(table, sweep, m)
    with rc_context(STYLE):
        rows = 1 if m is not None else len(set(table.column("cell").to_pylist()))
        height = 3.2 if m is not None else 1.4 + 0.25 * rows
        fig = Figure(figsize=(3.6 * len(panels) + 1.2, height), dpi=100, layout="constrained")
        for j, (title, part) in enumerate(panels):
            ax = fig.add_subplot(1, len(panels), j + 1, sharey=fig.axes[0] if j else None)
            if m is not None:
                xe = _edges(sweep, m.x, m.x_bins)
                groups = _bin(part.column(f"spec.{m.x}").to_pylist(), xe)
                labels = [f"{(a + b) / 2:.3g}" for a, b in itertools.pairwise(xe)]
                ax.set_xlabel(m.x)
            else:
                cells = part.column("cell").to_pylist()
                labels = list(dict.fromkeys(cells))
                groups = np.array([labels.index(c) for c in cells])
            fm = part.column("failure_mode").to_pylist()
            share = np.zeros((len(modes), len(labels)))
            for g, f in zip(groups, fm, strict=True):
                share[modes.index(f), g] += 1
            share /= np.maximum(share.sum(axis=0), 1)
            bottom = np.zeros(len(labels))
            for i, md in enumerate(modes):
                name = "success" if md == SUCCESS else md
                if m is not None:
                    ax.bar(
                        range(len(labels)), share[i], 0.85, bottom, color=colours[md], label=name
                    )
                else:
                    ax.barh(
                        range(len(labels)), share[i], 0.85, bottom, color=colours[md], label=name
                    )
                bottom += share[i]
            if m is not None:
                ax.set_xticks(range(len(labels)), labels)
                ax.set_ylim(0, 1)
                if j == 0:
                    ax.set_ylabel("share of trials")
            else:
                ax.set_yticks(range(len(labels)), labels)
                ax.invert_yaxis()
                ax.set_xlim(0, 1)
                ax.set_xlabel("share of trials")
            ax.set_title(f"{title}  ({part.num_rows} trials)")
        handles, names = fig.axes[0].get_legend_handles_labels()
        fig.legend(handles, names, loc="outside lower center", ncols=len(names))
        fig.suptitle(f"{sweep.name}: outcomes (failure modes judged from the truth)")
        out = Path(path)
        out.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(out)
    return out

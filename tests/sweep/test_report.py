"""The report: cells with binomial intervals from scipy, the pivot, the pictures."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.compute as pc
import pytest
from matplotlib.image import imread

from motiontree.sweep import cell_stats, cell_table, load_sweep
from motiontree.sweep.plots import _edges, _grid, failure_modes, regime_map
from motiontree.sweep.report import proportion_ci
from tests.sweep.fakes import ROOT

REGIME = ROOT / "src" / "motiontree" / "tasks" / "piston" / "regime.yaml"


def test_intervals_are_wilson_or_clopper_pearson() -> None:
    # Wilson 0/20: upper z^2 / (n + z^2) = 3.8415 / 23.8415; Clopper-Pearson 0/20: 1 - 0.025^(1/20)
    lo, hi = proportion_ci(0, 20)
    assert lo == 0.0 and hi == pytest.approx(0.16113, abs=1e-4)
    lo, hi = proportion_ci(20, 20)
    assert lo == pytest.approx(1 - 0.16113, abs=1e-4) and hi == 1.0
    assert proportion_ci(0, 20, method="clopper-pearson")[1] == pytest.approx(1 - 0.025 ** (1 / 20))
    lo, hi = proportion_ci(10, 20)
    assert lo < 0.5 < hi and hi - lo == pytest.approx(0.4, abs=0.02)


def _table(rows: list[tuple[str, str, bool, str]]) -> pa.Table:
    return pa.table(
        {
            "index": list(range(len(rows))),
            "cell": [f"variant={v}, params.misalignment_mm={b}" for v, b, _, _ in rows],
            "cell.variant": [v for v, _, _, _ in rows],
            "cell.params.misalignment_mm": [b for _, b, _, _ in rows],
            "success": [s for _, _, s, _ in rows],
            "failure_mode": [m for _, _, _, m in rows],
        }
    )


def test_cells_count_successes_and_failure_modes_in_sweep_order() -> None:
    rows = [("B", "0-1", True, "none")] * 3 + [("A", "0-1", False, "rod_hit")] * 2
    rows += [("A", "0-1", True, "none"), ("A", "1-2", False, "timeout")]
    stats = cell_stats(_table(rows))
    assert [(c.label, c.n, c.successes) for c in stats] == [
        ("variant=B, params.misalignment_mm=0-1", 3, 3),
        ("variant=A, params.misalignment_mm=0-1", 3, 1),
        ("variant=A, params.misalignment_mm=1-2", 1, 0),
    ]
    assert stats[1].levels == {"variant": "A", "params.misalignment_mm": "0-1"}
    assert dict(stats[1].modes) == {"rod_hit": 2} and stats[1].rate == pytest.approx(1 / 3)
    assert (stats[1].ci_low, stats[1].ci_high) == proportion_ci(1, 3)
    text = cell_table(_table(rows), load_sweep(ROOT / "src/motiontree/tasks/piston/table2.yaml"))
    assert "| A | 0-1 | 3 | 1 | 33 | 6–79 | rod_hit 2 |" in text
    # the pivot of the spec's report.table, with the interval of each cell
    assert "| variant \\ params.misalignment_mm | 0-1 | 1-2 | 2-5 |" in text
    assert "| A | 1/3 33 % [6–79] | 0/1 0 % [0–79] | - |" in text


def _regime_rows() -> pa.Table:
    """A made-up regime sweep: A fails beyond 1 mm by the rod, C never fails."""
    sweep = load_sweep(REGIME)
    mags, dirs = (
        sweep.factor("params.misalignment_mm").values,
        sweep.factor("params.direction_deg").values,
    )
    rows = []
    for v in ("A", "C"):
        for m in mags:
            for d in dirs:
                ok = v == "C" or m <= 1.0
                rows.append((v, m, d, ok, "none" if ok else "rod_hit" if d < 180 else "timeout"))
    return pa.table(
        {
            "index": list(range(len(rows))),
            "cell": [f"variant={r[0]}" for r in rows],
            "cell.variant": [r[0] for r in rows],
            "spec.params.misalignment_mm": [r[1] for r in rows],
            "spec.params.direction_deg": [r[2] for r in rows],
            "success": [r[3] for r in rows],
            "failure_mode": [r[4] for r in rows],
        }
    )


def test_the_regime_map_bins_grid_values_and_marks_the_failure_mode() -> None:
    sweep = load_sweep(REGIME)
    m = sweep.report.map
    assert m is not None
    xe = _edges(sweep, m.x, m.x_bins)
    ye = _edges(sweep, m.y, m.y_bins)
    assert np.allclose(xe, np.arange(-0.25, 5.5, 0.5))  # one bin per grid value
    assert np.allclose(ye, np.arange(-22.5, 360.0, 45.0))
    table = _regime_rows()
    a = table.filter(pc.equal(table.column("cell.variant"), "A"))
    n, k, top = _grid(a, m, xe, ye, ["rod_hit", "timeout"])
    assert n.shape == (8, 11) and (n == 1).all()
    assert (k[:, :3] == 1).all() and (k[:, 3:] == 0).all()  # 0, 0.5, 1 mm succeed
    assert (top[:4, 3:] == 0).all() and (top[4:, 3:] == 1).all() and (top[:, :3] == -1).all()


def test_the_pictures_are_written_small(tmp_path: Path) -> None:
    sweep = load_sweep(REGIME)
    table = _regime_rows()
    for path in (regime_map(table, sweep, tmp_path / "map.png"),
                 failure_modes(table, sweep, tmp_path / "modes.png")):  # fmt: skip
        assert path.stat().st_size < 300_000
        h, w, _ = imread(path).shape
        assert w > h > 200

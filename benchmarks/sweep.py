"""Sweeps at scale: backend scaling, Table II through the sweep, the regime map.

``--scaling``: one sweep of ``--trials`` x 9 trials of Table II (default 5: 45 trials on the
gantry, real physics) run three times in one process, one after the other — the local
backend with 1 worker (in process), with 2 worker processes, and Ray on a local instance
with 2 CPUs (its start-up timed apart) — printing each wall time and throughput, the ratios
(the issue asks local 2 workers >= 1.8x one, Ray >= 0.9x local), and whether the three give
the same rows outside the wall-clock columns.

``--table2 ROBOT``: Table II (20 trials per cell, seed 0) through the sweep machinery and
the cells the README publishes side by side (measured with the piston scene's collider
tolerance fix; the sweep reproduced the cells of f5c9dec's ``motiontree table2``, from before
the sweep machinery, exactly until that physics change).

``--regime``: the 528-trial regime map (``tasks/piston/regime.yaml``, gantry) on 2 local
workers into ``out/sweeps/regime``, its wall time, and the figures (``--figures``, default
``docs/img``).

The machine is shared: the load average before and after each run is printed with it.

Run: ``.venv/bin/python benchmarks/sweep.py --scaling [--trials 5] [--table2 gantry]
[--regime]``.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path
from typing import Any

from motiontree.sweep import LocalBackend, RayBackend, cell_table, load_sweep, run_sweep
from motiontree.sweep.plots import failure_modes, regime_map
from motiontree.tasks.piston.table2 import run_table2, table2_sweep

ROOT = Path(__file__).resolve().parents[1]
REGIME = ROOT / "src" / "motiontree" / "tasks" / "piston" / "regime.yaml"
BEFORE = {
    "gantry": {"A": (100, 80, 25), "B": (100, 100, 80), "C": (100, 100, 80)},
    "iiwa": {"A": (100, 85, 15), "B": (100, 100, 85), "C": (100, 100, 90)},
}
"""Table II cells (%, bins 0-1 / 1-2 / 2-5 mm) of ``motiontree table2 --trials 20 --seed 0``
as the README publishes them."""
WALL_COLUMNS = ("host", "code_version")


def _load() -> str:
    one, five, _ = os.getloadavg()
    return f"load {one:.2f} (5 min {five:.2f}) on {os.cpu_count()} cores"


def _rows(done: Any) -> list[dict[str, Any]]:
    return [
        {k: v for k, v in r.items() if not k.startswith("timing.") and k not in WALL_COLUMNS}
        for r in done.table.to_pylist()
    ]


def _busy(done: Any) -> float:
    """The share of the workers' wall time spent in trials (build and run): 1.0 is a backend
    that never lets a worker wait — what scaling is left when the cores are free."""
    busy = sum(done.table.column("timing.trial_s").to_pylist())
    return busy / (done.wall_s * done.workers)


def scaling(trials: int) -> None:
    sweep = table2_sweep(trials=trials, robot="gantry", seed=0)
    n = 9 * trials
    print(f"scaling: Table II x {trials} per cell = {n} trials on the gantry; {_load()}")
    runs = {}
    for name, backend in (("local-1", LocalBackend(1)), ("local-2", LocalBackend(2))):
        done = run_sweep(sweep, backend=backend, progress=False)
        runs[name] = done
        print(
            f"  {name}: {done.wall_s:.1f} s, {done.throughput():.3f} trials/s, workers busy "
            f"{100 * _busy(done):.0f} %; {_load()}"
        )
    ray_backend = RayBackend(num_cpus=2)
    startup = ray_backend.start()
    try:
        done = run_sweep(sweep, backend=ray_backend, progress=False)
    finally:
        ray_backend.close()
    runs["ray-2"] = done
    print(
        f"  ray-2: start-up {startup:.1f} s (apart), {done.wall_s:.1f} s, "
        f"{done.throughput():.3f} trials/s, workers busy {100 * _busy(done):.0f} %; {_load()}"
    )
    t1, t2, tr = (runs[k].throughput() for k in ("local-1", "local-2", "ray-2"))
    print(f"  local 2 workers / 1 worker = {t2 / t1:.2f}x (asked >= 1.8x)")
    cpu = {k: sum(r.table.column("timing.trial_s").to_pylist()) for k, r in runs.items()}
    print(
        "  trial time summed (s): "
        + ", ".join(f"{k} {v:.1f}" for k, v in cpu.items())
        + " (grows when the cores are shared)"
    )
    print(f"  ray / local 2 workers = {tr / t2:.2f}x (asked >= 0.9x)")
    same = _rows(runs["local-1"]) == _rows(runs["local-2"]) == _rows(runs["ray-2"])
    print(f"  the three give the same rows outside wall-clock columns: {same}")


def table2(robot: str) -> None:
    print(f"table2 on the {robot}, 20 trials per cell, seed 0; {_load()}")
    t = run_table2(trials=20, workers=2, robot=robot, seed=0)
    print(f"  {t.wall_time_s:.0f} s wall on 2 local workers; {_load()}")
    match = True
    for exp, before in BEFORE[robot].items():
        now = tuple(round(100 * t.rates[exp][b]) for b in ("0-1", "1-2", "2-5"))
        match &= now == before
        print(f"  {exp}: now {now}, before {before}")
    print(f"  same cells as before: {match}")
    print(t.markdown())


def regime(figures: Path) -> None:
    sweep = load_sweep(REGIME)
    out = ROOT / "out" / "sweeps" / "regime"
    print(f"regime map: {REGIME.name} -> {out}; {_load()}")
    done = run_sweep(sweep, out=out, backend=LocalBackend(2), progress=sys.stderr.isatty())
    print(
        f"  ran {done.ran} trials ({done.skipped} stored before) in {done.wall_s:.0f} s wall "
        f"on 2 local workers; {done.table.num_rows} stored; {_load()}"
    )
    print(cell_table(done.table, sweep))
    for path in (
        regime_map(done.table, sweep, figures / "regime_map.png"),
        failure_modes(done.table, sweep, figures / "regime_failure_modes.png"),
    ):
        print(f"  wrote {path} ({path.stat().st_size // 1024} KB)")


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--scaling", action="store_true", help="local 1 / local 2 / Ray throughput")
    p.add_argument("--trials", type=int, default=5, help="(scaling) trials per cell (9 cells)")
    p.add_argument("--table2", choices=("gantry", "iiwa"), help="Table II through the sweep")
    p.add_argument("--regime", action="store_true", help="the 528-trial regime map")
    p.add_argument("--figures", default=str(ROOT / "docs" / "img"), help="(regime) PNGs here")
    args = p.parse_args()
    t0 = time.perf_counter()
    if args.scaling:
        scaling(args.trials)
    if args.table2:
        table2(args.table2)
    if args.regime:
        regime(Path(args.figures))
    print(f"total {time.perf_counter() - t0:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())

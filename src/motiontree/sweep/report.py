"""The report of a sweep: the success rate of every cell with its 95 % confidence interval.

The interval is the binomial one from :func:`scipy.stats.binomtest` — Wilson's score
interval by default (good coverage at the 0 % and 100 % a robustness sweep is full of),
or Clopper–Pearson's exact one (``method="exact"``). The failure modes of a cell are
counted from ``failure_mode`` (judged from the simulator's truth: ``rod_hit``,
``head_on_deck``, ``timeout``, ``safety_stop``, ...). The pictures (regime map, failure
modes) are :mod:`motiontree.sweep.plots`.

Example::

    table = read_results("out/sweeps/table2")
    print(cell_table(table, load_sweep("out/sweeps/table2/_sweep.yaml", check=False)))
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import pyarrow as pa
from scipy.stats import binomtest

from motiontree.sweep.spec import SweepSpec

CI_METHODS = {"wilson": "wilson", "clopper-pearson": "exact", "exact": "exact"}
"""Command-line names -> :meth:`scipy.stats._result_classes.BinomTestResult.proportion_ci`
methods."""


@dataclass
class CellStats:
    """One cell: its levels, trials, successes, rate and interval, failure modes."""

    label: str
    levels: dict[str, str]
    n: int
    successes: int
    ci_low: float
    ci_high: float
    modes: Counter[str] = field(default_factory=Counter)
    """Failure mode -> trials (successes not counted)."""

    @property
    def rate(self) -> float:
        return self.successes / self.n if self.n else float("nan")


def proportion_ci(
    successes: int, n: int, *, method: str = "wilson", confidence: float = 0.95
) -> tuple[float, float]:
    """The ``confidence`` binomial interval of ``successes`` in ``n`` (scipy)."""
    ci = binomtest(successes, n).proportion_ci(
        confidence_level=confidence, method=CI_METHODS[method]
    )
    return float(ci.low), float(ci.high)


def cell_stats(
    table: pa.Table, *, method: str = "wilson", confidence: float = 0.95
) -> list[CellStats]:
    """The cells of a results table, in sweep order (by their first trial)."""
    cols = [c for c in table.column_names if c.startswith("cell.")]
    data = table.select(["cell", "index", "success", "failure_mode", *cols]).to_pylist()
    order: dict[str, int] = {}
    groups: dict[str, list[dict[str, Any]]] = {}
    for row in data:
        groups.setdefault(row["cell"], []).append(row)
        order[row["cell"]] = min(order.get(row["cell"], row["index"]), row["index"])
    out = []
    for label in sorted(groups, key=order.__getitem__):
        rows = groups[label]
        k = sum(bool(r["success"]) for r in rows)
        lo, hi = proportion_ci(k, len(rows), method=method, confidence=confidence)
        out.append(
            CellStats(
                label=label,
                levels={c.removeprefix("cell."): str(rows[0][c]) for c in cols},
                n=len(rows),
                successes=k,
                ci_low=lo,
                ci_high=hi,
                modes=Counter(r["failure_mode"] for r in rows if not r["success"]),
            )
        )
    return out


def _pct(x: float) -> str:
    return f"{100.0 * x:.0f}"


def _modes(c: CellStats) -> str:
    return ", ".join(f"{m} {n}" for m, n in c.modes.most_common()) or "-"


def cell_table(
    table: pa.Table,
    sweep: SweepSpec | None = None,
    *,
    method: str = "wilson",
    confidence: float = 0.95,
) -> str:
    """The cells as a Markdown table: levels, trials, successes, rate, interval, failure
    modes; then, when the spec's report asks for one, its pivot (rows × columns)."""
    stats = cell_stats(table, method=method, confidence=confidence)
    names = list(stats[0].levels) if stats else []
    kind = "Wilson" if CI_METHODS[method] == "wilson" else "Clopper-Pearson"
    ci = f"{confidence * 100:g} % CI ({kind})"
    head = [*names, "n", "success", "rate %", ci, "failure modes"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for c in stats:
        cells = [
            *(c.levels[n] for n in names),
            str(c.n),
            str(c.successes),
            _pct(c.rate),
            f"{_pct(c.ci_low)}–{_pct(c.ci_high)}",
            _modes(c),
        ]
        lines.append("| " + " | ".join(cells) + " |")
    if sweep is not None and sweep.report.rows is not None and sweep.report.columns is not None:
        lines += ["", pivot_table(stats, sweep.report.rows, sweep.report.columns, sweep)]
    return "\n".join(lines)


def pivot_table(stats: Sequence[CellStats], rows: str, columns: str, sweep: SweepSpec) -> str:
    """Cells pooled over the other cell factors, ``rows`` × ``columns``: ``k/n rate %
    [lo–hi]`` in each (the interval of the pooled counts)."""
    row_levels = sweep.factor(rows).levels()
    col_levels = sweep.factor(columns).levels()
    counts: dict[tuple[str, str], list[int]] = {}
    for c in stats:
        k = counts.setdefault((c.levels[rows], c.levels[columns]), [0, 0])
        k[0] += c.successes
        k[1] += c.n
    lines = [
        f"| {rows} \\ {columns} | " + " | ".join(col_levels) + " |",
        "|---|" + "---|" * len(col_levels),
    ]
    for r in row_levels:
        cells = []
        for col in col_levels:
            ok, n = counts.get((r, col), [0, 0])
            if n == 0:
                cells.append("-")
                continue
            lo, hi = proportion_ci(ok, n)
            cells.append(f"{ok}/{n} {_pct(ok / n)} % [{_pct(lo)}–{_pct(hi)}]")
        lines.append(f"| {r} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def summary_lines(table: pa.Table) -> list[str]:
    """Notes on a results table: trials, errors, code versions (several: the results mix
    versions of motiontree), hosts."""
    n = table.num_rows
    errors = [e for e in table.column("error").to_pylist() if e is not None]
    versions = Counter(table.column("code_version").to_pylist())
    hosts = Counter(table.column("host").to_pylist())
    out = [f"{n} trials, {sum(table.column('success').to_pylist())} successes"]
    if errors:
        out.append(f"{len(errors)} trial(s) raised; first: {errors[0]}")
    if len(versions) > 1:
        out.append(
            "NOTE: the results come from several code versions: "
            + "; ".join(f"{v} ({k} trials)" for v, k in versions.most_common())
        )
    else:
        out.append(f"code version: {next(iter(versions), '?')}")
    out.append("hosts: " + ", ".join(f"{h} ({k})" for h, k in hosts.most_common()))
    return out

"""``motiontree table2``: the printed table, the files, the JSON last line.

The physics is stubbed here (a trial "succeeds" below 2 mm, or in C) so the test checks the
command's plumbing in milliseconds; the real grid is a benchmark (benchmarks/piston.py,
benchmarks/sweep.py).
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from motiontree.cli import main
from motiontree.tasks.piston import table2 as t2
from tests.sweep.fakes import below_2mm


def test_rates_json_last_and_files(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setattr(t2, "run_task", below_2mm)
    out = tmp_path / "t2"
    assert (
        main(
            [
                "table2",
                "--trials",
                "3",
                "--workers",
                "1",
                "--out",
                str(out),
                "--json",
                "--no-progress",
            ]
        )
        == 0
    )
    lines = capsys.readouterr().out.strip().splitlines()
    rates = json.loads(lines[-1])
    assert rates == {
        "A": {"0-1": 1.0, "1-2": 1.0, "2-5": 0.0},
        "B": {"0-1": 1.0, "1-2": 1.0, "2-5": 0.0},
        "C": {"0-1": 1.0, "1-2": 1.0, "2-5": 1.0},
    }
    md = (out / "table2.md").read_text(encoding="utf-8")
    assert "| C | ✓ 3/3" in md and "✗ 0/3" in md
    saved = json.loads((out / "table2.json").read_text(encoding="utf-8"))
    assert saved["rates"] == rates and len(saved["trials"]) == 27
    # the trials are a sweep's results too, with their intervals in the report
    assert len(list((out / "results").glob("part-*.parquet"))) >= 1
    assert "| C | 2-5 | 3 | 3 | 100 | 44–100 | - |" in md


def test_bad_counts_are_exit_2(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    assert main(["table2", "--trials", "0", "--out", str(tmp_path), "--no-progress"]) == 2
    assert "trials" in capsys.readouterr().err
    assert main(["table2", "--workers", "0", "--out", str(tmp_path), "--no-progress"]) == 2
    assert "workers" in capsys.readouterr().err


def test_bad_tree_param_is_exit_2(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    # the same bad --param is exit 2 for `motiontree run` (tests/commands/test_run.py)
    args = ["table2", "--trials", "1", "--workers", "1", "--out", str(tmp_path)]
    assert main([*args, "--no-progress", "--param", "bogus=1"]) == 2
    assert "unknown tree param 'bogus'" in capsys.readouterr().err

"""``motiontree sweep``: run a spec, print the report, write the pictures; report again."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from motiontree.cli import main
from tests.sweep.fakes import tiny_sweep


def test_a_sweep_then_its_report(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    spec, out = tiny_sweep(tmp_path), tmp_path / "out"
    args = ["sweep", str(spec), "--workers", "1", "--out", str(out), "--no-progress"]
    assert main(args) == 0
    text = capsys.readouterr().out
    assert "ran 8 trial(s), 0 stored before, 8/8 stored in" in text
    assert "on local (1 workers)" in text
    assert "| variant | params.misalignment_mm | n | success | rate % | 95 % CI (Wilson) |" in text
    assert "| A | 0-1 | 2 | 0 | 0 | 0–66 | timeout 2 |" in text  # 0.3 s: no time to insert
    assert (out / "failure_modes.png").stat().st_size > 0 and (out / "_sweep.yaml").is_file()
    assert main([*args, "--plan"]) == 0
    assert "8 trials in 4 cells of 2; 8 stored in" in capsys.readouterr().out
    assert main([*args, "--plan", "--trials-per-cell", "3"]) == 0
    assert "12 trials in 4 cells of 3; 8 stored in" in capsys.readouterr().out
    assert main([*args, "--no-plots"]) == 0  # everything stored: nothing runs again
    assert "ran 0 trial(s), 8 stored before" in capsys.readouterr().out
    assert main(["sweep", "report", str(out), "--json", "--ci", "clopper-pearson"]) == 0
    printed = capsys.readouterr().out
    cells = json.loads(printed.strip().splitlines()[-1])
    assert [c["cell"] for c in cells][:2] == [
        "variant=A, params.misalignment_mm=0-1",
        "variant=A, params.misalignment_mm=1-5",
    ]
    assert cells[0]["n"] == 2 and cells[0]["ci"][1] == pytest.approx(1 - 0.025**0.5)
    assert "8 trials, 0 successes" in printed and "Clopper-Pearson" in printed


def test_bad_input_is_exit_2_naming_file_line_field(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    spec = tiny_sweep(tmp_path)
    spec.write_text(spec.read_text(encoding="utf-8").replace("[A, C]", "[A, X]"), "utf-8")
    assert main(["sweep", str(spec), "--out", str(tmp_path / "o"), "--no-progress"]) == 2
    assert (
        f"{spec}:7: field factors.variant: task 'piston' has the variants"
        in capsys.readouterr().err
    )
    assert main(["sweep", "report", str(tmp_path / "nothing")]) == 2
    assert "no sweep results" in capsys.readouterr().err
    assert main(["sweep", "report"]) == 2
    assert "give the results directory" in capsys.readouterr().err
    (tmp_path / "good").mkdir()
    good = tiny_sweep(tmp_path / "good")
    assert main(["sweep", str(good), "--backend", "local", "--address", "x:1"]) == 2
    assert "--address is for the ray backend" in capsys.readouterr().err
    assert main(["sweep", str(good), "--workers", "0"]) == 2
    assert "field workers: must be >= 1, got 0" in capsys.readouterr().err


def test_trials_of_other_code_are_refused_unless_reused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    import motiontree.sweep.results as results
    import motiontree.sweep.runner as runner

    spec, out = tiny_sweep(tmp_path), tmp_path / "out"
    args = ["sweep", str(spec), "--workers", "1", "--out", str(out), "--no-progress"]
    assert main([*args, "--no-plots"]) == 0
    capsys.readouterr()
    other = "0.1.0+src.ffffffffffff (git v9)"
    monkeypatch.setattr(runner, "code_version", lambda: other)
    monkeypatch.setattr(results, "code_version", lambda: other)
    assert main([*args, "--plan"]) == 0
    assert "8 stored in" in (plan := capsys.readouterr().out)
    assert "8 of the stored were run by other code (--reuse any takes them)" in plan
    assert main([*args, "--no-plots"]) == 2
    err = capsys.readouterr().err
    assert "holds 8 of this sweep's trials run by other code" in err and "--reuse any" in err
    assert main([*args, "--no-plots", "--reuse", "any"]) == 0
    assert "ran 0 trial(s), 8 stored before" in capsys.readouterr().out

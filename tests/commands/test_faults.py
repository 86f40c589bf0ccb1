"""``motiontree faults``: one line per case, the survived count last, the exit status."""

from __future__ import annotations

import dataclasses

import pytest

from motiontree.cli import main
from motiontree.commands import faults as cmd
from motiontree.safety.drills import run_drill


def test_one_real_case_survives_and_exits_0(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["faults", "--robot", "gantry", "--case", "estop"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert len(lines) == 2
    assert lines[0].startswith("estop") and "robot=gantry" in lines[0]
    assert "survived=yes" in lines[0] and "outcome=stopped(estop)" in lines[0]
    assert lines[-1] == "faults_survived=1/1"


def test_scenario_all_runs_each_case_in_both_but_force_spike_only_pushing(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    calls: list[tuple[str, str, str | None]] = []
    real = run_drill("estop", robot="gantry")

    def fake(case: str, *, robot: str, scenario: str | None, seed: int) -> object:
        calls.append((robot, case, scenario))
        return real

    monkeypatch.setattr(cmd, "run_drill", fake)
    args = ["faults", "--robot", "iiwa", "--scenario", "all"]
    assert main([*args, "--case", "force_spike", "--case", "estop"]) == 0
    # estop's own scenario is "free" (passed as None), force_spike has only "push" (its own)
    assert calls == [
        ("iiwa", "force_spike", None),
        ("iiwa", "estop", "push"),
        ("iiwa", "estop", None),
    ]
    assert capsys.readouterr().out.strip().splitlines()[-1] == "faults_survived=3/3"


def test_a_case_that_does_not_survive_makes_exit_1(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = dataclasses.replace(run_drill("estop", robot="gantry"), stopped=False)
    assert not bad.survived
    monkeypatch.setattr(cmd, "run_drill", lambda *a, **k: bad)
    assert main(["faults", "--robot", "gantry", "--case", "estop"]) == 1
    out = capsys.readouterr().out.strip().splitlines()
    assert "survived=NO" in out[0] and out[-1] == "faults_survived=0/1"

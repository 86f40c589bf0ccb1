"""``motiontree faults``: one line per case, the survived count last, the exit status."""

from __future__ import annotations

import argparse
import dataclasses

import pytest

from motiontree.cli import main
from motiontree.commands import faults as cmd
from motiontree.commands.faults import _plan
from motiontree.tasks.piston.drills import run_drill

pytestmark = pytest.mark.slow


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


def args(**kw: object) -> argparse.Namespace:
    base: dict[str, object] = {"robot": "both", "scenario": "default", "case": None, "seed": 0}
    base.update(kw)
    return argparse.Namespace(**base)


def test_plan_covers_every_case_per_robot_and_both_scenarios_on_request() -> None:
    assert len(_plan(args())) == 18
    everything = _plan(args(robot="gantry", scenario="all"))
    assert len(everything) == 17  # force_spike has no free-space variant
    assert ("gantry", "force_spike", None) in everything
    assert _plan(args(robot="iiwa", scenario="free", case=["force_spike"])) == []


def test_piston_cases_run_after_the_drills_and_count(capsys: pytest.CaptureFixture[str]) -> None:
    from motiontree.safety.faults import FAULTS as PISTON_FAULTS

    status = main(["faults", "--robot", "gantry", "--case", "estop", "--piston"])
    lines = capsys.readouterr().out.strip().splitlines()
    n = 1 + len(PISTON_FAULTS)
    assert status == 0 and lines[-1] == f"faults_survived={n}/{n}"
    piston = [line for line in lines if line.startswith("piston:")]
    assert [line.split()[0] for line in piston] == [f"piston:{k}" for k in PISTON_FAULTS]
    assert all("survived=yes" in line and "robot=gantry" in line for line in piston)

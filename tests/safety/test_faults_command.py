"""``motiontree faults`` (src/motiontree/commands/faults.py), run through the real CLI."""

import argparse

import pytest

from motiontree.cli import main
from motiontree.commands.faults import _plan


def test_faults_prints_one_line_per_case_and_the_survival_count_last(
    capsys: pytest.CaptureFixture[str],
) -> None:
    status = main(["faults", "--robot", "gantry", "--case", "estop", "--case", "wrench_inf"])
    lines = capsys.readouterr().out.strip().splitlines()
    assert status == 0
    assert len(lines) == 3 and lines[-1] == "faults_survived=2/2"
    assert lines[0].startswith("estop") and "stopped=yes" in lines[0]
    for line in lines[:2]:
        for column in ("stopped=", "rest=", "max_force=", "logged=yes", "survived=yes"):
            assert column in line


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
    from motiontree.tasks.piston.faults import PISTON_FAULTS

    status = main(["faults", "--robot", "gantry", "--case", "estop", "--piston"])
    lines = capsys.readouterr().out.strip().splitlines()
    n = 1 + len(PISTON_FAULTS)
    assert status == 0 and lines[-1] == f"faults_survived={n}/{n}"
    piston = [line for line in lines if line.startswith("piston:")]
    assert [line.split()[0] for line in piston] == [f"piston:{k}" for k in PISTON_FAULTS]
    assert all("survived=yes" in line and "robot=gantry" in line for line in piston)

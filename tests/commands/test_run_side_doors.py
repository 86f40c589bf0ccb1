"""NaN and other non-values through the side doors of ``motiontree run`` (issue 14): every
one is refused before anything moves (exit 2), naming where the value goes — the tree
param's declaration line, the task param's, or the command line's field."""

from __future__ import annotations

from pathlib import Path

import pytest

from motiontree.cli import main

pytest.importorskip("mujoco")

TASKS = Path(__file__).resolve().parents[2] / "src/motiontree/tasks/piston"
INSERT = TASKS / "insert.yaml"
TASK = TASKS / "task.yaml"
RUN = ["run", "piston", "--robot", "gantry", "--time-limit-s", "0.01"]
HUGE = "9" * 5000


def line_of(path: Path, needle: str) -> int:
    text = path.read_text()
    return text[: text.index(needle)].count("\n") + 1


@pytest.mark.parametrize(
    ("args", "where", "why"),
    [
        (
            ["--param", "force_threshold_n=NaN"],
            f"{INSERT}:{line_of(INSERT, '  force_threshold_n:')}: node <tree>: "
            "field params.force_threshold_n",
            "non-finite number nan for float",
        ),
        (
            ["--param", "wait_s=Infinity"],
            f"{INSERT}:{line_of(INSERT, '  wait_s:')}: node <tree>: field params.wait_s",
            "non-finite number inf",
        ),
        (
            ["--param", "force_threshold_n=1e999"],
            "field params.force_threshold_n",
            "non-finite number inf",
        ),
        (
            ["--param", "force_threshold_n=ten"],
            "field params.force_threshold_n",
            "got the string 'ten': not a number",
        ),
        (["--param", f"force_threshold_n={HUGE}"], "field param.force_threshold_n", "4300 digits"),
        (
            ["--param", 'base={"v_max": NaN}'],
            "field params.base.v_max",
            "non-finite number nan (NaN and inf are not allowed)",
        ),
        (
            ["--param", 'base={"v_max": 0}'],
            f"{INSERT}:{line_of(INSERT, '  base:')}: node <tree>: field params.base.v_max",
            "must be > 0",
        ),
        (
            ["--set", "misalignment_mm=NaN"],
            f"{TASK}:{line_of(TASK, '  misalignment_mm:')}: field params.misalignment_mm",
            "non-finite number nan",
        ),
        (
            ["--misalignment-mm", "nan"],
            f"{TASK}:{line_of(TASK, '  misalignment_mm:')}: field params.misalignment_mm",
            "non-finite number nan",
        ),
        (["--set", f"misalignment_mm={HUGE}"], "field set.misalignment_mm", "4300 digits"),
        (
            ["--scene", "chamfer_width_m=NaN"],
            "<command line>: field scene.chamfer_width_m",
            "non-finite number nan",
        ),
        (["--scene", "chamfer_width_m=-Infinity"], "field scene.chamfer_width_m", "non-finite"),
        (["--scene", "chamfer_width_m=ten"], "chamfer_width_m", "must be a number"),
    ],
)
def test_a_side_door_refuses_the_value_naming_where_it_goes(
    args: list[str], where: str, why: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main([*RUN, *args]) == 2
    err = capsys.readouterr().err
    assert where in err and why in err, err
    assert "Traceback" not in err

"""A user's own robot runs a shipped task unchanged: the polish task with a 6-joint MJCF
arm (tests/sim/data/arm6.xml, a UR-like layout) added to its task file's robots — no seed
posture, no Python, the same runtime, controller and judge."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from motiontree.runtime import RunSpec, task_path
from motiontree.runtime.run import Run

pytestmark = pytest.mark.slow
ARM6 = Path(__file__).resolve().parents[2] / "sim" / "data" / "arm6.xml"


def test_the_polish_runs_on_a_users_mjcf_arm(tmp_path: Path) -> None:
    dst = tmp_path / "polish"
    shutil.copytree(Path(task_path("polish")).parent, dst)
    shutil.copy(ARM6, dst / "arm6.xml")
    task = dst / "task.yaml"
    text = task.read_text()
    anchor = "  gantry: {mount_m: [0.55, 0.0, 0.45]}"
    assert anchor in text
    task.write_text(
        text.replace(
            anchor,
            anchor + "\n  arm6: {mjcf: arm6.xml, joints: [j1, j2, j3, j4, j5, j6], flange: tool0}",
        )
    )
    result = Run(RunSpec(task=str(task), robot="arm6", seed=0)).run()
    assert result.success, (result.failure_mode, result.metrics)
    assert result.outcome == "ok" and result.safety_events == []
    assert abs(result.metrics["sensed_press_n"] - 15.0) <= 1.0
    assert abs(result.metrics["true_press_error_n"]) <= 3.0

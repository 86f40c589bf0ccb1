"""When the root finishes, the robot goes to the task's documented end state (task.yaml
``end:``): a hold with bounded force, or the final config — a run event, never a
``tree_stall``; every guard stays armed."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from motiontree.runtime import RunSpec, task_path
from motiontree.runtime.run import Run

pytestmark = pytest.mark.slow


def _polish_with_end(tmp_path: Path, end: str) -> str:
    src = Path(task_path("polish")).parent
    dst = tmp_path / "polish"
    shutil.copytree(src, dst)
    text = (dst / "task.yaml").read_text()
    old = (
        "end:\n  action: hold          # the root finished: hold where the tool is, "
        "with bounded force\n  settle_s: 0.5\n"
    )
    assert old in text
    (dst / "task.yaml").write_text(text.replace(old, end))
    return str(dst / "task.yaml")


def _finished_at(run: Run, result: object) -> float:
    (ev,) = [e for e in run.events if e["kind"] == "tree_finished"]
    return float(ev["t_s"])


def test_the_hold_keeps_the_tool_where_the_tree_left_it(tmp_path: Path) -> None:
    task = _polish_with_end(tmp_path, "end: {action: hold, settle_s: 2.0}\n")
    run = Run(RunSpec(task=task, robot="gantry", seed=0, params={"polish_s": 1.0}))
    positions: list[tuple[float, np.ndarray]] = []
    result = run.run(
        on_period=lambda t: positions.append((t, run.sim_robot.state().position.copy()))
    )
    t_end = _finished_at(run, result)
    after = np.array([p for t, p in positions if t >= t_end + 0.2])
    assert result.tree_status == "SUCCESS" and result.outcome == "ok"
    assert result.safety_events == [] and run.supervisor.holding
    # 1.8 s of hold: the tool stays within a millimetre and comes to rest
    assert np.ptp(after, axis=0).max() < 1e-3
    assert float(np.linalg.norm(run.sim_robot.state().linear_velocity)) < 1e-3
    assert result.sim_time_s == pytest.approx(t_end + 2.0, abs=0.051)


def test_a_final_config_is_driven_to_from_where_the_tool_is(tmp_path: Path) -> None:
    """``end: {action: config, fields: ...}`` superposes the fields on a config at the
    tool's pose when the tree finished: here 3 cm further up, springs on."""
    end = (
        "end:\n  action: config\n"
        "  fields: {k_1: 2000.0, k_2: 2000.0, k_3: 2000.0, x_off: [0.0, 0.0, 0.03]}\n"
        "  settle_s: 3.0\n"
    )
    task = _polish_with_end(tmp_path, end)
    run = Run(RunSpec(task=task, robot="iiwa", seed=0, params={"polish_s": 1.0}))
    z_at_end: list[float] = []

    def watch(t: float) -> None:
        if not z_at_end and run.events and run.events[-1]["kind"] == "tree_finished":
            z_at_end.append(float(run.sim_robot.state().position[2]))

    result = run.run(on_period=watch)
    assert result.tree_status == "SUCCESS" and result.outcome == "ok"
    assert result.safety_events == [] and not run.supervisor.holding
    z = float(run.sim_robot.state().position[2])
    assert z - z_at_end[0] == pytest.approx(0.03, abs=0.002)

"""The shipped polishing task, closed loop in MuJoCo on both robots: the force the tree
regulates, the force physics gives, the retract when the surface goes, the end state."""

from __future__ import annotations

import shutil
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from motiontree.runtime import RunSpec, load_task, task_path
from motiontree.runtime.run import Run, tree_of
from motiontree.tree import Tree

pytestmark = pytest.mark.slow

ROBOTS = ("iiwa", "gantry")
TICK_S = 0.05
REMOVED_AT_S = 8.023  # inside Press (it starts at ~5 s), between two ticks


def run_polish(robot: str, **spec: Any) -> tuple[Run, Any, list[tuple[float, str]]]:
    """One run; returns it, its result and the (time, path) of every activation."""
    run = Run(RunSpec(task="polish", robot=robot, seed=0, **spec))
    acts: list[tuple[float, str]] = []
    run.tree.add_listener(
        lambda ev: acts.append((run.supervisor.now(), ev.path)) if ev.kind == "activate" else None
    )
    return run, run.run(), acts


@pytest.fixture(scope="module", params=ROBOTS)
def polished(request: pytest.FixtureRequest) -> tuple[Run, Any, list[tuple[float, str]]]:
    return run_polish(request.param)


def test_the_task_and_its_tree_load_and_validate() -> None:
    task = load_task(task_path("polish"))
    assert set(task.robots) == set(ROBOTS)
    assert task.params["press_n"].default == 15.0
    tree, _ = tree_of(task)
    assert isinstance(tree, Tree)
    names = {n.name for n in tree.nodes()}
    assert {"Approach", "Press", "Abort", "Retract", "MotionCtrl"} <= names


def test_the_press_holds_the_asked_force_on_both_robots(polished: Any) -> None:
    _, result, _ = polished
    m = result.metrics
    assert result.success, (result.ended, result.failure_mode, m)
    assert result.outcome == "ok" and result.safety_events == []
    # what the tree regulated: the tick mean of the sensed F_z, within 1 N of 15 N
    assert abs(m["sensed_press_n"] - 15.0) <= 1.0, m
    # what physics gave: the true normal force on the top (a sample per tick)
    assert abs(m["true_press_error_n"]) <= 3.0, m
    assert m["press_lift_m"] <= 0.001, m


def test_the_tree_finishes_and_the_robot_holds_off_the_surface(polished: Any) -> None:
    run, result, acts = polished
    paths = [p for _, p in acts]
    assert "Polish/Motion/Work/Abort" not in paths  # contact was never lost
    assert paths.count("Polish/Motion/Retract") == 1
    assert result.tree_status == "SUCCESS" and result.ended == "success"
    finished = [e for e in result.events if e["kind"] == "tree_finished"]
    assert len(finished) == 1 and finished[0]["detail"]["status"] == "SUCCESS"
    assert run.supervisor.holding  # the end-of-tree hold, not a safety stop
    assert result.metrics["clearance_m"] >= 0.05
    s = run.sim_robot.state()
    assert float(np.linalg.norm(s.linear_velocity)) < 0.005  # at rest in the hold
    assert result.max_force_n < 40.0  # the landing at ~8 mm/s stays far from the 100 N limit


@pytest.mark.parametrize("robot", ROBOTS)
def test_a_lost_surface_retracts_within_two_ticks_and_fails_the_tree(robot: str) -> None:
    run, result, acts = run_polish(robot, remove_at_s={"table": REMOVED_AT_S})
    removed = [e for e in result.events if e["kind"] == "body_removed"]
    assert len(removed) == 1 and removed[0]["t_s"] == pytest.approx(REMOVED_AT_S, abs=1e-3)
    aborts = [t for t, p in acts if p == "Polish/Motion/Work/Abort/Retract"]
    assert len(aborts) == 1
    # the tick mean of F_z falls below 3 N in the first tick whose window lies wholly
    # after the removal: at most two ticks after it
    assert 0.0 < aborts[0] - REMOVED_AT_S <= 2 * TICK_S + 1e-9
    assert result.tree_status == "FAILURE" and not result.success
    assert result.failure_mode == "contact_lost"
    assert result.outcome == "ok" and result.safety_events == []  # a task failure, handled
    assert run.supervisor.holding
    # the table is gone, so the judge has no surface to measure against ...
    assert "clearance_m" not in result.metrics
    # ... but the pad did retract: 5 cm over where the top was
    top_z = float(run.scene.data.site_xpos[run.scene.site_id("surface")][2])
    assert float(run.sim_robot.state().position[2]) - top_z >= 0.05


@pytest.mark.parametrize("height_mm", [-5.0, 5.0])
def test_the_approach_finds_a_table_off_its_calibrated_height(height_mm: float) -> None:
    _, result, _ = run_polish("gantry", params={"height_error_mm": height_mm})
    assert result.placement["table"][2] == pytest.approx(height_mm * 1e-3)
    assert result.success, (result.failure_mode, result.metrics)


def test_a_hold_on_the_raw_sample_aborts_a_good_press(tmp_path: Path) -> None:
    """Why the tree reads the tick mean: the same tree with its hold on the raw 1 kHz
    sample (``ForceZ``) sees the micro-bouncing contact dip below 3 N and retracts from a
    surface that never went away."""
    src = Path(task_path("polish")).parent
    dst = tmp_path / "polish"
    shutil.copytree(src, dst)
    tree = dst / "polish.yaml"
    text = tree.read_text()
    assert 'hold: {property: [src, ForceZMean, ">", $lost_n]}' in text
    raw = text.replace('[src, ForceZMean, ">", $lost_n]', '[src, ForceZ, ">", $lost_n]')
    tree.write_text(raw)
    run = Run(RunSpec(task=str(dst / "task.yaml"), robot="gantry", seed=0))
    result = run.run()
    assert not result.success
    assert result.failure_mode == "contact_lost" and result.tree_status == "FAILURE"

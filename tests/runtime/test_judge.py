"""The judge reads only the simulator's truth: contact forces solved on a scratch copy,
statistics with targets, and points whose body left the physics no longer judged."""

from __future__ import annotations

import pytest

from motiontree.runtime import RunSpec, load_task, task_path
from motiontree.runtime.run import Run
from motiontree.runtime.task import TaskFileError

pytestmark = pytest.mark.slow


def test_a_removed_body_is_not_judged_any_more() -> None:
    """Once the table is out of the physics its `top` point is gone: a distance to it is
    no metric, a condition naming it is false — a run cannot succeed against a surface
    that no longer exists (the piston through a removed block would 'insert' otherwise)."""
    run = Run(
        RunSpec(task="polish", robot="gantry", seed=0, remove_at_s={"table": 0.0}, time_limit_s=0.3)
    )
    result = run.run()
    assert [e["kind"] for e in result.events][:1] == ["body_removed"]
    assert "clearance_m" not in result.metrics
    assert "top" not in run.judge._bindings and "pad" in run.judge._bindings
    assert not run.judge.holds(run.judge.success)


def test_the_judge_observing_changes_nothing_in_the_simulation() -> None:
    """Contact forces are solved on a scratch copy (mj_forward), so the same run with and
    without the contact-force probes ends in the same state, bit for bit."""

    def final(probe_forces: bool) -> tuple[float, ...]:
        run = Run(RunSpec(task="polish", robot="iiwa", seed=2, time_limit_s=6.0))
        if not probe_forces:
            run.judge.probe.contact_forces = lambda: {  # type: ignore[method-assign]
                k: (t, 0.0) for k, t in run.judge.probe.touching().items()
            }
        run.run()
        return tuple(run.scene.data.qpos.tolist()) + tuple(run.scene.data.qvel.tolist())

    assert final(True) == final(False)


def test_a_truth_metric_must_name_a_probe_property(tmp_path: object) -> None:
    import pathlib
    import shutil

    src = pathlib.Path(task_path("polish")).parent
    dst = pathlib.Path(str(tmp_path)) / "polish"
    shutil.copytree(src, dst)
    text = (dst / "task.yaml").read_text()
    (dst / "task.yaml").write_text(
        text.replace(
            "{truth: pad_on_top_n, while: Press}", "{truth: pad_on_top_force, while: Press}"
        )
    )
    task = load_task(dst / "task.yaml")
    with pytest.raises(TaskFileError) as err:
        Run(RunSpec(task=str(dst / "task.yaml")), task=task)
    assert err.value.field == "judge.metrics.true_press_n.truth"
    assert "pad_on_top_n" in err.value.reason  # the known properties are listed

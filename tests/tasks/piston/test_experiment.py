"""Short seeded closed-loop runs in MuJoCo: the three mechanisms of §IV-C, one run each.

These are single trials on the gantry (the fast robot, same gripper/piston/rod); the full
grid (Table II) is ``motiontree table2`` / benchmarks/piston.py, not a test.
"""

from __future__ import annotations

import math
from dataclasses import replace

import pytest

from motiontree.tasks.piston.experiment import Trial, TrialSpec, run_trial

pytest.importorskip("mujoco")


def test_a_inserts_a_nearly_aligned_piston_with_align_push_done() -> None:
    r = run_trial(
        TrialSpec(experiment="A", misalignment_mm=0.3, seed=0, robot="gantry", time_limit_s=6.0),
        raw_replay=True,
    )
    assert r.success and r.time_s is not None and r.time_s < 6.0
    assert r.skills == ["Insert", "Align", "Push", "Done"]
    assert r.final_head_depth_m >= 0.02
    assert r.raw_step_ratio > 0.0 and r.real_time_factor > 0.0


def test_head_on_the_deck_needs_shake_b_inserts_where_a_stays_stuck() -> None:
    spec = TrialSpec(
        misalignment_mm=2.5, direction_deg=30.0, seed=0, robot="gantry", time_limit_s=6.0
    )
    a = run_trial(replace(spec, experiment="A"), raw_replay=False)
    b = run_trial(replace(spec, experiment="B"), raw_replay=False)
    assert not a.success and a.final_head_depth_m < 0.005  # the head sits on the deck
    assert a.max_force_n > 60.0  # pressing with the 80 N push
    assert b.success and "Shake" in b.skills


def test_swinging_rod_on_the_deck_c_lifts_waits_and_retries() -> None:
    # seed 4: the Align motion leaves the rod swinging; at 3.5 mm its big end lands on
    # the deck on the first descent (B stays wedged), C lifts, waits 5 s and inserts
    spec = TrialSpec(misalignment_mm=3.5, seed=4, robot="gantry")
    b = run_trial(replace(spec, experiment="B", time_limit_s=9.0), raw_replay=False)
    c = run_trial(replace(spec, experiment="C", time_limit_s=12.0), raw_replay=False)
    assert not b.success and b.rod_block_contact
    assert c.success and c.activations.get("CheckCollision") == 1
    assert c.time_s is not None and c.time_s > 5.0  # the 5 s Wait is in there


def test_same_seed_same_trajectory() -> None:
    def run() -> list[tuple[float, ...]]:
        samples: list[tuple[float, ...]] = []
        Trial(
            TrialSpec(experiment="C", misalignment_mm=1.0, seed=7, robot="gantry", time_limit_s=1.0)
        ).run(on_sample=lambda s: samples.append((*s.position, *s.wrench)), raw_replay=False)
        return samples

    first, second = run(), run()
    assert len(first) == 21 and first == second


def test_the_controller_only_sees_the_estimate() -> None:
    trial = Trial(
        TrialSpec(
            experiment="A",
            misalignment_mm=3.0,
            direction_deg=0.0,
            seed=1,
            robot="gantry",
            time_limit_s=0.1,
        )
    )
    truth = trial.scene.true_target_position()
    assert trial.target_estimate[0] == pytest.approx(truth[0] - 0.003)
    assert trial.task_world.world.world_pose(trial.task_world.target_id)[0][0] == (
        pytest.approx(trial.target_estimate[0])
    )


def test_raw_replay_visits_the_same_trajectory_as_the_loop() -> None:
    trial = Trial(
        TrialSpec(experiment="B", misalignment_mm=2.0, seed=3, robot="gantry", time_limit_s=2.5)
    )
    r = trial.run(raw_replay=True)
    log = trial.control_log
    assert log is not None and log.steps == round(r.sim_time_s * 1000)
    body = trial.scene.piston_body
    # same path to well under a micrometre (split vs whole mj_step round differently)
    assert log.final_position(body) == pytest.approx(trial.scene.data.xpos[body], abs=1e-5)
    # a measured ratio of two wall-clock rates: finite and positive here; its value (the loop
    # can only add cost to bare physics) is a speed claim, printed by benchmarks/piston.py
    assert math.isfinite(r.raw_step_ratio) and r.raw_step_ratio > 0.0


@pytest.mark.parametrize("tick_hz", [30.0, 800.0])
def test_a_tick_rate_that_is_no_whole_number_of_control_periods_is_refused(
    tick_hz: float,
) -> None:
    # the tree ticks every whole number of 1 ms periods: 30 Hz would run at 30.3 Hz and
    # 800 Hz at 1000 Hz while the spec and the result said otherwise
    from motiontree.tasks.piston.errors import ExperimentSpecError

    with pytest.raises(ExperimentSpecError, match="tick_hz") as info:
        Trial(TrialSpec(experiment="A", robot="gantry", tick_hz=tick_hz))
    assert "1000 Hz control rate" in str(info.value)


def test_a_tick_rate_dividing_the_control_rate_is_accepted() -> None:
    assert Trial(TrialSpec(experiment="A", robot="gantry", tick_hz=250.0)).spec.tick_hz == 250.0


def test_scene_overrides_reach_the_scene_contact_params_included() -> None:
    tr = Trial(
        TrialSpec(
            experiment="A",
            robot="gantry",
            scene={"contact": {"friction": 0.1}, "deck_center_m": [0.5, 0.01, 0.25]},
        )
    )
    p = tr.scene.params
    assert p.contact.friction == 0.1 and p.contact.rod_friction == 0.3  # the rest kept
    assert p.deck_center_m == (0.5, 0.01, 0.25)
    assert tr.target_estimate == (0.5, 0.01, 0.25)

"""Short seeded closed-loop runs of the piston task in MuJoCo, through the one runtime:
the three mechanisms of §IV-C, one run each, and what the controller may know.

These are single runs on the gantry (the fast robot, same gripper/piston/rod); the full
grid (Table II) is ``motiontree table2`` / benchmarks/piston.py, not a test.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from motiontree.runtime import Run, RunSpec, RunSpecError
from motiontree.runtime.outputs import run_with_outputs

pytestmark = pytest.mark.slow


def _spec(variant: str, mm: float, **kw: object) -> RunSpec:
    direction = kw.pop("direction_deg", None)
    return RunSpec(
        task="piston",
        variant=variant,
        robot="gantry",
        params={"misalignment_mm": mm, "direction_deg": direction},
        **kw,  # type: ignore[arg-type]
    )


def test_a_inserts_a_nearly_aligned_piston_with_align_push_done() -> None:
    r, _, _ = run_with_outputs(_spec("A", 0.3, seed=0, time_limit_s=6.0), raw_replay=True)
    assert r.success and r.time_s is not None and r.time_s < 6.0
    assert r.skills == ["Insert", "Align", "Push", "Done"]
    assert r.metrics["head_depth_m"] >= 0.02 and r.ended == "success"
    assert r.failure_mode == "none" and r.outcome == "ok"
    assert r.timing["raw_step_ratio"] > 0.0 and r.timing["real_time_factor"] > 0.0


def test_head_on_the_deck_needs_shake_b_inserts_where_a_stays_stuck() -> None:
    spec = _spec("A", 2.5, direction_deg=30.0, seed=0, time_limit_s=6.0)
    a = Run(spec).run()
    b = Run(replace(spec, variant="B")).run()
    assert not a.success and a.metrics["head_depth_m"] < 0.005  # the head sits on the deck
    assert a.max_force_n > 60.0  # pressing with the 80 N push
    assert a.failure_mode == "head_on_deck" and a.ended == "time_limit"
    assert b.success and "Shake" in b.skills


def test_swinging_rod_on_the_deck_c_lifts_waits_and_retries() -> None:
    # seed 4: the Align motion leaves the rod swinging; at 3.5 mm its big end lands on
    # the deck on the first descent (B stays wedged), C lifts, waits 5 s and inserts
    b = Run(_spec("B", 3.5, seed=4, time_limit_s=9.0)).run()
    c = Run(_spec("C", 3.5, seed=4, time_limit_s=12.0)).run()
    assert not b.success and b.failure_mode == "rod_hit"
    assert c.success and c.activations.get("CheckCollision") == 1
    assert c.time_s is not None and c.time_s > 5.0  # the 5 s Wait is in there


def test_same_seed_same_trajectory_and_json_outside_timing() -> None:
    def run() -> tuple[list[tuple[float, ...]], dict[str, object]]:
        samples: list[tuple[float, ...]] = []
        r = Run(_spec("C", 1.0, seed=7, time_limit_s=1.0)).run(
            on_sample=lambda s: samples.append((*s.position, *s.wrench))
        )
        summary = r.summary()
        summary.pop("timing")
        return samples, summary

    (first, s1), (second, s2) = run(), run()
    assert len(first) == 21 and first == second
    assert s1 == s2  # every field but the wall-clock ones


def test_the_controller_only_sees_the_estimate() -> None:
    run = Run(_spec("A", 3.0, direction_deg=0.0, seed=1, time_limit_s=0.1))
    true = run.scene.data.site_xpos[run.scene.site_id("target")]
    estimate = run.estimates["target"]
    assert estimate[0] == pytest.approx(true[0] - 0.003) and estimate[1] == pytest.approx(true[1])
    assert run.world.position("target") == pytest.approx(estimate)
    assert run.placement["block"] == pytest.approx([0.003, 0.0, 0.0])


def test_the_start_is_drawn_from_the_seed_around_the_estimate() -> None:
    a, b = Run(_spec("A", 1.0, seed=3)), Run(_spec("A", 1.0, seed=4))
    for run in (a, b):
        off = run.start_position - np.array(run.estimates["target"])
        assert math.hypot(off[0], off[1]) <= 0.05 and 0.20 <= off[2] <= 0.24
    assert not np.array_equal(a.start_position, b.start_position)


def test_raw_replay_visits_the_same_trajectory_as_the_loop() -> None:
    from motiontree.sim.replay import ControlLog

    run = Run(_spec("B", 2.0, seed=3, time_limit_s=2.5))
    log = ControlLog(run.scene, 2600)
    r = run.run(control_log=log)
    assert log.steps == round(r.sim_time_s * 1000)
    body = run.scene.body_id("tool/piston")
    # same path to well under a micrometre (split vs whole mj_step round differently)
    assert log.final_position(body) == pytest.approx(run.scene.data.xpos[body], abs=1e-5)
    # a measured ratio of two wall-clock rates: finite and positive here; its value is a
    # speed claim, printed by benchmarks/piston.py
    assert math.isfinite(r.timing["raw_step_ratio"]) and r.timing["raw_step_ratio"] > 0.0


@pytest.mark.parametrize("tick_hz", [30.0, 800.0])
def test_a_tick_rate_that_is_no_whole_number_of_control_periods_is_refused(
    tick_hz: float,
) -> None:
    # the tree ticks every whole number of 1 ms periods: 30 Hz would run at 30.3 Hz and
    # 800 Hz at 1000 Hz while the spec and the result said otherwise
    with pytest.raises(RunSpecError, match="1000 Hz control rate") as info:
        Run(_spec("A", 0.0, tick_hz=tick_hz))
    assert info.value.field == "tick_hz"


def test_a_tick_rate_dividing_the_control_rate_is_accepted() -> None:
    assert Run(_spec("A", 0.0, tick_hz=250.0)).tick_hz == 250.0


def test_scene_overrides_reach_the_scene_contact_params_included() -> None:
    run = Run(
        _spec("A", 0.0, scene={"contact": {"friction": 0.1}, "deck_center_m": [0.5, 0.01, 0.25]})
    )
    m = run.scene.model
    deck = run.scene.geom_id("deck0")
    assert m.geom_friction[deck][0] == pytest.approx(0.1)
    assert m.geom_friction[run.scene.geom_id("tool/rod")][0] == pytest.approx(0.3)  # kept
    assert run.estimates["target"] == pytest.approx((0.5, 0.01, 0.25))


@pytest.mark.parametrize(
    ("change", "field"),
    [
        ({"robot": "ur5"}, "robot"),
        ({"params": {"misalignment_mm": -1.0}}, "params.misalignment_mm"),
        ({"params": {"misalignment_mm": math.nan}}, "params.misalignment_mm"),
        ({"params": {"misalignment": 1.0}}, "params.misalignment"),
        ({"time_limit_s": 0.0}, "time_limit_s"),
        ({"fault": "meteor"}, "fault"),
        ({"fault": "estop", "fault_at_s": math.inf}, "fault_at_s"),
    ],
)
def test_bad_run_specs_name_the_field(change: dict[str, object], field: str) -> None:
    with pytest.raises(RunSpecError) as info:
        Run(replace(_spec("A", 0.0), **change))  # type: ignore[arg-type]
    assert info.value.field == field

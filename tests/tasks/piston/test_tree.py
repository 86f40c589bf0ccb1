"""The Insert tree (insert.yaml): experiment selection and the reactive choice of skills.

The world model is driven by hand here (no physics): each test places the tool and sets the
sensed force, ticks, and reads which skills contributed to the published config.
"""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from motiontree.motion import Platform, check_config
from motiontree.runtime import Run, RunSpec
from motiontree.runtime.run import RunSpecError
from motiontree.tree import Status, TreeDefinitionError

from .helpers import TASK, insert_tree, place, sources


def test_experiments_keep_one_two_three_branches_of_one_file() -> None:
    branches = {}
    for exp in "ABC":
        tree, _, _ = insert_tree(exp)
        branches[exp] = [p for p in tree.paths() if p.count("/") == 2]
        assert tree.file == str(TASK.tree.file)
    assert branches["A"] == ["Insert/Config/Branch1"]
    assert branches["B"] == ["Insert/Config/Branch1", "Insert/Config/Branch2"]
    assert branches["C"] == [
        "Insert/Config/Branch1",
        "Insert/Config/Branch2",
        "Insert/Config/Branch3",
    ]


def test_bad_experiment_and_unknown_param_are_typed_errors() -> None:
    with pytest.raises(RunSpecError) as info:
        Run(RunSpec(task="piston", variant="D"))
    assert info.value.field == "experiment" and "'A', 'B', 'C'" in info.value.reason
    with pytest.raises(TreeDefinitionError) as e:
        insert_tree("A", force_treshold_n=5.0)
    assert e.value.field == "params.force_treshold_n"


def test_align_until_the_gripper_is_within_the_opening_then_push() -> None:
    tree, world, sink = insert_tree("A")
    place(world, 0.0013, 0.0, 0.2)  # 1.3 mm off on x: outside the 1.2 mm opening tolerance
    tree.tick(0.0)
    assert sources(sink) == ["Align"]
    place(world, 0.0011, -0.0011, 0.2)  # inside on x and on y
    tree.tick(0.05)
    assert sources(sink) == ["Push"]
    assert sink.last.config.c_F[2] == -80.0 and sink.last.config.k[2] == 0.0
    # pre-conditions are checked at activation only: Push keeps running when pushed aside
    place(world, 0.003, 0.0, 0.1)
    tree.tick(0.1)
    assert sources(sink) == ["Push"]


def test_done_preempts_push_at_depth() -> None:
    tree, world, sink = insert_tree("A")
    place(world, 0.0, 0.0, 0.2)
    tree.tick(0.0)
    place(world, 0.0, 0.0, -0.001)  # head centre below the estimated deck: inserted
    tree.tick(0.05)
    assert sources(sink) == ["Done"]
    assert tree.node("Insert/Config/Branch1/Push").status is Status.IDLE  # preempted
    assert sink.last.config.c_F[2] == 0.0  # no more push


def test_shake_joins_push_near_the_deck_under_force_and_stays() -> None:
    tree, world, sink = insert_tree("B")
    place(world, 0.0, 0.0, 0.2)
    tree.tick(0.0)
    place(world, 0.0, 0.0, 0.025, force_n=80.0)  # head resting on the deck
    tree.tick(0.05)
    assert sources(sink) == ["Push", "Shake"]
    terms = sink.last.config.force_excitation
    assert [(t.axis, t.amplitude, t.frequency_hz) for t in terms] == [
        (1, 10.0, 2.0),
        (2, 10.0, 2.0),
    ]
    assert terms[1].phase_rad - terms[0].phase_rad == pytest.approx(1.5707963267948966)
    place(world, 0.0, 0.0, 0.01, force_n=2.0)  # force gone: Shake was activated, keeps running
    tree.tick(0.1)
    assert sources(sink) == ["Push", "Shake"]


def test_shake_not_far_above_and_check_collision_not_near() -> None:
    tree, world, sink = insert_tree("C")
    place(world, 0.0, 0.0, 0.2)
    tree.tick(0.0)
    place(world, 0.0, 0.0, 0.06, force_n=50.0)  # between 4 and 8 cm: neither branch
    tree.tick(0.05)
    assert sources(sink) == ["Push"]


def test_check_collision_lifts_for_the_wait_then_lets_push_resume() -> None:
    tree, world, sink = insert_tree("C", wait_s=1.0)
    place(world, 0.0, 0.0, 0.2)
    tree.tick(0.0)
    place(world, 0.0, 0.0, 0.15, force_n=30.0)  # rod on the deck, head 15 cm up
    tree.tick(0.05)
    assert sources(sink) == ["Push", "Lift"]
    cfg = sink.last.config
    assert cfg.x_off == (0.0, 0.0, 0.2) and cfg.k[2] == 900.0  # rightmost k_3 wins
    assert cfg.c_F[2] == 0.0  # Lift's +80 N cancels Push's -80 N (additive)
    conflict = [c for c in sink.last.conflicts if c.field == "k_3"]
    assert conflict and conflict[0].winner.endswith("Lift") and not conflict[0].agrees
    t = 0.05
    while t < 1.0:  # force gone while lifting: CheckCollision keeps running (§III-B)
        t = round(t + 0.05, 10)
        place(world, 0.0, 0.0, 0.2, force_n=0.0)
        tree.tick(t)
        assert "Lift" in sources(sink)
    cc = tree.node("Insert/Config/Branch3/CheckCollision")
    assert cc.status is Status.RUNNING
    t = round(t + 0.05, 10)
    tree.tick(t)  # 1 s after activation: Wait succeeds and ends the ParallelFs
    assert cc.status is Status.SUCCESS
    t = round(t + 0.05, 10)
    tree.tick(t)  # re-activation checks the pre-condition again: no force, no lift
    assert sources(sink) == ["Push"]
    assert tree.status is Status.RUNNING  # a finished branch never ends Insert


@settings(max_examples=60, deadline=None)
@given(
    st.lists(
        st.tuples(
            st.floats(-0.01, 0.01),
            st.floats(-0.01, 0.01),
            st.floats(-0.01, 0.25),
            st.floats(0.0, 200.0),
        ),
        min_size=1,
        max_size=40,
    )
)
def test_every_tick_publishes_one_config_that_passes_the_safety_check(
    states: list[tuple[float, float, float, float]],
) -> None:
    tree, world, sink = insert_tree("C", wait_s=0.5)
    platform = Platform()
    for k, (dx, dy, dz, f) in enumerate(states):
        place(world, dx, dy, dz, force_n=f)
        assert tree.tick(0.05 * k) is Status.RUNNING  # Insert never finishes by itself
        assert len(sink.published) == k + 1
        issues = check_config(sink.last.config, platform)
        assert not [i for i in issues if i.severity == "error"], issues
        assert "contributions" not in tree.blackboard  # the per-tick channel, not blackboard

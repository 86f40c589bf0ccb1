"""ConfigMotion, MotionCtrl and Wait on their own (no robot, no simulator)."""

from __future__ import annotations

import pytest

from motiontree.motion import MotionContribution
from motiontree.tasks.piston.errors import SkillConfigError
from motiontree.tasks.piston.primitives import ConfigMotion, MotionCtrl, Wait, piston_registry
from motiontree.tree import ParallelFf, Skill, Status, Tree
from motiontree.tree.params import ParamSpec

from .helpers import TARGET, insert_tree, place


def test_config_motion_contributes_every_tick_with_its_path_as_source() -> None:
    push = ConfigMotion("Push", params={"fields": {"k_3": 0.0, "c_F3": -80.0}})
    tree = Tree(
        Skill("Root", ParallelFf(), children=[push]),
        params={"contributions": ParamSpec("contributions", "list")},
    )
    for k in range(3):
        assert tree.tick(0.05 * k) is Status.RUNNING
    contribs = tree.blackboard["contributions"]
    assert len(contribs) == 3  # nobody consumed them: one per tick
    assert all(c is contribs[0] for c in contribs)  # one immutable object, reused
    assert contribs[0].source == "Root/Push"
    assert dict(contribs[0].fields) == {"k_3": 0.0, "c_F3": -80.0}


def test_motion_contribution_is_available_without_a_tree() -> None:
    shake = ConfigMotion(
        "Shake",
        params={
            "fields": {"A_F1": 10.0, "f_F1": 2.0, "A_F2": 10.0, "f_F2": 2.0, "phi_F2_deg": 90.0}
        },
    )
    c = shake.motion_contribution({"fields": shake.consts["fields"]})
    assert isinstance(c, MotionContribution)
    assert c.fields["phi_F2"] == pytest.approx(1.5707963267948966)
    lift = ConfigMotion("Lift", params={"fields": {"x_off": [0.0, 0.0, 0.2]}})
    assert lift.motion_contribution().fields["x_off"] == (0.0, 0.0, 0.2)
    assert ConfigMotion.tick_statuses == frozenset({Status.RUNNING})


def test_bad_fields_name_node_and_field() -> None:
    bad = ConfigMotion("Push", params={"fields": {"c_F9": 1.0}})
    with pytest.raises(SkillConfigError) as e:
        bad.motion_contribution()
    assert e.value.node_path == "Push" and e.value.field == "fields.c_F9"
    neg = ConfigMotion("Align", params={"fields": {"k_3": -1.0}})
    with pytest.raises(SkillConfigError, match="k_3"):
        neg.motion_contribution()


def test_motion_ctrl_superposes_in_tree_order_onto_the_estimated_target() -> None:
    tree, tw, sink = insert_tree("A", base={"v_max": 0.3})
    place(tw, 0.02, 0.0, 0.2)  # 2 cm off: Align
    tree.tick(0.0)
    sp = sink.last
    assert sp.config.x_g == pytest.approx(TARGET)  # goal = the world model's target
    assert sp.config.v_max == 0.3  # base fields apply
    assert sp.config.k[2] == 0.0  # Align frees z
    assert sp.sources == ("Insert/Config/Branch1/Align",)
    assert tree.blackboard["contributions"] == []  # consumed and cleared
    # the estimate moves: the goal follows on the next tick
    tw.set_target_estimate((0.56, 0.0, 0.25))
    tree.tick(0.05)
    assert sink.last.config.x_g == pytest.approx((0.56, 0.0, 0.25))


def test_motion_ctrl_without_sink_is_a_typed_error() -> None:
    tree, tw, _ = insert_tree("A")
    tree.blackboard["sink"] = None
    place(tw, 0.0, 0.0, 0.2)
    with pytest.raises(Exception) as e:
        tree.tick(0.0)
    assert "sink" in str(e.value)


def test_wait_succeeds_after_its_duration_on_the_tick_clock() -> None:
    wait = Wait(params={"duration_s": 0.2})
    tree = Tree(wait)
    times = [0.0, 0.05, 0.1, 0.15, 0.2, 0.25]
    statuses = [tree.tick(t) for t in times]
    assert statuses[:4] == [Status.RUNNING] * 4
    assert statuses[4] is Status.SUCCESS


def test_registry_names_the_three_primitives() -> None:
    assert piston_registry().names() == ["ConfigMotion", "MotionCtrl", "Wait"]
    assert MotionCtrl.tick_statuses == {Status.RUNNING}

"""The motion skills: contributions on the per-tick channel, MotionCtrl's superposition,
the presets, load-time checks of their params (motiontree.skills.motion)."""

from __future__ import annotations

import math

import pytest

from motiontree.motion import MotionConfig, Superposition
from motiontree.skills import (
    Aligning,
    CircularSearch,
    ConfigMotion,
    GuardedMotion,
    LissajousSearch,
    MotionCtrl,
    Screwing,
    SkillConfigError,
    SpiralSearch,
    Withdrawal,
    standard_registry,
)
from motiontree.tree import (
    ParallelFf,
    Primitive,
    Skill,
    Status,
    TickContext,
    Tree,
    TreeDefinitionError,
    load_tree_text,
)
from motiontree.world import WorldModel, WorldObject


class Sink:
    """A ConfigSink keeping what it is given."""

    def __init__(self) -> None:
        self.published: list[Superposition] = []

    def publish(self, superposition: Superposition) -> None:
        self.published.append(superposition)


def _world(target: tuple[float, float, float] = (0.5, 0.0, 0.2)) -> WorldModel:
    wm = WorldModel()
    wm.add(WorldObject(wm.next_id(), "Target", "target", {"position": target}))
    return wm


def _run(children: list[Primitive], ticks: int = 1) -> tuple[Tree, Sink]:
    sink = Sink()
    ctrl = MotionCtrl("MotionCtrl")
    tree = Tree(Skill("Root", ParallelFf(), children=[*children, ctrl]), world=_world())
    tree.blackboard["sink"] = sink
    for k in range(ticks):
        tree.tick(0.05 * k)
    return tree, sink


def test_contributions_live_one_tick_and_reach_motion_ctrl_in_tree_order() -> None:
    push = ConfigMotion("Push", params={"fields": {"k_3": 0.0, "c_F3": -80.0}})
    shake = CircularSearch("Shake", params={"amplitude_n": 10.0, "frequency_hz": 2.0})
    tree, sink = _run([push, shake], ticks=3)
    assert len(sink.published) == 3
    last = sink.published[-1]
    assert last.sources == ("Root/Push", "Root/Shake") and last.config.c_F == (0.0, 0.0, -80.0)
    assert last.config.x_g == (0.5, 0.0, 0.2)  # the goal is the target object's position
    assert sink.published[0] is sink.published[2]  # unchanged inputs: the same object
    assert "contributions" not in tree.blackboard


class FailOnce(Primitive):
    """FAILURE on its first tick, RUNNING afterwards."""

    def on_tick(self, ctx: TickContext) -> Status:
        first = not getattr(self, "seen", False)
        self.seen = True
        return Status.FAILURE if first else Status.RUNNING


def test_a_failed_tick_leaves_no_contribution_behind() -> None:
    # the bug the per-tick channel fixed: with the contributions on the blackboard, the
    # failing tick never reached MotionCtrl and the next one published c_F3 = -160 N
    push = ConfigMotion("Push", params={"fields": {"c_F3": -80.0}})
    _, sink = _run([push, FailOnce("FailOnce")], ticks=2)
    [only] = sink.published  # the failed tick published nothing
    assert only.config.c_F == (0.0, 0.0, -80.0)


def test_presets_give_the_section_ii_motions() -> None:
    def fields(skill: Primitive) -> dict[str, object]:
        (c,) = skill.motion_contributions()  # type: ignore[attr-defined]
        return dict(c.fields)

    assert fields(GuardedMotion("G", params={"force_n": -15.0})) == {"k_3": 0.0, "c_F3": -15.0}
    assert fields(GuardedMotion("G", params={"force_n": -5.0, "speed_m_s": 0.02})) == {
        "k_3": 0.0,
        "c_F3": -5.0,
        "v_max": 0.02,
    }
    assert fields(Aligning("A", params={"axis": 1})) == {"k_1": 0.0}
    assert fields(Screwing("S", params={"force_n": -5.0, "torque_nm": 1.0})) == {
        "k_3": 0.0,
        "kappa_3": 0.0,
        "c_F3": -5.0,
        "c_T3": 1.0,
    }
    w = fields(Withdrawal("W", params={"offset_m": [0, 0, 0.1], "stiffness_n_per_m": 900.0}))
    assert w == {"x_off": (0.0, 0.0, 0.1), "k_1": 900.0, "k_2": 900.0, "k_3": 900.0}
    lis = fields(LissajousSearch("L", params={"amplitude_n": 4.0, "frequency_hz": 1.0}))
    assert lis["f_F2"] == 1.5 and lis["phi_F2"] == pytest.approx(math.pi / 2)
    spiral = SpiralSearch("Sp", params={"amplitude_n": 8.0, "frequency_hz": 1.0})
    a, b = spiral.motion_contributions()
    assert a.source == "Sp/a" and b.source == "Sp/b" and a.fields["A_F1"] == 4.0


def test_bad_params_are_load_errors_naming_the_field_and_line() -> None:
    text = (
        "params: {press_n: {type: float, default: -15.0}}\n"
        "tree:\n"
        "  processor: ParallelFf\n"
        "  children:\n"
        "    - skill: ConfigMotion\n"
        "      params:\n"
        "        fields:\n"
        "          k_3: -1.0\n"
        "    - {skill: GuardedMotion, params: {force_n: 0.0}}\n"
        "    - {skill: GuardedMotion, params: {force_n: $press_n, speed_m_s: -1.0}}\n"
        "    - MotionCtrl\n"
    )
    with pytest.raises(TreeDefinitionError) as info:
        load_tree_text(text, standard_registry(), file="p.yaml")
    errs = info.value.errors  # type: ignore[attr-defined]
    assert [(e.line, e.field) for e in errs] == [
        (8, "params.fields.k_3"),
        (9, "params.-"),
        (10, "params.speed_m_s"),
    ]
    assert "must be >= 0" in errs[0].reason and "non-zero" in errs[1].reason


def test_fields_take_params_read_at_every_tick() -> None:
    text = (
        "params:\n"
        "  press_n: {type: float, default: -15.0}\n"
        "  target: {type: object, default: target}\n"
        "tree:\n"
        "  processor: ParallelFf\n"
        "  children:\n"
        "    - {skill: ConfigMotion, params: {fields: {k_3: 0.0, c_F3: $press_n}}}\n"
        "    - MotionCtrl\n"
    )
    tree = load_tree_text(text, standard_registry(), world=_world())
    sink = Sink()
    tree.blackboard["sink"] = sink
    tree.tick(0.0)
    tree.blackboard["press_n"] = -20.0
    tree.tick(0.05)
    assert [s.config.c_F[2] for s in sink.published] == [-15.0, -20.0]


def test_motion_ctrl_needs_a_sink_and_a_target_and_takes_a_base() -> None:
    ctrl = MotionCtrl("M", params={"base": {"v_max": 0.3}})
    tree = Tree(ctrl, world=_world())
    with pytest.raises(Exception, match="sink"):
        tree.tick(0.0)
    sink = Sink()
    tree.blackboard["sink"] = sink
    tree.tick(0.05)
    cfg: MotionConfig = sink.published[-1].config
    assert cfg.v_max == 0.3 and cfg.x_g == (0.5, 0.0, 0.2)
    lost = Tree(MotionCtrl("M", params={"target": "nowhere"}), world=_world())
    lost.blackboard["sink"] = sink
    with pytest.raises(Exception, match="target"):
        lost.tick(0.0)


def test_motion_contributions_name_node_and_field() -> None:
    with pytest.raises(SkillConfigError) as e:
        ConfigMotion("Push", params={"fields": {"c_F9": 1.0}}).motion_contributions()
    assert e.value.node_path == "Push" and e.value.field == "fields.c_F9"
    with pytest.raises(SkillConfigError) as e:
        CircularSearch(
            "S", params={"amplitude_n": -1.0, "frequency_hz": 1.0}
        ).motion_contributions()
    assert e.value.field == "amplitude_n"


def test_the_standard_registry_holds_every_skill() -> None:
    names = standard_registry().names()
    for n in ("ConfigMotion", "MotionCtrl", "Wait", "Check", "WaitUntil", "GuardedMotion"):
        assert n in names
    assert MotionCtrl.tick_statuses == {Status.RUNNING}

"""Wait, Check and WaitUntil: time on the tick clock, conditions evaluated every tick."""

from __future__ import annotations

import pytest

from motiontree.skills import Check, Wait, WaitUntil, standard_registry
from motiontree.tree import Status, Tree, TreeDefinitionError, load_tree_text
from motiontree.world import WorldModel, WorldObject
from motiontree.world.conditions import PropertyCompare

S, F, R = Status.SUCCESS, Status.FAILURE, Status.RUNNING


def _world(force: float) -> tuple[WorldModel, int]:
    wm = WorldModel()
    sensor = wm.add(WorldObject(wm.next_id(), "Sensor", "ft_sensor", {"ForceZ": force}))
    return wm, sensor.id


def test_wait_succeeds_after_its_duration_on_the_tick_clock() -> None:
    tree = Tree(Wait(params={"duration_s": 0.2}))
    statuses = [tree.tick(t) for t in (0.0, 0.05, 0.1, 0.15, 0.2)]
    assert statuses == [R, R, R, R, S]


def test_check_is_a_condition_as_a_node_and_wait_until_waits_with_a_timeout() -> None:
    world, sensor = _world(0.0)
    cond = PropertyCompare("src", "ForceZ", "<", -5.0)
    check = Tree(Check(params={"condition": cond}), world=world)
    check.blackboard.declare("src", "object", "ft_sensor")
    assert check.tick(0.0) is F
    until = Tree(WaitUntil(params={"until": cond, "timeout_s": 0.1}), world=world)
    until.blackboard.declare("src", "object", "ft_sensor")
    assert [until.tick(t) for t in (0.0, 0.05, 0.1)] == [R, R, F]
    world.set_property(sensor, "ForceZ", -8.0)
    assert check.tick(0.2) is S
    until.halt()
    assert until.tick(0.3) is S


def test_in_a_tree_file_the_condition_is_checked_at_load_time() -> None:
    text = (
        "params:\n"
        "  src: {type: object, default: ft_sensor}\n"
        "  contact_n: {type: float, default: -5.0}\n"
        "tree:\n"
        "  skill: WaitUntil\n"
        "  params:\n"
        "    until: {property: [src, ForceZ, '<', $contact_n]}\n"
        "    timeout_s: 2.0\n"
    )
    world, sensor = _world(-1.0)
    tree = load_tree_text(text, standard_registry(), world=world)
    assert tree.tick(0.0) is R
    world.set_property(sensor, "ForceZ", -6.0)
    assert tree.tick(0.05) is S
    for bad, field in (
        ("$contact_n]}", "$nope]}"),
        ("timeout_s: 2.0", "timeout_s: -1.0"),
    ):
        with pytest.raises(TreeDefinitionError) as info:
            load_tree_text(
                text.replace(*bad) if False else text.replace(bad, field), standard_registry()
            )
        assert info.value.line in (7, 8)


def test_a_negative_wait_is_refused_at_load_time() -> None:
    with pytest.raises(TreeDefinitionError) as info:
        load_tree_text("tree:\n  skill: Wait\n  params: {duration_s: -5}\n", standard_registry())
    assert (info.value.line, info.value.field) == (3, "params.duration_s")

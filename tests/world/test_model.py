"""WorldModel: the scene graph, relative poses chained to world poses, and its caches."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from motiontree.world.errors import WorldModelError
from motiontree.world.model import WorldModel, WorldObject
from tests.world.piston_scene import piston_ontology


def small_world() -> tuple[WorldModel, int, int, int]:
    wm = WorldModel(piston_ontology())
    robot = wm.add(WorldObject(0, "Robot", "robot", {"position": (1.0, 0.0, 0.0)})).id
    s = np.sqrt(0.5)
    grip = wm.add(
        WorldObject(
            1, "Gripper", "gripper", {"position": (0.0, 0.0, 1.0), "orientation": (s, 0, 0, s)}
        ),
        parent=robot,
        relation="hasA",
    ).id
    piston = wm.add(
        WorldObject(2, "Piston", "piston", {"position": (0.1, 0.0, 0.0)}), parent=grip
    ).id
    return wm, robot, grip, piston


def test_world_pose_chains_parent_frames() -> None:
    wm, _, _, piston = small_world()
    p, q = wm.world_pose(piston)
    # gripper is turned 90 deg about z, so its +x is the world's +y
    np.testing.assert_allclose(p, [1.0, 0.1, 1.0], atol=1e-12)
    np.testing.assert_allclose(q, [np.sqrt(0.5), 0, 0, np.sqrt(0.5)], atol=1e-12)
    assert not p.flags.writeable


def test_tree_structure_and_relations() -> None:
    wm, robot, grip, piston = small_world()
    assert wm.parent(piston) == grip and wm.parent(robot) is None
    assert wm.parent_relation(grip) == "hasA"
    assert wm.children(robot) == [grip]
    assert wm.has_relation(grip, "contain", piston)
    assert not wm.has_relation(robot, "contain", piston)  # direct edges only
    assert not wm.has_relation(grip, "hasA", piston)
    wm.add_relation(piston, "near", robot)
    assert wm.has_relation(piston, "near", robot)
    assert (piston, "near", robot) in wm.relations()
    wm.remove_relation(piston, "near", robot)
    assert not wm.has_relation(piston, "near", robot)
    assert wm.roots() == [robot]


def test_lookup_and_find_use_ontology() -> None:
    wm, _, grip, piston = small_world()
    assert wm.by_label("piston").id == piston
    assert [o.label for o in wm.find(type="Workpiece")] == ["piston"]
    assert [o.label for o in wm.find(type="Object")] == ["robot", "gripper", "piston"]
    assert wm.find(label="gripper")[0].id == grip
    assert wm.next_id() == 3 and len(wm) == 3


def test_cache_invalidated_on_pose_change_but_not_on_other_properties() -> None:
    wm, robot, grip, piston = small_world()
    before = wm.world_pose(piston)
    gv = wm.geometry_version
    wm.set_property(grip, "WrenchNorm", 3.0)
    assert wm.world_pose(piston) is before and wm.geometry_version == gv
    wm.set_property(robot, "position", (2.0, 0.0, 0.0))
    np.testing.assert_allclose(wm.world_pose(piston)[0], [2.0, 0.1, 1.0], atol=1e-12)
    assert wm.geometry_version > gv


def test_move_keeps_world_pose() -> None:
    wm, robot, grip, piston = small_world()
    table = wm.add(WorldObject(3, "Fixture", "table", {"position": (0.5, 0.5, 0.0)})).id
    p_before, q_before = (a.copy() for a in wm.world_pose(piston))
    wm.move(piston, table, "contain")
    assert wm.parent(piston) == table and piston not in wm.children(grip)
    np.testing.assert_allclose(wm.world_pose(piston)[0], p_before, atol=1e-12)
    np.testing.assert_allclose(wm.world_pose(piston)[1], q_before, atol=1e-12)
    with pytest.raises(WorldModelError, match="cycle"):
        wm.move(robot, grip)


def test_world_box_of_rotated_object_is_axis_aligned_bound() -> None:
    wm = WorldModel()
    s = np.sqrt(0.5)
    wm.add(WorldObject(0, "Box", "box", {"size": (2.0, 1.0, 1.0), "orientation": (s, 0, 0, s)}))
    lo, hi = wm.world_box(0)
    np.testing.assert_allclose(hi - lo, [1.0, 2.0, 1.0], atol=1e-12)


@pytest.mark.parametrize(
    ("obj", "parent", "relation", "match"),
    [
        (WorldObject(-1, "Piston", "p"), None, "contain", "id must be"),
        (WorldObject(0, "Piston", "x"), None, "contain", "already used"),
        (WorldObject(5, "Piston", "robot"), None, "contain", "label is already"),
        (WorldObject(5, "Banana", "b"), None, "contain", "not an ontology class"),
        (WorldObject(5, "Piston", "b"), 99, "contain", "no object"),
        (WorldObject(5, "Piston", "b"), 0, "on", "relation must be"),
        (WorldObject(5, "Piston", "b", {"position": (1, 2)}), None, "contain", "3 finite"),
        (WorldObject(5, "Piston", "b", {"size": (1, -2, 1)}), None, "contain", ">= 0"),
        (
            WorldObject(5, "Piston", "b", {"orientation": (0, 0, 0, 0)}),
            None,
            "contain",
            "zero norm",
        ),
        (WorldObject(5, "Piston", "b", {"position": "abc"}), None, "contain", "numbers"),
    ],
)
def test_bad_adds_are_typed_errors(
    obj: WorldObject, parent: int | None, relation: str, match: str
) -> None:
    wm = WorldModel(piston_ontology())
    wm.add(WorldObject(0, "Robot", "robot"))
    with pytest.raises(WorldModelError, match=match):
        wm.add(obj, parent, relation)


def test_unknown_lookups_name_the_subject() -> None:
    wm, *_ = small_world()
    with pytest.raises(WorldModelError, match="'nope'"):
        wm.by_label("nope")
    with pytest.raises(WorldModelError, match="42"):
        wm.get(42)
    with pytest.raises(WorldModelError, match="scene-graph edge"):
        wm.add_relation(0, "contain", 2)
    assert not issubclass(WorldModelError, KeyError)


def test_orientation_is_normalised() -> None:
    wm = WorldModel()
    wm.add(WorldObject(0, "T", "a", {"orientation": (2.0, 0.0, 0.0, 0.0)}))
    assert wm.get(0).properties["orientation"] == (1.0, 0.0, 0.0, 0.0)


rot = st.lists(st.floats(-3.0, 3.0), min_size=3, max_size=3)
pos = st.lists(st.floats(-1.0, 1.0), min_size=3, max_size=3)


@settings(max_examples=50)
@given(st.lists(st.tuples(pos, rot), min_size=1, max_size=5))
def test_chain_matches_scipy_composition(chain: list[tuple[list[float], list[float]]]) -> None:
    wm = WorldModel()
    parent: int | None = None
    expected_r, expected_p = Rotation.identity(), np.zeros(3)
    for i, (p, rv) in enumerate(chain):
        r = Rotation.from_rotvec(rv)
        xyzw = r.as_quat()
        wxyz = (xyzw[3], xyzw[0], xyzw[1], xyzw[2])
        parent = wm.add(
            WorldObject(i, "T", f"o{i}", {"position": p, "orientation": wxyz}), parent
        ).id
        expected_p = expected_p + expected_r.apply(p)
        expected_r = expected_r * r
    assert parent is not None
    got_p, got_q = wm.world_pose(parent)
    np.testing.assert_allclose(got_p, expected_p, atol=1e-9)
    exp = expected_r.as_quat()
    exp_wxyz = np.array([exp[3], exp[0], exp[1], exp[2]])
    assert min(np.abs(got_q - exp_wxyz).max(), np.abs(got_q + exp_wxyz).max()) < 1e-9


def test_pose_change_invalidates_only_the_subtree() -> None:
    wm, robot, grip, piston = small_world()
    other = wm.add(WorldObject(3, "Fixture", "table", {"position": (5.0, 0.0, 0.0)})).id
    table_pose, piston_pose = wm.world_pose(other), wm.world_pose(piston)
    wm.set_property(grip, "position", (0.0, 0.0, 2.0))
    assert wm.world_pose(other) is table_pose  # unrelated branch stays cached
    assert wm.world_pose(piston) is not piston_pose
    np.testing.assert_allclose(wm.world_pose(piston)[0], [1.0, 0.1, 2.0], atol=1e-12)
    wm.set_property(grip, "size", (0.1, 0.1, 0.1))
    np.testing.assert_allclose(wm.world_box(grip)[1], [1.05, 0.05, 2.05], atol=1e-12)
    wm.remove_property(robot, "position")
    np.testing.assert_allclose(wm.world_pose(piston)[0], [0.0, 0.1, 2.0], atol=1e-12)

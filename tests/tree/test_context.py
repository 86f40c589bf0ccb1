"""The ConditionContext a node gives its conditions: params resolved against the world now."""

from __future__ import annotations

from motiontree.tree import ParamSpec, Sequence, Skill, Tree
from motiontree.world.model import WorldModel, WorldObject

from .helpers import Counter


def _tree(world: WorldModel | None, target: object) -> Tree:
    skill = Skill(
        "S",
        Sequence(),
        children=[Counter("c")],
        specs=[ParamSpec("target", "object", default=None)],
        params={"target": target},
    )
    tree = Tree(
        skill,
        world=world,
        params={"force_threshold_n": ParamSpec("force_threshold_n", "float", 10.0)},
    )
    tree.tick(0.0)
    return tree


def test_resolve_label_id_and_unbound() -> None:
    world = WorldModel()
    hole = world.add(WorldObject(world.next_id(), "Hole", "hole", {}))
    ctx = _tree(world, "hole").root._cond_ctx
    assert ctx is not None and ctx.resolve("target") is hole and ctx.world is world
    assert _tree(world, hole.id).root._cond_ctx.resolve("target") is hole  # type: ignore[union-attr]
    assert _tree(world, -1).root._cond_ctx.resolve("target") is None  # type: ignore[union-attr]
    assert _tree(world, "ghost").root._cond_ctx.resolve("target") is None  # type: ignore[union-attr]
    assert _tree(None, "hole").root._cond_ctx.resolve("target") is None  # type: ignore[union-attr]


def test_resolution_follows_the_world_every_call() -> None:
    world = WorldModel()
    ctx = _tree(world, "peg").root._cond_ctx
    assert ctx is not None and ctx.resolve("target") is None
    peg = world.add(WorldObject(world.next_id(), "Peg", "peg", {}))
    assert ctx.resolve("target") is peg  # synchronized with the world model, no caching


def test_value_falls_back_to_tree_level_params() -> None:
    tree = _tree(None, "hole")
    ctx = tree.root._cond_ctx
    assert ctx is not None and ctx.value("force_threshold_n") == 10.0
    tree.blackboard["force_threshold_n"] = 20.0
    assert ctx.value("force_threshold_n") == 20.0 and ctx.value("target") == "hole"

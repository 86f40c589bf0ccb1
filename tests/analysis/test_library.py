"""Resolving --library and --world, and the default-library fallback."""

from __future__ import annotations

from pathlib import Path

import pytest

from motiontree.analysis.errors import LibraryError
from motiontree.analysis.library import load_with_libraries, merge, registry_from, world_from
from motiontree.tree import Registry, TreeDefinitionError

from .prims import INSERT_YAML


def test_registry_from_module_function_or_instance() -> None:
    reg = registry_from("tests.tree.example_tree:example_registry")
    assert "Contribute" in reg
    for bad, why in (
        ("no.such.module", "cannot import"),
        ("tests.tree.example_tree:nothing", "no attribute"),
        ("tests.tree.example_tree:EXAMPLE_YAML", "not a Registry"),
    ):
        with pytest.raises(LibraryError, match=why):
            registry_from(bad)


def test_merge_rejects_two_classes_under_one_name() -> None:
    a = registry_from("tests.tree.example_tree:example_registry")
    assert merge([a, a]).names() == a.names()
    from motiontree.tree import Primitive

    class MotionCtrl(Primitive):
        pass

    b = Registry()
    b.register(MotionCtrl)
    with pytest.raises(LibraryError, match="already registered"):
        merge([a, b])


def test_world_from(tmp_path: Path) -> None:
    from motiontree.world.turtle import save_scene
    from tests.world.piston_scene import build_piston_world

    assert world_from(None) is None and world_from("none") is None
    scene = tmp_path / "scene.ttl"
    save_scene(build_piston_world(), scene)
    assert world_from(str(scene)).by_label("target") is not None
    with pytest.raises(LibraryError, match=r"expected 'none' or a \.ttl scene file"):
        world_from("piston")  # a task's world is the commands' to resolve (above analysis)


def test_default_libraries_pick_the_one_the_file_validates_with(tmp_path: Path) -> None:
    piston = Path(__file__).resolve().parents[2] / "src/motiontree/tasks/piston/insert.yaml"
    tree = load_with_libraries(piston)  # the standard skills (the only default library)
    assert type(tree.node("Insert/Config/Branch1/Push")).__name__ == "ConfigMotion"
    bad = tmp_path / "bad.yaml"
    bad.write_text(INSERT_YAML)  # uses the test primitives: no default library has them
    with pytest.raises(TreeDefinitionError, match="Motion"):
        load_with_libraries(bad)
    tree = load_with_libraries(bad, ["tests.analysis.prims:registry"])
    assert tree.root.name == "Insert"

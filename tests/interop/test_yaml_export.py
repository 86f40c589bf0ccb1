"""Writing trees (e.g. imported from BT.CPP XML) as motiontree YAML tree files."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings

from motiontree.interop import load_btcpp_text, tree_to_yaml
from motiontree.interop.btcpp_import import builtin_registry
from motiontree.interop.equivalence import signature, tree_params_signature
from motiontree.tree import (
    ForceSuccess,
    Node,
    ParamSpec,
    Procedure,
    Registry,
    Skill,
    Tree,
    load_tree,
    load_tree_text,
)
from motiontree.world.conditions import PropertyCompare
from tests.analysis.prims import INSERT_YAML, Wait, registry

from .test_btcpp_import import STANDARD, trees

PARAMS = {
    "src": ParamSpec("src", "object", default="src"),
    "a": ParamSpec("a", "object", default="a"),
    "b": ParamSpec("b", "object", default="b"),
    "gain": ParamSpec("gain", "float"),
}


def again(tree: Tree, reg: Registry | None = None) -> Tree:
    reg = reg if reg is not None else registry()
    return load_tree_text(tree_to_yaml(tree, registry=reg), reg)


@pytest.mark.filterwarnings("ignore::motiontree.interop.InteropWarning")  # its XML has them
def test_insert_shaped_tree_and_imported_xml_round_trip() -> None:
    tree = load_tree_text(INSERT_YAML, registry())
    assert signature(again(tree)) == signature(tree)
    assert tree_params_signature(again(tree)) == tree_params_signature(tree)
    imported = load_btcpp_text(STANDARD, registry())
    # its SequenceWithMemory is BT.CPP's own: a YAML file naming it needs it registered
    with_btcpp = builtin_registry(registry())
    assert signature(again(imported, with_btcpp)) == signature(imported)


def test_piston_tree_round_trips() -> None:
    path = Path(__file__).parents[2] / "src/motiontree/tasks/piston/insert.yaml"
    if not path.exists():
        pytest.skip("piston library not present")
    from motiontree.skills import standard_registry

    reg = standard_registry()
    tree = load_tree(path, reg)
    assert signature(load_tree_text(tree_to_yaml(tree, registry=reg), reg)) == signature(tree)


def test_constructs_without_a_yaml_form_are_value_errors() -> None:
    leaf = Wait("W")
    deco = Skill("F", ForceSuccess(), children=[leaf], pre=[PropertyCompare("src", "f", ">", 1)])
    with pytest.raises(ValueError, match="decorator with conditions"):
        tree_to_yaml(Tree(deco, params=PARAMS))
    inner = Skill("S", ForceSuccess(), children=[Wait("W2")])
    with pytest.raises(ValueError, match="only primitive implementations"):
        tree_to_yaml(Tree(Procedure("P", [inner]), params=PARAMS))


def _yamlable(node: Node) -> Node:
    """Procedures in YAML are their implementations' definitions: same type, no remap."""
    for n in node.walk():
        if n.kind == "procedure":
            for impl in n.children:
                impl.skill_type = n.skill_type
                impl.remap = {}
    return node


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(trees())
def test_random_trees_round_trip_through_yaml(root: Any) -> None:
    tree = Tree(_yamlable(root), params=dict(PARAMS))
    assert signature(again(tree)) == signature(tree)

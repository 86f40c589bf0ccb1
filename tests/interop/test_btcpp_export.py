"""Export to BT.CPP v4 XML: format, control mapping, ports, TreeNodesModel."""

from __future__ import annotations

from pathlib import Path

import pytest
from defusedxml import ElementTree

from motiontree.interop import export_btcpp
from motiontree.tree import (
    ForceSuccess,
    ParallelFf,
    ParallelFfStar,
    ParallelFs,
    Repeat,
    Retry,
    Selector,
    SelectorStar,
    Sequence,
    SerialStar,
    Skill,
    Timeout,
    Tree,
    load_tree_text,
)
from motiontree.tree.processors import Processor
from tests.analysis.prims import INSERT_YAML, Motion, registry


def parse(xml: str) -> ElementTree.Element:
    return ElementTree.fromstring(xml.encode())


def test_root_behavior_tree_and_model() -> None:
    root = parse(export_btcpp(load_tree_text(INSERT_YAML, registry()), registry=registry()))
    assert root.tag == "root" and root.get("BTCPP_format") == "4"
    assert root.get("main_tree_to_execute") == "Insert"
    (bt,) = root.findall("BehaviorTree")
    assert bt.get("ID") == "Insert"
    model = root.find("TreeNodesModel")
    assert model is not None
    ids = {el.get("ID") for el in model}
    assert {"Motion", "Wait", "Ctrl", "ParallelFf"} <= ids
    motion = next(el for el in model if el.get("ID") == "Motion")
    assert {p.get("name") for p in motion.findall("input_port")} == {"fields", "gain"}


def test_ports_literals_and_blackboard_entries() -> None:
    bt = parse(export_btcpp(load_tree_text(INSERT_YAML, registry()))).find("BehaviorTree")
    assert bt is not None
    push = next(el for el in bt.iter("Motion") if el.get("name") == "Push")
    assert push.get("fields") == 'json:{"k_3":0.0,"c_F3":-80.0}'
    assert push.get("gain") == "{gain}"
    assert "allen" in (push.get("_mt_pre") or "")
    wait = next(bt.iter("Wait"))
    assert wait.get("duration_s") == "5.0"


@pytest.mark.parametrize(
    ("proc", "tag", "attrs"),
    [
        (Sequence(), "ReactiveSequence", {}),
        (SerialStar(), "Sequence", {}),
        (Selector(), "ReactiveFallback", {}),
        (SelectorStar(), "Fallback", {}),
        (ParallelFs(), "Parallel", {"success_count": "1", "failure_count": "1"}),
        (ParallelFfStar(), "Parallel", {"success_count": "-1", "failure_count": "1"}),
        (ParallelFf(), "ParallelFf", {}),
        (Retry(3), "RetryUntilSuccessful", {"num_attempts": "3"}),
        (Repeat(2), "Repeat", {"num_cycles": "2"}),
        (Timeout(1.5), "Timeout", {"msec": "1500"}),
        (ForceSuccess(), "ForceSuccess", {}),
    ],
)
def test_processor_mapping(proc: Processor, tag: str, attrs: dict[str, str]) -> None:
    leaf = Motion("A", params={"fields": {"k_1": 1.0}})
    root = parse(export_btcpp(Tree(Skill("Root", proc, children=[leaf]))))
    el = root.find("BehaviorTree/*")
    assert el is not None and el.tag == tag and el.get("name") == "Root"
    for k, v in attrs.items():
        assert el.get(k) == v


@pytest.mark.parametrize(("timeout_s", "msec"), [(0.25, "250"), (0.1, "100"), (7.0, "7000")])
def test_timeout_msec_is_a_whole_number(timeout_s: float, msec: str) -> None:
    root = parse(export_btcpp(Tree(Skill("T", Timeout(timeout_s), children=[Motion("A")]))))
    el = root.find("BehaviorTree/Timeout")
    assert el is not None and el.get("msec") == msec


@pytest.mark.parametrize("timeout_s", [0.0015, 0.0001, 1e-9 + 2.0, 4294967.296])
def test_a_timeout_that_is_not_a_whole_unsigned_number_of_ms_is_refused(
    timeout_s: float,
) -> None:
    # BT.CPP reads msec as an unsigned int: "1.5" would silently become 1 ms
    # (tests/interop/test_btcpp_runtime.py::test_btcpp_truncates_a_fractional_msec)
    tree = Tree(Skill("T", Timeout(timeout_s), children=[Motion("A")]))
    with pytest.raises(ValueError, match="whole number of milliseconds"):
        export_btcpp(tree)


def test_a_tree_id_that_names_a_node_gets_tree_appended() -> None:
    """BT.CPP refuses a BehaviorTree ID naming a node (checked in test_btcpp_runtime.py)."""
    for root, tree_id in (
        (Motion("Motion"), "MotionTree"),
        (Skill("Sequence", SerialStar(), children=[Motion()]), "SequenceTree"),
        (Skill("ParallelFf", SerialStar(), children=[Motion()]), "ParallelFfTree"),
        (Skill("Insert", SerialStar(), children=[Motion()]), "Insert"),
    ):
        bt = parse(export_btcpp(Tree(root))).find("BehaviorTree")
        assert bt is not None and bt.get("ID") == tree_id


def test_piston_tree_exports(tmp_path: Path) -> None:
    path = Path(__file__).parents[2] / "src/motiontree/tasks/piston/insert.yaml"
    if not path.exists():
        pytest.skip("piston library not present")
    from motiontree.skills import standard_registry
    from motiontree.tree import load_tree

    reg = standard_registry()
    root = parse(export_btcpp(load_tree(path, reg), registry=reg))
    names = [el.get("name") for el in root.iter() if el.get("name")]
    assert {"Insert", "Branch1", "Push", "Shake", "CheckCollision", "Lift", "MotionCtrl"} <= set(
        names
    )

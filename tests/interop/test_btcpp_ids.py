"""The BT.CPP IDs and attribute names the importer knows are consistent with each other."""

from __future__ import annotations

from motiontree.interop.btcpp_ids import (
    BTCPP_BUILTINS,
    EXPLICIT,
    IGNORED,
    MT_ATTRS,
    SCRIPT_ATTRS,
    processor_ids,
    supported_ids,
)
from motiontree.tree import (
    ParallelFf,
    ParallelFfStar,
    ParallelFs,
    Registry,
    Selector,
    SelectorStar,
    Sequence,
    SerialStar,
)
from motiontree.tree.processors import Processor


def test_bt_cpp_control_nodes_map_onto_our_processors() -> None:
    ids = processor_ids(Registry())
    assert ids["Sequence"] == [SerialStar] and ids["SequenceWithMemory"] == [SerialStar]
    assert ids["ReactiveSequence"] == [Sequence]
    assert ids["Fallback"] == [SelectorStar] and ids["ReactiveFallback"] == [Selector]
    assert ids["Parallel"] == [ParallelFs, ParallelFfStar] and ids["ParallelFf"] == [ParallelFf]
    assert all(issubclass(p, Processor) for ps in ids.values() for p in ps)


def test_supported_and_unsupported_ids_do_not_overlap() -> None:
    reg = Registry()
    mapped = set(processor_ids(reg)) | {"SubTree"}
    supported = set(supported_ids(reg))
    assert supported == {
        "Sequence",
        "SequenceWithMemory",
        "ReactiveSequence",
        "Fallback",
        "ReactiveFallback",
        "Parallel",
        "Inverter",
        "ForceSuccess",
        "RetryUntilSuccessful",
        "Repeat",
        "Timeout",
        "SubTree",
    }
    assert supported <= mapped and supported <= BTCPP_BUILTINS
    assert {"ForceFailure", "Sleep", "Switch2", "ParallelAll"} <= BTCPP_BUILTINS - mapped
    assert not set(EXPLICIT) & (mapped | BTCPP_BUILTINS)


def test_attribute_classes_are_disjoint() -> None:
    groups = [set(SCRIPT_ATTRS), set(MT_ATTRS), set(IGNORED)]
    assert sum(map(len, groups)) == len(set().union(*groups))
    assert all(a.startswith("_mt_") for a in MT_ATTRS)


def test_node_ids_and_the_differences_are_of_supported_nodes() -> None:
    assert {"Sequence", "Parallel", "SubTree", "Sleep"} <= BTCPP_BUILTINS
    supported = set(supported_ids(Registry()))
    differing = {tag for p in Registry().processors() for tag in p.btcpp.differs}
    assert differing == {"SequenceWithMemory", "RetryUntilSuccessful", "Repeat"}
    assert differing <= supported
    assert all(set(p.btcpp.differs) <= set(p.btcpp.ids) for p in Registry().processors())

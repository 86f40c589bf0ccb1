"""The BT.CPP IDs and attribute names the importer knows are consistent with each other."""

from __future__ import annotations

from motiontree.interop.btcpp_ids import (
    BTCPP_NODE_IDS,
    DECORATOR_IDS,
    EXPLICIT,
    IGNORED,
    MT_ATTRS,
    SCRIPT_ATTRS,
    SEQUENTIAL,
    SUPPORTED,
    TICKS_DIFFERENTLY,
    UNSUPPORTED_BUILTINS,
)
from motiontree.tree import Selector, SelectorStar, Sequence, SerialStar
from motiontree.tree.processors import Processor


def test_bt_cpp_control_nodes_map_onto_our_processors() -> None:
    assert SEQUENTIAL["Sequence"] is SerialStar and SEQUENTIAL["SequenceWithMemory"] is SerialStar
    assert SEQUENTIAL["ReactiveSequence"] is Sequence
    assert SEQUENTIAL["Fallback"] is SelectorStar and SEQUENTIAL["ReactiveFallback"] is Selector
    assert all(issubclass(p, Processor) for p in SEQUENTIAL.values())


def test_supported_and_unsupported_ids_do_not_overlap() -> None:
    mapped = set(SEQUENTIAL) | set(DECORATOR_IDS) | {"Parallel", "SubTree"}
    assert set(SUPPORTED) <= mapped
    assert not UNSUPPORTED_BUILTINS & mapped
    assert not set(EXPLICIT) & (mapped | UNSUPPORTED_BUILTINS)


def test_attribute_classes_are_disjoint() -> None:
    groups = [set(SCRIPT_ATTRS), set(MT_ATTRS), set(IGNORED)]
    assert sum(map(len, groups)) == len(set().union(*groups))
    assert all(a.startswith("_mt_") for a in MT_ATTRS)


def test_node_ids_and_the_differences_are_of_supported_nodes() -> None:
    assert {"Sequence", "Parallel", "SubTree", "Sleep"} <= BTCPP_NODE_IDS
    assert set(TICKS_DIFFERENTLY) <= set(SUPPORTED)

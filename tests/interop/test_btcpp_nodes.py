"""Mapping BT.CPP elements onto our nodes per kind: compounds, Parallel, decorators, leaves."""

from __future__ import annotations

import warnings

import pytest

from motiontree.interop import InteropError, InteropWarning, load_btcpp_text
from motiontree.interop.btcpp_nodes import NodeMapper
from motiontree.interop.xml import Elem
from motiontree.tree import Node, ParallelFfStar, ParallelFs, Processor, Repeat, Timeout
from tests.analysis.prims import registry


class _Leaves(NodeMapper):
    """A mapper whose only node kind is a leaf (the importer adds the others)."""

    def node(self, el: Elem, prefix: str, keys: set[str], stack: tuple[str, ...]) -> Node:
        return self.leaf(el, el.tag, el.tag, f"{prefix}/{el.tag}", keys)


def _load(body: str) -> Node:
    xml = f'<root BTCPP_format="4"><BehaviorTree ID="M">{body}</BehaviorTree></root>'
    return load_btcpp_text(xml, registry(), file="t.xml").root


def test_parallel_counts_choose_the_processor() -> None:
    m = _Leaves("t.xml", registry())
    classes = [ParallelFs, ParallelFfStar]  # the processors that claim BT.CPP's Parallel

    def par(attrs: dict[str, str], n: int) -> Processor:
        el = Elem("Parallel", attrs, 1, [Elem("Wait", {}, 2) for _ in range(n)])
        return m.processor(el, "Parallel", "p", classes)

    assert isinstance(par({}, 3), ParallelFfStar)
    assert isinstance(par({"success_count": "3", "failure_count": "1"}, 3), ParallelFfStar)
    assert isinstance(par({"success_count": "1", "failure_count": "1"}, 1), ParallelFs)
    with pytest.raises(InteropError, match="must be an integer"):
        par({"failure_count": "x"}, 2)


def test_leaf_ports_become_values_and_remaps() -> None:
    m = _Leaves("t.xml", registry())
    leaf = m.leaf(Elem("Wait", {"duration_s": "{d}"}, 1), "Wait", "w", "w", set())
    assert leaf.consts == {} and leaf.blackboard_key("duration_s") == "d"
    leaf = m.leaf(Elem("Wait", {"duration_s": "1.5"}, 1), "Wait", "w", "w", set())
    assert leaf.consts == {"duration_s": 1.5}
    with pytest.raises(InteropError, match="missing required port 'fields'"):
        m.leaf(Elem("Motion", {}, 1), "Motion", "m", "m", set())


def test_children_counts() -> None:
    m = _Leaves("t.xml", registry())
    with pytest.raises(InteropError, match="needs at least one child"):
        m.children(Elem("Sequence", {}, 1), "p", set(), ())
    el = Elem("Inverter", {}, 1, [Elem("Wait", {}, 2), Elem("Wait", {}, 3)])
    assert len(m.children(el, "p", set(), ())) == 2
    with pytest.raises(InteropError, match="exactly one child, got 2"):
        m.children(el, "p", set(), (), exactly_one=True)


def test_decorator_arguments() -> None:
    root = _load('<Timeout msec="1500"><Wait/></Timeout>')
    assert isinstance(root.processor, Timeout) and root.processor.timeout_s == 1.5  # type: ignore[attr-defined]
    with pytest.warns(InteropWarning, match="num_cycles > 1"):
        root = _load('<Repeat num_cycles="4" _mt_processor="Repeat"><Wait/></Repeat>')
    assert isinstance(root.processor, Repeat)  # type: ignore[attr-defined]
    with pytest.raises(InteropError, match="needs num_cycles"):
        _load("<Repeat><Wait/></Repeat>")
    with pytest.raises(InteropError, match="num_attempts with value 'many' can not be conv"):
        _load('<RetryUntilSuccessful num_attempts="many"><Wait/></RetryUntilSuccessful>')
    with pytest.raises(InteropError, match="_mt_processor 'Nope' is none of"):
        _load('<Repeat num_cycles="4" _mt_processor="Nope"><Wait/></Repeat>')


def test_mappings_that_tick_differently_warn_with_their_location() -> None:
    """Checked against the real BT.CPP (tests/interop/test_btcpp_runtime.py)."""
    with pytest.warns(InteropWarning, match="num_attempts > 1 is imported as Retry") as got:
        _load(
            '<RetryUntilSuccessful num_attempts="2" _mt_processor="Retry"><Wait/>'
            "</RetryUntilSuccessful>"
        )
    # the warning points at the user's file and line (warnings.warn_explicit)
    assert (got[0].filename, got[0].lineno) == ("t.xml", 1)
    with warnings.catch_warnings():
        warnings.simplefilter("error", InteropWarning)  # count 1: the same in both runtimes
        _load('<RetryUntilSuccessful num_attempts="1"><Wait/></RetryUntilSuccessful>')
        _load('<Repeat num_cycles="1"><Wait/></Repeat>')


def test_compound_values_must_map_declared_params() -> None:
    body = (
        '<Sequence _mt_params=\'json:{"d": {"type": "float"}}\' _mt_values=\'json:{"e": 1}\'>'
        "<Wait/></Sequence>"
    )
    with pytest.raises(InteropError, match=r"must map declared params \['d'\]"):
        _load(body)
    with pytest.raises(InteropError, match="expected float"):
        _load(body.replace('"e": 1', '"d": "x"'))


@pytest.mark.parametrize("msec", ["1.5", "-5", "1e3", " "])
def test_timeout_msec_must_be_a_whole_number_of_milliseconds(msec: str) -> None:
    # BT.CPP would run "1.5" as 1 ms and "1e3" as 1 ms: refuse instead of importing 1.5 ms
    xml = (
        '<root BTCPP_format="4"><BehaviorTree ID="T">'
        f'<Timeout msec="{msec}"><Wait duration_s="1.0"/></Timeout>'
        "</BehaviorTree></root>"
    )
    with pytest.raises(InteropError) as e:
        load_btcpp_text(xml, registry(), file="t.xml")
    assert e.value.field == "msec" and "whole number of milliseconds" in str(e.value)


def test_a_precondition_goes_through_yaml_and_back_as_it_ticks() -> None:
    # its ports are the keys 'if' and 'else' in both documents (the YAML export wrote
    # if_/else_, which the loader refused)
    from motiontree.interop import export_btcpp, tree_to_yaml
    from motiontree.interop.btcpp_import import builtin_registry
    from motiontree.tree import Registry, load_tree_text

    xml = (
        '<root BTCPP_format="4"><BehaviorTree ID="M"><Sequence><Script code="k:=1"/>'
        '<Precondition if="k==2" else="SUCCESS"><AlwaysFailure/></Precondition>'
        "</Sequence></BehaviorTree></root>"
    )
    first = load_btcpp_text(xml, Registry())
    text = tree_to_yaml(first)
    assert "if: k==2" in text and "else: SUCCESS" in text
    again = load_tree_text(text, builtin_registry(Registry()))
    assert [first.tick(0.0).name, first.tick(0.05).name] == ["SUCCESS", "SUCCESS"]
    assert [again.tick(0.0).name, again.tick(0.05).name] == ["SUCCESS", "SUCCESS"]
    assert 'if="k==2"' in export_btcpp(again) and 'else="SUCCESS"' in export_btcpp(again)

"""Hostile BT.CPP XML (issue 14): bounded cost and clear refusals.

SubTrees that fan out are refused before any node is built (the expansion is counted on
the element tree); files beyond the size cap are refused unread; defusedxml's refusals
say what was refused and at which line, in words; NaN / inf / 5000-digit numbers in ports
and in ``json:`` values are refused naming the attribute (and the key inside it).
"""

from __future__ import annotations

import time
import tracemalloc
from pathlib import Path

import pytest

from motiontree.interop import InteropError, load_btcpp, load_btcpp_text
from motiontree.tree import ParamSpec, Primitive, Registry, Status, TickContext
from tests.analysis.prims import registry

ROOT = '<root BTCPP_format="4" main_tree_to_execute="Main">\n{}\n</root>\n'


def fan_out(refs: int, levels: int) -> str:
    trees = [
        f'<BehaviorTree ID="T{i}"><Sequence>'
        + f'<SubTree ID="T{i + 1}"/>' * refs
        + "</Sequence></BehaviorTree>"
        for i in range(levels)
    ]
    trees.append(f'<BehaviorTree ID="T{levels}"><Wait duration_s="1"/></BehaviorTree>')
    return '<root BTCPP_format="4" main_tree_to_execute="T0">\n' + "\n".join(trees) + "\n</root>"


def test_subtrees_fanning_out_are_refused_fast_in_bounded_memory() -> None:
    text = fan_out(10, 9)  # 10^9 leaves once expanded; the file is 2.4 KB
    assert len(text) < 2500
    tracemalloc.start()
    t0 = time.perf_counter()
    with pytest.raises(InteropError) as info:
        load_btcpp_text(text, registry(), file="fan.xml")
    elapsed = time.perf_counter() - t0
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert elapsed < 2.0 and peak < 50e6
    e = info.value
    assert e.file == "fan.xml" and e.line >= 1 and e.field == "ID"
    assert "expand to more than 200000 nodes" in e.reason


def test_the_expansion_budget_is_exact_and_can_be_raised() -> None:
    text = fan_out(10, 2)  # 1 + 10 * (1 + 10) = 111 nodes
    with pytest.raises(InteropError, match="more than 100 nodes"):
        load_btcpp_text(text, registry(), max_nodes=100)
    tree = load_btcpp_text(text, registry(), max_nodes=111)
    assert len(tree.paths()) == 111


def test_a_file_beyond_the_size_cap_is_refused_unread(tmp_path: Path) -> None:
    p = tmp_path / "big.xml"
    p.write_text(ROOT.format('<BehaviorTree ID="Main"><Wait/></BehaviorTree>'))
    with pytest.raises(InteropError, match=r"more than 50 \(max_bytes\)") as info:
        load_btcpp(p, registry(), max_bytes=50)
    assert info.value.file == str(p)
    load_btcpp(p, registry())  # under the default cap


@pytest.mark.parametrize(
    ("dtd", "line", "words"),
    [
        ('<!ENTITY xxe SYSTEM "file:///etc/passwd">', 2, "external entity declaration 'xxe'"),
        ('<!ENTITY lol "lol">', 2, "entity declaration 'lol'"),
        ('<!ENTITY % p SYSTEM "file:///etc/hostname"> %p;', 2, "external entity declaration"),
    ],
)
def test_forbidden_constructs_are_refused_in_words_at_their_line(
    dtd: str, line: int, words: str
) -> None:
    text = f'<?xml version="1.0"?>\n<!DOCTYPE root [{dtd}]>\n' + ROOT.format(
        '<BehaviorTree ID="Main"><Wait/></BehaviorTree>'
    )
    with pytest.raises(InteropError) as info:
        load_btcpp_text(text, registry(), file="x.xml")
    assert info.value.line == line and words in info.value.reason
    assert "Forbidden(" not in str(info.value)  # no raw repr of defusedxml's exception


@pytest.mark.parametrize(
    ("port", "words"),
    [
        ('duration_s="nan"', "non-finite number 'nan'"),
        ('duration_s="-inf"', "non-finite number '-inf'"),
        ('duration_s="1e999"', "non-finite number '1e999'"),
        (f'duration_s="{"9" * 5000}"', "(5000 characters)"),
        ('duration_s="json:NaN"', "non-finite number nan"),
        ('duration_s="json:1e999"', "non-finite number inf"),
        ('duration_s="ten"', "'ten' is not a number"),
    ],
)
def test_a_port_that_is_no_finite_number_names_the_attribute(port: str, words: str) -> None:
    text = ROOT.format(f'<BehaviorTree ID="Main">\n<Wait {port}/></BehaviorTree>')
    with pytest.raises(InteropError) as info:
        load_btcpp_text(text, registry(), file="x.xml")
    e = info.value
    assert (e.line, e.node_path, e.field) == (3, "Wait", "duration_s")
    assert words in e.reason and len(e.reason) < 160


def test_a_nan_declaration_default_names_the_key_inside_the_json() -> None:
    decl = '\'json:{"force_threshold_n": {"type": "float", "default": NaN}}\''
    text = ROOT.format(f'<BehaviorTree ID="Main" _mt_params={decl}>\n<Wait/></BehaviorTree>')
    with pytest.raises(InteropError) as info:
        load_btcpp_text(text, registry(), file="x.xml")
    e = info.value
    assert (e.line, e.field) == (2, "_mt_params.force_threshold_n.default")
    assert "non-finite number nan" in e.reason


def test_a_param_spec_that_allows_non_finite_numbers_gets_them() -> None:
    class Limit(Primitive):
        params = (ParamSpec("bound", "float", default=1.0, finite=False),)

        def on_tick(self, ctx: TickContext) -> Status:
            return Status.SUCCESS

    lib = Registry()
    lib.register(Limit)
    tree = load_btcpp_text(
        ROOT.format('<BehaviorTree ID="Main"><Limit bound="inf"/></BehaviorTree>'), lib
    )
    assert tree.root.consts["bound"] == float("inf")

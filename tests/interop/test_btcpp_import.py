"""Import BT.CPP v4 XML: mapping, ports, typed errors, round trips."""

from __future__ import annotations

import itertools
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from motiontree.interop import InteropError, export_btcpp, load_btcpp, load_btcpp_text
from motiontree.interop.equivalence import signature, tree_params_signature
from motiontree.tree import (
    ForceSuccess,
    Inverter,
    Node,
    ParallelFf,
    ParallelFfStar,
    ParallelFs,
    ParamSpec,
    Procedure,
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
from motiontree.world.allen import AllenRelation
from motiontree.world.conditions import AllenCondition, DistanceCompare, Not, PropertyCompare
from tests.analysis.prims import INSERT_YAML, Motion, Wait, registry

#: SequenceWithMemory, RetryUntilSuccessful / Repeat with counts > 1 warn on import that they
#: tick differently from BT.CPP (test_btcpp_nodes.py, test_btcpp_runtime.py); here only the
#: mapping's structure is checked
pytestmark = pytest.mark.filterwarnings("ignore::motiontree.interop.InteropWarning")

STANDARD = """<?xml version="1.0"?>
<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <Sequence name="seq">
      <Fallback>
        <Inverter><Motion name="a" fields='json:{"k_1": 1.0}'/></Inverter>
        <Action ID="Motion" name="b" fields='json:{"k_2": 2}' gain="{g}"/>
      </Fallback>
      <ReactiveSequence>
        <RetryUntilSuccessful num_attempts="3"><Wait duration_s="2.5"/></RetryUntilSuccessful>
        <Repeat num_cycles="2"><Wait duration_s="{=}"/></Repeat>
      </ReactiveSequence>
      <ReactiveFallback>
        <Timeout msec="250"><Wait/></Timeout>
        <ForceSuccess><Wait/></ForceSuccess>
      </ReactiveFallback>
      <SequenceWithMemory><Wait/></SequenceWithMemory>
      <Parallel success_count="1" failure_count="1"><Wait/><Wait/></Parallel>
      <Parallel success_count="-1" failure_count="1"><Wait/></Parallel>
      <SubTree ID="Other"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Other"><Wait name="inner"/></BehaviorTree>
  <TreeNodesModel><Action ID="Motion"/></TreeNodesModel>
</root>
"""


def test_standard_nodes_map_onto_ours() -> None:
    tree = load_btcpp_text(STANDARD, registry())
    kinds = {n.path: getattr(n, "processor", None) for n in tree.nodes()}
    proc = {p: type(v).__name__ for p, v in kinds.items() if v is not None}
    assert proc["seq"] == "SerialStar"
    assert proc["seq/Fallback"] == "SelectorStar"
    assert proc["seq/ReactiveSequence"] == "Sequence"
    assert proc["seq/ReactiveFallback"] == "Selector"
    # BT.CPP's own SequenceWithMemory (resumes at the failed child): btcpp_controls
    assert proc["seq/SequenceWithMemory"] == "SequenceWithMemory"
    assert proc["seq/Parallel"] == "ParallelFs"
    assert proc["seq/Parallel[1]"] == "ParallelFfStar"
    assert proc["seq/Fallback/Inverter"] == "Inverter"
    retry = tree.node("seq/ReactiveSequence/RetryUntilSuccessful").processor  # type: ignore[attr-defined]
    assert type(retry).__name__ == "RetryUntilSuccessful"  # BT.CPP's own, btcpp_decorators
    assert retry.args() == {"num_attempts": "3"}
    timeout = tree.node("seq/ReactiveFallback/Timeout").processor  # type: ignore[attr-defined]
    assert timeout.timeout_s == 0.25
    b = tree.node("seq/Fallback/b")
    assert b.consts["fields"] == {"k_2": 2} and b.blackboard_key("gain") == "g"
    assert tree.node("seq/ReactiveSequence/RetryUntilSuccessful/Wait").consts == {"duration_s": 2.5}
    assert tree.node("seq/ReactiveSequence/Repeat/Wait").consts == {}
    assert tree.node("seq/inner").name == "inner"  # SubTree inlined


def bad(xml: str, body: bool = True) -> InteropError:
    text = (
        f'<root BTCPP_format="4"><BehaviorTree ID="M">\n{xml}\n</BehaviorTree></root>'
        if body
        else xml
    )
    with pytest.raises(InteropError) as e:
        load_btcpp_text(text, registry(), file="t.xml")
    return e.value


def test_typed_errors_name_element_line_and_port() -> None:
    e = bad('<Mooove name="x"/>')
    assert (e.file, e.line, e.element, e.field) == ("t.xml", 2, "Mooove", "ID")
    assert "unknown node ID" in e.reason and "Motion" in e.reason
    e = bad("<ManualSelector><Wait/></ManualSelector>")
    assert "interactive" in e.reason and e.element == "ManualSelector"
    e = bad('<Wait duration_s="2" speed="3"/>')
    assert e.field == "speed" and "unknown port" in e.reason and e.node_path == "Wait"
    e = bad('<Wait duration_s="soon"/>')
    assert e.field == "duration_s" and e.line == 2
    e = bad("<Motion/>")
    assert "missing required port 'fields'" in e.reason
    e = bad('<Motion fields="k_1"/>')
    assert "json" in e.reason
    e = bad('<Parallel success_count="two" failure_count="2"><Wait/><Wait/><Wait/></Parallel>')
    assert "must be an integer" in e.reason and e.field == "success_count"
    e = bad('<Wait _skipIf="x &gt;"/>')
    assert "script" in e.reason and e.field == "_skipIf" and e.line == 2
    e = bad("<Inverter><Wait/><Wait/></Inverter>")
    assert "exactly one child" in e.reason
    e = bad('<SubTree ID="Nope" x="{y}"/>')
    assert "unknown SubTree ID 'Nope'" in e.reason
    e = bad('<SubTree ID="M"/>')
    assert "recursive" in e.reason
    e = bad('<Wait _mt_pre=\'json:[{"property": [nobody, F, ">", 1]}]\'/>')
    assert e.field == "_mt_pre"
    e = bad('<Wait _mt_pre=\'json:[{"property": ["nobody", "F", ">", 1]}]\'/>')
    assert "unknown param" in e.reason
    e = bad('<Timeout msec="{t}"><Wait/></Timeout>')
    assert e.field == "msec"


def test_document_level_errors() -> None:
    assert (
        "BTCPP_format"
        in bad(
            '<root BTCPP_format="3"><BehaviorTree ID="M"><Wait/></BehaviorTree></root>', body=False
        ).reason
    )
    assert "syntax" in bad("<root BTCPP_format='4'><BehaviorTree", body=False).reason
    assert bad("<notroot/>", body=False).reason.endswith("must be <root>")
    assert "no <BehaviorTree>" in bad('<root BTCPP_format="4"/>', body=False).reason
    e = bad(
        '<root BTCPP_format="4" main_tree_to_execute="X"><BehaviorTree ID="M"><Wait/>'
        "</BehaviorTree></root>",
        body=False,
    )
    assert e.field == "main_tree_to_execute"


def test_entities_are_refused() -> None:
    bomb = (
        '<?xml version="1.0"?><!DOCTYPE r [<!ENTITY a "aaaa"><!ENTITY b "&a;&a;&a;">]>'
        '<root BTCPP_format="4"><BehaviorTree ID="M"><Wait name="&b;"/></BehaviorTree>'
        "</root>"
    )
    assert "forbidden" in bad(bomb, body=False).reason


def test_missing_file_is_typed(tmp_path: Path) -> None:
    with pytest.raises(InteropError, match="cannot read"):
        load_btcpp(tmp_path / "nope.xml", registry())


def round_trip(tree: Tree) -> Tree:
    return load_btcpp_text(export_btcpp(tree, registry=registry()), registry())


def test_round_trip_of_the_insert_shaped_tree() -> None:
    tree = load_tree_text(INSERT_YAML, registry())
    back = round_trip(tree)
    assert signature(back) == signature(tree)
    assert tree_params_signature(back) == tree_params_signature(tree)


def test_round_trip_of_the_piston_insert_tree() -> None:
    path = Path(__file__).parents[2] / "src/motiontree/tasks/piston/insert.yaml"
    if not path.exists():
        pytest.skip("piston library not present")
    from motiontree.skills import standard_registry
    from motiontree.tree import load_tree

    reg = standard_registry()
    tree = load_tree(path, reg)
    back = load_btcpp_text(export_btcpp(tree, registry=reg), reg)
    assert signature(back) == signature(tree)
    from motiontree.analysis import check_tree

    # the same combinations come out of the imported tree
    assert [c.label() for c in check_tree(back).combinations] == [
        c.label() for c in check_tree(tree).combinations
    ]


# ------------------------------------------------------------------ random round trips
conditions = st.one_of(
    st.builds(
        PropertyCompare,
        st.just("src"),
        st.just("force"),
        st.sampled_from(["<", ">=", "=="]),
        st.sampled_from([0.5, 10, -3.25]),
    ),
    st.builds(
        DistanceCompare,
        st.just("a"),
        st.just("b"),
        st.just("z"),
        st.just("<"),
        st.just(0.04),
        absolute=st.booleans(),
    ),
    st.builds(
        AllenCondition,
        st.just("a"),
        st.sampled_from(list(AllenRelation)),
        st.sampled_from(["x", "y"]),
        st.just("b"),
    ),
)
conds = st.lists(st.one_of(conditions, st.builds(Not, conditions)), max_size=2)
field_values = st.dictionaries(
    st.sampled_from(["k_1", "c_F3", "x_off"]), st.floats(-100, 100, allow_nan=False), max_size=2
)


@st.composite
def trees(draw: Any, depth: int = 0) -> Node:
    counter = draw(st.shared(st.builds(itertools.count), key="n"))
    name = f"n{next(counter)}"
    if depth >= 3 or draw(st.integers(0, 3)) == 0:
        if draw(st.booleans()):
            f = draw(field_values)
            f = {k: ([v, 0.0, v] if k == "x_off" else v) for k, v in f.items()}
            return Motion(
                name,
                params={"fields": f},
                pre=draw(conds),
                hold=draw(conds),
                remap=draw(st.sampled_from([{}, {"gain": "c2"}])),
            )
        params = draw(st.sampled_from([{}, {"duration_s": 0.1}, {"duration_s": 3}]))
        return Wait(name, params=params, post=draw(conds))
    kind = draw(st.sampled_from(["proc", "proc", "deco", "procedure"]))
    if kind == "deco":
        deco = draw(
            st.sampled_from(
                [
                    Inverter,
                    ForceSuccess,
                    lambda: Retry(2),
                    lambda: Repeat(3),
                    lambda: Timeout(0.125),
                ]
            )
        )()
        return Skill(name, deco, children=[draw(trees(depth + 1))])
    if kind == "procedure":
        return Procedure(name, [draw(trees(3)) for _ in range(draw(st.integers(1, 2)))])
    proc = draw(
        st.sampled_from(
            [Sequence, SerialStar, Selector, SelectorStar, ParallelFf, ParallelFs, ParallelFfStar]
        )
    )()
    specs = draw(
        st.sampled_from(
            [
                (),
                (ParamSpec("gain", "float", default=1.0),),
                (ParamSpec("target", "object", default="b"),),
            ]
        )
    )
    values = {"gain": 2.5} if specs and specs[0].name == "gain" and draw(st.booleans()) else {}
    return Skill(
        name,
        proc,
        children=[draw(trees(depth + 1)) for _ in range(draw(st.integers(1, 3)))],
        specs=specs,
        params=values,
        pre=draw(conds),
        skill_type=draw(st.sampled_from([None, "Move"])),
    )


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(trees())
def test_random_trees_survive_export_and_import(root: Node) -> None:
    tree = Tree(
        root,
        params={
            "src": ParamSpec("src", "object", default="src"),
            "a": ParamSpec("a", "object", default="a"),
            "b": ParamSpec("b", "object", default="b"),
            "gain": ParamSpec("gain", "float"),
        },
    )
    back = round_trip(tree)
    assert signature(back) == signature(tree)
    assert tree_params_signature(back) == tree_params_signature(tree)


# ------------------------------------------------------------------ fuzzing
EXPORTED = export_btcpp(load_tree_text(INSERT_YAML, registry()), registry=registry())


@settings(max_examples=200, deadline=None)
@given(
    st.lists(
        st.tuples(
            st.integers(0, len(EXPORTED) - 1),
            st.sampled_from(
                ["", "<", ">", '"', "{", "}", "x", "json:", "/", "&amp;", " a='1'", "\n"]
            ),
        ),
        min_size=1,
        max_size=4,
    )
)
def test_fuzzed_documents_raise_only_typed_errors(edits: list[tuple[int, str]]) -> None:
    """Like BT.CPP's XML fuzzing: a damaged export loads or fails with an InteropError."""
    text = EXPORTED
    for pos, ins in edits:
        text = text[:pos] + ins + text[pos + 1 :]
    try:
        tree = load_btcpp_text(text, registry())
    except InteropError as e:
        assert e.file == "<string>" and e.reason
    else:
        assert tree.root.name

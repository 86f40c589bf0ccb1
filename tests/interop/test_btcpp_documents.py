"""Documents as BT.CPP reads them (docs/interop.md "Documents"): several trees and
``main_tree_to_execute``, an ID-less single tree, ``<include>`` confined to a root folder,
``BTCPP_format`` missing (a warning) or 3 (refused with the reason), tinyxml2's lenient
attributes, the SubTree scopes, and the export writing the trees back as they were read."""

from __future__ import annotations

import warnings
from pathlib import Path

import pytest

from motiontree.interop import InteropError, InteropWarning, export_btcpp, load_btcpp
from motiontree.interop import load_btcpp_text as load
from motiontree.interop.btcpp_stubs import stub_registry
from motiontree.tree import Registry

TWO = """<root BTCPP_format="4"{main}>
  <BehaviorTree ID="A"><Script code="x := 1"/></BehaviorTree>
  <BehaviorTree ID="B"><Script code="x := 2"/></BehaviorTree>
</root>"""


def _x(tree: object) -> object:
    tree.tick(0.0)  # type: ignore[attr-defined]
    return tree.blackboard["x"]  # type: ignore[attr-defined]


def test_the_main_tree_is_chosen_as_btcpp_chooses_it() -> None:
    assert _x(load(TWO.format(main=' main_tree_to_execute="B"'), Registry())) == 2
    assert _x(load(TWO.format(main=""), Registry(), tree="A")) == 1
    with pytest.raises(InteropError, match="2 BehaviorTrees") as e:
        load(TWO.format(main=""), Registry())
    assert e.value.field == "main_tree_to_execute"
    with pytest.raises(InteropError, match="no BehaviorTree 'C'"):
        load(TWO.format(main=""), Registry(), tree="C")
    one = '<root BTCPP_format="4"><BehaviorTree><Script code="x := 3"/></BehaviorTree></root>'
    assert _x(load(one, Registry())) == 3  # a single tree needs no ID


def test_format_missing_warns_at_the_line_and_format_3_is_refused() -> None:
    with pytest.warns(InteropWarning, match="no BTCPP_format") as got:
        load(
            '<root>\n<BehaviorTree ID="M"><AlwaysSuccess/></BehaviorTree></root>',
            Registry(),
            file="f.xml",
        )
    assert (got[0].filename, got[0].lineno) == ("f.xml", 1)
    with pytest.raises(InteropError, match="convert_v3_to_v4") as e:
        load(
            '<root BTCPP_format="3"><BehaviorTree ID="M"><AlwaysSuccess/></BehaviorTree></root>',
            Registry(),
        )
    assert e.value.field == "BTCPP_format"


def test_bare_ampersands_and_less_than_in_attributes_are_read_as_tinyxml2_reads_them() -> None:
    text = (
        '<root BTCPP_format="4"><BehaviorTree ID="M"><Sequence>'
        '<Script code="a := 1; b := 2"/>'
        '<ScriptCondition code="a < b && b > a"/>'
        '<Script code="ok := 1" _skipIf="a >= b || b < 0"/>'
        "</Sequence></BehaviorTree></root>"
    )
    tree = load(text, Registry())
    assert tree.tick(0.0).name == "SUCCESS" and tree.blackboard["ok"] == 1


def _files(tmp_path: Path) -> Path:
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "inner.xml").write_text(
        '<root BTCPP_format="4"><BehaviorTree ID="Inner"><Script code="x := 7"/>'
        "</BehaviorTree></root>"
    )
    main = tmp_path / "main.xml"
    main.write_text(
        '<root BTCPP_format="4" main_tree_to_execute="M"><include path="sub/inner.xml"/>'
        '<BehaviorTree ID="M"><SubTree ID="Inner" _autoremap="true"/></BehaviorTree></root>'
    )
    return main


def test_includes_are_relative_to_the_including_file_and_stay_in_the_root(tmp_path: Path) -> None:
    main = _files(tmp_path)
    assert _x(load_btcpp(main, Registry())) == 7
    escape = tmp_path / "sub" / "escape.xml"
    escape.write_text(
        '<root BTCPP_format="4"><include path="../main.xml"/><BehaviorTree ID="E">'
        "<AlwaysSuccess/></BehaviorTree></root>"
    )
    with pytest.raises(InteropError, match="outside") as e:
        load_btcpp(escape, Registry())  # the root is the file's own folder by default
    assert e.value.field == "path" and e.value.file == str(escape)
    absolute = tmp_path / "abs.xml"
    absolute.write_text(
        f'<root BTCPP_format="4"><include path="{main}"/><BehaviorTree ID="E">'
        "<AlwaysSuccess/></BehaviorTree></root>"
    )
    with pytest.raises(InteropError, match="outside"):
        load_btcpp(absolute, Registry())
    assert load_btcpp(escape, Registry(), include_root=tmp_path, tree="E") is not None


def test_subtree_scopes_remap_and_literal_ports() -> None:
    text = """<root BTCPP_format="4" main_tree_to_execute="M">
      <BehaviorTree ID="M"><Sequence>
        <Script code="a := 1; secret := 9"/>
        <SubTree ID="S" p="{a}" lit="5"/>
      </Sequence></BehaviorTree>
      <BehaviorTree ID="S"><Script code="p := p + 1; r := lit; secret := 0"/></BehaviorTree>
    </root>"""
    tree = load(text, Registry())
    tree.tick(0.0)
    bb = tree.blackboard
    assert bb["a"] == 2 and bb["secret"] == 9  # p is the parent's a; secret is the SubTree's
    assert bb["Sequence/S/r"] == "5" and bb["Sequence/S/secret"] == 0  # keys by path


def test_the_export_writes_the_trees_back_and_refuses_a_tree_id_naming_a_node() -> None:
    text = """<root BTCPP_format="4" main_tree_to_execute="M">
      <BehaviorTree ID="M"><Sequence>
        <SubTree ID="S" p="{a}" _skipIf="a == 3"/>
        <AlwaysSuccess/>
      </Sequence></BehaviorTree>
      <BehaviorTree ID="S"><Sleep msec="{p}"/></BehaviorTree>
    </root>"""
    xml = export_btcpp(load(text, Registry()))
    assert 'main_tree_to_execute="M"' in xml and '<BehaviorTree ID="S">' in xml
    assert '<SubTree ID="S" p="{a}" _skipIf="a == 3"/>' in xml
    assert 'msec="{p}"' in xml
    assert "json:" not in xml
    again = load(xml, Registry())
    assert [n.path for n in again.nodes()] == [n.path for n in load(text, Registry()).nodes()]
    clash = '<root BTCPP_format="4"><BehaviorTree ID="Sleep"><AlwaysSuccess/></BehaviorTree></root>'
    with pytest.raises(InteropError, match="name of a registered node"):
        load(clash, Registry())


def test_stubs_come_from_the_model_and_the_ports_used() -> None:
    text = """<root BTCPP_format="4"><BehaviorTree ID="M"><Sequence>
        <Move goal="{g}" speed="2"/><Guard><Move/></Guard>
        <Pipeline><AlwaysSuccess/><AlwaysSuccess/></Pipeline>
      </Sequence></BehaviorTree>
      <TreeNodesModel><Action ID="Move"><input_port name="timeout"/></Action></TreeNodesModel>
    </root>"""
    reg = stub_registry(text)
    assert [s.name for s in reg.get("Move").params] == ["timeout", "goal", "speed"]
    assert reg.processor("Guard").is_decorator  # type: ignore[union-attr]
    assert not reg.processor("Pipeline").is_decorator  # type: ignore[union-attr]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        tree = load(text, reg)
    assert tree.tick(0.0).name == "SUCCESS"
    with pytest.raises(InteropError, match="unknown node ID 'Move'"):
        load(text, Registry())


def test_scripting_enums_are_the_applications() -> None:
    text = (
        '<root BTCPP_format="4"><BehaviorTree ID="M"><Sequence><Script code="c := BLUE"/>'
        '<ScriptCondition code="c == BLUE &amp;&amp; c != RED"/>'
        '<Switch2 variable="{c}" case_1="RED" case_2="BLUE"><AlwaysFailure/><AlwaysSuccess/>'
        "<AlwaysFailure/></Switch2></Sequence></BehaviorTree></root>"
    )
    tree = load(text, Registry(), enums={"RED": 1, "BLUE": 2})
    assert tree.tick(0.0).name == "SUCCESS" and tree.blackboard["c"] == 2.0
    with pytest.raises(ValueError, match="identifier"):
        load(text, Registry(), enums={"a b": 1})


def test_a_wrong_number_of_children_is_refused_when_imported_naming_the_node() -> None:
    """BT.CPP creates such a tree and throws at its first tick; refused here at once."""
    for tag in ("IfThenElse", "WhileDoElse"):
        text = f'<root BTCPP_format="4"><BehaviorTree>\n<{tag}><AlwaysSuccess/></{tag}>'
        with pytest.raises(InteropError, match="either 2 or 3 children") as e:
            load(text + "</BehaviorTree></root>", Registry(), file="f.xml")
        assert (e.value.file, e.value.line, e.value.field) == ("f.xml", 2, "children")

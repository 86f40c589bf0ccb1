"""`motiontree btcpp export|import`."""

from __future__ import annotations

from pathlib import Path

import pytest

from motiontree.cli import main
from tests.analysis.prims import INSERT_YAML

LIB = ["--library", "tests.analysis.prims:registry"]


def test_export_then_import(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    src = tmp_path / "insert.yaml"
    src.write_text(INSERT_YAML)
    xml = tmp_path / "insert.xml"
    assert main(["btcpp", "export", str(src), "-o", str(xml), *LIB]) == 0
    assert xml.read_text().startswith('<?xml version="1.0"')
    capsys.readouterr()
    assert main(["btcpp", "import", str(xml), *LIB]) == 0
    outline = capsys.readouterr().out.splitlines()
    assert outline[0] == "Insert  [ParallelFf]"
    assert "      Push  [primitive]" in outline
    again = tmp_path / "again.xml"
    assert main(["btcpp", "import", str(xml), "-o", str(again), *LIB]) == 0
    assert again.read_text() == xml.read_text()  # the export is already normal form
    assert main(["check", str(xml), *LIB]) == 0  # check reads the XML directly


def test_export_to_stdout_and_errors(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    src = tmp_path / "insert.yaml"
    src.write_text(INSERT_YAML)
    assert main(["btcpp", "export", str(src), *LIB]) == 0
    assert '<BehaviorTree ID="Insert"' in capsys.readouterr().out
    bad = tmp_path / "bad.xml"
    bad.write_text('<root BTCPP_format="4"><BehaviorTree ID="M">\n<Nope/></BehaviorTree></root>')
    assert main(["btcpp", "import", str(bad), *LIB]) == 2
    err = capsys.readouterr().err
    assert "bad.xml:2:" in err and "<Nope>" in err
    assert main(["btcpp", "import", str(src), *LIB]) == 2  # not an .xml file


def test_import_converts_to_yaml(tmp_path: Path) -> None:
    src = tmp_path / "insert.yaml"
    src.write_text(INSERT_YAML)
    xml = tmp_path / "insert.xml"
    assert main(["btcpp", "export", str(src), "-o", str(xml), *LIB]) == 0
    out = tmp_path / "converted.yaml"
    assert main(["btcpp", "import", str(xml), "-o", str(out), *LIB]) == 0
    assert main(["check", str(out), *LIB]) == 0
    assert main(["btcpp", "import", str(xml), "-o", str(tmp_path / "x.txt"), *LIB]) == 2


def test_an_unwritable_output_is_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    src = tmp_path / "insert.yaml"
    src.write_text(INSERT_YAML)
    xml = tmp_path / "insert.xml"
    assert main(["btcpp", "export", str(src), "-o", str(xml), *LIB]) == 0
    capsys.readouterr()
    missing = tmp_path / "missing"
    assert main(["btcpp", "export", str(src), "-o", str(missing / "x.xml"), *LIB]) == 2
    assert "x.xml" in capsys.readouterr().err
    assert main(["btcpp", "import", str(xml), "-o", str(missing / "x.yaml"), *LIB]) == 2
    assert "x.yaml" in capsys.readouterr().err


TWO_TREES = """<root BTCPP_format="4">
  <BehaviorTree ID="MainTree"><Sequence><Approach speed="{v}"/><SubTree ID="Sub"/></Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Sub"><Retreat/></BehaviorTree>
  <TreeNodesModel><Action ID="Retreat"><input_port name="distance"/></Action></TreeNodesModel>
</root>
"""


def test_stubs_list_the_missing_nodes_and_import_with_them(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    xml = tmp_path / "two.xml"
    xml.write_text(TWO_TREES)
    assert main(["btcpp", "stubs", str(xml), "--tree", "MainTree"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[:2] == ["leaf      Approach  ports: speed", "leaf      Retreat  ports: distance"]
    assert out[2].endswith("imports with 2 stubs (3 nodes)")
    # without --tree: two trees, no main_tree_to_execute, as BT.CPP refuses it
    assert main(["btcpp", "import", "--stubs", str(xml)]) == 2
    assert "--tree ID" in capsys.readouterr().err
    assert main(["btcpp", "import", "--stubs", "--tree", "Sub", str(xml)]) == 0
    assert capsys.readouterr().out.splitlines() == ["Retreat  [primitive]"]
    model = tmp_path / "model.xml"
    model.write_text(
        '<root BTCPP_format="4"><TreeNodesModel><Decorator ID="Guard">'
        '<input_port name="level"/></Decorator></TreeNodesModel></root>'
    )
    assert main(["btcpp", "stubs", str(model)]) == 0
    assert capsys.readouterr().out.splitlines() == ["decorator Guard  ports: level"]

"""`motiontree check`: table, --json last line, exit statuses 0 / 1 / 2."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from motiontree.cli import main
from tests.analysis.prims import INSERT_YAML

LIB = ["--library", "tests.analysis.prims:registry"]


def write(tmp_path: Path, text: str, name: str = "insert.yaml") -> str:
    p = tmp_path / name
    p.write_text(text)
    return str(p)


def test_safe_tree_prints_the_table_and_exits_0(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["check", write(tmp_path, INSERT_YAML), *LIB]) == 0
    out = capsys.readouterr().out
    assert "Push+Shake" in out and "0 unsafe" in out


def test_json_last_line_is_one_object_with_combinations_and_unsafe(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    text = INSERT_YAML.replace("{k_3: 0.0, c_F3: -80.0}", "{k_3: 20000.0, c_F3: -80.0}")
    assert main(["check", write(tmp_path, text), "--json", *LIB]) == 1
    last = capsys.readouterr().out.strip().splitlines()[-1]
    obj = json.loads(last)
    assert obj["unsafe"] == sum(c["verdict"] == "unsafe" for c in obj["combinations"]) > 0
    push = next(c for c in obj["combinations"] if c["names"] == ["Push"])
    (issue,) = [i for i in push["issues"] if i["severity"] == "error"]
    assert (issue["code"], issue["axis"], issue["skills"]) == (
        "underdamped",
        3,
        ["Insert/Config/Branch1/Push"],
    )


def test_invalid_file_exits_2_with_the_loader_errors(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    text = INSERT_YAML.replace("children: [Done, Push, Align]", "children: [Done, Pussh, Align]")
    assert main(["check", write(tmp_path, text), *LIB]) == 2
    err = capsys.readouterr().err
    assert "Pussh" in err and "insert.yaml:" in err
    assert main(["check", str(tmp_path / "missing.yaml"), *LIB]) == 2
    assert main(["check", write(tmp_path, INSERT_YAML), "--library", "nope.nope"]) == 2
    assert main(["check", write(tmp_path, INSERT_YAML), "--mass-kg", "-1", *LIB]) == 2


def test_malformed_motion_fields_exit_2_naming_node_and_field(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    text = INSERT_YAML.replace("{k_3: 0.0, c_F3: -80.0}", "{k_3: 0.0, c_F9: -80.0}")
    assert main(["check", write(tmp_path, text), "--json", *LIB]) == 2
    captured = capsys.readouterr()
    assert json.loads(captured.out.strip().splitlines()[-1])["error"]
    assert "Insert/Config/Branch1/Push" in captured.err and "c_F9" in captured.err


PISTON = Path(__file__).parents[2] / "src/motiontree/tasks/piston/insert.yaml"


@pytest.mark.skipif(not PISTON.exists(), reason="piston library not present")
def test_piston_tree_with_the_default_library(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", str(PISTON), "--json"]) == 0
    obj = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    names = {"+".join(c["names"]) for c in obj["combinations"]}
    assert {"Push", "Push+Shake", "Align+Lift"} <= names
    labels = {c["label"] for c in obj["combinations"]}
    assert "Align+CheckCollision/Lift" in labels


def test_a_task_is_checked_as_a_run_loads_it(capsys: pytest.CaptureFixture[str]) -> None:
    """``check piston`` checks the task's tree (its default variant C: Branches 1-3) and
    ``--variant A`` only Branch 1; the piston's platform and world come with it."""
    assert main(["check", "piston", "--json"]) == 0
    full = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert main(["check", "piston", "--variant", "A", "--json"]) == 0
    only_1 = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    names = {n for c in full["combinations"] for n in c["names"]}
    assert {"Push", "Shake", "Lift"} <= names
    assert {n for c in only_1["combinations"] for n in c["names"]} == {"Align", "Push", "Done"}


def test_the_polish_task_has_no_transition_tick_with_two_forces(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """The polish tree puts each ParallelFs's deciding child first, so no tick superposes
    the approach's force on the press's (the channel keeps what a node contributed before
    it was halted in the same tick; docs/semantics.md)."""
    assert main(["check", "polish", "--json"]) == 0
    obj = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    sets = [set(c["names"]) for c in obj["combinations"]]
    assert {"Normal", "Pattern"} in sets
    assert not any("Descend" in s and "Normal" in s for s in sets)


def test_world_option_takes_a_task(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    insert = Path(__file__).resolve().parents[2] / "src/motiontree/tasks/piston/insert.yaml"
    assert main(["check", str(insert), "--world", "piston"]) == 0
    bad = tmp_path / "insert.yaml"
    bad.write_text(
        insert.read_text().replace(
            "default: target, class: Cylinder", "default: bore, class: Cylinder"
        )
    )
    assert main(["check", str(bad), "--world", "piston"]) == 2
    err = capsys.readouterr().err
    assert "bore" in err
    assert main(["check", str(insert), "--world", "mars"]) == 2
    assert "expected 'none', a task" in capsys.readouterr().err


# ------------------------------------------------------------------ issue 14: where it is
PISTON = Path(__file__).resolve().parents[2] / "src/motiontree/tasks/piston/insert.yaml"


def _line(text: str, needle: str) -> int:
    return text[: text.index(needle)].count("\n") + 1


def test_an_unsafe_verdict_names_the_file_line_and_field_of_the_value(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # v_max = 1e308 leaves no over-damped stiffness at all: the verdict blames v_max (not
    # "k_3 = 0 N/m is under-damped: must be < 0 N/m" on the base and Align)
    text = PISTON.read_text().replace(
        "params: {fields: {k_3: 0.0}}\n  Push", "params: {fields: {k_3: 0.0, v_max: 1e308}}\n  Push"
    )
    path = write(tmp_path, text)
    assert main(["check", path, "--json"]) == 1
    obj = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    align = next(c for c in obj["combinations"] if c["names"] == ["Align"])
    [issue] = align["issues"]
    assert (issue["code"], issue["field"], issue["skills"]) == (
        "limit_out_of_range",
        "v_max",
        ["Insert/Config/Branch1/Align"],
    )
    assert issue["where"] == [f"{path}:{_line(text, 'v_max: 1e308')} params.fields.v_max"]


def test_a_base_value_is_located_at_the_tree_param_it_is_the_default_of(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    text = PISTON.read_text().replace("k_1: 900.0, k_2: 900.0}", "k_1: 1.0e+6, k_2: 900.0}")
    path = write(tmp_path, text)
    assert main(["check", path]) == 1
    out = capsys.readouterr().out
    line = _line(text, "k_1: 1.0e+6")
    assert f"set by <base> at {path}:{line} params.base.default.k_1: k_1 = 1e+06 N/m" in out


def test_a_zero_base_v_max_is_invalid_at_its_declaration(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    text = PISTON.read_text().replace("default: {v_max: 0.5,", "default: {v_max: 0,")
    path = write(tmp_path, text)
    assert main(["check", path]) == 2
    err = capsys.readouterr().err
    line = _line(text, "default: {v_max: 0,")
    assert f"{path}:{line}: node <tree>: field params.base.default.v_max: must be > 0" in err


def _two_trees(tmp_path: Path) -> str:
    """A BT.CPP file of two BehaviorTrees and no main_tree_to_execute: Insert (safe) and
    Unsafe (Push with k_3 = 20000 N/m beside its -80 N: under-damped)."""
    import re

    from motiontree.interop import export_btcpp
    from motiontree.tree import load_tree_text
    from tests.analysis.prims import registry

    xml = export_btcpp(load_tree_text(INSERT_YAML, registry()), registry=registry())
    (block,) = re.findall(r"  <BehaviorTree .*?</BehaviorTree>\n", xml, flags=re.S)
    unsafe = block.replace('ID="Insert"', 'ID="Unsafe"').replace(
        '"k_3":0.0,"c_F3":-80.0', '"k_3":20000.0,"c_F3":-80.0'
    )
    xml = xml.replace(block, block + unsafe).replace(' main_tree_to_execute="Insert"', "")
    return write(tmp_path, xml, "two.xml")


def test_tree_option_picks_the_behaviortree_of_a_btcpp_file(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = _two_trees(tmp_path)
    assert main(["check", path, "--tree", "Insert", *LIB]) == 0
    assert "0 unsafe" in capsys.readouterr().out
    assert main(["check", path, "--tree", "Unsafe", *LIB]) == 1
    capsys.readouterr()
    # several trees and no main_tree_to_execute: refused, as BT.CPP refuses it
    assert main(["check", path, *LIB]) == 2
    assert "main_tree_to_execute" in capsys.readouterr().err
    assert main(["check", path, "--tree", "Nope", *LIB]) == 2
    assert "Nope" in capsys.readouterr().err
    assert main(["check", write(tmp_path, INSERT_YAML), "--tree", "Insert", *LIB]) == 2
    assert "BT.CPP XML" in capsys.readouterr().err
    out = tmp_path / "unsafe.dot"
    assert main(["render", path, "--tree", "Unsafe", "-o", str(out), *LIB]) == 0
    assert "Push" in out.read_text()

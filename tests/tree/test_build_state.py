"""The builder's shared state: error records, key checks and the location helpers."""

from __future__ import annotations

from motiontree.tree import Registry
from motiontree.tree.build_state import TOP_KEYS, as_loc, key_line, plain
from motiontree.tree.builder import Builder
from motiontree.tree.yaml_marks import LocDict, LocList, load_yaml
from motiontree.world import conditions


def test_err_records_file_line_path_and_field() -> None:
    b = Builder("f.yaml", Registry(), None, conditions)
    b.err("bad", line=3, path="a/b", field="params.x")
    [e] = b.errors
    assert (e.reason, e.file, e.line, e.node_path, e.field) == (
        "bad",
        "f.yaml",
        3,
        "a/b",
        "params.x",
    )


def test_check_keys_reports_each_unknown_key_at_its_line() -> None:
    doc = load_yaml("a: 1\nzap: 2\nzip: 3\n")
    b = Builder("f.yaml", Registry(), None, conditions)
    b._check_keys(doc, frozenset({"a"}), "p")
    assert [(e.field, e.line, e.node_path) for e in b.errors] == [("zap", 2, "p"), ("zip", 3, "p")]
    assert all("expected one of ['a']" in e.reason for e in b.errors)


def test_location_helpers() -> None:
    doc = load_yaml("x: 1\ny:\n  - {k: 2}\n")
    assert isinstance(doc, LocDict) and isinstance(doc["y"], LocList)
    assert key_line(doc, "y") == 2
    assert key_line({"y": 1}, "y") == 0  # a plain mapping has no marks
    loc = as_loc({"skill": "S"}, 7)
    assert isinstance(loc, LocDict) and loc.line == 7 and loc.key_lines == {}
    p = plain(doc)
    assert p == {"x": 1, "y": [{"k": 2}]}
    assert type(p) is dict and type(p["y"]) is list and type(p["y"][0]) is dict
    assert {"params", "skills", "tree"} == TOP_KEYS

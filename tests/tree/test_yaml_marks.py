"""Safe YAML loading with line numbers."""

from __future__ import annotations

import pytest
import yaml

from motiontree.tree.yaml_marks import DuplicateKeyError, LocDict, LocList, line_of, load_yaml


def test_lines_of_mappings_keys_and_items() -> None:
    doc = load_yaml("a: 1\nb:\n  - x\n  - {y: 2}\n")
    assert isinstance(doc, LocDict) and doc == {"a": 1, "b": ["x", {"y": 2}]}
    assert (doc.line, doc.line_of("b"), doc.line_of("zz")) == (1, 2, 1)
    assert isinstance(doc["b"], LocList) and doc["b"].item_lines == [3, 4]
    assert doc["b"].line_of(1) == 4 and doc["b"].line_of(9) == 3 and line_of(doc["b"][1]) == 4
    assert line_of(5, default=7) == 7


def test_duplicate_keys_and_unsafe_tags_are_rejected() -> None:
    with pytest.raises(DuplicateKeyError) as e:
        load_yaml("a: 1\na: 2\n")
    assert e.value.line == 2
    with pytest.raises(yaml.YAMLError):
        load_yaml("!!python/object/apply:os.system [echo hi]")


# --------------------------------------------------------------------------- YAML 1.2 core
@pytest.mark.parametrize(
    ("text", "value"),
    [
        ("1e6", 1e6),
        ("1E-3", 1e-3),
        ("-2.5e+2", -250.0),
        (".5", 0.5),
        ("1.", 1.0),
        ("010", 10),  # a leading zero is no octal marker in YAML 1.2
        ("0o17", 15),
        ("0x1F", 31),
        ("true", True),
        ("FALSE", False),
        ("~", None),
        ("null", None),
    ],
)
def test_scalars_resolve_by_the_yaml_1_2_core_schema(text: str, value: object) -> None:
    got = load_yaml(f"v: {text}\n")["v"]
    assert got == value and type(got) is type(value)


@pytest.mark.parametrize(
    "word", ["No", "no", "On", "off", "Yes", "y", "n", "1_000", "1:30", "2001-12-14", "0b101"]
)
def test_yaml_1_1_forms_are_strings(word: str) -> None:
    # YAML 1.1 (PyYAML's default) reads these as bools, ints or dates
    assert load_yaml(f"v: {word}\n")["v"] == word


def test_a_skill_named_no_is_a_skill_not_false() -> None:
    from motiontree.tree import load_tree_text
    from tests.tree.example_tree import example_registry

    text = "skills:\n  No: {primitive: Contribute, params: {motion: a}}\ntree: No\n"
    tree = load_tree_text(text, example_registry(), file="no.yaml")
    assert tree.root.name == "No"


@pytest.mark.parametrize("number", [".nan", "-.inf", "1.0e+400", "9" * 5000])
def test_bad_numbers_kept_carry_text_line_and_path(number: str) -> None:
    from motiontree.tree.yaml_marks import BadNumber, bad_numbers

    doc = load_yaml(f"a: 1\nb: {{c: [0, {number}]}}\n", bad_numbers="keep")
    found = list(bad_numbers(doc))
    assert [p for p, _ in found] == ["b.c[1]"]
    bad = found[0][1]
    assert isinstance(bad, BadNumber) and bad.line == 2 and bad.text == number
    assert len(repr(bad)) < 60  # a 5000-digit number is shortened in messages
    assert not isinstance(bad, int | float)

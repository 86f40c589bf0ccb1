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

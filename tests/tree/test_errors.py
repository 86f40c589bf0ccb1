"""Error types carry file, line, node path, field and reason."""

import pytest

from motiontree.tree import TreeDefinitionError, TreeValidationError


def test_definition_error_fields_and_one_line_str() -> None:
    e = TreeDefinitionError("bad", file="f.yaml", line=3, node_path="A/B", field="params.x")
    assert str(e) == "f.yaml:3: node A/B: field params.x: bad"
    assert (e.file, e.line, e.node_path, e.field, e.reason) == (
        "f.yaml",
        3,
        "A/B",
        "params.x",
        "bad",
    )


def test_validation_error_lists_all() -> None:
    a = TreeDefinitionError("one", line=1)
    b = TreeDefinitionError("two", line=2)
    e = TreeValidationError([a, b])
    assert e.errors == [a, b] and e.line == 1 and "2 error(s)" in str(e) and "two" in str(e)
    with pytest.raises(ValueError):
        TreeValidationError([])

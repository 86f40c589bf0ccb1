"""AnalysisError names file, node and field on one line."""

from motiontree.analysis.errors import AnalysisError


def test_one_line_with_file_node_field() -> None:
    e = AnalysisError("bad value", file="t.yaml", node_path="Insert/Push", field="fields.k_3")
    assert str(e) == "t.yaml: node Insert/Push: field fields.k_3: bad value"
    assert str(AnalysisError("x")) == "<python>: node <root>: field -: x"

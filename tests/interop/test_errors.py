"""InteropError is a TreeDefinitionError naming element, line and port."""

from motiontree.interop.errors import InteropError, InteropWarning
from motiontree.tree import TreeDefinitionError


def test_one_line_with_element() -> None:
    e = InteropError(
        "unknown port 'x'", file="t.xml", line=4, element="Wait", node_path="M/Wait", field="x"
    )
    assert isinstance(e, TreeDefinitionError)
    assert str(e) == "t.xml:4: node M/Wait: field x: <Wait> unknown port 'x'"
    assert e.element == "Wait"


def test_the_warning_is_a_user_warning() -> None:
    assert issubclass(InteropWarning, UserWarning)

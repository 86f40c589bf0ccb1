"""The defusedxml-based element tree keeps line numbers."""

import pytest

from motiontree.interop.errors import InteropError
from motiontree.interop.xml import parse_xml


def test_lines_and_attributes() -> None:
    root = parse_xml('<root a="1">\n  <x b="2"/>\n  <y>\n    <z/>\n  </y>\n</root>', "f")
    assert (root.tag, root.attrs, root.line) == ("root", {"a": "1"}, 1)
    x, y = root.children
    assert (x.line, x.attrs, y.line, y.children[0].line) == (2, {"b": "2"}, 3, 4)


def test_syntax_error_has_its_line() -> None:
    with pytest.raises(InteropError) as e:
        parse_xml("<root>\n<a>\n</root>", "f.xml")
    assert e.value.line == 3 and e.value.file == "f.xml"

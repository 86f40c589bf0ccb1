"""A tiny element tree with line numbers, parsed with defusedxml (no entities, no DTDs)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any
from xml.sax import SAXParseException
from xml.sax.handler import ContentHandler

import defusedxml.sax
from defusedxml import DefusedXmlException

from motiontree.interop.errors import InteropError

#: Deeper element nesting is refused while parsing: the importer recurses once per level,
#: and no real behavior tree comes near this.
MAX_DEPTH = 200


@dataclass
class Elem:
    """One XML element: tag, attributes in document order, children, 1-based line."""

    tag: str
    attrs: dict[str, str]
    line: int
    children: list[Elem] = field(default_factory=list)


class _Handler(ContentHandler):
    def __init__(self, file: str) -> None:
        super().__init__()
        self.file = file
        self.stack: list[Elem] = []
        self.root: Elem | None = None
        self._locator: Any = None

    def setDocumentLocator(self, locator: Any) -> None:  # noqa: N802 - SAX API
        self._locator = locator

    def startElement(self, name: str, attrs: Any) -> None:  # noqa: N802 - SAX API
        line = self._locator.getLineNumber() if self._locator is not None else 0
        if len(self.stack) >= MAX_DEPTH:
            raise InteropError(
                f"elements nested deeper than {MAX_DEPTH} levels",
                file=self.file,
                line=line,
                element=name,
            )
        el = Elem(name, {k: attrs.getValue(k) for k in attrs.getNames()}, line)
        if self.stack:
            self.stack[-1].children.append(el)
        else:
            self.root = el
        self.stack.append(el)

    def endElement(self, name: str) -> None:  # noqa: N802 - SAX API
        self.stack.pop()


def parse_xml(text: str, file: str) -> Elem:
    """Parse ``text``; syntax errors and forbidden constructs become :class:`InteropError`."""
    handler = _Handler(file)
    try:
        defusedxml.sax.parseString(text.encode("utf-8"), handler)
    except SAXParseException as e:
        raise InteropError(
            f"XML syntax: {e.getMessage()}", file=file, line=int(e.getLineNumber() or 0)
        ) from None
    except LookupError as e:  # a damaged encoding="..." declaration (found by fuzzing)
        raise InteropError(f"XML declaration: {e}", file=file) from None
    except DefusedXmlException as e:
        raise InteropError(f"forbidden XML construct: {e}", file=file) from None
    if handler.root is None:
        raise InteropError("empty XML document", file=file)
    return handler.root

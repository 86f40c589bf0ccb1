"""A tiny element tree with line numbers, parsed with defusedxml (no entities, no DTDs)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any
from xml.sax import SAXParseException
from xml.sax.handler import ContentHandler

import defusedxml.sax
from defusedxml import (
    DefusedXmlException,
    DTDForbidden,
    EntitiesForbidden,
    ExternalReferenceForbidden,
)

from motiontree.interop.errors import InteropError

#: Deeper element nesting is refused while parsing: the importer recurses once per level,
#: and no real behavior tree comes near this.
MAX_DEPTH = 200
MAX_XML_FILE_BYTES = 16 * 1024 * 1024
"""XML files (and texts) above this size are refused before parsing: a 100,000-node tree is
~5 MB, and expat holds a whole attribute value in memory (a 100 MB attribute took > 30 s);
``load_btcpp(..., max_bytes=...)`` overrides it."""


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
        line = handler._locator.getLineNumber() if handler._locator is not None else 0
        raise InteropError(_forbidden(e), file=file, line=int(line or 0)) from None
    if handler.root is None:
        raise InteropError("empty XML document", file=file)
    return handler.root


def _forbidden(e: DefusedXmlException) -> str:
    """What defusedxml refused, in words (its own ``str()`` is a repr)."""
    why = "BT.CPP files need none, and they are how XML files read other files or expand"
    why += " without bound"
    if isinstance(e, EntitiesForbidden):
        target = f" referring to {e.sysid}" if e.sysid else ""
        kind = "external entity" if e.sysid or e.pubid else "entity"
        return f"forbidden XML construct: {kind} declaration {e.name!r}{target} ({why})"
    if isinstance(e, ExternalReferenceForbidden):
        return f"forbidden XML construct: external reference to {e.sysid} ({why})"
    if isinstance(e, DTDForbidden):
        return f"forbidden XML construct: DOCTYPE {e.name!r} ({why})"
    return f"forbidden XML construct: {type(e).__name__}"

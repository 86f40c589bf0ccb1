"""Turtle text to triples: the linear-time scanner first, rdflib for the rest; syntax errors.

:func:`read_triples` gives the :class:`~motiontree.world.turtle_scan.Triples` of a text:
:func:`~motiontree.world.turtle_scan.scan` reads plain Turtle in one pass; anything else goes
to rdflib whole. A parse failure becomes a :class:`TurtleFormatError` with the line, what
was expected there and what was found, in Turtle's words rather than rdflib's ("string
index out of range" for a truncated file); :func:`locate` finds the line of a node or of one
of its predicates when a reader later refuses a value, and :func:`show` writes a term as
Turtle for a message. rdflib is used only here, in the scanner (rare datatypes) and in
:mod:`motiontree.world.turtle`, at load/save time.
"""

from __future__ import annotations

import re

from rdflib import BNode, Graph, Literal, URIRef

from motiontree.world.errors import TurtleFormatError
from motiontree.world.turtle_scan import (
    EXPECTED,
    IRI_TOKEN,
    KNOWN_PREFIXES,
    OBJECT,
    SUBJECT,
    XSD_BOOLEAN,
    XSD_DECIMAL,
    XSD_DOUBLE,
    XSD_INTEGER,
    XSD_STRING,
    Blank,
    Lit,
    Subject,
    Term,
    Triples,
    lit_from_rdflib,
    quiet_rdflib,
    scan,
)


# -- the entry point --------------------------------------------------------------------
def read_triples(text: str, file: str) -> Triples:
    """The triples of Turtle ``text``; :class:`TurtleFormatError` naming ``file`` and the
    line if it is not valid Turtle."""
    with quiet_rdflib():
        triples, _ = scan(text)
        if triples is not None:
            return triples
        graph = _rdflib_parse(text, file)
    _check_terms(graph, text, file)
    triples = triples_from_graph(graph)
    triples.prefixes = _declared_prefixes(text)
    return triples


def _check_terms(graph: Graph, text: str, file: str) -> None:
    """Refuse what rdflib lets through but Turtle forbids: N3's literal subjects and
    predicates, and IRIs with whitespace or ``<>"{}|^`\\`` (rdflib only warns)."""

    def line_of(needle: str) -> int:
        where = text.find(needle)
        return text.count("\n", 0, where) + 1 if where >= 0 else 0

    for triple in graph:
        for role, term in zip(("subject", "predicate", "object"), triple, strict=True):
            if isinstance(term, Literal):
                if role != "object":
                    raise TurtleFormatError(
                        f'not valid Turtle: a literal ("{term}") cannot be a {role}',
                        file=file,
                        line=next((n for n in map(line_of, _spellings(term)) if n), 0),
                    )
            elif isinstance(term, URIRef) and (bad := _BAD_IRI_CHAR.search(term)) is not None:
                # it came from an <...> in the text: find it up to the bad character
                raise TurtleFormatError(
                    f"not valid Turtle: an IRI cannot contain {bad.group()!r} (after "
                    f"<{term[: bad.start()]})",
                    file=file,
                    line=line_of("<" + term[: bad.start() + 1])
                    or line_of(_local_tail(term, bad.start() + 1)),
                )


def _spellings(term: Literal) -> list[str]:
    """How a literal rdflib read may be written in the text: quoted, bare, and a number
    without its leading zero (``0..15`` reads as the subject ``0.15`` after ``0.``)."""
    bare = str(term)
    out = [f'"{bare}"', bare]
    if re.fullmatch(r"[+-]?0\.\d+", bare):
        out.append(bare[bare.index(".") :])
    return out


def _local_tail(iri: str, end: int) -> str:
    """The part of ``iri[:end]`` after its last ``#`` or ``/``: what a prefixed name wrote."""
    return iri[max(iri.rfind("#", 0, end), iri.rfind("/", 0, end)) + 1 : end]


_BAD_IRI_CHAR = re.compile(r'[\x00-\x20<>"{}|^`\\]')


def triples_from_graph(graph: Graph) -> Triples:
    """The :class:`Triples` of an rdflib graph."""
    triples = Triples()
    for s, p, o in graph:
        if isinstance(s, Literal) or isinstance(p, Literal):
            continue  # rdflib's N3 heritage; read_triples refuses them
        subj: Subject = Blank(str(s)) if isinstance(s, BNode) else str(s)
        obj: Term
        if isinstance(o, Literal):
            obj = lit_from_rdflib(o)
        else:
            obj = Blank(str(o)) if isinstance(o, BNode) else str(o)
        triples.add(subj, str(p), obj)
    return triples


def _rdflib_parse(text: str, file: str) -> Graph:
    g = Graph()
    try:
        g.parse(data=text, format="turtle")
    except RecursionError:
        raise _too_deep(text, file) from None
    except Exception as exc:  # rdflib raises many unrelated types for syntax errors
        raise syntax_error(exc, text, file) from None
    return g


_DECLARED = re.compile(r"@prefix[ \t]+([A-Za-z][A-Za-z0-9_-]*)?:[ \t]*<([^<>\s]*)>")


def _declared_prefixes(text: str) -> dict[str, str]:
    return {m.group(1) or "": m.group(2) for m in _DECLARED.finditer(text)}


# -- messages ---------------------------------------------------------------------------
# rdflib's reason for a failure, in Turtle's words; _STATE_OR: the scanner's state at the
# failure, when it read the text up to there, says better what the statement needed
_STATE_OR = "\0"
_WHY = [
    (
        re.compile(r"expected '\.' or '\}' or '\]' at end of statement"),
        _STATE_OR + "'.' at the end of the statement",
    ),
    (
        re.compile(r"EOF found when expected verb in property list"),
        "the file ends where a predicate was expected",
    ),
    (
        re.compile(r"EOF found after object"),
        "the file ends after an object: expected '.' to end the statement, ';' or ','",
    ),
    (
        re.compile(r'Prefix "([^"]*):" not bound'),
        "prefix '{0}:' is not declared (add '@prefix {0}: <...> .' before its first use)",
    ),
    (re.compile(r"unterminated URI reference"), "an <IRI> is not closed by '>'"),
    (
        re.compile(r"bad escape"),
        "unknown escape in a string (Turtle has \\t \\n \\r \\b "
        "\\f \\\" \\' \\\\ \\uXXXX \\UXXXXXXXX)",
    ),
    (
        re.compile(r"Keyword '([^']*)' was ancient N3"),
        "'{0}' is not a Turtle term: expected a prefixed name (prefix:name), an <IRI> or a literal",
    ),
    (re.compile(r"expected directive or statement"), _STATE_OR + EXPECTED[SUBJECT]),
    (
        re.compile(r"newline found in string literal"),
        'a "..." string cannot span lines (use """...""")',
    ),
    (re.compile(r"unterminated string literal"), "a string is not closed"),
    (re.compile(r"objectList expected"), _STATE_OR + EXPECTED[OBJECT]),
    (re.compile(r"Bad language code syntax"), "expected a language tag after '@' (\"text\"@en)"),
    (re.compile(r"expected qname after @prefix"), "expected 'name:' after @prefix"),
]


def syntax_error(exc: Exception, text: str, file: str) -> TurtleFormatError:
    """The :class:`TurtleFormatError` for an rdflib parse failure: the line, what was
    expected there and what was found."""
    _, end = scan(text)
    last_line = text.count("\n", 0, len(text.rstrip())) + 1
    if end.plain and end.state != SUBJECT:
        # plain Turtle cut short: the scanner knows exactly what the statement still needs
        return TurtleFormatError(
            f"not valid Turtle: the file ends inside a statement, expected {EXPECTED[end.state]}",
            file=file,
            line=last_line,
        )
    why = getattr(exc, "_why", None)
    at = getattr(exc, "_i", None)
    raw = getattr(exc, "_str", None)
    if isinstance(why, str) and isinstance(at, int) and isinstance(raw, bytes):
        if at < 0:  # rdflib does not know the offset, only the line the statement began on
            line = int(getattr(exc, "lines", -1)) + 1
            return TurtleFormatError(
                f"not valid Turtle: {_rewrite(why, None)}", file=file, line=max(line, 0)
            )
        src = raw.decode("utf-8", errors="replace")  # rdflib's own copy of the text
        line = src.count("\n", 0, at) + 1
        column = at - (src.rfind("\n", 0, at) + 1) + 1
        _, here = scan(src[:at])
        detail = _rewrite(why, here.state if here.plain else None)
        found = src[at : at + 30].split("\n")[0].strip()
        if "the file ends" not in detail:
            detail += f", found {found!r}" if found else ", found the end of the line"
        return TurtleFormatError(
            f"not valid Turtle at column {column}: {detail}", file=file, line=line
        )
    digits = re.search(r"[0-9]{4301,}", text)
    if isinstance(exc, ValueError) and digits is not None:
        return TurtleFormatError(
            f"not valid Turtle: an integer of {len(digits.group())} digits (at most 4300 are read)",
            file=file,
            line=text.count("\n", 0, digits.start()) + 1,
        )
    # rdflib met the end of the text inside a token (IndexError, AssertionError): look at
    # what is open where the scanner stopped
    line = text.count("\n", 0, end.pos) + 1
    rest = text[end.pos :]
    if rest[:3] in ('"""', "'''") and rest.find(rest[:3], 3) < 0:
        what = "a long string opened here is not closed"
    elif rest[:1] in "\"'" and _SHORT_STRING.match(rest) is None:
        what = "a string opened here is not closed on its line"
    elif rest[:1] == "<" and re.match(IRI_TOKEN, rest) is None:
        what = "an <IRI> opened here is not closed by '>'"
    elif rest[:2] == "^^":
        what = "expected a datatype (xsd:double, <IRI>) after '^^'"
    else:
        what = f"cannot read it from {end.token!r} on"
    return TurtleFormatError(f"not valid Turtle: {what}", file=file, line=line)


_SHORT_STRING = re.compile(r"""(?:"(?:[^"\\\n\r]|\\.)*"|'(?:[^'\\\n\r]|\\.)*')""")


def _rewrite(why: str, state: int | None) -> str:
    why = " ".join(why.split())
    for pattern, replacement in _WHY:
        m = pattern.search(why)
        if m is not None:
            if replacement.startswith(_STATE_OR):
                known = EXPECTED[state] if state is not None else replacement[1:]
                return f"expected {known}"
            # invisible characters (a BOM, U+00A0) shown as escapes
            shown = (g if g.isascii() else ascii(g)[1:-1] for g in m.groups())
            return replacement.format(*shown)
    return why


MAX_NESTING = 100
_NEST = re.compile(r'"(?:[^"\\]|\\.)*"|\'(?:[^\'\\]|\\.)*\'|<[^<>\s]*>|#[^\n]*|[\[\](){}]')


def _too_deep(text: str, file: str) -> TurtleFormatError:
    depth, deepest = 0, 0
    for m in _NEST.finditer(text):
        c = m.group()
        if c in "[({":
            depth += 1
            if depth > MAX_NESTING:
                deepest = m.start()
                break
        elif c in "])}":
            depth -= 1
    return TurtleFormatError(
        f"not valid Turtle: '[' or '(' nested more than {MAX_NESTING} deep",
        file=file,
        line=text.count("\n", 0, deepest) + 1 if deepest else 0,
    )


def show(term: Term | None, prefixes: dict[str, str] | None = None) -> str:
    """A term as Turtle for a message: ``mt:Piston-3``, ``"abc"^^xsd:integer``, ``3.5``."""
    if term is None:
        return "nothing"
    if isinstance(term, Blank):
        return "a blank node"
    if isinstance(term, Lit):
        lex = term.lexical if len(term.lexical) <= 60 else term.lexical[:57] + "..."
        if term.datatype in (XSD_INTEGER, XSD_DECIMAL, XSD_DOUBLE, XSD_BOOLEAN) and (
            re.fullmatch(r"[-+]?[0-9]+(\.[0-9]+)?([eE][-+]?[0-9]+)?|true|false", lex)
        ):
            return lex
        quoted = '"' + lex.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'
        if term.lang:
            return f"{quoted}@{term.lang}"
        if term.datatype and term.datatype != XSD_STRING:
            return f"{quoted}^^{show(term.datatype, prefixes)}"
        return quoted
    for pfx, ns in {**KNOWN_PREFIXES, **(prefixes or {})}.items():
        if term.startswith(ns) and re.fullmatch(r"[A-Za-z0-9_-]*", term[len(ns) :]):
            return f"{pfx}:{term[len(ns) :]}"
    return f"<{term}>"


def locate(text: str, node: Subject | None, predicate: str | None = None) -> int:
    """The line of ``node``'s first statement, or of its first ``predicate`` when given;
    0 when unknown. Reads the text again: for error messages only."""
    if node is None or isinstance(node, Blank):
        return 0
    lines: dict[tuple[Subject, str | None], int] = {}
    scan(text, lines)
    found = lines.get((node, predicate)) or lines.get((node, None))
    if found:
        return found
    # past where the scanner stopped (Turtle it leaves to rdflib): the first mention
    forms = [re.escape(f"<{node}>")]
    for pfx, ns in {**_declared_prefixes(text)}.items():
        if node.startswith(ns):
            forms.append(re.escape(f"{pfx}:{node[len(ns) :]}") + r"(?![A-Za-z0-9_:-])")
    m = re.search("|".join(forms), text)
    if m is None:  # e.g. a relative IRI rdflib resolved against the working directory
        tail = re.escape(_local_tail(node, len(node)))
        m = re.search(rf"(?<![A-Za-z0-9_-]){tail}(?![A-Za-z0-9_-])", text) if tail else None
    return 0 if m is None else text.count("\n", 0, m.start()) + 1

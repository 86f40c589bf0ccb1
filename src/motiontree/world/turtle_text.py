"""Turtle text to triples: a linear-time reader for plain Turtle, rdflib for the rest.

rdflib's Turtle parser costs ~35 µs per triple on the shared machine: 14 s for a
50,000-object scene (400,000 triples), three times the budget of issue 11 before a single
object is built. Scene and ontology files are almost always *plain* Turtle — ``@prefix``
lines and ``subject predicate object ;`` statements of IRIs, prefixed names, strings and
numbers, which is all :func:`motiontree.world.turtle.save_scene` writes — so
:func:`read_triples` first tries :func:`_scan`, one regular expression over the text and a
four-state loop, and hands the *whole* text to rdflib as soon as it meets anything else:
blank nodes, collections, long strings, ``@base``, relative IRIs, unusual escapes, a
literal given twice for one subject and predicate (rdflib's literal identity decides those),
and every syntax error. rdflib stays the authority on what Turtle means; the scanner only
accepts text it reads exactly as rdflib does (``tests/world/test_turtle_text.py`` checks
both agree).

Both produce :class:`Triples`. Syntax errors become :class:`TurtleFormatError` with the
line and what was expected; :func:`locate` finds the line of a node or of one of its
predicates when a later check refuses a value. rdflib is used only here and in
:mod:`motiontree.world.turtle`, at load/save time.
"""

from __future__ import annotations

import logging
import re
import warnings
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from decimal import Decimal
from typing import Any

from rdflib import RDF, XSD, BNode, Graph, Literal, URIRef

from motiontree.world.errors import TurtleFormatError


@dataclass(frozen=True, slots=True)
class Blank:
    """A blank node (an OWL restriction, a ``[ ... ]``): never a class or a scene object."""

    id: str


@dataclass(frozen=True, slots=True, eq=False)
class Lit:
    """A literal: its lexical form, datatype IRI or language tag, and Python value.

    ``value`` is what rdflib's ``toPython`` gives, with ``xsd:decimal`` as ``float`` and a
    literal rdflib cannot convert (unknown datatype, language tag) as its text.
    ``ill_typed`` marks a lexical form that is not valid for its XSD datatype
    (``"abc"^^xsd:integer``); its value is ``None``.
    """

    lexical: str
    datatype: str | None
    lang: str | None
    value: Any
    ill_typed: bool = False


Subject = str | Blank
Term = str | Blank | Lit  # an IRI is a plain str

MT_NS = "https://motiontree.dev/ns#"
MT_JSON = MT_NS + "json"
_XSD = str(XSD)
XSD_INTEGER, XSD_DECIMAL, XSD_DOUBLE = _XSD + "integer", _XSD + "decimal", _XSD + "double"
XSD_BOOLEAN, XSD_STRING = _XSD + "boolean", _XSD + "string"
RDF_TYPE = str(RDF.type)
# prefixes a message may use even if the file declares none
KNOWN_PREFIXES = {
    "mt": MT_NS,
    "owl": "http://www.w3.org/2002/07/owl#",
    "rdf": "http://www.w3.org/1999/02/22-rdf-syntax-ns#",
    "rdfs": "http://www.w3.org/2000/01/rdf-schema#",
    "xsd": _XSD,
}


class Triples:
    """The triples of one file, by subject then predicate; a set, like an RDF graph.

    ``prefixes`` are the ``@prefix`` declarations seen (for messages).
    """

    def __init__(self) -> None:
        self.by_subject: dict[Subject, dict[str, dict[Term, None]]] = {}
        self.prefixes: dict[str, str] = {}

    def add(self, s: Subject, p: str, o: Term) -> None:
        self.by_subject.setdefault(s, {}).setdefault(p, {})[o] = None

    def objects(self, s: Subject, p: str) -> list[Term]:
        return list(self.by_subject.get(s, {}).get(p, ()))

    def subjects_with(self, p: str, o: Term | None = None) -> list[Subject]:
        """Subjects having predicate ``p`` (with object ``o`` when given), sorted."""
        found = [s for s, po in self.by_subject.items() if p in po and (o is None or o in po[p])]
        return sorted(found, key=subject_key)

    def __len__(self) -> int:
        return sum(len(objs) for po in self.by_subject.values() for objs in po.values())


def subject_key(s: Subject) -> tuple[int, str]:
    return (1, s.id) if isinstance(s, Blank) else (0, s)


# -- the scanner ------------------------------------------------------------------------
_IRI = r"""<[^<>"{}|^`\\\x00-\x20]*>"""
_PNAME = r"(?:[A-Za-z][A-Za-z0-9_-]*)?:[A-Za-z0-9_-]*"
# what may follow a bare word: rdflib ends a prefixed name before whitespace , ; # or a
# final '.'; anything else ("mt:a.b", "1abc") is left to rdflib
_END = r"(?=[ \t\r\n;,\#]|\.(?:[ \t\r\n\#]|\Z)|\Z)"
_TOKEN = re.compile(
    rf"""
    (?:[ \t\r\n]|\#[^\n]*)*                      # whitespace and comments (not \s: rdflib
    (?:                                          # does not skip U+00A0 and friends)
      (?P<pname>{_PNAME}){_END}
    | (?P<punct>[;,.])
    | (?P<number>[-+]?[0-9]+(?:\.[0-9]+)?(?:[eE][-+]?[0-9]+)?){_END}
    | (?P<str>"(?:[^"\\\n\r]|\\.)*"(?!")         # short strings; a third quote starts a
            |'(?:[^'\\\n\r]|\\.)*'(?!'))         # long string, which rdflib reads
      (?:@(?P<lang>[a-zA-Z0-9]+(?:-[a-zA-Z0-9]+)*)
        |\^\^(?:(?P<dtiri>{_IRI})|(?P<dtp>{_PNAME}){_END}))?
    | (?P<iri>{_IRI})
    | (?P<a>a)(?=[ \t\r\n\#])
    | (?P<bool>true|false){_END}
    | (?P<prefix>@prefix[ \t]+(?P<pfx>(?:[A-Za-z][A-Za-z0-9_-]*)?):[ \t]*(?P<ns>{_IRI})[ \t]*\.)
    | (?P<eof>\Z)
    | (?P<other>[\s\S])                          # anything else: rdflib's turn
    )""",
    re.VERBOSE,
)
_ABSOLUTE = re.compile(r"[A-Za-z][A-Za-z0-9+.-]*:")
_ESCAPE = re.compile(r"\\(?:u([0-9A-Fa-f]{4})|U([0-9A-Fa-f]{8})|([tbnrf\"'\\]))|\\")
_SIMPLE_ESCAPES = {"t": "\t", "b": "\b", "n": "\n", "r": "\r", "f": "\f"}
# states of the statement loop
SUBJECT, PREDICATE, OBJECT, AFTER_OBJECT, AFTER_SEMICOLON = range(5)
EXPECTED = {
    SUBJECT: "a statement (subject predicate object .) or an @prefix directive",
    PREDICATE: "a predicate (a prefixed name, an <IRI> or 'a')",
    OBJECT: "an object (a prefixed name, an <IRI> or a literal)",
    AFTER_OBJECT: "'.' to end the statement, ';' or ','",
    AFTER_SEMICOLON: "a predicate or '.'",
}


class _NotPlainError(Exception):
    """The text uses Turtle the scanner leaves to rdflib."""


def _unescape(body: str) -> str:
    def one(m: re.Match[str]) -> str:
        hex_digits = m.group(1) or m.group(2)
        if hex_digits is not None:
            code = int(hex_digits, 16)
            if 0xD800 <= code <= 0xDFFF or code > 0x10FFFF:
                raise _NotPlainError
            return chr(code)
        if m.group(3) is None:
            raise _NotPlainError  # \a, \v, ... : rdflib's own rules
        c = m.group(3)
        return _SIMPLE_ESCAPES.get(c, c)

    return _ESCAPE.sub(one, body)


def _absolute(iri_token: str) -> str:
    iri = iri_token[1:-1]
    if not _ABSOLUTE.match(iri):
        raise _NotPlainError  # relative: rdflib resolves it against the base
    return iri


@dataclass
class ScanEnd:
    """Where :func:`_scan` stopped: the state, offset and token when it left the text."""

    state: int
    pos: int
    token: str
    plain: bool  # False: it met Turtle it leaves to rdflib (``token`` starts there)


def _scan(
    text: str, lines: dict[tuple[Subject, str | None], int] | None = None
) -> tuple[Triples | None, ScanEnd]:
    """Read plain Turtle in one pass; ``(None, end)`` where it is not plain.

    With ``lines``, record the line of each subject's first statement (key ``(s, None)``)
    and of each subject's first use of a predicate (``(s, p)``): the error path only.
    """
    triples = Triples()
    subjects = triples.by_subject
    prefixes = triples.prefixes
    state = SUBJECT
    po: dict[str, dict[Term, None]] = {}
    s: Subject = ""
    p = ""
    line, line_pos = 1, 0
    m: re.Match[str] | None = None
    try:
        for m in _TOKEN.finditer(text):
            kind = m.lastgroup or "other"
            if lines is not None:
                line += text.count("\n", line_pos, m.start(kind))
                line_pos = m.start(kind)
            if kind == "pname" or kind == "iri" or kind == "a":
                tok = m.group(kind)
                if kind == "pname":
                    pfx, _, local = tok.partition(":")
                    ns = prefixes.get(pfx)
                    if ns is None:
                        raise _NotPlainError  # rdflib: prefix not bound
                    term = ns + local
                elif kind == "iri":
                    term = _absolute(tok)
                elif state in (PREDICATE, AFTER_SEMICOLON):
                    term = RDF_TYPE
                else:
                    raise _NotPlainError
                if state == OBJECT:
                    objs = po.get(p)
                    if objs is None:
                        po[p] = {term: None}
                    else:
                        objs[term] = None
                    state = AFTER_OBJECT
                elif state in (PREDICATE, AFTER_SEMICOLON):
                    p = term
                    state = OBJECT
                    if lines is not None:
                        lines.setdefault((s, p), line)
                elif state == SUBJECT:
                    s = term
                    got = subjects.get(s)
                    po = subjects[s] = {} if got is None else got
                    state = PREDICATE
                    if lines is not None:
                        lines.setdefault((s, None), line)
                else:
                    raise _NotPlainError
            elif kind == "punct":
                c = m.group(kind)
                if state == AFTER_OBJECT:
                    state = OBJECT if c == "," else AFTER_SEMICOLON if c == ";" else SUBJECT
                elif state == AFTER_SEMICOLON and c != ",":
                    state = AFTER_SEMICOLON if c == ";" else SUBJECT
                else:
                    raise _NotPlainError
            elif kind in ("number", "str", "lang", "dtiri", "dtp", "bool"):
                if state != OBJECT:
                    raise _NotPlainError
                lit = _literal(m, kind, prefixes)
                objs = po.get(p)
                if objs is None:
                    po[p] = {lit: None}
                elif any(type(o) is Lit for o in objs):
                    raise _NotPlainError  # two literals: rdflib decides whether they are one
                else:
                    objs[lit] = None
                state = AFTER_OBJECT
            elif kind == "prefix" and state == SUBJECT:
                prefixes[m.group("pfx")] = _absolute(m.group("ns"))
            elif kind == "eof":
                if state != SUBJECT:
                    return None, ScanEnd(state, m.start(kind), "", True)
                return triples, ScanEnd(state, len(text), "", True)
            else:
                raise _NotPlainError
    except _NotPlainError:
        pass
    pos = len(text) if m is None else m.start(m.lastgroup or 0)
    return None, ScanEnd(state, pos, text[pos : pos + 40].split("\n")[0], False)


def _literal(m: re.Match[str], kind: str, prefixes: dict[str, str]) -> Lit:
    if kind == "number":
        lex = m.group(kind)
        try:
            if "e" in lex or "E" in lex:
                return Lit(lex, XSD_DOUBLE, None, float(lex))
            if "." in lex:
                return Lit(lex, XSD_DECIMAL, None, float(lex))
            return Lit(lex, XSD_INTEGER, None, int(lex))
        except ValueError:
            raise _NotPlainError from None  # more digits than int() takes: rdflib's error
    if kind == "bool":
        lex = m.group(kind)
        return Lit(lex, XSD_BOOLEAN, None, lex == "true")
    quoted = m.group("str")
    body = quoted[1:-1]
    text = _unescape(body) if "\\" in body else body
    if kind == "lang":
        return Lit(text, None, m.group("lang"), text)
    if kind == "str":
        return Lit(text, None, None, text)
    if kind == "dtiri":
        datatype = _absolute(m.group(kind))
    else:
        pfx, _, local = m.group(kind).partition(":")
        if pfx not in prefixes:
            raise _NotPlainError
        datatype = prefixes[pfx] + local
    if datatype in (XSD_STRING, MT_JSON):  # the common ones, kept as text by rdflib too
        return Lit(text, datatype, None, text)
    with _quiet_rdflib():  # rdflib's own conversion, exactly: xsd:date, ill-typed, ...
        return lit_from_rdflib(Literal(text, datatype=URIRef(datatype)), lexical=text)


def lit_from_rdflib(lit: Literal, lexical: str | None = None) -> Lit:
    """The :class:`Lit` of an rdflib literal (see :class:`Lit` for the value rules);
    ``lexical``: the text as written, if known (rdflib normalises "NaN" to "nan")."""
    datatype = None if lit.datatype is None else str(lit.datatype)
    lexical = str(lit) if lexical is None else lexical
    if lit.ill_typed:
        return Lit(lexical, datatype, lit.language, None, True)
    value = lit.toPython()
    if isinstance(value, Literal):
        value = str(value)
    elif isinstance(value, Decimal):
        value = float(value)
    return Lit(lexical, datatype, lit.language, value)


# -- the entry point --------------------------------------------------------------------
def read_triples(text: str, file: str) -> Triples:
    """The triples of Turtle ``text``; :class:`TurtleFormatError` naming ``file`` and the
    line if it is not valid Turtle."""
    with _quiet_rdflib():
        triples, _ = _scan(text)
        if triples is not None:
            return triples
        graph = _rdflib_parse(text, file)
    for s, p, _ in graph:
        if isinstance(s, Literal) or isinstance(p, Literal):
            # rdflib accepts N3's literal subjects and predicates; Turtle has neither
            bad = s if isinstance(s, Literal) else p
            where = text.find(f'"{bad}"')
            role = "subject" if bad is s else "predicate"
            raise TurtleFormatError(
                f'not valid Turtle: a literal ("{bad}") cannot be a {role}',
                file=file,
                line=text.count("\n", 0, where) + 1 if where >= 0 else 0,
            )
    triples = triples_from_graph(graph)
    triples.prefixes = _declared_prefixes(text)
    return triples


@contextmanager
def _quiet_rdflib() -> Iterator[None]:
    # rdflib logs a traceback and warns for every ill-typed literal ("abc"^^xsd:integer);
    # the readers report those themselves, so keep the user's terminal clean
    term_log = logging.getLogger("rdflib.term")
    level = term_log.level
    term_log.setLevel(logging.CRITICAL)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            yield
    finally:
        term_log.setLevel(level)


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
    _, end = _scan(text)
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
        _, here = _scan(src[:at])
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
    elif rest[:1] == "<" and re.match(_IRI, rest) is None:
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
    _scan(text, lines)
    found = lines.get((node, predicate)) or lines.get((node, None))
    if found:
        return found
    # past where the scanner stopped (Turtle it leaves to rdflib): the first mention
    forms = [re.escape(f"<{node}>")]
    for pfx, ns in {**_declared_prefixes(text)}.items():
        if node.startswith(ns):
            forms.append(re.escape(f"{pfx}:{node[len(ns) :]}") + r"(?![A-Za-z0-9_:-])")
    m = re.search("|".join(forms), text)
    return 0 if m is None else text.count("\n", 0, m.start()) + 1


def iter_literals(terms: list[Term]) -> Iterator[Lit]:
    """The literals among ``terms``."""
    return (t for t in terms if isinstance(t, Lit))

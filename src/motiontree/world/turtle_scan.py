"""The linear-time Turtle scanner: plain Turtle to :class:`Triples` in one pass.

rdflib's Turtle parser costs ~35 µs per triple on the shared machine: 17 s for a
50,000-object scene (400,000 triples), three times the budget of issue 11 before a single
object is built. Scene and ontology files are almost always *plain* Turtle — ``@prefix``
lines and ``subject predicate object ;`` statements of IRIs, prefixed names, short strings
and numbers, which is all :func:`motiontree.world.turtle.save_scene` writes — so
:func:`scan` reads that with one regular expression and a five-state loop, and gives up
(``None``) as soon as it meets anything else: blank nodes, collections, long strings,
``@base``, relative IRIs, unusual escapes, a literal given twice for one subject and
predicate (rdflib's literal identity decides those), and every syntax error.
:func:`motiontree.world.turtle_text.read_triples` then hands the *whole* text to rdflib,
which stays the authority on what Turtle means: the scanner only accepts text it reads
exactly as rdflib does (``tests/world/test_turtle_text.py`` checks both agree).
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

from rdflib import RDF, XSD, Literal, URIRef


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
IRI_TOKEN = r"""<[^<>"{}|^`\\\x00-\x20]*>"""  # noqa: S105 - a regex, not a password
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
        |\^\^(?:(?P<dtiri>{IRI_TOKEN})|(?P<dtp>{_PNAME}){_END}))?
    | (?P<iri>{IRI_TOKEN})
    | (?P<a>a)(?=[ \t\r\n\#])
    | (?P<bool>true|false){_END}
    | (?P<prefix>@prefix[ \t]+(?P<pfx>(?:[A-Za-z][A-Za-z0-9_-]*)?):
                 [ \t]*(?P<ns>{IRI_TOKEN})[ \t]*\.)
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


def scan(
    text: str, lines: dict[tuple[Subject, str | None], int] | None = None
) -> tuple[Triples | None, ScanEnd]:
    """Read plain Turtle in one pass; ``(None, end)`` where it is not plain.

    A measured hot path (``benchmarks/loaders.py``: 1.2 million tokens for 50,000 objects),
    hence one flat loop over the tokens with no helper call for the common ones.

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
    with quiet_rdflib():  # rdflib's own conversion, exactly: xsd:date, ill-typed, ...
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


@contextmanager
def quiet_rdflib() -> Iterator[None]:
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

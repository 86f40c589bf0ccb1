"""The linear-time Turtle scanner reads exactly what rdflib reads, or hands over to it.

``turtle_scan.scan`` accepts only plain Turtle; whenever it accepts a text, rdflib must
accept it too and produce the same triples (differential test over generated and mutated
texts). Errors from the rdflib side say the line and what was expected.
"""

from __future__ import annotations

import math
import warnings
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from rdflib import Graph

from motiontree.world.errors import TurtleFormatError
from motiontree.world.turtle import scene_from_turtle, scene_to_turtle
from motiontree.world.turtle_scan import Blank, Lit, Term, Triples, scan
from motiontree.world.turtle_text import read_triples, triples_from_graph
from tests.world.piston_scene import build_piston_world

PREFIXES = (
    "@prefix mt: <https://motiontree.dev/ns#> .\n"
    "@prefix rdfs: <http://www.w3.org/2000/01/rdf-schema#> .\n"
    "@prefix xsd: <http://www.w3.org/2001/XMLSchema#> .\n"
    "@prefix : <urn:empty:> .\n"
)


def keyed(t: Triples) -> set[tuple[Any, ...]]:
    def key(o: Term) -> Any:
        if isinstance(o, Lit):
            v = o.value
            value = "nan" if isinstance(v, float) and math.isnan(v) else (type(v).__name__, v)
            return ("lit", o.datatype, o.lang, value, o.ill_typed)
        return "_:blank" if isinstance(o, Blank) else o  # ids differ between parses

    return {
        (key(s), p, key(o)) for s, po in t.by_subject.items() for p, os in po.items() for o in os
    }


def rdflib_triples(text: str) -> Triples | None:
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # rdflib warns about "tru"^^xsd:boolean
            g = Graph().parse(data=text, format="turtle")
    except Exception:
        return None
    return triples_from_graph(g)


SUBJECTS = ["mt:a", "mt:Box-1", "<https://x.org/c>", ":e", "mt:_f"]
PREDICATES = ["mt:p", "a", "rdfs:label", "<urn:q>", "mt:PositionX"]
OBJECTS = [
    "mt:a",
    "<urn:o>",
    "0",
    "-7",
    "+007",
    "1.50",
    "-0.0",
    "2.5e-3",
    "1E5",
    "1e999",
    "9" * 30,
    "true",
    "false",
    '"plain"',
    "'single'",
    '"esc \\" \\\\ \\n \\t \\u00e9 \\U0001F600"',
    '"x"@en-US',
    '"3"^^xsd:integer',
    '"x3"^^xsd:integer',
    '"NaN"^^xsd:double',
    '"tru"^^xsd:boolean',
    '"2020-01-31"^^xsd:date',
    '"{\\"a\\": 1}"^^mt:json',
    '"s"^^xsd:string',
    '"u"^^<urn:custom>',
]
SPACES = [" ", "  ", "\n", "\t", " # comment\n", ""]


@st.composite
def plain_turtle(draw: st.DrawFn) -> str:
    out = [PREFIXES]
    for _ in range(draw(st.integers(1, 4))):
        out.append(draw(st.sampled_from(SUBJECTS)) + " ")
        for j in range(draw(st.integers(1, 3))):
            if j:
                out.append(draw(st.sampled_from(SPACES)) + ";" + draw(st.sampled_from(SPACES)))
            out.append(draw(st.sampled_from(PREDICATES)) + " ")
            for k in range(draw(st.integers(1, 2))):
                if k:
                    out.append("," + draw(st.sampled_from(SPACES)))
                out.append(draw(st.sampled_from(OBJECTS)))
        out.append(draw(st.sampled_from(SPACES)) + "." + draw(st.sampled_from(SPACES[:3])))
    return "".join(out)


@st.composite
def mutated(draw: st.DrawFn) -> str:
    text = draw(plain_turtle())
    for _ in range(draw(st.integers(1, 3))):
        at = draw(st.integers(len(PREFIXES), len(text)))
        if draw(st.booleans()):
            junk = draw(st.sampled_from(list(".;,:#<>\"'\\_[](){}@^ \n-+eE0a\u00a0")))
            text = text[:at] + junk + text[at:]
        else:
            text = text[:at] + text[at + 1 :]
    return text


def check_agreement(text: str) -> None:
    fast, _ = scan(text)
    if fast is None:
        return  # handed to rdflib: nothing to compare
    slow = rdflib_triples(text)
    assert slow is not None, "the scanner accepted a text rdflib refuses"
    assert keyed(fast) == keyed(slow)


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(plain_turtle())
def test_plain_turtle_reads_as_rdflib_reads_it(text: str) -> None:
    check_agreement(text)


@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mutated())
def test_damaged_turtle_is_never_read_differently(text: str) -> None:
    check_agreement(text)


def test_the_files_we_write_take_the_fast_path() -> None:
    # what save_scene writes is what must load fast (50,000 objects within 5 s)
    text = scene_to_turtle(build_piston_world())
    fast, _ = scan(text)
    assert fast is not None
    assert keyed(fast) == keyed(rdflib_triples(text) or Triples())


@pytest.mark.parametrize(
    "body",
    [
        "mt:a mt:p [ mt:q 1 ] .",  # blank node
        "mt:a mt:p ( 1 2 ) .",  # collection
        'mt:a mt:p """long""" .',  # long string
        "mt:a mt:p <relative> .",  # resolved against a base
        "mt:a mt:p 1, 01 .",  # two literals rdflib makes one
        "mt:x.mt:y mt:p mt:o .",  # rdflib's local name 'x.mt:y'
    ],
)
def test_other_turtle_goes_to_rdflib_and_reads_the_same(body: str) -> None:
    text = PREFIXES + body
    assert scan(text)[0] is None
    expected = rdflib_triples(text)
    assert expected is not None
    assert keyed(read_triples(text, "f.ttl")) == keyed(expected)


@pytest.mark.parametrize(
    ("body", "line", "expected"),
    [
        # cut inside a name: rdflib itself says "string index out of range"
        ("mt:a mt:p 1 ;\n  mt:Posit", 6, "ends inside a statement, expected an object"),
        ("mt:a mt:p 1 ;\n  rdf", 6, "expected a predicate or '.', found 'rdf'"),
        ("mt:a mt:p 1", 5, "expected '.' to end the statement"),
        ('mt:a mt:p "open', 5, "string opened here is not closed"),
        ("mt:a mt:p <urn:x .", 5, "not closed by '>'"),
        ("\n\nmt:a mt:p zz:b .", 7, "prefix 'zz:' is not declared"),
        ("mt:a mt:p " + "9" * 5000 + " .", 5, "integer of 5000 digits"),
        ("mt:a mt:p " + "[ mt:n " * 3000 + "1" + " ]" * 3000 + " .", 5, "nested more than"),
    ],
)
def test_syntax_errors_say_line_and_what_was_expected(body: str, line: int, expected: str) -> None:
    with pytest.raises(TurtleFormatError) as info:
        read_triples(PREFIXES + body, "bad.ttl")
    err = info.value
    assert (err.file, err.line) == ("bad.ttl", line), str(err)
    assert expected in err.reason
    assert str(err).startswith(f"bad.ttl:{line}: ")
    for internal in ("rdflib", "index out of range", "sys.set_int_max_str_digits", "b'"):
        assert internal not in str(err)


SCENE = scene_to_turtle(build_piston_world())
JUNK = [*".;,:#<>\"'\\_[](){}@^ \n-+eE0a\u00a0\ufeff\x00", '"""', "1e999", "^^xsd:double"]


@st.composite
def damaged_scene(draw: st.DrawFn) -> str:
    text = SCENE
    for _ in range(draw(st.integers(1, 3))):
        at = draw(st.integers(0, len(text)))
        op = draw(st.sampled_from(["insert", "delete", "cut"]))
        if op == "insert":
            text = text[:at] + draw(st.sampled_from(JUNK)) + text[at:]
        elif op == "delete":
            text = text[:at] + text[at + draw(st.integers(1, 5)) :]
        else:
            text = text[:at]
    return text


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(damaged_scene())
def test_a_damaged_scene_loads_or_is_refused_with_a_line(text: str) -> None:
    try:
        scene_from_turtle(text, file="d.ttl")
    except TurtleFormatError as err:
        message = str(err)
        assert err.file == "d.ttl"
        assert err.line >= 1 or err.reason == "declares no class", message
        for internal in ("rdflib", "Literal(", "index out of range", "sys.set_int", "Traceback"):
            assert internal not in message

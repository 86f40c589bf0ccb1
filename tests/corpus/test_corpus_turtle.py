"""The Turtle part of the corpus, read as a user reads the refusals (issue 14 item 4).

``test_corpus.py`` proves every file is refused with a typed error naming the file; here
each refusal must also point at a line and speak Turtle: no rdflib reprs
(``rdflib.term.Literal('abc', ...)``), no Python internals ("string index out of range",
"use sys.set_int_max_str_digits()"), no byte strings.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from motiontree.world.errors import TurtleFormatError
from motiontree.world.turtle import load_ontology, load_scene

HERE = Path(__file__).resolve().parent
FILES = sorted(p for d in ("scene", "ontology") for p in (HERE / d).iterdir() if p.is_file())
INTERNALS = (
    "rdflib",
    "Literal(",
    "URIRef",
    "index out of range",
    "sys.set_int_max_str_digits",
    "Quote expected",
    "Traceback",
    "ancient N3",
)
# refusals about the file as a whole: no line to point at
WHOLE_FILE = ("declares no class",)


@pytest.mark.parametrize("path", FILES, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_refusal_names_a_line_and_no_internals(path: Path) -> None:
    load = load_scene if path.parent.name == "scene" else load_ontology
    with pytest.raises(TurtleFormatError) as info:
        load(path)
    err = info.value
    message = str(err)
    for internal in INTERNALS:
        assert internal not in message, message
    assert re.search(r"(?<![A-Za-z0-9])b'", message) is None, message  # a bytes repr
    if err.reason not in WHOLE_FILE:
        assert err.line >= 1, message
        assert message.startswith(f"{path}:{err.line}: "), message
        assert err.line <= path.read_bytes().count(b"\n") + 1


def test_root_class_takes_no_parent() -> None:
    for name in ("ontology__root_subclass_of_gripper", "ontology__local_thing_subclass"):
        with pytest.raises(TurtleFormatError, match="root class cannot be a subclass") as info:
            load_ontology(HERE / "ontology" / f"{name}.ttl")
        assert info.value.field == "rdfs:subClassOf"


def test_truncated_file_says_what_was_expected_on_its_last_line() -> None:
    path = HERE / "scene" / "truncated__in_prefixed_name.ttl"  # "... mt:Positi" at EOF
    with pytest.raises(TurtleFormatError) as info:
        load_scene(path)
    assert info.value.line == path.read_text().count("\n") + 1
    assert "the file ends inside a statement, expected an object" in info.value.reason

"""Hypothesis fuzzing of every loader: 0 uncaught exceptions, only our typed errors.

CI runs a few hundred cases per target in seconds; the opt-in long run is
``MOTIONTREE_FUZZ_EXAMPLES=10000 .venv/bin/pytest tests/fuzz -q`` (10 000 per target,
five targets). A case passes when the loader either returns or raises its typed error;
anything else (a traceback the user would see) fails the test.
"""

from __future__ import annotations

import contextlib
import importlib.util
import math
import os
import random
from pathlib import Path
from typing import Any

import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from motiontree.motion import KNOWN_KEYS, MotionConfigError
from motiontree.safety.inputs import check_motion_fields
from motiontree.tree import TreeDefinitionError, build_tree, load_tree_text
from motiontree.world.errors import TurtleFormatError
from motiontree.world.turtle import ontology_from_turtle, scene_from_turtle
from tests.tree.example_tree import EXAMPLE_YAML, example_registry, example_world


def _corpus_module() -> Any:
    # the corpus generator holds the valid base scene the mutations start from
    path = Path(__file__).resolve().parents[1] / "corpus" / "make_corpus.py"
    spec = importlib.util.spec_from_file_location("make_corpus", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


VALID_SCENE: str = _corpus_module().VALID_SCENE

EXAMPLES = int(os.environ.get("MOTIONTREE_FUZZ_EXAMPLES", "200"))
FUZZ = settings(
    max_examples=EXAMPLES,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
    derandomize=EXAMPLES <= 1000,  # CI: the same cases every run; long runs explore
)
REGISTRY = example_registry()
YAML_TOKENS = [
    ": ",
    "- ",
    "[",
    "]",
    "{",
    "}",
    ",",
    "&a ",
    "*a",
    "!!python/object ",
    "? ",
    "|",
    ">",
    "'",
    '"',
    "#",
    "\t",
    "\n",
    "  ",
    "---\n",
    "...",
    "%YAML 1.1\n",
    ".nan",
    ".inf",
    "1e400",
    "9" * 50,
    "~",
    "<<: ",
    "\ufeff",
    "\x00",
    "\xff",
]
TTL_TOKENS = [
    " .",
    " ;",
    " ,",
    "<",
    ">",
    '"',
    "'''",
    "^^xsd:double",
    "^^mt:json",
    "@en",
    "mt:contain",
    "mt:objectId",
    "rdfs:subClassOf",
    "owl:Class",
    "(",
    ")",
    "[",
    "]",
    "NaN",
    "INF",
    "1e999",
    "\n",
    "_:b0",
    "true",
    "-",
]


def mutate(text: str, rng: random.Random, tokens: list[str], n: int) -> str:
    """Byte-level havoc: delete, duplicate, insert grammar tokens, truncate, swap chunks."""
    for _ in range(n):
        if not text:
            text = rng.choice(tokens)
        i = rng.randrange(len(text))
        j = min(len(text), i + rng.randrange(1, 40))
        op = rng.randrange(6)
        if op == 0:
            text = text[:i] + text[j:]
        elif op == 1:
            text = text[:i] + text[i:j] * rng.randrange(2, 5) + text[j:]
        elif op == 2:
            text = text[:i] + rng.choice(tokens) + text[i:]
        elif op == 3:
            text = text[:i]
        elif op == 4:
            k = rng.randrange(len(text))
            text = text[:i] + text[k : k + (j - i)] + text[j:]
        else:
            text = text[:i] + chr(rng.randrange(1, 0x2FF)) + text[i + 1 :]
    return text


def load_or_typed_error(fn: Any, *args: Any, typed: type[Exception], **kw: Any) -> None:
    with contextlib.suppress(typed):
        fn(*args, **kw)


@FUZZ
@given(st.integers(0, 2**32 - 1), st.integers(1, 12))
def test_mutated_tree_files_never_escape_the_typed_error(seed: int, n: int) -> None:
    text = mutate(EXAMPLE_YAML, random.Random(seed), YAML_TOKENS, n)
    load_or_typed_error(
        load_tree_text,
        text,
        REGISTRY,
        typed=TreeDefinitionError,
        world=example_world(),
        file="fuzz.yaml",
    )


NAMES = st.sampled_from(
    [
        "Align",
        "Push",
        "Done",
        "Contribute",
        "MotionCtrl",
        "Sequence",
        "Selector",
        "ParallelFf",
        "Retry",
        "Timeout",
        "Inverter",
        "skill",
        "processor",
        "decorator",
        "children",
        "child",
        "params",
        "remap",
        "pre",
        "hold",
        "name",
        "motion",
        "finish",
        "step_m",
        "attempts",
        "timeout_s",
        "type",
        "default",
        "allen",
        "distance",
        "gripper",
        "target",
        "x",
        "z",
        "<=",
        "$align_step_m",
        "tree",
        "skills",
        "",
    ]
)
KEYS_ANY = st.one_of(NAMES, NAMES, NAMES, st.integers(-5, 5), st.floats(-2, 2), st.booleans())
SCALARS = st.one_of(
    NAMES,
    st.integers(-(10**6), 10**6),
    st.booleans(),
    st.none(),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=8),
)
DOCS = st.recursive(
    SCALARS,
    lambda kids: st.one_of(st.lists(kids, max_size=4), st.dictionaries(KEYS_ANY, kids, max_size=4)),
    max_leaves=25,
)
TOP = st.fixed_dictionaries({}, optional={"params": DOCS, "skills": DOCS, "tree": DOCS})


@FUZZ
@given(TOP)
def test_random_documents_through_build_tree(doc: dict[str, Any]) -> None:
    load_or_typed_error(
        build_tree, doc, REGISTRY, typed=TreeDefinitionError, world=example_world(), file="fuzz.py"
    )


@FUZZ
@given(TOP)
def test_random_documents_dumped_as_yaml(doc: dict[str, Any]) -> None:
    text = yaml.safe_dump(doc, allow_unicode=True)
    load_or_typed_error(
        load_tree_text,
        text,
        REGISTRY,
        typed=TreeDefinitionError,
        world=example_world(),
        file="fuzz.yaml",
    )


@FUZZ
@given(st.integers(0, 2**32 - 1), st.integers(1, 10))
def test_mutated_scene_files_never_escape_the_typed_error(seed: int, n: int) -> None:
    text = mutate(VALID_SCENE, random.Random(seed), TTL_TOKENS, n)
    load_or_typed_error(scene_from_turtle, text, typed=TurtleFormatError, file="fuzz.ttl")
    load_or_typed_error(ontology_from_turtle, text, typed=TurtleFormatError, file="fuzz.ttl")


VALUES = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(-(10**400), 10**400),
    st.booleans(),
    st.none(),
    st.text(max_size=5),
    st.lists(st.floats(allow_nan=True, allow_infinity=True), max_size=5),
    st.dictionaries(st.text(max_size=3), st.floats(), max_size=2),
)
KEYS = st.one_of(st.sampled_from(sorted(KNOWN_KEYS)), st.text(max_size=6))


@FUZZ
@given(st.dictionaries(KEYS, VALUES, max_size=6))
def test_random_motion_mappings_are_checked_or_refused(fields: dict[str, Any]) -> None:
    try:
        c = check_motion_fields("Fuzz", fields, file="fuzz.yaml", node="Fuzz")
    except MotionConfigError as e:
        assert e.file == "fuzz.yaml" and e.node == "Fuzz" and isinstance(e.field, str)
        return
    for v in c.fields.values():  # what passes is finite
        items = v if isinstance(v, tuple) else (v,)
        assert all(math.isfinite(float(x)) for x in items)

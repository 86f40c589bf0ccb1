"""A processor is one class that carries everything about it: for every registered processor
(the built-ins and the test-only ones below) each facet exists and agrees with the others —
its symbol is what ``render`` draws, its BT.CPP element exports and imports back to the same
class with its children and arguments, its analysis rule (or the sound fallback) covers
every set of motion primitives its tick makes active, and its docs/semantics.md row is the
class's own."""

from __future__ import annotations

import re
import warnings
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import pytest
from defusedxml import ElementTree
from hypothesis import given, settings
from hypothesis import strategies as st

from motiontree.analysis.enumerate import Enumerator
from motiontree.interop import InteropWarning, export_btcpp, load_btcpp_text, tree_to_yaml
from motiontree.interop.equivalence import signature
from motiontree.record.render import tree_graph
from motiontree.tree import (
    BUILTIN_PROCESSORS,
    Node,
    ParamSpec,
    Registry,
    Status,
    TickContext,
    Tree,
    load_tree_text,
)
from motiontree.tree.processor import Processor, semantics_row
from tests.analysis.prims import RAN, SCRIPT, F, R, S, Scripted, registry

ROOT = Path(__file__).parents[1]


class RecoveryNode(Processor):
    """Nav2's RecoveryNode: ticks its first child; when that fails, its second (the
    recovery) and, once the recovery succeeded, the first again, at most ``retries`` times."""

    __slots__ = ("recovering", "retries", "used")
    name = "RecoveryNode"
    arguments = (ParamSpec("retries", "int", required=True, description="recoveries, >= 0"),)

    def __init__(self, retries: int) -> None:
        self.configure(retries=retries)
        self.reset()

    def configure(self, **arguments: Any) -> None:
        retries = arguments.get("retries")
        if not isinstance(retries, int) or isinstance(retries, bool) or retries < 0:
            raise ValueError(f"RecoveryNode retries must be an integer >= 0, got {retries!r}")
        self.retries = retries

    def reset(self) -> None:
        self.used, self.recovering = 0, False

    def args(self) -> dict[str, object]:
        return {"retries": self.retries}

    def check_children(self, n: int) -> None:
        if n != 2:
            raise ValueError(f"RecoveryNode needs two children (main, recovery), got {n}")

    def tick(self, children: Sequence[Node], ctx: TickContext) -> Status:
        main, recovery = children
        if not self.recovering:
            s = main.tick(ctx)
            if s is not F or self.used >= self.retries:
                return s
            self.used, self.recovering = self.used + 1, True
        s = recovery.tick(ctx)
        if s is not R:
            self.recovering = False
        return F if s is F else R  # recovered: the first child again on the next tick


#: processors only the tests register (a user's control nodes): adding one is adding it here
TEST_ONLY: tuple[type[Processor], ...] = (RecoveryNode,)


def _registry() -> Registry:
    reg = registry()
    reg.register(Scripted)
    for cls in TEST_ONLY:
        reg.register(cls)
    return reg


CLASSES = _registry().processors()


def _example(spec: ParamSpec) -> Any:
    return {"int": 2, "float": 1.5, "bool": True}.get(spec.type, "x")


def _children(cls: type[Processor]) -> int:
    """A number of children the processor accepts (2 where it can, to have siblings)."""
    for n in (2, 1, 3):
        try:
            cls(**{a.name: _example(a) for a in cls.arguments}).check_children(n)
            return n
        except ValueError:
            continue
    raise AssertionError(f"{cls.name} accepts no child count tried")


def _tree(cls: type[Processor]) -> Tree:
    """``cls`` over scripted motion leaves, loaded from a tree file (arguments included)."""
    form = "decorator" if cls.is_decorator else "processor"
    args = "".join(f", {a.name}: {_example(a)}" for a in cls.arguments)
    kids = ", ".join(
        f"{{skill: Scripted, name: L{i}, params: {{fields: {{k_1: {i + 1}.0}}}}}}"
        for i in range(_children(cls))
    )
    text = f"tree: {{{form}: {cls.name}, name: Root{args}, children: [{kids}]}}\n"
    return load_tree_text(text, _registry())


@pytest.mark.parametrize("cls", CLASSES, ids=lambda c: c.name)
def test_render_draws_the_symbol(cls: type[Processor]) -> None:
    assert cls.symbol, "a processor has a symbol"
    src = tree_graph(_tree(cls)).source
    drawn = cls.symbol.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
    assert f">{drawn}<" in src, src


@pytest.mark.parametrize("cls", CLASSES, ids=lambda c: c.name)
def test_btcpp_export_then_import_is_the_same_processor(cls: type[Processor]) -> None:
    reg = _registry()
    tree = _tree(cls)
    xml = export_btcpp(tree, registry=reg)
    el = ElementTree.fromstring(xml.encode()).find("BehaviorTree/*")
    assert el is not None and el.tag in cls.btcpp.ids
    assert [c.get("name") for c in el] == [c.name for c in tree.root.children]  # its children
    if cls.btcpp.custom:  # declared for Groot2 and the BT.CPP runtime, with its ports
        model = ElementTree.fromstring(xml.encode()).find("TreeNodesModel")
        assert model is not None
        decl = next(d for d in model if d.get("ID") == cls.btcpp.id)
        assert decl.tag == ("Decorator" if cls.is_decorator else "Control")
        ports = {p.get("name") for p in decl.findall("input_port")}
        assert ports == set(cls.btcpp.ports.values())
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", InteropWarning)
        back = load_btcpp_text(xml, reg)
    assert type(back.root.processor) is cls  # type: ignore[attr-defined]
    # it warns exactly when the class says it ticks differently from BT.CPP's node
    note = back.root.processor.btcpp_difference(el.tag)  # type: ignore[attr-defined]
    assert [str(w.message).endswith(note) for w in caught] == ([True] if note else [])
    assert signature(back) == signature(tree)
    # and the tree file written from it loads back the same
    assert signature(load_tree_text(tree_to_yaml(back, registry=reg), reg)) == signature(tree)


def _has_rule(cls: type[Processor]) -> bool:
    return (
        cls.fresh_outcomes is not Processor.fresh_outcomes
        and cls.continuing_outcomes is not Processor.continuing_outcomes
    )


@pytest.mark.parametrize("cls", BUILTIN_PROCESSORS, ids=lambda c: c.name)
def test_built_in_processors_have_their_own_analysis_rule(cls: type[Processor]) -> None:
    assert _has_rule(cls)


@pytest.mark.parametrize("cls", CLASSES, ids=lambda c: c.name)
@settings(max_examples=40, deadline=None)
@given(data=st.data())
def test_the_analysis_rule_covers_every_tick(cls: type[Processor], data: Any) -> None:
    """Rule or fallback: every set of leaves that ran active in a tick was enumerated; the
    rule of a built-in is sharper than the fallback (no set of its own is missing, and the
    fallback's every-subset is not what it gives)."""
    tree = _tree(cls)
    enumerated = Enumerator(tree).active_sets()
    leaves = [n.path for n in tree.root.children]
    for k in range(6):
        for path in leaves:
            SCRIPT[path] = data.draw(st.sampled_from([S, F, R]))
        RAN.clear()
        tree.tick(0.4 * k)  # a Timeout of 1.5 s expires within the run
        active = frozenset(p for p, s in RAN if s is not F)
        assert active in enumerated, (active, sorted(map(sorted, enumerated)))
    if not _has_rule(cls):  # the fallback: any child may or may not run
        every = range(2 ** len(leaves))
        assert set(enumerated) == {
            frozenset(c for i, c in enumerate(leaves) if m >> i & 1) for m in every
        }


@pytest.mark.parametrize("cls", CLASSES, ids=lambda c: c.name)
def test_docs_row_is_the_class_and_names_existing_tests(cls: type[Processor]) -> None:
    row = semantics_row(cls)
    assert cls.semantics  # every processor says what it does (the row is built from it)
    for test in cls.semantics_tests:
        file, _, name = test.partition("::")
        text = (ROOT / "tests/tree" / file).read_text(encoding="utf-8")
        assert re.search(rf"^def {name}\(", text, re.M), f"{test} does not exist"
    if cls in BUILTIN_PROCESSORS:
        assert row in (ROOT / "docs/semantics.md").read_text(encoding="utf-8").splitlines()


def _table(doc: str, heading: str) -> list[str]:
    """The rows of the first table under ``heading`` that name a processor (``| `X`...``)."""
    text = (ROOT / doc).read_text(encoding="utf-8")
    section = text.split(heading, 1)[1].split("\n## ", 1)[0]
    return [line for line in section.splitlines() if line.startswith("| `")]


def test_semantics_md_tables_are_generated_from_the_classes() -> None:
    """docs/semantics.md cannot drift from the classes: its processor and decorator rows
    are exactly what ``semantics_row`` makes of the built-ins, in order."""
    for heading, decorators in (("## Processors\n", False), ("## Decorators", True)):
        want = [semantics_row(c) for c in BUILTIN_PROCESSORS if c.is_decorator is decorators]
        assert _table("docs/semantics.md", heading) == want, "\n".join(want)


def test_interop_md_symbols_are_the_classes() -> None:
    rows = _table("docs/interop.md", "| processor | symbol |")
    shown = {r.split("|")[1].strip(" `"): r.split("`")[3].replace("\\|", "|") for r in rows}
    want = {c.name: c.symbol for c in BUILTIN_PROCESSORS if not c.is_decorator}
    assert shown == want

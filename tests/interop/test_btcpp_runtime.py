"""Differential test against the real BehaviorTree.CPP v4 runtime (``behaviortreepy``, the
pybind11 bindings of the C++ library): the same XML is ticked in BT.CPP and, through our
importer, in motiontree; per tick the root status and the leaves' tick / halt events must be
equal wherever ``docs/interop.md`` claims the mapping is equivalent, and every documented
difference is shown on a small explicit example.

Leaves are port-less scripted actions ``L0``..``Ln``: each tick of a leaf (BT.CPP's
``onStart`` or ``onRunning``, our ``on_tick``) returns the next status of its script
(cyclically); BT.CPP's ``onHalted`` and our ``on_end(preempted=True)`` record a halt.
``Timeout`` is left out: it depends on wall time in BT.CPP.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from motiontree.interop import export_btcpp, load_btcpp_text
from motiontree.interop.errors import InteropWarning
from motiontree.tree import (
    ForceSuccess,
    Inverter,
    ParallelFf,
    ParallelFfStar,
    ParallelFs,
    Primitive,
    Registry,
    Repeat,
    Retry,
    Selector,
    SelectorStar,
    Sequence,
    SerialStar,
    Skill,
    Status,
    Tree,
)

pytestmark = pytest.mark.slow

bt = pytest.importorskip(
    "behaviortreepy",
    reason="behaviortreepy (the real BT.CPP v4 runtime) has a wheel for cp311 "
    "linux x86_64 only; install the dev extra there",
)

Event = tuple[str, str]  # ("tick" | "halt", leaf name)
Trace = list[tuple[str, list[Event]]]  # per tick: (root status, events in order)
Scripts = Mapping[str, list[str]]
ROOT = (
    '<root BTCPP_format="4" main_tree_to_execute="M"><BehaviorTree ID="M">{}</BehaviorTree></root>'
)


def doc(body: str) -> str:
    return ROOT.format(body)


class _Script:
    """One leaf's scripted statuses and the shared event log."""

    def __init__(self, name: str, script: list[str], log: list[Event]) -> None:
        self.name, self.script, self.log, self.i = name, script, log, 0

    def step(self) -> str:
        self.log.append(("tick", self.name))
        s = self.script[self.i % len(self.script)]
        self.i += 1
        return s

    def halted(self) -> None:
        self.log.append(("halt", self.name))


def run_btcpp(xml: str, scripts: Scripts, ticks: int, *, once: bool = False) -> Trace:
    """Tick ``xml`` in the real BT.CPP ``ticks`` times: ``tick_exactly_once`` (one
    ``executeTick`` of the root, like one of our ticks) or, with ``once``, ``tick_once``
    (which re-ticks the root while a node asked to be woken up)."""
    log: list[Event] = []
    factory = bt.BehaviorTreeFactory()
    for name, script in scripts.items():
        sc = _Script(name, script, log)

        def step(node: Any, sc: _Script = sc) -> Any:
            return getattr(bt.NodeStatus, sc.step())

        def halted(node: Any, sc: _Script = sc) -> None:
            sc.halted()

        factory.register_simple_stateful_action(name, step, step, halted)
    tree = factory.create_tree_from_text(xml)
    out: Trace = []
    for _ in range(ticks):
        log.clear()
        status = tree.tick_once() if once else tree.tick_exactly_once()
        out.append((status.name, list(log)))
    return out


class Scripted(Primitive):
    """A port-less leaf returning its script's next status each tick; a BT.CPP
    StatefulActionNode like the ones run_btcpp registers (``btcpp_stateful``: ticked again
    without a reset it keeps its status, as BT.CPP's IfThenElse / WhileDoElse see it)."""

    script: _Script
    btcpp_stateful = True

    def on_tick(self, ctx: Any) -> Status:
        return Status[self.script.step()]

    def on_end(self, ctx: Any, preempted: bool) -> None:
        if preempted:
            self.script.halted()


def scripted_registry(scripts: Scripts, log: list[Event]) -> Registry:
    reg = Registry()
    for name, script in scripts.items():
        reg.register(type(name, (Scripted,), {"script": _Script(name, script, log)}))
    return reg


def run_ours(tree: Tree, log: list[Event], ticks: int) -> Trace:
    out: Trace = []
    for k in range(ticks):
        log.clear()
        status = tree.tick(0.1 * k)
        out.append((status.name, list(log)))
    return out


def short(trace: Trace) -> list[str]:
    """``["RUNNING L0 L1 -L2", ...]``: per tick the root status, the leaves ticked and, with
    ``-``, the leaves halted, in order."""
    return [
        " ".join([status, *(("-" if e == "halt" else "") + n for e, n in ev)])
        for status, ev in trace
    ]


def import_ours(
    xml: str, scripts: Scripts, *, warns: str = ""
) -> tuple[Tree, list[Event], Registry]:
    """Import ``xml`` onto scripted leaves; ``warns``: the InteropWarning expected (none
    otherwise: a mapping claimed equivalent must not warn)."""
    log: list[Event] = []
    reg = scripted_registry(scripts, log)
    if warns:
        with pytest.warns(InteropWarning, match=warns):
            tree = load_btcpp_text(xml, reg)
    else:
        with warnings.catch_warnings():
            warnings.simplefilter("error", InteropWarning)
            tree = load_btcpp_text(xml, reg)
    return tree, log, reg


def compare(
    body: str, scripts: Scripts, ticks: int, *, warns: str = "", once: bool = True
) -> dict[str, list[str]]:
    """The short traces of ``body`` in BT.CPP (``exactly_once``, ``once``: not with
    ``once=False``, for a tree that asks to be woken up forever) and in ours."""
    xml = doc(body)
    tree, log, _ = import_ours(xml, scripts, warns=warns)
    out = {
        "exactly_once": short(run_btcpp(xml, scripts, ticks)),
        "ours": short(run_ours(tree, log, ticks)),
    }
    if once:
        out["once"] = short(run_btcpp(xml, scripts, ticks, once=True))
    return out


# ---------------------------------------------------------------------- generated trees
CONTROLS = ("Sequence", "ReactiveSequence", "Fallback", "ReactiveFallback")
PARALLELS = (("-1", "1"), ("1", "1"), ("N", "1"))
DECORATORS = ("Inverter", "ForceSuccess", "RetryUntilSuccessful", "Repeat")
STATUS = st.sampled_from(("RUNNING", "SUCCESS", "FAILURE"))
MAX_NODES = 12


@st.composite
def shapes(draw: Callable[..., Any], depth: int = 4) -> Any:
    """A nested ``(kind, attrs, children)`` / ``"leaf"`` shape of depth <= ``depth``."""
    budget = [MAX_NODES]

    def grow(d: int) -> Any:
        budget[0] -= 1
        if d == 1 or budget[0] <= 1 or draw(st.integers(0, 2)) == 0:
            return "leaf"
        kind = draw(st.sampled_from((*CONTROLS, "Parallel", *DECORATORS)))
        if kind in DECORATORS:
            # count 1 only: with more, BT.CPP restarts a child that finished after
            # RUNNING in the same tick (the explicit tests below; the import warns)
            attrs = {"RetryUntilSuccessful": {"num_attempts": "1"}, "Repeat": {"num_cycles": "1"}}
            return (kind, attrs.get(kind, {}), [grow(d - 1)])
        n = draw(st.integers(1, 3))
        kids = [grow(d - 1) for _ in range(n) if budget[0] > 0] or ["leaf"]
        if kind == "Parallel":
            s, f = draw(st.sampled_from(PARALLELS))
            return (
                kind,
                {"success_count": str(len(kids)) if s == "N" else s, "failure_count": f},
                kids,
            )
        return (kind, {}, kids)

    return grow(depth)


def render(shape: Any, names: list[str]) -> str:
    if shape == "leaf":
        names.append(f"L{len(names)}")
        return f"<{names[-1]}/>"
    kind, attrs, kids = shape
    a = "".join(f' {k}="{v}"' for k, v in attrs.items())
    return f"<{kind}{a}>{''.join(render(k, names) for k in kids)}</{kind}>"


@st.composite
def cases(draw: Callable[..., Any]) -> tuple[str, dict[str, list[str]]]:
    names: list[str] = []
    xml = doc(render(draw(shapes()), names))
    scripts = {n: draw(st.lists(STATUS, min_size=1, max_size=5)) for n in names}
    return xml, scripts


TICKS = 8


@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(cases())
def test_generated_trees_tick_like_btcpp(case: tuple[str, dict[str, list[str]]]) -> None:
    xml, scripts = case
    theirs = run_btcpp(xml, scripts, TICKS)
    event("a leaf was halted" if any(e == "halt" for _, ev in theirs for e, _ in ev) else "no halt")
    tree, log, reg = import_ours(xml, scripts)
    assert run_ours(tree, log, TICKS) == theirs, xml
    # no node here asks to be woken up, so tick_once is one pass too
    assert run_btcpp(xml, scripts, TICKS, once=True) == theirs
    # round trip: BT.CPP XML -> ours -> export -> BT.CPP ticks the same
    assert run_btcpp(export_btcpp(tree, registry=reg), scripts, TICKS) == theirs


# ---------------------------------------------------------------------- documented differences
SWM = "SequenceWithMemory"


def test_sequence_with_memory_resumes_after_a_failure_and_a_halt() -> None:
    """BT.CPP's SequenceWithMemory keeps its index after a failure and after a halt, and
    returns RUNNING after a child that started and succeeded in one tick: imported as
    BT.CPP's own node (btcpp_controls), it ticks the same, without a warning."""
    fail = compare(
        f"<{SWM}><L0/><L1/></{SWM}>",
        {"L0": ["SUCCESS"], "L1": ["FAILURE", "SUCCESS"]},
        3,
    )
    assert fail["ours"] == fail["exactly_once"] == ["RUNNING L0", "FAILURE L1", "SUCCESS L1"]
    halted = compare(
        f"<ReactiveSequence><L0/><{SWM}><L1/><L2/></{SWM}></ReactiveSequence>",
        {"L0": ["SUCCESS", "SUCCESS", "FAILURE", "SUCCESS"], "L1": ["SUCCESS"], "L2": ["RUNNING"]},
        4,
    )
    assert (
        halted["ours"]
        == halted["exactly_once"]
        == ["RUNNING L0 L1", "RUNNING L0 L2", "FAILURE L0 -L2", "RUNNING L0 L2"]
    )


def test_retry_and_repeat_restart_a_child_that_finished_after_running_in_the_same_tick() -> None:
    """A child that started and finished in one tick is restarted on the next tick (BT.CPP
    returns RUNNING and asks to be woken up); a child that was RUNNING before it failed
    (Retry) or succeeded (Repeat) is restarted by BT.CPP in the same tick. A BT.CPP file's
    RetryUntilSuccessful / Repeat is imported as BT.CPP's own node and ticks the same; our
    eBT Retry / Repeat (exported with ``_mt_processor``) restart on the next tick, with a
    warning."""
    retry = "<RetryUntilSuccessful num_attempts='3'{}><L0/></RetryUntilSuccessful>"
    repeat = "<Repeat num_cycles='3'{}><L0/></Repeat>"
    for body, script in (
        (retry, ["FAILURE"]),
        (repeat, ["SUCCESS"]),
        (retry, ["RUNNING", "FAILURE"]),
        (repeat, ["RUNNING", "SUCCESS"]),
    ):
        got = compare(body.format(""), {"L0": script}, 4)
        assert got["ours"] == got["exactly_once"]
    sync_r = compare(retry.format(""), {"L0": ["FAILURE"]}, 3)
    assert sync_r["ours"] == ["RUNNING L0", "RUNNING L0", "FAILURE L0"]
    async_r = compare(retry.format(""), {"L0": ["RUNNING", "FAILURE"]}, 4)
    assert async_r["ours"] == ["RUNNING L0", "RUNNING L0 L0", "RUNNING L0 L0", "FAILURE L0"]
    ebt_r = compare(
        retry.format(" _mt_processor='Retry'"),
        {"L0": ["RUNNING", "FAILURE"]},
        4,
        warns="num_attempts > 1",
    )
    assert ebt_r["ours"] == ["RUNNING L0"] * 4 != ebt_r["exactly_once"]
    ebt_p = compare(
        repeat.format(" _mt_processor='Repeat'"),
        {"L0": ["RUNNING", "SUCCESS"]},
        4,
        warns="num_cycles > 1",
    )
    assert ebt_p["ours"] == ["RUNNING L0"] * 4 != ebt_p["exactly_once"]


def test_retry_and_repeat_forever() -> None:
    """``num_attempts="-1"`` / ``num_cycles="-1"``: no limit, as BT.CPP."""
    for body, script in (
        ("<RetryUntilSuccessful num_attempts='-1'><L0/></RetryUntilSuccessful>", ["FAILURE"]),
        ("<Repeat num_cycles='-1'><L0/></Repeat>", ["RUNNING", "SUCCESS"]),
        (
            "<RetryUntilSuccessful num_attempts='-1'><L0/></RetryUntilSuccessful>",
            ["RUNNING", "FAILURE", "SUCCESS"],
        ),
    ):
        got = compare(body, {"L0": script}, 7, once=False)
        assert got["ours"] == got["exactly_once"]
        assert not any(t.startswith("FAILURE") for t in got["ours"])  # never gives up


def test_tick_once_reticks_the_whole_tree_while_a_node_asks_to_be_woken_up() -> None:
    """BT.CPP's ``tick_once`` ticks the root again at once when a node returned RUNNING only
    to be woken up: a retry over a synchronous child runs out in one call, re-ticking the
    reactive parent's earlier children each time; a motiontree tick is one pass, BT.CPP's
    ``tick_exactly_once``."""
    got = compare(
        "<ReactiveSequence><L0/><RetryUntilSuccessful num_attempts='3'><L1/>"
        "</RetryUntilSuccessful></ReactiveSequence>",
        {"L0": ["SUCCESS"], "L1": ["FAILURE", "FAILURE", "SUCCESS"]},
        2,
    )
    assert got == {
        "exactly_once": ["RUNNING L0 L1", "RUNNING L0 L1"],
        "once": ["SUCCESS L0 L1 L0 L1 L0 L1", "SUCCESS L0 L1 L0 L1 L0 L1"],
        "ours": ["RUNNING L0 L1", "RUNNING L0 L1"],
    }


def test_parallel_ff_is_not_btcpp_parallel_but_parallel_ff_star_is() -> None:
    """BT.CPP's Parallel never re-ticks a finished child: it is our ParallelFfStar (which
    the importer picks); ParallelFf re-ticks finished children every tick, so it is
    exported as a custom control."""
    scripts = {"L0": ["SUCCESS"], "L1": ["RUNNING", "RUNNING", "SUCCESS"]}
    theirs = short(
        run_btcpp(
            doc('<Parallel success_count="2" failure_count="1"><L0/><L1/></Parallel>'), scripts, 4
        )
    )
    assert theirs == ["RUNNING L0 L1", "RUNNING L1", "SUCCESS L1", "RUNNING L0 L1"]
    for proc, expected in (
        (ParallelFfStar(), theirs),
        (ParallelFf(), ["RUNNING L0 L1", "RUNNING L0 L1", "SUCCESS L0 L1", "RUNNING L0 L1"]),
    ):
        log: list[Event] = []
        reg = scripted_registry(scripts, log)
        tree = Tree(Skill("P", proc, children=[reg.get("L0")(), reg.get("L1")()]))
        assert short(run_ours(tree, log, 4)) == expected


# ---------------------------------------------------------------------- export
def _every_processor(reg: Registry) -> Tree:
    leaf = [reg.get(f"L{i}")() for i in range(10)]

    def sk(name: str, proc: Any, *kids: Any) -> Skill:
        return Skill(name, proc, children=list(kids))

    return Tree(
        sk(
            "Root",
            ParallelFfStar(),
            sk(
                "A",
                SerialStar(),
                sk("S", Sequence(), leaf[0], sk("I", Inverter(), leaf[1])),
                leaf[2],
            ),
            sk("B", Selector(), leaf[3], sk("F", ForceSuccess(), leaf[4])),
            sk("C", ParallelFs(), leaf[5], sk("R", Retry(1), leaf[6])),
            sk("E", SelectorStar(), leaf[7], sk("P", Repeat(1), leaf[8]), leaf[9]),
        )
    )


@settings(max_examples=60, deadline=None)
@given(st.lists(st.lists(STATUS, min_size=1, max_size=4), min_size=10, max_size=10))
def test_exported_processors_tick_alike_in_btcpp(lists: list[list[str]]) -> None:
    scripts = {f"L{i}": s for i, s in enumerate(lists)}
    log: list[Event] = []
    reg = scripted_registry(scripts, log)
    tree = _every_processor(reg)
    xml = export_btcpp(tree, registry=reg)
    assert run_btcpp(xml, scripts, TICKS) == run_ours(tree, log, TICKS)


def test_a_tree_id_naming_a_node_is_renamed_so_btcpp_loads_it() -> None:
    scripts = {"L0": ["RUNNING", "SUCCESS"]}
    log: list[Event] = []
    reg = scripted_registry(scripts, log)
    tree = Tree(reg.get("L0")())
    xml = export_btcpp(tree, registry=reg)
    assert '<BehaviorTree ID="L0Tree">' in xml
    assert short(run_btcpp(xml, scripts, 2)) == short(run_ours(tree, log, 2))


def test_the_piston_export_needs_parallel_ff_registered() -> None:
    path = Path(__file__).parents[2] / "src/motiontree/tasks/piston/insert.yaml"
    if not path.exists():
        pytest.skip("piston library not present")
    from motiontree.skills import standard_registry
    from motiontree.tree import load_tree

    reg = standard_registry()
    xml = export_btcpp(load_tree(path, reg), registry=reg)
    with pytest.raises(RuntimeError) as e:
        bt.BehaviorTreeFactory().create_tree_from_text(xml)
    assert str(e.value) == "Error at line 4: -> Node not recognized: ParallelFf"


def test_btcpp_truncates_a_fractional_msec() -> None:
    """Why the export writes whole milliseconds: BT.CPP parses msec as an unsigned int and
    stops at the '.', so msec="1.5" times out after 1 ms, not 1.5 ms. Measured on wall time
    with a margin of 100x: a 1 ms Timeout fails by 0.1 s, a 1000 ms one does not."""
    import time

    def status_after(msec: str, wait_s: float) -> str:
        factory = bt.BehaviorTreeFactory()
        running = lambda node: bt.NodeStatus.RUNNING  # noqa: E731
        factory.register_simple_stateful_action("L0", running, running, lambda node: None)
        tree = factory.create_tree_from_text(doc(f'<Timeout msec="{msec}"><L0/></Timeout>'))
        tree.tick_exactly_once()
        time.sleep(wait_s)
        return str(tree.tick_exactly_once().name)

    assert status_after("1.5", 0.1) == "FAILURE"  # read as 1 ms
    assert status_after("1e3", 0.1) == "FAILURE"  # read as 1 ms, not 1000
    assert status_after("1000", 0.1) == "RUNNING"
    scripts = {"L0": ["RUNNING"]}
    log: list[Event] = []
    reg = scripted_registry(scripts, log)
    from motiontree.tree import Timeout

    xml = export_btcpp(Tree(Skill("T", Timeout(60.0), children=[reg.get("L0")()])), registry=reg)
    assert 'msec="60000"' in xml
    assert short(run_btcpp(xml, scripts, 2)) == ["RUNNING L0", "RUNNING L0"]

"""BT.CPP 4.10's TryCatch, which the behaviortreepy of the differential tests predates: the
cases of BT.CPP's own ``tests/gtest_try_catch.cpp`` (its expectations are the
specification), each named after the gtest it follows."""

from __future__ import annotations

from typing import ClassVar

import pytest

from motiontree.interop import InteropError, load_btcpp_text
from motiontree.tree import Primitive, Registry, Status, TickContext, Tree


class Counted(Primitive):
    """Answers its class's ``script`` (the last status repeats), counting ticks and halts."""

    script: ClassVar[list[str]] = ["SUCCESS"]
    ticks: ClassVar[int] = 0
    halts: ClassVar[int] = 0

    def on_tick(self, ctx: TickContext) -> Status:
        cls = type(self)
        s = cls.script[min(cls.ticks, len(cls.script) - 1)]
        cls.ticks += 1
        return Status[s]

    def on_end(self, ctx: TickContext, preempted: bool) -> None:
        if preempted:
            type(self).halts += 1


def _load(body: str, **scripts: list[str]) -> tuple[Tree, dict[str, type[Counted]]]:
    reg = Registry()
    classes = {}
    for name, script in scripts.items():
        classes[name] = type(name, (Counted,), {"script": script, "ticks": 0, "halts": 0})
        reg.register(classes[name])
    text = f'<root BTCPP_format="4"><BehaviorTree>{body}</BehaviorTree></root>'
    return load_btcpp_text(text, reg), classes


def _while_running(tree: Tree, limit: int = 20) -> str:
    for k in range(limit):
        s = tree.tick(float(k))
        if s is not Status.RUNNING:
            return s.name
    return "RUNNING"


def test_all_try_children_succeed() -> None:
    tree, c = _load(
        "<TryCatch><A/><B/><C/></TryCatch>", A=["SUCCESS"], B=["SUCCESS"], C=["SUCCESS"]
    )
    assert _while_running(tree) == "SUCCESS"
    assert (c["A"].ticks, c["B"].ticks, c["C"].ticks) == (1, 1, 0)


@pytest.mark.parametrize(
    ("body", "try_ticks"),
    [
        ("<TryCatch><AlwaysFailure/><A/><B/></TryCatch>", 0),  # FirstChildFails_CatchExecuted
        ("<TryCatch><A/><AlwaysFailure/><B/></TryCatch>", 1),  # SecondChildFails_CatchExecuted
    ],
)
def test_a_failing_try_child_runs_the_catch(body: str, try_ticks: int) -> None:
    tree, c = _load(body, A=["SUCCESS"], B=["SUCCESS"])
    assert _while_running(tree) == "FAILURE"
    assert (c["A"].ticks, c["B"].ticks) == (try_ticks, 1)


@pytest.mark.parametrize("catch", ["AlwaysFailure", "AlwaysSuccess"])
def test_the_catch_answer_is_failure_either_way(catch: str) -> None:
    tree, _ = _load(f"<TryCatch><AlwaysFailure/><{catch}/></TryCatch>")
    assert _while_running(tree) == "FAILURE"


def test_try_child_running_then_catch_child_running() -> None:
    tree, c = _load("<TryCatch><R/><A/></TryCatch>", R=["RUNNING", "SUCCESS"], A=["SUCCESS"])
    assert tree.tick(0.0) is Status.RUNNING
    assert _while_running(tree) == "SUCCESS" and c["A"].ticks == 0
    tree, c = _load("<TryCatch><AlwaysFailure/><R/></TryCatch>", R=["RUNNING", "FAILURE"])
    assert tree.tick(0.0) is Status.RUNNING
    assert _while_running(tree) == "FAILURE"


def test_minimum_two_children_at_parse_time() -> None:
    with pytest.raises(InteropError, match="at least 2 children"):
        _load("<TryCatch><AlwaysSuccess/></TryCatch>")


def test_re_execute_after_success_and_after_failure() -> None:
    tree, c = _load("<TryCatch><A/><B/></TryCatch>", A=["SUCCESS"], B=["SUCCESS"])
    assert _while_running(tree) == "SUCCESS"
    tree.halt()
    assert _while_running(tree) == "SUCCESS" and (c["A"].ticks, c["B"].ticks) == (2, 0)
    tree, c = _load("<TryCatch><F/><A/></TryCatch>", F=["FAILURE", "SUCCESS"], A=["SUCCESS"])
    assert _while_running(tree) == "FAILURE" and c["A"].ticks == 1
    tree.halt()
    assert _while_running(tree) == "SUCCESS" and c["A"].ticks == 1


@pytest.mark.parametrize(("attr", "catches"), [("", 0), (' catch_on_halt="true"', 1)])
def test_catch_on_halt(attr: str, catches: int) -> None:
    tree, c = _load(f"<TryCatch{attr}><R/><K/></TryCatch>", R=["RUNNING"], K=["SUCCESS"])
    assert tree.tick(0.0) is Status.RUNNING
    tree.halt()
    assert c["K"].ticks == catches and c["R"].halts == 1

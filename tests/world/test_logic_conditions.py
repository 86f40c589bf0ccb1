"""not / all / any: evaluation order, short-circuit, params read and the YAML form."""

from __future__ import annotations

from dataclasses import dataclass

from motiontree.world.condition_spec import condition_from_spec
from motiontree.world.conditions import (
    All,
    Any_,
    AnyOf,
    Condition,
    ConditionContext,
    IsGrounded,
    Not,
    ParamRef,
    PropertyCompare,
)

from .helpers import ctx_for


@dataclass(frozen=True)
class _Logged(Condition):
    """A constant condition that records its evaluations in ``log``."""

    name: str
    result: bool
    log: list[str]

    def evaluate(self, ctx: ConditionContext) -> bool:
        self.log.append(self.name)
        return self.result

    def param_names(self) -> frozenset[str]:
        return frozenset({self.name})

    def to_spec(self) -> object:
        return {"is_grounded": self.name}


def test_all_and_any_evaluate_left_to_right_and_short_circuit() -> None:
    ctx = ctx_for()
    log: list[str] = []
    a, b, c = _Logged("a", True, log), _Logged("b", False, log), _Logged("c", True, log)
    assert not All((a, b, c)).evaluate(ctx) and log == ["a", "b"]
    log.clear()
    assert AnyOf((b, c, a)).evaluate(ctx) and log == ["b", "c"]
    log.clear()
    assert not Not(c).evaluate(ctx) and log == ["c"]


def test_combinators_read_what_their_children_read() -> None:
    p = PropertyCompare("src", "WrenchNorm", ">", ParamRef("force_max"))
    assert Not(p).param_names() == {"src", "force_max"}
    assert All((p, IsGrounded("x"))).param_names() == {"src", "force_max", "x"}
    assert AnyOf(()).param_names() == frozenset()


def test_combinators_round_trip_through_their_spec() -> None:
    p, g = PropertyCompare("src", "WrenchNorm", ">", 10), IsGrounded("piston")
    for cond in (Not(p), All((p, g)), Any_((g, Not(g)))):
        assert condition_from_spec(cond.to_spec()) == cond
    assert All((p, g)).to_spec() == {"all": [p.to_spec(), g.to_spec()]}
    assert str(All((g, g))) == "(isGrounded(piston) and isGrounded(piston))"

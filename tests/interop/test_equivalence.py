"""signature() tells structurally different trees apart."""

from motiontree.interop.equivalence import signature
from motiontree.tree import Selector, Sequence, Skill, Tree
from motiontree.world.conditions import PropertyCompare
from tests.analysis.prims import Motion


def make(proc: object, value: float = 1.0, pre: tuple = ()) -> Tree:
    leaf = Motion("A", params={"fields": {"k_1": value}}, pre=list(pre))
    return Tree(Skill("R", proc, children=[leaf]))  # type: ignore[arg-type]


def test_signature_sees_processor_values_and_conditions() -> None:
    assert signature(make(Selector())) == signature(make(Selector()))
    assert signature(make(Selector())) != signature(make(Sequence()))
    assert signature(make(Selector(), 1.0)) == signature(make(Selector(), 1))
    assert signature(make(Selector(), 2.0)) != signature(make(Selector(), 1.0))
    c = PropertyCompare("src", "f", ">", 1.0)
    assert signature(make(Selector(), pre=(c,))) != signature(make(Selector()))

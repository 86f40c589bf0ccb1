"""A user's own control nodes and decorators in BT.CPP XML: registered as Processor
subclasses (children and ports), imported with their children and ports, exported with
them and declared in the TreeNodesModel; a primitive given children is refused, naming it."""

from __future__ import annotations

from collections.abc import Sequence as Seq
from typing import Any, ClassVar

import pytest

from motiontree.interop import InteropError, export_btcpp, load_btcpp_text
from motiontree.interop.equivalence import signature
from motiontree.tree import ParamSpec, Primitive, Registry, Status, TickContext
from motiontree.tree.node import Node
from motiontree.tree.processor import Processor

S, F = Status.SUCCESS, Status.FAILURE


class RecoveryNode(Processor):
    """Ticks its first child; when that fails, the second (the recovery) and then the first
    again, at most ``retries`` times."""

    __slots__ = ("left", "retries")
    name = "RecoveryNode"
    arguments = (ParamSpec("retries", "int", required=True, description="recoveries"),)

    def __init__(self, retries: int) -> None:
        self.configure(retries=retries)

    def configure(self, **arguments: Any) -> None:
        self.retries = int(arguments["retries"])
        self.left = self.retries

    def args(self) -> dict[str, object]:
        return {"retries": self.retries}

    def reset(self) -> None:
        self.left = self.retries

    def tick(self, children: Seq[Node], ctx: TickContext) -> Status:
        s = children[0].tick(ctx)
        while s is F and self.left > 0:
            self.left -= 1
            if children[1].tick(ctx) is not S:
                return F
            s = children[0].tick(ctx)
        return s


class Gate(Processor):
    """A decorator of one child: FAILURE without ticking it unless ``enabled``."""

    __slots__ = ("enabled",)
    name = "Gate"
    is_decorator = True
    arguments = (ParamSpec("enabled", "bool", default=True),)

    def __init__(self, enabled: bool = True) -> None:
        self.enabled = enabled

    def args(self) -> dict[str, object]:
        return {"enabled": self.enabled}

    def tick(self, children: Seq[Node], ctx: TickContext) -> Status:
        return children[0].tick(ctx) if self.enabled else F


class Step(Primitive):
    """Answers the next of ``answers`` (a text of S and F letters, the last repeats)."""

    params = (ParamSpec("answers", "str", default="S"),)
    ticks: ClassVar[list[str]] = []

    def on_start(self, ctx: TickContext) -> None:
        self.i = getattr(self, "i", 0)

    def on_tick(self, ctx: TickContext) -> Status:
        text = self["answers"]
        c = text[min(self.i, len(text) - 1)]
        self.i += 1
        Step.ticks.append(self.name)
        return S if c == "S" else F


def _registry() -> Registry:
    reg = Registry()
    reg.register(Step)
    reg.register(RecoveryNode)
    reg.register(Gate)
    return reg


XML = """<root BTCPP_format="4" main_tree_to_execute="M"><BehaviorTree ID="M">
  <RecoveryNode retries="2">
    <Gate enabled="true"><Step name="work" answers="FFS"/></Gate>
    <Step name="fix"/>
  </RecoveryNode>
</BehaviorTree></root>"""


def test_a_users_control_and_decorator_import_tick_and_round_trip() -> None:
    tree = load_btcpp_text(XML, _registry())
    root = tree.root
    assert type(root.processor).__name__ == "RecoveryNode"  # type: ignore[attr-defined]
    assert root.processor.retries == 2  # type: ignore[attr-defined]
    assert [c.name for c in root.children] == ["Gate", "fix"]
    Step.ticks = []
    assert tree.tick(0.0) is S
    assert Step.ticks == ["work", "fix", "work", "fix", "work"]
    xml = export_btcpp(tree, registry=_registry())
    assert '<RecoveryNode name="RecoveryNode" retries="2">' in xml
    assert '<Control ID="RecoveryNode">' in xml and '<Decorator ID="Gate">' in xml
    assert '<input_port name="retries" type="int">recoveries</input_port>' in xml
    assert signature(load_btcpp_text(xml, _registry())) == signature(tree)


def test_bad_ports_and_children_name_the_node() -> None:
    with pytest.raises(InteropError, match="RecoveryNode needs retries") as e:
        load_btcpp_text(XML.replace(' retries="2"', ""), _registry(), file="t.xml")
    assert (e.value.file, e.value.field, e.value.node_path) == ("t.xml", "retries", "RecoveryNode")
    with pytest.raises(InteropError, match="exactly one child"):
        load_btcpp_text(XML.replace("</Gate>", '<Step name="x"/></Gate>'), _registry())
    with pytest.raises(InteropError, match="Step is a primitive") as e:
        load_btcpp_text(
            XML.replace('<Step name="fix"/>', '<Step name="fix"><Step/></Step>'), _registry()
        )
    assert e.value.node_path == "RecoveryNode/fix" and e.value.field == "children"
    assert e.value.line == 4

"""motiontree.tree — the eBT core: skills, processors, blackboard, executor, tree files.

Typical use::

    from motiontree.tree import Registry, load_tree, Executor, SimClock

    lib = Registry()
    lib.register(MyPrimitive)
    tree = load_tree("insert.yaml", lib, world=world)
    Executor(tree, SimClock(), rate_hz=20.0).run(max_ticks=200)
"""

from motiontree.tree.blackboard import Blackboard
from motiontree.tree.clock import Clock, PacedClock, SimClock, WallClock
from motiontree.tree.context import ConditionLike, NodeConditionContext, TickContext, TreeEvent
from motiontree.tree.decorators import (
    Decorator,
    ForceSuccess,
    Inverter,
    Repeat,
    Retry,
    Timeout,
)
from motiontree.tree.errors import (
    BlackboardKeyError,
    BlackboardTypeError,
    ParamAccessError,
    SkillExecutionError,
    TreeDefinitionError,
    TreeError,
    TreeValidationError,
)
from motiontree.tree.executor import Executor, TickStats
from motiontree.tree.loader import build_tree, load_tree, load_tree_text
from motiontree.tree.node import Node, Ref
from motiontree.tree.params import DIRECTIONS, PARAM_TYPES, ParamSpec
from motiontree.tree.primitive import Primitive, primitive
from motiontree.tree.processor import Btcpp, TickAnalysis
from motiontree.tree.processors import (
    ParallelFf,
    ParallelFfStar,
    ParallelFs,
    Processor,
    Selector,
    SelectorStar,
    Sequence,
    SerialStar,
)
from motiontree.tree.registry import BUILTIN_PROCESSORS, Registry
from motiontree.tree.skill import Procedure, Skill
from motiontree.tree.status import Status
from motiontree.tree.tree import NodeInfo, Tree

__all__ = [
    "BUILTIN_PROCESSORS",
    "DIRECTIONS",
    "PARAM_TYPES",
    "Blackboard",
    "BlackboardKeyError",
    "BlackboardTypeError",
    "Btcpp",
    "Clock",
    "ConditionLike",
    "Decorator",
    "Executor",
    "ForceSuccess",
    "Inverter",
    "Node",
    "NodeConditionContext",
    "NodeInfo",
    "PacedClock",
    "ParallelFf",
    "ParallelFfStar",
    "ParallelFs",
    "ParamAccessError",
    "ParamSpec",
    "Primitive",
    "Procedure",
    "Processor",
    "Ref",
    "Registry",
    "Repeat",
    "Retry",
    "Selector",
    "SelectorStar",
    "Sequence",
    "SerialStar",
    "SimClock",
    "Skill",
    "SkillExecutionError",
    "Status",
    "TickAnalysis",
    "TickContext",
    "TickStats",
    "Timeout",
    "Tree",
    "TreeDefinitionError",
    "TreeError",
    "TreeEvent",
    "TreeValidationError",
    "WallClock",
    "build_tree",
    "load_tree",
    "load_tree_text",
    "primitive",
]

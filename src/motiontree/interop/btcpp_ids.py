"""The BT.CPP v4 node IDs and attributes the importer knows: which control nodes and
decorators map onto motiontree processors, which built-ins have no equivalent (a clear
error instead of "unknown ID"), and which attributes are ours, scripts or ignored."""

from __future__ import annotations

from motiontree.tree import ParallelFf, Selector, SelectorStar, Sequence, SerialStar
from motiontree.tree.processors import Processor

SEQUENTIAL: dict[str, type[Processor]] = {
    "Sequence": SerialStar,  # BT.CPP Sequence resumes at the running child: our SerialStar
    "SequenceWithMemory": SerialStar,  # nearest only: TICKS_DIFFERENTLY
    "ReactiveSequence": Sequence,
    "Fallback": SelectorStar,
    "ReactiveFallback": Selector,
    "ParallelFf": ParallelFf,
}
#: BT.CPP nodes whose nearest processor ticks differently (checked against the real
#: runtime, tests/interop/test_btcpp_runtime.py): importing them warns with this difference
TICKS_DIFFERENTLY = {
    "SequenceWithMemory": "is imported as SerialStar, which restarts at the first child after "
    "a failure or a halt and goes on to the next child in the same tick; BT.CPP resumes at "
    "the failed or halted child and returns RUNNING after a child that started and "
    "succeeded in one tick (docs/interop.md)",
    "RetryUntilSuccessful": "num_attempts > 1 is imported as Retry, which restarts a failed "
    "child on the next tick; BT.CPP restarts a child that was RUNNING before it failed in "
    "the same tick (docs/interop.md)",
    "Repeat": "num_cycles > 1 is imported as Repeat, which restarts a succeeded child on the "
    "next tick; BT.CPP restarts a child that was RUNNING before it succeeded in the same "
    "tick (docs/interop.md)",
}
DECORATOR_IDS = ("Inverter", "ForceSuccess", "RetryUntilSuccessful", "Repeat", "Timeout")
EXPLICIT = ("Action", "Condition", "Control", "Decorator")
#: BT.CPP v4 built-ins we do not map (a clear error instead of "unknown ID")
UNSUPPORTED_BUILTINS = frozenset(
    {
        "ForceFailure",
        "KeepRunningUntilFailure",
        "Delay",
        "RunOnce",
        "Precondition",
        "Script",
        "ScriptCondition",
        "SetBlackboard",
        "UnsetBlackboard",
        "AlwaysSuccess",
        "AlwaysFailure",
        "Sleep",
        "ParallelAll",
        "IfThenElse",
        "WhileDoElse",
        "Switch2",
        "Switch3",
        "Switch4",
        "Switch5",
        "Switch6",
        "ManualSelector",
        "LoopInt",
        "LoopDouble",
        "LoopString",
        "LoopBool",
        "WasEntryUpdated",
        "SkipUnlessUpdated",
        "WaitValueUpdate",
        "EntryUpdated",
        "ReactiveSequenceWithMemory",
        "SubTreePlus",
    }
)
SUPPORTED = (
    "Sequence",
    "SequenceWithMemory",
    "ReactiveSequence",
    "Fallback",
    "ReactiveFallback",
    "Parallel",
    "Inverter",
    "ForceSuccess",
    "RetryUntilSuccessful",
    "Repeat",
    "Timeout",
    "SubTree",
)
#: every node ID BT.CPP v4 registers itself (a BehaviorTree ID must not be one of them)
BTCPP_NODE_IDS = frozenset(SUPPORTED) | UNSUPPORTED_BUILTINS
#: BT.CPP scripted pre/post conditions: we cannot evaluate BT.CPP scripts
SCRIPT_ATTRS = (
    "_skipIf",
    "_failureIf",
    "_successIf",
    "_while",
    "_onSuccess",
    "_onFailure",
    "_onHalted",
    "_post",
)
MT_ATTRS = ("_mt_pre", "_mt_post", "_mt_hold", "_mt_params", "_mt_values", "_mt_remap", "_mt_type")
IGNORED = ("name", "ID", "_description", "_uid", "_fullpath")

"""The BT.CPP v4 node IDs and attributes the importer knows: which control nodes and
decorators map onto motiontree processors, which built-ins have no equivalent (a clear
error instead of "unknown ID"), and which attributes are ours, scripts or ignored."""

from __future__ import annotations

from motiontree.tree import ParallelFf, Selector, SelectorStar, Sequence, SerialStar
from motiontree.tree.processors import Processor

SEQUENTIAL: dict[str, type[Processor]] = {
    "Sequence": SerialStar,  # BT.CPP Sequence resumes at the running child: our SerialStar
    "SequenceWithMemory": SerialStar,  # also keeps its index after a failure (docs)
    "ReactiveSequence": Sequence,
    "Fallback": SelectorStar,
    "ReactiveFallback": Selector,
    "ParallelFf": ParallelFf,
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

"""BehaviorTree.CPP v4's own node IDs and the attribute names the importer knows: which
attributes are ours, scripts or ignored. Which BT.CPP ID is which motiontree processor each
processor class says itself (``Processor.btcpp``); :func:`processor_ids` collects that
from a registry, so a user's control node is found like a built-in one."""

from __future__ import annotations

from motiontree.interop.xml import Elem
from motiontree.tree import Registry
from motiontree.tree.processor import Processor

#: every node ID BT.CPP v4 registers itself (a BehaviorTree ID must not be one of them);
#: those no registered processor claims have no motiontree equivalent (a clear error
#: instead of "unknown ID")
BTCPP_BUILTINS = frozenset(
    {
        "Sequence",
        "SequenceWithMemory",
        "ReactiveSequence",
        "Fallback",
        "ReactiveFallback",
        "Parallel",
        "ParallelAll",
        "Inverter",
        "ForceSuccess",
        "ForceFailure",
        "RetryUntilSuccessful",
        "Repeat",
        "Timeout",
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
        "SubTree",
        "SubTreePlus",
    }
)
#: our custom control for an abstract procedure (a node kind, not a processor)
PROCEDURE = "Procedure"
EXPLICIT = ("Action", "Condition", "Control", "Decorator")
#: BT.CPP's pre-condition scripts, in the order BT.CPP checks them (btcpp_hooks runs them)
SCRIPT_PRE = ("_failureIf", "_successIf", "_skipIf", "_while")
#: BT.CPP's post-condition scripts
SCRIPT_POST = ("_onSuccess", "_onFailure", "_post", "_onHalted")
SCRIPT_ATTRS = (*SCRIPT_PRE, *SCRIPT_POST)
MT_ATTRS = (
    "_mt_pre",
    "_mt_post",
    "_mt_hold",
    "_mt_params",
    "_mt_values",
    "_mt_remap",
    "_mt_type",
    "_mt_processor",
)
IGNORED = ("name", "ID", "_description", "_uid", "_fullpath")


def processor_ids(registry: Registry) -> dict[str, list[type[Processor]]]:
    """BT.CPP ID -> the registered processors imported from it, in registration order
    (several share ``Parallel``; their ``btcpp_accepts`` chooses by the attributes)."""
    out: dict[str, list[type[Processor]]] = {}
    for cls in registry.processors():
        for tag in cls.btcpp.ids:
            out.setdefault(tag, []).append(cls)
    return out


def supported_ids(registry: Registry) -> list[str]:
    """The BT.CPP built-ins the importer maps (for the "no equivalent" error)."""
    return sorted((set(processor_ids(registry)) & BTCPP_BUILTINS) | {"SubTree"})


def element_id(el: Elem) -> str:
    """The node ID of an element: its ``ID`` in the explicit form (``<Action ID="X">``),
    else its tag."""
    return el.attrs.get("ID", "") if el.tag in EXPLICIT else el.tag

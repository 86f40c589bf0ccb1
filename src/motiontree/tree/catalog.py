"""Names of the processors and decorators a tree file may use."""

from __future__ import annotations

from collections.abc import Callable

from motiontree.tree import decorators as d
from motiontree.tree import processors as p

#: processor name -> factory (one fresh instance per skill node)
PROCESSORS: dict[str, Callable[[], p.Processor]] = {
    "Sequence": p.Sequence,
    "SerialStar": p.SerialStar,
    "Selector": p.Selector,
    "SelectorStar": p.SelectorStar,
    "ParallelFf": p.ParallelFf,
    "ParallelFs": p.ParallelFs,
    "ParallelFfStar": p.ParallelFfStar,
}

#: decorator name -> (class, {argument: python type}); all arguments are required
DECORATORS: dict[str, tuple[type[d.Decorator], dict[str, type]]] = {
    "Inverter": (d.Inverter, {}),
    "ForceSuccess": (d.ForceSuccess, {}),
    "NoFail": (d.ForceSuccess, {}),
    "Retry": (d.Retry, {"attempts": int}),
    "Repeat": (d.Repeat, {"count": int}),
    "Timeout": (d.Timeout, {"timeout_s": float}),
}

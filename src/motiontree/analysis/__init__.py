"""motiontree.analysis — static enumeration of every motion combination a tree can produce.

Typical use::

    from motiontree.analysis import check_tree, format_table

    report = check_tree(tree)            # a loaded motiontree.tree.Tree
    print(format_table(report))
    report.unsafe                        # combinations with a safety error

A primitive takes part when it declares ``motion_contributions(params)`` (see
:mod:`motiontree.analysis.protocol`); ``docs/analysis.md`` states what is proven.
"""

from motiontree.analysis.check import CheckReport, Combination, Finding, check_tree
from motiontree.analysis.enumerate import Enumerator
from motiontree.analysis.errors import AnalysisError, LibraryError
from motiontree.analysis.protocol import (
    MotionPrimitive,
    contributions_of,
    is_motion_primitive,
    tick_statuses_of,
    written_params_of,
)
from motiontree.analysis.report import format_table, key_parameters, to_json

__all__ = [
    "AnalysisError",
    "CheckReport",
    "Combination",
    "Enumerator",
    "Finding",
    "LibraryError",
    "MotionPrimitive",
    "check_tree",
    "contributions_of",
    "format_table",
    "is_motion_primitive",
    "key_parameters",
    "tick_statuses_of",
    "to_json",
    "written_params_of",
]

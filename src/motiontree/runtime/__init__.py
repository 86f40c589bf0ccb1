"""motiontree.runtime — task files and the one closed-loop runner (docs/tasks.md).

:func:`load_task` reads and validates a task file; :class:`Run` builds a run of it from a
:class:`RunSpec` (robot, variant, seed, params, a fault) and runs it once; the outputs
module writes the recording and the plot. Every trial, sweep, drill and the demo use it.
"""

from motiontree.runtime.run import (
    HOLD_AFTER_STOP_S,
    Run,
    RunResult,
    RunSpec,
    RunSpecError,
    run_task,
    shipped_tasks,
    task_path,
    tree_of,
)
from motiontree.runtime.task import TaskFileError, load_task
from motiontree.runtime.task_model import Task

__all__ = [
    "HOLD_AFTER_STOP_S",
    "Run",
    "RunResult",
    "RunSpec",
    "RunSpecError",
    "Task",
    "TaskFileError",
    "load_task",
    "run_task",
    "shipped_tasks",
    "task_path",
    "tree_of",
]

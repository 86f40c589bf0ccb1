"""motiontree.tasks.piston: the paper's piston insertion (§IV) as a skill library and tree.

    from motiontree.tasks.piston import TrialSpec, run_trial, load_insert_tree

    result = run_trial(TrialSpec(experiment="C", misalignment_mm=3.0, robot="gantry"))
    result.success, result.skills

See docs/piston.md. The simulator is imported only when a trial is built, so the tree, the
primitives and the world model work without MuJoCo.
"""

from motiontree.tasks.piston.errors import ExperimentSpecError, PistonTaskError
from motiontree.tasks.piston.experiment import Trial, TrialResult, TrialSpec, run_trial
from motiontree.tasks.piston.faults import PISTON_FAULTS
from motiontree.tasks.piston.limits import piston_safety_limits
from motiontree.tasks.piston.tree import (
    EXPERIMENTS,
    INSERT_TREE_PATH,
    SKILL_NAMES,
    insert_document,
    load_insert_tree,
)
from motiontree.tasks.piston.world import InsertGeometry, TaskWorld

__all__ = [
    "EXPERIMENTS",
    "INSERT_TREE_PATH",
    "PISTON_FAULTS",
    "SKILL_NAMES",
    "ExperimentSpecError",
    "InsertGeometry",
    "PistonTaskError",
    "TaskWorld",
    "Trial",
    "TrialResult",
    "TrialSpec",
    "insert_document",
    "load_insert_tree",
    "piston_safety_limits",
    "run_trial",
]

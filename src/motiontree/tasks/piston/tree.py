"""Loading the Insert tree (``insert.yaml``) for experiment A, B or C of §IV-C.

One tree file serves all three experiments: the file's ``Config`` Parallel lists Branch 1,
2 and 3 in order, and :func:`load_insert_tree` keeps the first 1 (A), 2 (B) or 3 (C) of them
before the tree is built, so what runs is exactly the file, minus whole branches. Tree-level
params (thresholds, ``base``) can be overridden without editing the file.

Example::

    tw = TaskWorld(InsertGeometry(), target_estimate_m=(0.55, 0.0, 0.25))
    tree = load_insert_tree("B", world=tw.world, params={"force_threshold_n": 12.0})
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any, Literal

from motiontree.skills import standard_registry
from motiontree.tasks.piston.errors import ExperimentSpecError
from motiontree.tree import Tree, TreeDefinitionError, build_tree
from motiontree.tree.yaml_marks import load_yaml

Experiment = Literal["A", "B", "C"]
EXPERIMENTS: tuple[Experiment, ...] = ("A", "B", "C")
BRANCHES_OF: dict[str, int] = {"A": 1, "B": 2, "C": 3}
INSERT_TREE_PATH = Path(__file__).with_name("insert.yaml")
SKILL_NAMES = ("Insert", "Align", "Push", "Done", "Shake", "CheckCollision")
"""The skills of Fig. 6 reported as "active" (recordings, plots, results)."""


def check_experiment(experiment: str) -> Experiment:
    """``experiment`` as an :data:`Experiment`, or :class:`ExperimentSpecError`."""
    if experiment not in BRANCHES_OF:
        raise ExperimentSpecError("experiment", f"must be one of A, B, C; got {experiment!r}")
    return experiment  # type: ignore[return-value]


def insert_document(
    experiment: str = "C",
    *,
    path: str | Path = INSERT_TREE_PATH,
    params: Mapping[str, Any] | None = None,
) -> Any:
    """The parsed tree document for ``experiment`` (line numbers kept for errors)."""
    n = BRANCHES_OF[check_experiment(experiment)]
    p = Path(path)
    try:
        doc = load_yaml(p.read_text(encoding="utf-8"))
    except OSError as e:
        raise TreeDefinitionError(f"cannot read tree file: {e.strerror}", file=str(p)) from None
    try:
        config = next(c for c in doc["tree"]["children"] if c.get("name") == "Config")
    except (KeyError, TypeError, AttributeError, StopIteration):
        raise TreeDefinitionError(
            "the Insert tree needs a child named Config",
            file=str(p),
            node_path="Insert",
            field="children",
        ) from None
    kids = config["children"]
    if len(kids) < n:
        raise TreeDefinitionError(
            f"experiment {experiment} needs {n} branches, file has {len(kids)}",
            file=str(p),
            node_path="Insert/Config",
            field="children",
        )
    del kids[n:]
    if hasattr(kids, "item_lines"):  # keep the loader's line bookkeeping consistent
        kids.item_lines = kids.item_lines[:n]
    for key, value in (params or {}).items():
        decl = doc.get("params", {}).get(key)
        if decl is None:
            raise TreeDefinitionError(
                f"unknown tree param {key!r}", file=str(p), field=f"params.{key}"
            )
        if isinstance(decl, dict):
            decl["default"] = value
        else:
            doc["params"][key] = {"type": decl, "default": value}
    return doc


def load_insert_tree(
    experiment: str = "C",
    *,
    world: Any = None,
    params: Mapping[str, Any] | None = None,
    path: str | Path = INSERT_TREE_PATH,
) -> Tree:
    """Build the Insert tree of ``experiment`` over ``world`` (validated on load)."""
    doc = insert_document(experiment, path=path, params=params)
    return build_tree(doc, standard_registry(), file=str(path), world=world)

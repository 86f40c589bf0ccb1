"""``motiontree check TREE_FILE``: validate a tree and judge every motion combination.

TREE_FILE is a tree file (YAML or BehaviorTree.CPP XML), or a task (a shipped task's name,
``piston``, ``polish``, or a task file): then its tree is checked as a run would load it
(``--variant``, default the task's), over the task's world and with its platform.

Exit status: 0 every combination is safe (warnings allowed), 1 some combination is unsafe,
2 the file is invalid (load errors, a malformed motion contribution, a bad option).
"""

from __future__ import annotations

import argparse
import functools
import json
import math
import sys
from typing import Any

from motiontree.analysis.check import check_tree
from motiontree.analysis.errors import AnalysisError, LibraryError
from motiontree.analysis.library import load_with_libraries, world_from
from motiontree.analysis.report import format_table, to_json
from motiontree.motion import MotionConfigError, Platform
from motiontree.runtime.task import TaskFileError
from motiontree.tree import TreeDefinitionError

EXIT_SAFE, EXIT_UNSAFE, EXIT_INVALID = 0, 1, 2


def add_loading_options(p: argparse.ArgumentParser, *, tree: bool = False) -> None:
    """``--library`` and ``--world``, shared by check / render / btcpp; ``--tree ID`` (the
    BehaviorTree of a BT.CPP file with several) where ``tree``."""
    p.add_argument(
        "--library",
        action="append",
        metavar="MODULE[:ATTR]",
        help="primitive registry to resolve names with (repeatable); default: the "
        "standard skill library (motiontree.skills:standard_registry)",
    )
    p.add_argument(
        "--world",
        default=None,
        metavar="none|TASK|FILE.ttl",
        help="world model to validate conditions against: a task's (a shipped task's name "
        "or a task file) or a Turtle scene (default: none)",
    )
    if tree:
        p.add_argument(
            "--tree",
            metavar="ID",
            default=None,
            help="(BT.CPP XML) the BehaviorTree to load, where the file has several "
            "(default: its main_tree_to_execute, or its only tree)",
        )


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "check",
        help="enumerate every reachable motion combination of a tree and judge it",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument(
        "tree_file", help="tree file (YAML, or BehaviorTree.CPP XML), or a task (name or file)"
    )
    p.add_argument("--variant", default=None, help="the task's variant (with a task)")
    p.add_argument(
        "--json", action="store_true", help="print one JSON object (last line) instead of the table"
    )
    p.add_argument(
        "--mass-kg",
        type=float,
        default=None,
        help=f"apparent Cartesian mass m of the platform (default: the task's, else "
        f"{Platform().mass_kg})",
    )
    p.add_argument(
        "--inertia-kgm2",
        type=float,
        default=None,
        help=f"rotational inertia I of the platform (default: the task's, else "
        f"{Platform().inertia_kgm2})",
    )
    add_loading_options(p, tree=True)
    p.set_defaults(func=run)


def is_task(spec: str) -> bool:
    """Is ``spec`` a task (a shipped task's name, or a YAML file with ``task:`` and
    ``tree:`` at its top) rather than a tree file?"""
    from pathlib import Path

    from motiontree.runtime.run import shipped_tasks

    if spec in shipped_tasks():
        return True
    p = Path(spec)
    if p.is_dir():
        return (p / "task.yaml").is_file()
    if p.suffix not in (".yaml", ".yml") or not p.is_file():
        return False
    head = p.read_text(encoding="utf-8", errors="replace")[:65536]
    tops = {line.split(":", 1)[0] for line in head.splitlines() if line[:1].isalpha()}
    return {"task", "tree"} <= tops


def task_world(spec: str) -> Any:
    """The controller world of a task (its objects and ontology; estimated objects at the
    origin — a world for validating names and classes, not a run's poses)."""
    from motiontree.runtime import load_task, task_path
    from motiontree.runtime.run import controller_world, task_env

    task = load_task(task_path(spec))
    est = {o.label: (0.0, 0.0, 0.0) for o in task.objects if o.estimate is not None}
    return controller_world(task, task_env(task), est).model


def world_of(spec: str | None) -> Any:
    """``--world``: none, a task's world, or a Turtle scene."""
    if spec is not None and spec not in ("none",) and not spec.endswith((".ttl", ".turtle")):
        if is_task(spec):
            return task_world(spec)
        raise LibraryError(
            f"--world {spec}: expected 'none', a task (one of the shipped tasks or a task "
            "file) or a .ttl scene file"
        )
    return world_from(spec)


def load_any(
    path: str,
    libraries: list[str] | None,
    world_spec: str | None,
    variant: str | None = None,
    *,
    tree: str | None = None,
) -> Any:
    """Load a task's tree, YAML with the loader, or ``.xml`` through the BehaviorTree.CPP
    importer (``tree``: which of its BehaviorTrees; only for XML)."""
    if tree is not None and not path.endswith(".xml"):
        raise LibraryError("--tree: picks a BehaviorTree of a BT.CPP XML file")
    if is_task(path):
        from motiontree.runtime.run import tree_of

        if libraries:
            raise LibraryError("--library: a task names its own libraries (tree.library)")
        return tree_of(path, variant=variant)[0]
    world = world_of(world_spec)
    if path.endswith(".xml"):
        from motiontree.interop.btcpp_import import load_btcpp

        loader = functools.partial(load_btcpp, tree=tree) if tree is not None else load_btcpp
        return load_with_libraries(path, libraries, world=world, loader=loader)
    return load_with_libraries(path, libraries, world=world)


def platform_of(args: argparse.Namespace) -> Platform:
    """The platform: the options, else the task's ``platform`` section, else defaults."""
    base: dict[str, float] = {}
    if is_task(args.tree_file):
        from motiontree.runtime import load_task, task_path

        base = {k: float(v) for k, v in load_task(task_path(args.tree_file)).platform.items()}
    if args.mass_kg is not None:
        base["mass_kg"] = args.mass_kg
    if args.inertia_kgm2 is not None:
        base["inertia_kgm2"] = args.inertia_kgm2
    return Platform(**base)  # type: ignore[arg-type]


def _plain(v: Any) -> Any:
    if isinstance(v, float) and not math.isfinite(v):
        return str(v)
    if isinstance(v, dict):
        return {k: _plain(x) for k, x in v.items()}
    if isinstance(v, list | tuple):
        return [_plain(x) for x in v]
    return v


def run(args: argparse.Namespace) -> int:
    try:
        platform = platform_of(args)
        tree = load_any(args.tree_file, args.library, args.world, args.variant, tree=args.tree)
        report = check_tree(tree, platform=platform)
    except (
        TreeDefinitionError,
        AnalysisError,
        LibraryError,
        MotionConfigError,
        TaskFileError,
    ) as e:
        if args.json:
            print(
                json.dumps(
                    {"file": args.tree_file, "error": str(e), "combinations": [], "unsafe": 0}
                )
            )
        print(f"motiontree check: invalid: {e}", file=sys.stderr)
        return EXIT_INVALID
    if args.json:
        print(json.dumps(_plain(to_json(report))))
    else:
        print(format_table(report))
    return EXIT_UNSAFE if report.unsafe else EXIT_SAFE

"""The `motiontree` command: one sub-command per module in `motiontree.commands`.

Each module there defines ``register(subparsers)`` which adds its sub-parser and sets
``func`` (taking the parsed ``argparse.Namespace`` and returning an exit status). A module
that fails to import (a missing optional dependency) is reported, never hidden.
"""

from __future__ import annotations

import argparse
import importlib
import pkgutil
import sys

from motiontree import commands


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="motiontree",
        description="Extended Behavior Trees that superpose motion primitives into one "
        "motion generator.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for info in sorted(pkgutil.iter_modules(commands.__path__), key=lambda m: m.name):
        if info.name.startswith("_"):
            continue
        module = importlib.import_module(f"motiontree.commands.{info.name}")
        module.register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    # commands that run a task take the task's own options too (its params, its variant
    # option): they are read once the task file is loaded, so they are parsed there
    args, extra = parser.parse_known_args(argv)
    if extra and not getattr(args, "takes_task_options", False):
        parser.error(f"unrecognized arguments: {' '.join(extra)}")
    args.task_options = extra
    if getattr(args, "func", None) is None:
        parser.print_help()
        return 0
    status: int = args.func(args)
    return status


if __name__ == "__main__":
    sys.exit(main())

"""``motiontree check TREE_FILE``: validate a tree and judge every motion combination.

Exit status: 0 every combination is safe (warnings allowed), 1 some combination is unsafe,
2 the file is invalid (load errors, a malformed motion contribution, a bad option).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from typing import Any

from motiontree.analysis.check import check_tree
from motiontree.analysis.errors import AnalysisError, LibraryError
from motiontree.analysis.library import load_with_libraries, world_from
from motiontree.analysis.report import format_table, to_json
from motiontree.motion import MotionConfigError, Platform
from motiontree.tree import TreeDefinitionError

EXIT_SAFE, EXIT_UNSAFE, EXIT_INVALID = 0, 1, 2


def add_loading_options(p: argparse.ArgumentParser) -> None:
    """``--library`` and ``--world``, shared by check / render / btcpp."""
    p.add_argument(
        "--library",
        action="append",
        metavar="MODULE[:ATTR]",
        help="primitive registry to resolve names with (repeatable); default: the "
        "piston library, then the tree examples",
    )
    p.add_argument(
        "--world",
        default=None,
        metavar="none|piston|FILE.ttl",
        help="world model to validate conditions against (default: none)",
    )


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "check",
        help="enumerate every reachable motion combination of a tree and judge it",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("tree_file", help="tree file (YAML, or BehaviorTree.CPP XML)")
    p.add_argument(
        "--json", action="store_true", help="print one JSON object (last line) instead of the table"
    )
    p.add_argument(
        "--mass-kg",
        type=float,
        default=Platform().mass_kg,
        help="apparent Cartesian mass m of the platform (default %(default)s)",
    )
    p.add_argument(
        "--inertia-kgm2",
        type=float,
        default=Platform().inertia_kgm2,
        help="rotational inertia I of the platform (default %(default)s)",
    )
    add_loading_options(p)
    p.set_defaults(func=run)


def load_any(path: str, libraries: list[str] | None, world_spec: str | None) -> Any:
    """Load YAML with the loader, or ``.xml`` through the BehaviorTree.CPP importer."""
    world = world_from(world_spec)
    if path.endswith(".xml"):
        from motiontree.interop.btcpp_import import load_btcpp

        return load_with_libraries(path, libraries, world=world, loader=load_btcpp)
    return load_with_libraries(path, libraries, world=world)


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
        platform = Platform(mass_kg=args.mass_kg, inertia_kgm2=args.inertia_kgm2)
        tree = load_any(args.tree_file, args.library, args.world)
        report = check_tree(tree, platform=platform)
    except (TreeDefinitionError, AnalysisError, LibraryError, MotionConfigError) as e:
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

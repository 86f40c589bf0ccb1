"""``motiontree render TREE_FILE -o out.svg|png|pdf|dot``: the tree in the paper's notation.

With ``--recording FILE.mcap --at SECONDS`` every node is coloured by its status at the last
tick at or before that time of the recording. Exit status: 0 written, 2 invalid input (tree
file, recording, time) or the picture cannot be produced (``dot`` missing for svg/png).
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

from motiontree.analysis.errors import LibraryError
from motiontree.commands.check import add_loading_options, load_any
from motiontree.record.render import RenderError, render_tree
from motiontree.tree import TreeDefinitionError


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "render",
        help="draw a tree with Graphviz (optionally coloured by a recording)",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("tree_file", help="tree file (YAML, or BehaviorTree.CPP XML)")
    p.add_argument(
        "-o",
        "--output",
        required=True,
        metavar="OUT",
        help="output file: .svg, .png, .pdf (need Graphviz 'dot') or .dot",
    )
    p.add_argument("--recording", metavar="FILE.mcap", help="colour nodes by this recording")
    p.add_argument(
        "--at",
        type=float,
        metavar="SECONDS",
        help="simulation time of the recording to show (with --recording)",
    )
    add_loading_options(p, tree=True)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    if (args.recording is None) != (args.at is None):
        print("motiontree render: --recording and --at go together", file=sys.stderr)
        return 2
    try:
        tree = load_any(args.tree_file, args.library, args.world, tree=args.tree)
        statuses = None
        title = None
        if args.recording is not None:
            from motiontree.record import RecordingError, status_at

            try:
                statuses = status_at(args.recording, args.at)
            except (RecordingError, OSError) as e:
                print(f"motiontree render: {e}", file=sys.stderr)
                return 2
            unknown = sorted(set(statuses) - set(tree.paths()))
            if unknown:
                print(
                    f"motiontree render: warning: the recording has nodes not in the tree: "
                    f"{unknown[:5]}",
                    file=sys.stderr,
                )
            title = f"{args.recording} at t = {args.at:g} s"
        out = render_tree(tree, args.output, statuses=statuses, title=title)
    except (TreeDefinitionError, LibraryError, RenderError) as e:
        print(f"motiontree render: {e}", file=sys.stderr)
        return 2
    print(f"wrote {out}")
    return 0

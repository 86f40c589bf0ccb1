"""``motiontree btcpp export|import``: BehaviorTree.CPP v4 XML (Groot2 opens the export).

``export TREE_FILE [-o out.xml]`` writes the tree as BT.CPP v4 XML with a TreeNodesModel.
``import FILE.xml`` validates an XML file against the primitive library and prints the
tree it maps onto (node paths, processors); ``-o out.yaml`` converts it to a motiontree tree
file, ``-o out.xml`` writes it back out normalised.
Exit status: 0 done, 2 invalid input (with file, line, element and port).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from motiontree.analysis.errors import LibraryError
from motiontree.analysis.library import merge, registry_from
from motiontree.commands.check import add_loading_options, load_any
from motiontree.interop import export_btcpp
from motiontree.interop.yaml_export import tree_to_yaml
from motiontree.tree import Registry, Tree, TreeDefinitionError


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "btcpp",
        help="export to / import from BehaviorTree.CPP v4 XML",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    sub = p.add_subparsers(dest="btcpp_command", metavar="export|import", required=True)
    ex = sub.add_parser("export", help="write a tree as BT.CPP v4 XML")
    ex.add_argument("tree_file", help="tree file (YAML)")
    ex.add_argument("-o", "--output", metavar="OUT.xml", help="output file (default: stdout)")
    add_loading_options(ex)
    ex.set_defaults(func=run_export)
    im = sub.add_parser("import", help="validate BT.CPP v4 XML and show the mapped tree")
    im.add_argument("xml_file", help="BehaviorTree.CPP v4 XML file")
    im.add_argument(
        "-o",
        "--output",
        metavar="OUT.xml",
        help="write the imported tree back as normalised BT.CPP XML",
    )
    add_loading_options(im)
    im.set_defaults(func=run_import)


def _registry(libraries: list[str] | None, tree: Tree) -> Registry | None:
    """The registry to name primitives by (the given libraries, else class names)."""
    if libraries:
        return merge([registry_from(s) for s in libraries])
    return None


def _write(text: str, output: str | None, command: str) -> int:
    """Write ``text`` to ``output`` (stdout when ``None``); the exit status."""
    if output is None:
        sys.stdout.write(text)
        return 0
    try:
        Path(output).write_text(text, encoding="utf-8")
    except OSError as e:  # a missing folder, a read-only file: invalid input, exit 2
        print(
            f"motiontree btcpp {command}: {output}: cannot write: {e.strerror or e}",
            file=sys.stderr,
        )
        return 2
    print(f"wrote {output}")
    return 0


def run_export(args: argparse.Namespace) -> int:
    try:
        tree = load_any(args.tree_file, args.library, args.world)
        text = export_btcpp(tree, registry=_registry(args.library, tree))
    except (TreeDefinitionError, LibraryError, ValueError) as e:
        print(f"motiontree btcpp export: {e}", file=sys.stderr)
        return 2
    return _write(text, args.output, "export")


def run_import(args: argparse.Namespace) -> int:
    path = str(args.xml_file)
    if not path.endswith(".xml"):
        print(f"motiontree btcpp import: {path}: expected a .xml file", file=sys.stderr)
        return 2
    out = args.output or ""
    try:
        tree = load_any(path, args.library, args.world)
        reg = _registry(args.library, tree)
        if out.endswith((".yaml", ".yml")):
            text = tree_to_yaml(tree, registry=reg)
        elif out and not out.endswith(".xml"):
            raise ValueError(f"{out}: expected a .yaml or .xml output file")
        else:
            text = export_btcpp(tree, registry=reg)
    except (TreeDefinitionError, LibraryError, ValueError) as e:
        print(f"motiontree btcpp import: {e}", file=sys.stderr)
        return 2
    if args.output:
        return _write(text, args.output, "import")
    for info in tree.info():
        depth = info.path.count("/")
        what = info.processor or info.kind
        print(f"{'  ' * depth}{info.name}  [{what}]")
    return 0

"""``motiontree btcpp export|import|stubs``: BehaviorTree.CPP v4 XML (Groot2 opens the export).

``export TREE_FILE [-o out.xml]`` writes the tree as BT.CPP v4 XML with a TreeNodesModel.
``import FILE.xml`` validates an XML file against the primitive library and prints the
tree it maps onto (node paths, processors); ``-o out.yaml`` converts it to a motiontree tree
file, ``-o out.xml`` writes it back out; ``--tree ID`` imports that BehaviorTree of a
document of several; ``--stubs`` stands in for the nodes the library lacks.
``stubs FILE.xml|MODEL.xml`` lists the stubs a file needs (from its TreeNodesModel and the
ports it uses) and, for a file with trees, imports it with them.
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
    sub = p.add_subparsers(dest="btcpp_command", metavar="export|import|stubs", required=True)
    ex = sub.add_parser("export", help="write a tree as BT.CPP v4 XML")
    ex.add_argument("tree_file", help="tree file (YAML)")
    ex.add_argument("-o", "--output", metavar="OUT.xml", help="output file (default: stdout)")
    add_loading_options(ex, tree=True)
    ex.set_defaults(func=run_export)
    im = sub.add_parser("import", help="validate BT.CPP v4 XML and show the mapped tree")
    im.add_argument("xml_file", help="BehaviorTree.CPP v4 XML file")
    im.add_argument(
        "-o",
        "--output",
        metavar="OUT.xml",
        help="write the imported tree back as normalised BT.CPP XML",
    )
    im.add_argument("--tree", metavar="ID", help="the BehaviorTree to import (several in the file)")
    im.add_argument(
        "--stubs",
        action="store_true",
        help="stub the nodes neither the library nor BT.CPP provides (btcpp stubs lists them)",
    )
    add_loading_options(im)
    im.set_defaults(func=run_import)
    st = sub.add_parser("stubs", help="the stub nodes a BT.CPP file needs, and the file with them")
    st.add_argument("xml_file", help="BehaviorTree.CPP v4 XML file, or a TreeNodesModel file")
    st.add_argument("--tree", metavar="ID", help="the BehaviorTree to import (several in the file)")
    add_loading_options(st)
    st.set_defaults(func=run_stubs)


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
        tree = load_any(args.tree_file, args.library, args.world, tree=args.tree)
        text = export_btcpp(tree, registry=_registry(args.library, tree))
    except (TreeDefinitionError, LibraryError, ValueError) as e:
        print(f"motiontree btcpp export: {e}", file=sys.stderr)
        return 2
    return _write(text, args.output, "export")


def _load_xml(args: argparse.Namespace, stubs: bool = False) -> Tree:
    """The XML file of ``args`` with ``--tree`` and (``--stubs``) stubs."""
    from motiontree.commands.check import world_of
    from motiontree.interop.btcpp_import import load_btcpp
    from motiontree.interop.btcpp_stubs import stub_registry

    if not (stubs or args.stubs) and not args.tree:
        return load_any(str(args.xml_file), args.library, args.world)
    base = merge([registry_from(s) for s in args.library]) if args.library else Registry()
    reg = stub_registry(Path(args.xml_file), base) if stubs or args.stubs else base
    return load_btcpp(args.xml_file, reg, world=world_of(args.world), tree=args.tree)


def run_stubs(args: argparse.Namespace) -> int:
    from motiontree.interop.btcpp_import import read_xml
    from motiontree.interop.btcpp_stubs import stub_specs

    path = Path(args.xml_file)
    try:
        base = merge([registry_from(s) for s in args.library]) if args.library else None
        specs = stub_specs(path, base)
        has_trees = "<BehaviorTree" in read_xml(path)
        tree = _load_xml(args, stubs=True) if has_trees else None
    except (TreeDefinitionError, LibraryError, ValueError) as e:
        print(f"motiontree btcpp stubs: {e}", file=sys.stderr)
        return 2
    for nid, (kind, ports) in sorted(specs.items()):
        print(f"{kind:9} {nid}" + (f"  ports: {', '.join(ports)}" if ports else ""))
    if tree is not None:
        n = sum(1 for _ in tree.nodes())
        print(f"{path}: imports with {len(specs)} stubs ({n} nodes)")
    return 0


def run_import(args: argparse.Namespace) -> int:
    path = str(args.xml_file)
    if not path.endswith(".xml"):
        print(f"motiontree btcpp import: {path}: expected a .xml file", file=sys.stderr)
        return 2
    out = args.output or ""
    try:
        tree = _load_xml(args)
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

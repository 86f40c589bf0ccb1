"""``motiontree demo``: experiment C at ~3 mm on the iiwa, with every output in one folder.

Writes into ``--out`` (default ``out/demo``): ``fig8.png`` (errors to the true target, force,
active skills), ``tree.png`` / ``tree.dot`` / ``tree.txt`` (the Insert tree), ``demo.mcap``
(the recording, readable in Foxglove), ``summary.json`` and ``summary.md``. The tree
picture is drawn in the paper's notation by Graphviz's ``dot``; without it the demo says so
and leaves the ``.dot`` source and the text picture.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from motiontree.commands.run import add_trial_arguments, spec_from_args


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "demo", help="run the piston demo (experiment C, ~3 mm, iiwa)", description=__doc__
    )
    p.add_argument("--out", default="out/demo", help="output directory (default out/demo)")
    add_trial_arguments(p)
    p.set_defaults(func=handler)


def summary_markdown(summary: dict[str, Any], tree_text: str) -> str:
    s = summary
    t = f"{s['time_s']:.2f} s" if s["time_s"] is not None else "-"
    spec = s["spec"]
    return (
        f"# motiontree demo: piston insertion, experiment {spec['experiment']}\n\n"
        f"Robot {spec['robot']}, misalignment {spec['misalignment_mm']:g} mm at "
        f"{spec['direction_deg']}°, seed {spec['seed']}.\n\n"
        f"| result | value |\n|---|---|\n"
        f"| success | {s['success']} |\n| time to success | {t} |\n"
        f"| max sensed force | {s['max_force_n']:.0f} N at 1 kHz (impact peaks), "
        f"{s['max_force_tick_n']:.0f} N at the tree ticks |\n"
        f"| skills activated | {', '.join(s['skills'])} |\n"
        f"| simulated / wall time | {s['sim_time_s']:.2f} s / {s['wall_time_s']:.2f} s |\n"
        f"| real-time factor | {s['real_time_factor']:.1f}x |\n"
        f"| raw_step_ratio | {s['raw_step_ratio']:.2f} |\n\n"
        f"![Fig. 8-style plot](fig8.png)\n\n![Insert tree](tree.png)\n\n"
        f"```\n{tree_text}```\n"
    )


def handler(args: argparse.Namespace) -> int:
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    from motiontree.record.render import RenderError, render_tree
    from motiontree.tasks.piston.picture import tree_text
    from motiontree.tasks.piston.session import run_with_outputs
    from motiontree.tasks.piston.tree import load_insert_tree

    spec = spec_from_args(args)
    if spec.direction_deg is None:
        spec = type(spec)(**{**spec.__dict__, "direction_deg": 45.0})
    result, _ = run_with_outputs(spec, record_path=out / "demo.mcap", plot_path=out / "fig8.png")
    tree = load_insert_tree(spec.experiment)
    text = tree_text(tree)
    (out / "tree.txt").write_text(text, encoding="utf-8")
    render_tree(tree, out / "tree.dot")
    pictures = "tree.png, tree.dot"
    try:
        render_tree(tree, out / "tree.png")
    except RenderError as e:  # no Graphviz `dot`: the .dot source and text picture remain
        print(f"motiontree demo: no tree.png: {e}", file=sys.stderr)
        pictures = "tree.dot"
    summary = result.summary()
    (out / "summary.json").write_text(json.dumps(summary, indent=1), encoding="utf-8")
    (out / "summary.md").write_text(summary_markdown(summary, text), encoding="utf-8")
    print(summary_markdown(summary, text))
    print(f"wrote fig8.png, {pictures}, tree.txt, demo.mcap, summary.json, summary.md to {out}")
    return 0  # the demo worked even when the insertion failed: its outputs say which

"""``motiontree demo``: the piston task, experiment C at 3 mm on the iiwa, outputs in one folder.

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

from motiontree.commands.run import add_run_arguments, spec_from_args

DEMO_PARAMS = {"misalignment_mm": 3.0, "direction_deg": 45.0}
"""The demo's situation unless the command line says otherwise: 3 mm at 45°."""


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "demo", help="run the piston demo (experiment C, 3 mm, iiwa)", description=__doc__
    )
    p.add_argument("--out", default="out/demo", help="output directory (default out/demo)")
    p.add_argument("--task", default="piston", help=argparse.SUPPRESS)
    add_run_arguments(p)
    p.set_defaults(func=handler, takes_task_options=True)


def summary_markdown(summary: dict[str, Any], tree_text: str) -> str:
    s = summary
    t = f"{s['time_s']:.2f} s" if s["time_s"] is not None else "-"
    tm = s["timing"]
    params = ", ".join(f"{k} {v}" for k, v in s["params"].items())
    return (
        f"# motiontree demo: {s['task']}, {s['variant']}\n\n"
        f"Robot {s['robot']}, {params}, seed {s['spec']['seed']}.\n\n"
        f"| result | value |\n|---|---|\n"
        f"| success | {s['success']} |\n| time to success | {t} |\n"
        f"| ended | {s['ended']} ({s['failure_mode']}) |\n"
        f"| max sensed force | {s['max_force_n']:.0f} N at 1 kHz (impact peaks), "
        f"{s['max_force_tick_n']:.0f} N at the tree ticks |\n"
        f"| skills activated | {', '.join(s['skills'])} |\n"
        f"| simulated / wall time | {s['sim_time_s']:.2f} s / {tm['wall_time_s']:.2f} s |\n"
        f"| real-time factor | {tm['real_time_factor']:.1f}x |\n"
        f"| raw_step_ratio | {tm['raw_step_ratio']:.2f} |\n\n"
        f"![Fig. 8-style plot](fig8.png)\n\n![Insert tree](tree.png)\n\n"
        f"```\n{tree_text}```\n"
    )


def handler(args: argparse.Namespace) -> int:
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    from dataclasses import replace

    from motiontree.record.render import RenderError, render_tree
    from motiontree.record.text import tree_text
    from motiontree.runtime.outputs import run_with_outputs

    spec, _ = spec_from_args(args, getattr(args, "task_options", []))
    spec = replace(spec, params={**DEMO_PARAMS, **spec.params}, robot=spec.robot or "iiwa")
    result, _, run = run_with_outputs(
        spec, record_path=out / "demo.mcap", plot_path=out / "fig8.png"
    )
    tree = run.tree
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

"""The monitor page replaying a recording (``motiontree view RECORDING.mcap``).

The page is the live one, with every frame in its ``hello`` and a time slider. The tree
is rebuilt from the task file and variant named in the recording's metadata (with the
task's default params: a tree param set on the command line is not recorded); when that
file cannot be loaded the page draws an outline of the recorded node paths instead.
Nothing can be commanded: there is no run.

Example::

    server = replay_server("run.mcap", port=8000).start()
    print(server.url)
"""

from __future__ import annotations

import logging
import secrets
from pathlib import Path
from typing import Any

from motiontree.monitor.errors import MonitorError
from motiontree.monitor.server import MonitorServer
from motiontree.monitor.view import (
    PLOTS,
    View,
    charts_for,
    describe_nodes,
    nodes_from_paths,
    parse_params,
    tick_frame,
    tree_svg,
)
from motiontree.record import Recording, RecordingError, read_recording

log = logging.getLogger("motiontree.monitor")


def _task_tree(meta: dict[str, str]) -> tuple[Any, Any]:
    """(task, tree) of a recording's metadata, or (None, None) with the reason logged."""
    from motiontree.runtime import TaskFileError, load_task, tree_of
    from motiontree.tree import TreeDefinitionError

    file = meta.get("task_file")
    if not file or not Path(file).is_file():
        log.warning("view: the recording's task file %r is not here: drawing an outline", file)
        return None, None
    try:
        task = load_task(Path(file))
        variant = meta.get("variant")
        tree, _ = tree_of(task, variant=None if variant in (None, "None") else variant)
    except (TaskFileError, TreeDefinitionError, OSError) as e:
        log.warning("view: cannot rebuild the tree from %s (%s): drawing an outline", file, e)
        return None, None
    return task, tree


def view_of_recording(rec: Recording) -> View:
    """What the page draws of a recording (module docstring)."""
    if not rec.samples:
        raise MonitorError("recording", f"{rec.path}: no complete tick in the recording")
    meta = dict(rec.metadata)
    task, tree = _task_tree(meta)
    params = parse_params(meta.get("params", ""))
    plot, opts = "fig8", {}
    if task is not None and task.plot in PLOTS:
        plot, opts = task.plot, dict(task.plot_options)
    threshold = None
    name = opts.get("force_limit_param")
    if plot == "fig8" and name:
        value = rec.samples[0].blackboard.get(str(name))
        if isinstance(value, int | float) and not isinstance(value, bool):
            threshold = (str(name), float(value))
    asked = params.get(str(opts.get("force_param"))) if plot == "press" else None
    truth_force = opts.get("truth_force") if plot == "press" else None
    charts = charts_for(
        plot,
        threshold=threshold,
        asked_n=asked if isinstance(asked, float) else None,
        truth_force=truth_force,
        safety_limit_n=task.safety.force_limit_n if task is not None else None,
    )
    if tree is not None:
        nodes, svg = describe_nodes(tree), tree_svg(tree)
    else:
        nodes, svg = nodes_from_paths(list(rec.samples[0].statuses)), None
    info = {
        "mode": "replay",
        "recording": rec.path,
        "complete": rec.complete,
        "task": meta.get("task", "?"),
        "robot": meta.get("robot", "?"),
        "variant": None if meta.get("variant") in (None, "None") else meta.get("variant"),
        "seed": meta.get("seed"),
        "params": {k: v for k, v in params.items() if v is not None},
        "fault": meta.get("fault"),
        "skills": list(task.report_skills) if task is not None else [],
        "commands": False,
        "tree_from": "task file (default tree params)" if tree is not None else "recorded paths",
    }
    return View(nodes=nodes, svg=svg, charts=charts, plot=plot, truth_force=truth_force, info=info)


def replay_server(
    path: str | Path, *, bind: str = "127.0.0.1", port: int = 0, allow_remote: bool = False
) -> MonitorServer:
    """The page server of a recording: every tick in the history, nothing to command."""
    try:
        rec = read_recording(path)
    except (RecordingError, OSError) as e:
        raise MonitorError("recording", str(e)) from None
    view = view_of_recording(rec)
    server = MonitorServer(
        view.as_json(), token=secrets.token_hex(16), bind=bind, port=port, allow_remote=allow_remote
    )
    if rec.samples:
        extra = sorted(set(rec.samples[0].statuses) - set(view.paths))
        if extra:
            log.warning("view: the recording has nodes the tree has not: %s", extra[:5])
    for i, sample in enumerate(rec.samples):
        server.history.append(_frame_text(view, i, sample))
    return server


def _frame_text(view: View, index: int, sample: Any) -> str:
    from motiontree.record.schemas import encode_json

    return encode_json(tick_frame(view, index, sample), "view", "tick").decode("utf-8")

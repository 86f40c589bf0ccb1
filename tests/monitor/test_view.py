"""What the page is told: the tree in the paper's notation, the task's charts, one frame
per tick built from the same TickSample the recording stores."""

from __future__ import annotations

import math
import shutil

import pytest

from motiontree.monitor.view import (
    View,
    charts_for,
    describe_nodes,
    nodes_from_paths,
    parse_params,
    tick_frame,
    tree_svg,
)
from motiontree.record.trace import TickSample
from motiontree.runtime import tree_of


def piston_view() -> View:
    tree, _ = tree_of("piston", variant="C")
    return View(describe_nodes(tree), None, charts_for("fig8", safety_limit_n=120.0), "fig8")


def test_the_nodes_carry_the_papers_notation() -> None:
    view = piston_view()
    by_path = {n["path"]: n for n in view.nodes}
    assert view.paths[0] == "Insert" and by_path["Insert"]["parent"] is None
    roles = {r["role"]: r for r in by_path["Insert"]["rows"]}
    assert roles["symbol"]["text"] == "||"  # the root is a parallel
    push = by_path["Insert/Config/Branch1/Push"]
    assert push["kind"] == "primitive" and push["depth"] == 3
    assert any(r["role"] == "fields" and "c_F" in r["text"] for r in push["rows"])
    assert any(r["role"] == "condition" and r["text"].startswith("pre:") for r in push["rows"])


@pytest.mark.skipif(shutil.which("dot") is None, reason="Graphviz 'dot' is not installed")
def test_the_svg_names_every_node_by_its_index() -> None:
    tree, _ = tree_of("piston", variant="C")
    svg = tree_svg(tree)
    assert svg is not None and svg.startswith("<svg")
    for i in range(len(list(tree.nodes()))):
        assert f'id="node&#45;{i}"' in svg


def test_a_frame_aligns_statuses_with_the_nodes_and_gaps_are_nulls() -> None:
    view = piston_view()
    sample = TickSample(
        t_s=0.5,
        statuses={"Insert": "RUNNING", "Insert/Config": "RUNNING", "Unknown/Path": "IDLE"},
        active=("Insert", "Align"),
        wrench=(3.0, 4.0, 0.0, 0.0, 0.0, 0.0),
        motion_config={"k": [1.0, 2.0, 3.0]},
        truth={"error_to_true_target": [0.001, "NaN", -0.002]},
    )
    f = tick_frame(view, 7, sample, safety_events=[{"t_s": 0.5, "kind": "estop", "cause": "x"}])
    assert f["i"] == 7 and f["t_s"] == 0.5
    assert f["statuses"][:2] == ["RUNNING", "RUNNING"] and f["statuses"][2] is None
    assert len(f["statuses"]) == len(view.nodes)
    assert f["values"]["force"] == [5.0]
    assert f["values"]["error"] == [pytest.approx(1.0), None, pytest.approx(-2.0)]
    assert f["safety_events"][0]["kind"] == "estop" and f["active"] == ["Insert", "Align"]


def test_a_press_task_charts_the_normal_force_with_the_true_contact() -> None:
    charts = charts_for("press", asked_n=15.0, truth_force="pad_n", safety_limit_n=100.0)
    assert [c.id for c in charts] == ["force", "error"]
    assert charts[0].limits == {"asked": 15.0, "safety limit": 100.0}
    view = View((), None, charts, "press", truth_force="pad_n")
    s = TickSample(t_s=0.0, wrench=(0.0, 0.0, -14.5, 0, 0, 0), truth={"pad_n": math.inf})
    assert tick_frame(view, 0, s)["values"]["force"] == [-14.5, None]
    with pytest.raises(ValueError, match="unknown plot kind"):
        charts_for("bar")


def test_an_outline_from_recorded_paths_and_params_read_back() -> None:
    nodes = nodes_from_paths(["A", "A/B", "A/B/C"])
    assert [(n["name"], n["parent"], n["depth"]) for n in nodes] == [
        ("A", None, 0),
        ("B", "A", 1),
        ("C", "A/B", 2),
    ]
    assert parse_params("misalignment_mm=3.0, direction_deg=None, mode=fast") == {
        "misalignment_mm": 3.0,
        "direction_deg": None,
        "mode": "fast",
    }

"""``motiontree demo``: every output lands in the out directory."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from motiontree.cli import main

pytestmark = pytest.mark.slow


def test_demo_writes_plot_tree_recording_and_summary(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    pytest.importorskip("mujoco")
    out = tmp_path / "demo"
    assert (
        main(
            [
                "demo",
                "--out",
                str(out),
                "--robot",
                "gantry",
                "--misalignment-mm",
                "0.5",
                "--time-limit-s",
                "4",
                "--seed",
                "0",
            ]
        )
        == 0
    )
    has_dot = shutil.which("dot") is not None
    assert (out / "tree.png").exists() == has_dot  # the paper-notation picture needs Graphviz
    captured = capsys.readouterr()
    assert has_dot or "no tree.png" in captured.err
    for name in (
        "fig8.png",
        "tree.dot",
        "tree.txt",
        "demo.mcap",
        "summary.json",
        "summary.md",
    ):
        assert (out / name).stat().st_size > 0, name
    summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    assert summary["variant"] == "C" and summary["params"]["direction_deg"] == 45.0
    assert summary["params"]["misalignment_mm"] == 0.5  # the command line over the demo's 3 mm
    assert "CheckCollision" in (out / "tree.txt").read_text(encoding="utf-8")
    assert "digraph" in (out / "tree.dot").read_text(encoding="utf-8")
    assert "real-time factor" in captured.out

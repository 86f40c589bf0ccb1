"""``motiontree demo``: every output lands in the out directory; the fallback works."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from motiontree.cli import main
from motiontree.commands import demo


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
    for name in (
        "fig8.png",
        "tree.png",
        "tree.dot",
        "tree.txt",
        "demo.mcap",
        "summary.json",
        "summary.md",
    ):
        assert (out / name).stat().st_size > 0, name
    summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    assert summary["spec"]["experiment"] == "C" and summary["spec"]["direction_deg"] == 45.0
    assert "CheckCollision" in (out / "tree.txt").read_text(encoding="utf-8")
    assert "digraph" in (out / "tree.dot").read_text(encoding="utf-8")
    assert "real-time factor" in capsys.readouterr().out


def test_fallback_runs_the_tree_example(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert demo._fallback(tmp_path, "no mujoco") == 0
    text = (tmp_path / "example.txt").read_text(encoding="utf-8")
    assert "tick" in text and "active=" in text
    assert "simulator unavailable" in capsys.readouterr().err

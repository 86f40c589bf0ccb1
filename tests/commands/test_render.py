"""`motiontree render`: dot/svg output, colouring by a recording, errors."""

from __future__ import annotations

from pathlib import Path

import pytest

from motiontree.cli import main
from motiontree.record import McapRecorder, TickSample
from motiontree.record.render import STATUS_COLOURS
from motiontree.tree import load_tree_text
from tests.analysis.prims import INSERT_YAML, registry

LIB = ["--library", "tests.analysis.prims:registry"]


def tree_file(tmp_path: Path) -> str:
    p = tmp_path / "insert.yaml"
    p.write_text(INSERT_YAML)
    return str(p)


def recording(tmp_path: Path) -> str:
    """Three ticks of the real tree (no world: Align is chosen), statuses recorded."""
    tree = load_tree_text(INSERT_YAML, registry())
    path = tmp_path / "run.mcap"
    with McapRecorder(path, background_flush=False) as rec:
        for k in range(3):
            tree.tick(0.05 * k)
            snap = {p: s.value for p, s in tree.status_snapshot().items()}
            rec.write(TickSample(t_s=0.05 * k, statuses=snap))
    return str(path)


def test_render_dot_and_svg(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "t.dot"
    assert main(["render", tree_file(tmp_path), "-o", str(out), *LIB]) == 0
    assert "Branch1" in out.read_text()
    assert "wrote" in capsys.readouterr().out


def test_render_coloured_by_a_recording(tmp_path: Path) -> None:
    out = tmp_path / "t.dot"
    rec = recording(tmp_path)
    assert (
        main(
            [
                "render",
                tree_file(tmp_path),
                "-o",
                str(out),
                "--recording",
                rec,
                "--at",
                "0.07",
                *LIB,
            ]
        )
        == 0
    )
    src = out.read_text()
    assert "at t = 0.07 s" in src
    # Align runs (its Selector and the parallels too): RUNNING-coloured nodes
    running = STATUS_COLOURS["RUNNING"]
    align = next(ln for ln in src.splitlines() if "<B>Align</B>" in ln)
    assert running in align
    push = next(ln for ln in src.splitlines() if "<B>Push</B>" in ln)
    assert STATUS_COLOURS["FAILURE"] in push  # its pre-condition failed


def test_render_errors_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    t = tree_file(tmp_path)
    rec = recording(tmp_path)
    assert main(["render", t, "-o", str(tmp_path / "x.dot"), "--recording", rec, *LIB]) == 2
    assert (
        main(["render", t, "-o", str(tmp_path / "x.dot"), "--recording", rec, "--at", "-1", *LIB])
        == 2
    )
    assert "before the first tick" in capsys.readouterr().err
    assert (
        main(
            [
                "render",
                t,
                "-o",
                str(tmp_path / "x.dot"),
                "--recording",
                str(tmp_path / "none.mcap"),
                "--at",
                "1",
                *LIB,
            ]
        )
        == 2
    )
    assert main(["render", t, "-o", str(tmp_path / "x.bmp"), *LIB]) == 2
    assert main(["render", str(tmp_path / "missing.yaml"), "-o", "x.dot", *LIB]) == 2


def test_unwritable_output_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # "2 ... the picture cannot be produced": a missing output folder is not a traceback
    out = tmp_path / "no" / "such" / "dir" / "x.dot"
    assert main(["render", tree_file(tmp_path), "-o", str(out), *LIB]) == 2
    assert "x.dot" in capsys.readouterr().err

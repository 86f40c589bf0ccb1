"""The corpus end to end through the CLI a user runs: ``motiontree check FILE`` (and
``--world FILE.ttl``) must answer exit status 2 with a one-line message naming the file —
never a traceback (the CLI is called in-process, so any escaping exception fails here)."""

from __future__ import annotations

from pathlib import Path

import pytest

from motiontree.cli import main

HERE = Path(__file__).resolve().parent
# unknown__default_object is only wrong against a world that lacks the object; without
# --world the CLI cannot know (test_corpus.py loads it with the example world)
NEEDS_WORLD = {"unknown__default_object.yaml"}
TREES = sorted(p for p in (HERE / "tree").iterdir() if p.name not in NEEDS_WORLD) + sorted(
    (HERE / "xml").iterdir()
)
SEMANTIC = sorted((HERE / "semantic").iterdir())
UNSAFE = sorted((HERE / "unsafe").iterdir())
SCENES = sorted((HERE / "scene").iterdir())
GOOD_TREE = Path(__file__).resolve().parents[2] / "src/motiontree/tasks/piston/insert.yaml"


def _check(argv: list[str], path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    status = main(argv)
    out = capsys.readouterr()
    text = out.out + out.err
    assert status == 2, text
    assert str(path) in text
    assert "Traceback" not in text


@pytest.mark.parametrize("path", TREES, ids=lambda p: p.name)
def test_check_refuses_each_malformed_tree_file(
    path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    _check(["check", str(path)], path, capsys)


@pytest.mark.parametrize("path", SCENES, ids=lambda p: p.name)
def test_check_refuses_each_malformed_world_file(
    path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    _check(["check", "--world", str(path), str(GOOD_TREE)], path, capsys)


@pytest.mark.parametrize("path", SEMANTIC, ids=lambda p: p.name)
def test_check_refuses_each_bad_value_with_its_line(
    path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # issue 14: a bad value of the piston's tree is invalid (exit 2), at a line >= 1
    status = main(["check", str(path)])
    text = capsys.readouterr().err
    assert status == 2, text
    assert f"{path}:" in text and f"{path}:0:" not in text
    assert "Traceback" not in text


@pytest.mark.parametrize("path", UNSAFE, ids=lambda p: p.name)
def test_check_says_where_the_value_behind_an_unsafe_verdict_is(
    path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    status = main(["check", str(path)])
    out = capsys.readouterr().out
    assert status == 1, out
    assert "UNSAFE" in out and f" at {path}:" in out

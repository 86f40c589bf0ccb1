"""``motiontree run --serve`` / ``motiontree view``: bad input is exit 2 naming what is
wrong, before anything is served."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from motiontree.cli import main
from motiontree.record import McapRecorder
from motiontree.record.trace import TickSample

pytest.importorskip("mujoco")

RUN = ["run", "piston", "--robot", "gantry", "--time-limit-s", "0.1"]


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--serve", "--bind", "0.0.0.0"], "--bind: 0.0.0.0 is reachable"),  # noqa: S104 - refused
        (["--serve", "--bind", "my-laptop"], "--bind: expected an IP address"),
        (["--serve", "--speed", "-1"], "--speed"),
        (["--serve", "--port", "70000"], "--port: expected a port"),
        (["--foxglove", "--foxglove-port", "-3"], "--foxglove-port"),
        (["--serve", "--wait-s", "nan"], "wait-s"),
    ],
)
def test_bad_monitor_options_are_exit_2_naming_the_option(
    args: list[str], needle: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main([*RUN, *args]) == 2
    err = capsys.readouterr().err
    assert needle in err, err


def test_view_of_a_file_that_is_no_recording_is_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    missing = tmp_path / "nope.mcap"
    assert main(["view", str(missing)]) == 2
    assert "nope.mcap" in capsys.readouterr().err
    junk = tmp_path / "junk.mcap"
    junk.write_bytes(b"not an mcap file")
    assert main(["view", str(junk)]) == 2
    assert "not an MCAP file" in capsys.readouterr().err
    empty = tmp_path / "empty.mcap"
    with McapRecorder(empty):
        pass
    assert main(["view", str(empty)]) == 2
    assert "no complete tick" in capsys.readouterr().err


def test_view_draws_an_outline_when_the_task_file_is_gone(tmp_path: Path) -> None:
    from motiontree.monitor import view_of_recording
    from motiontree.record import read_recording

    path = tmp_path / "moved.mcap"
    with McapRecorder(path, metadata={"task": "piston", "task_file": "/no/such/task.yaml"}) as r:
        r.write(TickSample(t_s=0.0, statuses={"Root": "RUNNING", "Root/Leaf": "IDLE"}))
    view = view_of_recording(read_recording(path))
    assert view.svg is None and view.info["tree_from"] == "recorded paths"
    assert [(n["path"], n["parent"]) for n in view.nodes] == [
        ("Root", None),
        ("Root/Leaf", "Root"),
    ]
    assert [c.id for c in view.charts] == ["error", "force"]


def test_view_serves_a_recording_and_says_where(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "run.mcap"
    with McapRecorder(path, metadata={"task_file": "/no/such/task.yaml"}) as r:
        r.write(TickSample(t_s=0.0, statuses={"Root": "RUNNING"}))
    assert main(["view", str(path), "--for-s", "0.1"]) == 0
    out = capsys.readouterr().out
    assert re.search(r"open http://127\.0\.0\.1:\d+/#token=[0-9a-f]{32}", out), out

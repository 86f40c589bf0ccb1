"""``motiontree run piston``: JSON contract, outputs, typed errors for bad input."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from motiontree.cli import main

pytest.importorskip("mujoco")

FAST = [
    "run",
    "piston",
    "--experiment",
    "A",
    "--misalignment-mm",
    "0.3",
    "--seed",
    "0",
    "--robot",
    "gantry",
    "--time-limit-s",
    "5",
]


def test_json_is_the_last_line_with_the_promised_keys(capsys: pytest.CaptureFixture[str]) -> None:
    assert main([*FAST, "--json"]) == 0
    last = capsys.readouterr().out.strip().splitlines()[-1]
    result = json.loads(last)
    for key in (
        "success",
        "time_s",
        "max_force_n",
        "skills",
        "sim_time_s",
        "outcome",
        "ended",
        "failure_mode",
        "metrics",
        "safety_events",
        "timing",
    ):
        assert key in result
    for key in ("wall_time_s", "real_time_factor", "raw_step_ratio"):
        assert key in result["timing"]  # every wall-clock figure under one key
    assert result["outcome"] == "ok" and result["safety_events"] == []
    assert result["success"] is True and "Push" in result["skills"]
    assert result["sim_time_s"] >= result["time_s"] > 0.0


def test_plot_and_record_are_written(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from motiontree.record import read_samples

    png, mcap = tmp_path / "fig8.png", tmp_path / "run.mcap"
    assert main([*FAST, "--plot", str(png), "--record", str(mcap)]) == 0
    assert png.stat().st_size > 10_000
    samples = list(read_samples(mcap))
    assert len(samples) > 20  # one per tree tick
    assert samples[0].active[:2] == ("Insert", "Align")
    assert "Insert/Config/Branch1/Push" in samples[-1].statuses
    assert "error_to_true_target" in samples[-1].truth
    capsys.readouterr()


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--tick-hz", "0"], "tick_hz"),
        (["--misalignment-mm", "-2"], "misalignment_mm"),
        (["--param", "nonsense"], "NAME=JSON"),
        (["--param", "force_treshold_n=3"], "force_treshold_n"),
    ],
)
def test_bad_input_is_exit_2_with_the_field_named(
    args: list[str], needle: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main([*FAST, *args]) == 2
    assert needle in capsys.readouterr().err


def test_an_injected_fault_is_a_safety_stop_exit_3_with_the_cause(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from motiontree.record import read_samples

    mcap = tmp_path / "nan.mcap"
    args = [*FAST, "--fault", "wrench_nan", "--fault-at", "2.0", "--record", str(mcap), "--json"]
    assert main(args) == 3
    out, err = capsys.readouterr()
    result = json.loads(out.strip().splitlines()[-1])
    assert result["outcome"] == "stopped(non_finite_wrench)"
    assert [e["kind"] for e in result["safety_events"]] == ["non_finite_wrench"]
    assert set(result["safety_events"][0]) == {"t_s", "kind", "cause"}
    assert "safety stop, stopped(non_finite_wrench)" in err and "NaN" in err
    assert str(mcap) in err and "finished" in err
    assert len(list(read_samples(mcap))) > 40  # readable; ticks of the hold included


def test_a_bad_fault_time_is_exit_2_naming_the_field(capsys: pytest.CaptureFixture[str]) -> None:
    assert main([*FAST, "--fault", "estop", "--fault-at", "nan"]) == 2
    assert "fault_at_s" in capsys.readouterr().err


@pytest.mark.parametrize("option", ["--record", "--plot"])
def test_an_unwritable_output_is_exit_2_naming_the_file(
    option: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "missing" / ("x.mcap" if option == "--record" else "x.png")
    assert main([*FAST, option, str(out)]) == 2
    assert str(out) in capsys.readouterr().err

"""A run with outputs: samples every tick; files only when asked for (runtime.outputs)."""

from __future__ import annotations

from pathlib import Path

import pytest

from motiontree.record.trace import TickSample
from motiontree.runtime import HOLD_AFTER_STOP_S, RunSpec
from motiontree.runtime.outputs import metadata, run_with_outputs


def test_one_sample_per_tick_and_no_files_unless_asked(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    result, samples, _ = run_with_outputs(
        RunSpec(
            task="piston",
            variant="B",
            params={"misalignment_mm": 0.5},
            seed=2,
            robot="gantry",
            time_limit_s=0.5,
        ),
        raw_replay=False,
    )
    assert [round(s.t_s, 6) for s in samples] == [round(0.05 * k, 6) for k in range(11)]
    assert not result.success and list(tmp_path.iterdir()) == []


def test_ctrl_c_mid_run_is_an_estop_and_the_recording_is_finished(tmp_path: Path) -> None:
    import signal

    from motiontree.record import read_samples

    def interrupt_at_1_s(sample: TickSample) -> None:
        if abs(sample.t_s - 1.0) < 1e-6:
            signal.raise_signal(signal.SIGINT)  # what Ctrl-C in the terminal does

    previous = signal.getsignal(signal.SIGINT)
    spec = RunSpec(
        task="piston",
        variant="A",
        params={"misalignment_mm": 0.5},
        seed=2,
        robot="gantry",
        time_limit_s=5.0,
    )
    mcap = tmp_path / "run.mcap"
    result, samples, _ = run_with_outputs(
        spec, record_path=mcap, raw_replay=False, handle_signals=True, on_sample=interrupt_at_1_s
    )
    assert signal.getsignal(signal.SIGINT) is previous  # handlers restored
    assert result.outcome == "stopped(estop)"
    assert result.safety_events[0]["cause"] == "emergency stop: SIGINT received"
    assert 1.0 < result.safety_events[0]["t_s"] <= 1.002
    assert result.sim_time_s == pytest.approx(1.05 + HOLD_AFTER_STOP_S, abs=1e-6)
    recorded = list(read_samples(mcap))  # footer written: the file reads back whole
    assert [s.t_s for s in recorded] == [s.t_s for s in samples]
    assert recorded[-1].t_s == pytest.approx(result.sim_time_s)


def test_the_recording_metadata_says_what_was_run() -> None:
    from motiontree.runtime import Run

    run = Run(
        RunSpec(task="piston", variant="C", params={"misalignment_mm": 2.5}, seed=3, robot="iiwa")
    )
    meta = metadata(run)
    assert {k: meta[k] for k in ("task", "variant", "robot", "seed", "fault")} == {
        "task": "piston",
        "variant": "C",
        "robot": "iiwa",
        "seed": "3",
        "fault": "none",
    }
    assert meta["params"] == "direction_deg=None, misalignment_mm=2.5"
    assert meta["task_file"].endswith("tasks/piston/task.yaml")
    faulty = Run(RunSpec(task="piston", fault="estop", fault_at_s=1.5))
    assert metadata(faulty)["fault"] == "estop at 1.5 s"


def test_a_plot_is_written_when_asked(tmp_path: Path) -> None:
    pytest.importorskip("matplotlib")
    plot = tmp_path / "fig8.png"
    _, samples, _ = run_with_outputs(
        RunSpec(
            task="piston",
            variant="A",
            params={"misalignment_mm": 0.5},
            seed=2,
            robot="gantry",
            time_limit_s=0.3,
        ),
        plot_path=plot,
        raw_replay=False,
    )
    assert len(samples) == 7 and plot.stat().st_size > 0

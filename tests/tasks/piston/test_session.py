"""A trial with outputs: samples every tick; files only when asked for."""

from __future__ import annotations

from pathlib import Path

import pytest

from motiontree.tasks.piston.experiment import TrialSpec
from motiontree.tasks.piston.session import run_with_outputs

pytest.importorskip("mujoco")


def test_one_sample_per_tick_and_no_files_unless_asked(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    result, samples = run_with_outputs(
        TrialSpec(experiment="B", misalignment_mm=0.5, seed=2, robot="gantry", time_limit_s=0.5),
        raw_replay=False,
    )
    assert [round(s.t_s, 6) for s in samples] == [round(0.05 * k, 6) for k in range(11)]
    assert not result.success and list(tmp_path.iterdir()) == []

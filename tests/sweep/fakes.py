"""Stand-ins for the physics in sweep tests: a RunResult made up from the spec.

They are module-level functions, so a worker process (fork) or a Ray worker (by reference,
with the repository root on its ``PYTHONPATH``) finds them.
"""

from __future__ import annotations

from dataclasses import asdict
from pathlib import Path
from typing import Any

from motiontree.runtime import RunResult, RunSpec

ROOT = Path(__file__).resolve().parents[2]


def fake_result(spec: RunSpec, *, success: bool, failure_mode: str | None = None) -> RunResult:
    """A result of ``spec`` as the piston's run would shape it."""
    return RunResult(
        spec=asdict(spec),
        task="piston",
        robot=spec.robot or "iiwa",
        variant=spec.variant,
        success=success,
        time_s=1.0 if success else None,
        outcome="ok",
        ended="success" if success else "time_limit",
        failure_mode=failure_mode or ("none" if success else "timeout"),
        tree_status="RUNNING",
        skills=["Insert", "Align"],
        activations={"Insert": 1, "Align": 1},
        sim_time_s=1.5,
        max_force_n=10.0,
        max_force_tick_n=9.0,
        max_contact_force_n=8.0,
        max_over_force_periods=0,
        safety_events=[],
        events=[],
        metrics={"head_depth_m": -0.03 if success else 0.01},
        placement={"block": [0.001, 0.0, 0.0]},
        params={k: v for k, v in spec.params.items()},
        timing={"wall_time_s": 0.01},
    )


def below_2mm(spec: RunSpec) -> RunResult:
    """Succeeds below 2 mm of misalignment, or always in experiment C."""
    mm = spec.params.get("misalignment_mm", 0.0)
    return fake_result(spec, success=mm < 2.0 or spec.variant == "C")


def raises_in_a(spec: RunSpec) -> Any:
    """Raises in experiment A (a run that breaks), succeeds otherwise."""
    if spec.variant == "A":
        raise RuntimeError("simulated instability")
    return fake_result(spec, success=True)


def tiny_sweep(directory: Path, *, trials_per_cell: int = 2, time_limit_s: float = 0.3) -> Path:
    """A sweep spec of 2 x 2 cells of short real piston runs (tens of ms each)."""
    path = directory / "tiny.yaml"
    path.write_text(
        "sweep: tiny\n"
        "task: piston\n"
        "seed: 1\n"
        f"trials_per_cell: {trials_per_cell}\n"
        f"run: {{robot: gantry, time_limit_s: {time_limit_s}}}\n"
        "factors:\n"
        "  variant: [A, C]\n"
        "  params.misalignment_mm: {strata: [0, 1, 5]}\n"
        "  params.direction_deg: {uniform: [0, 360]}\n"
        "report:\n"
        "  table: {rows: variant, columns: params.misalignment_mm}\n",
        encoding="utf-8",
    )
    return path


def killed_on_its_first_attempt(spec: RunSpec, *, victim: RunSpec, fifo: str, attempts: str) -> Any:
    """Runs ``spec`` (real physics); on the first attempt at ``victim`` it writes its pid
    into the named pipe ``fifo`` (which blocks until the test reads it) and waits to be
    killed. Every attempt at ``victim`` appends its pid to ``attempts``."""
    import os
    import threading

    from motiontree.runtime import run_task

    if spec == victim:
        path = Path(attempts)
        first = not path.exists()
        with path.open("a", encoding="utf-8") as f:
            f.write(f"{os.getpid()}\n")
        if first:
            with open(fifo, "w", encoding="utf-8") as f:
                f.write(str(os.getpid()))
            threading.Event().wait(120.0)  # the test kills this process here
    return run_task(spec)

"""The three contact mechanisms of §IV-C happen in physics (short scripted versions).

(a) aligned → the head slides in; (b) past the chamfer → the head sits on the deck;
(c) a swinging rod lands its flat big end on the deck and wedges, rotated outward — and
the same misalignment with a settled rod (or after lift-and-wait) passes.
"""

from __future__ import annotations

import pytest

from motiontree.sim.harness import (
    ScriptedInsertion,
    ScriptParams,
    ScriptResult,
    shake_radius_m,
    summarize,
)
from motiontree.sim.scene import RobotKind


def _run(
    mode: str,
    mis_mm: float,
    *,
    rod: float = 0.0,
    height: float = 0.03,
    t: float = 3.0,
    robot: RobotKind = "gantry",
) -> ScriptResult:
    script = ScriptParams(shake=mode in "BC", check_collision=mode == "C", time_limit_s=t)
    return ScriptedInsertion(
        robot=robot,
        script=script,
        misalignment_m=(mis_mm * 1e-3, 0.0),
        start_offset_m=(0.0, 0.0, height),
        rod_angle_rad=rod,
    ).run()


def test_a_aligned_head_slides_in_along_the_chamfer() -> None:
    result = _run("A", 0.8)
    assert result.inserted
    assert result.final.head_depth_m >= 0.020


def test_b_head_past_the_chamfer_rests_on_the_deck() -> None:
    result = _run("A", 2.0, t=2.0)
    assert not result.inserted
    assert result.head_on_deck
    truth = result.final
    assert truth.head_bore_contact and truth.head_force_n > 60.0
    # the bottom face stays at the deck: neither in the bore nor sunk into the deck
    assert abs(truth.head_depth_m) < 1e-3


def test_c_swinging_rod_wedges_outward_high_above_the_target() -> None:
    result = _run("B", 3.0, rod=0.1, height=0.16, t=2.0)
    assert not result.inserted
    assert result.rod_wedged
    truth = result.final
    assert truth.rod_block_contact and truth.rod_force_n > 40.0
    assert -truth.head_center_depth_m > 0.08  # Branch 3's "> 8 cm" band
    assert result.first_rod_contact_height_m is not None
    assert result.first_rod_contact_height_m > 0.08


def test_c_settled_rod_passes_the_same_misalignment() -> None:
    result = _run("B", 3.0, rod=0.0, height=0.16, t=4.0)
    assert not result.rod_wedged
    assert result.first_rod_contact_height_m is None
    assert result.inserted  # the head then meets the deck and Shake finds the bore


def test_c_retry_after_lift_and_wait_succeeds_where_the_first_descent_failed() -> None:
    result = _run("C", 3.0, rod=0.1, height=0.16, t=12.0)
    # the rod hit the block high above the target (so the lift triggered), once
    assert result.first_rod_contact_height_m is not None
    assert result.first_rod_contact_height_m > 0.08
    assert result.retries == 1
    assert result.inserted


def test_same_inputs_same_trace() -> None:
    first = _run("B", 1.5, t=1.0)
    second = _run("B", 1.5, t=1.0)
    assert first.trace == second.trace
    assert summarize(first) == summarize(second)


def test_shake_radius_formula() -> None:
    # a pure damper: A / (b ω)
    assert shake_radius_m(10.0, 2.0, 0.0, 100.0) == pytest.approx(
        10.0 / (100.0 * 4 * 3.14159265), rel=1e-6
    )
    # resonance without damping is unbounded
    assert shake_radius_m(10.0, 1.0, 1.0, 1e-12, stiffness_n_per_m=(2 * 3.14159265) ** 2) > 1e3


def test_the_iiwa_shows_the_same_cases() -> None:
    assert _run("A", 0.8, robot="iiwa", t=1.0).inserted
    wedged = _run("B", 3.0, rod=0.1, height=0.16, t=1.5, robot="iiwa")
    assert wedged.rod_wedged and not wedged.inserted
    assert -wedged.final.head_center_depth_m > 0.08


def test_iiwa_at_its_one_ms_step_shows_the_chamfer_guide_and_the_rod_wedge() -> None:
    aligned = _run("A", 0.8, robot="iiwa")
    assert aligned.inserted
    wedged = _run("B", 3.0, rod=0.1, height=0.16, t=2.0, robot="iiwa")
    assert wedged.rod_wedged and not wedged.inserted
    assert -wedged.final.head_center_depth_m > 0.08

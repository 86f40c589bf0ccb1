"""The §II motions and the search patterns as contributions, and the motion they produce."""

from __future__ import annotations

import itertools
import math

import pytest

from motiontree.motion import (
    MotionConfig,
    MotionGenerator,
    Platform,
    aligning,
    check_config,
    circular_search,
    errors,
    guarded_motion,
    lissajous_search,
    screwing,
    spiral_search,
    superpose,
    withdrawal,
)

FREE = MotionConfig(k=(0.0, 0.0, 2000.0))  # no stiffness on x, y: wrench_cmd shows F_e


def excitation_xy(contributions, seconds: float):  # type: ignore[no-untyped-def]
    cfg = superpose(list(contributions), FREE).config
    mg = MotionGenerator(Platform())
    mg.reset((0.0, 0.0, 0.0), (1, 0, 0, 0))
    outs = [mg.step(cfg, (0.0,) * 6) for _ in range(int(seconds / mg.dt_s))]
    return [(o.wrench_cmd[0], o.wrench_cmd[1]) for o in outs]


def test_guarded_motion_frees_the_axis_and_pushes() -> None:
    assert dict(guarded_motion(-80.0).fields) == {"k_3": 0.0, "c_F3": -80.0}
    with pytest.raises(ValueError, match="non-zero"):
        guarded_motion(0.0)


def test_aligning_only_frees_the_axis() -> None:
    assert dict(aligning().fields) == {"k_3": 0.0}
    assert dict(aligning(axis=1).fields) == {"k_1": 0.0}
    with pytest.raises(ValueError, match="axis"):
        aligning(axis=0)


def test_screwing_frees_translation_and_rotation_and_pushes_and_turns() -> None:
    assert dict(screwing(-20.0, 1.5).fields) == {
        "k_3": 0.0,
        "kappa_3": 0.0,
        "c_F3": -20.0,
        "c_T3": 1.5,
    }


def test_withdrawal_sets_the_offset() -> None:
    assert withdrawal((0, 0, 0.2)).fields["x_off"] == (0.0, 0.0, 0.2)


def test_circular_search_force_has_constant_norm() -> None:
    xy = excitation_xy([circular_search(10.0, 2.0)], 1.0)
    norms = [math.hypot(x, y) for x, y in xy]
    assert min(norms) == pytest.approx(10.0) and max(norms) == pytest.approx(10.0)


def test_lissajous_search_has_the_frequency_ratio() -> None:
    c = lissajous_search(10.0, 2.0, ratio=1.5)
    assert c.fields["f_F2"] / c.fields["f_F1"] == pytest.approx(1.5)
    xy = excitation_xy([c], 2.0)

    # x crosses zero 2·f·T times, y 2·1.5·f·T times
    def crossings(v: list[float]) -> int:
        return sum(1 for a, b in itertools.pairwise(v) if a * b < 0)

    assert crossings([x for x, _ in xy]) == pytest.approx(8, abs=1)
    assert crossings([y for _, y in xy]) == pytest.approx(12, abs=1)


def test_spiral_search_radius_grows_from_zero_to_amplitude_and_back() -> None:
    xy = excitation_xy(spiral_search(20.0, 2.0, sweep_period_s=2.0), 2.0)
    radius = [math.hypot(x, y) for x, y in xy]
    assert radius[0] < 0.5  # starts at the centre
    assert max(radius) == pytest.approx(20.0, rel=0.01)  # reaches A at half the sweep
    mid = len(radius) // 2
    assert max(radius[mid - 50 : mid + 50]) == pytest.approx(20.0, rel=0.01)
    assert radius[-1] < 0.5  # and comes back


def test_paper_skill_set_superposes_into_a_safe_config_on_the_default_platform() -> None:
    s = superpose(
        [aligning(), guarded_motion(-80.0), circular_search(10.0, 2.0), withdrawal((0, 0, 0.2))],
        MotionConfig(),
    )
    # aligning and guarded motion both free k_3: an overlap, but one that agrees
    assert [(c.field, c.agrees) for c in s.conflicts] == [("k_3", True)]
    assert errors(check_config(s.config, Platform())) == []

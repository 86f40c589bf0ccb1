"""plot_fig8: the paper's Fig. 8 from samples; bands checked through the artists, not pixels."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from matplotlib.collections import PolyCollection

from motiontree.record.errors import SampleFormatError
from motiontree.record.plot import (
    SKILL_COLOURS,
    active_intervals,
    build_fig8,
    build_press,
    plot_fig8,
    plot_press,
    skill_colours,
)
from motiontree.record.trace import TickSample

from ._synthetic import TICK_S, experiment_b


def _bands(fig: object) -> dict[str, list[tuple[float, float]]]:
    """Each skill's bands as (start, end) read back from the broken_barh collection."""
    ax_skill = fig.axes[2]  # type: ignore[attr-defined]
    out: dict[str, list[tuple[float, float]]] = {}
    for coll in ax_skill.collections:
        if isinstance(coll, PolyCollection) and str(coll.get_gid()).startswith("skill:"):
            spans = []
            for path in coll.get_paths():
                xs = np.asarray(path.vertices)[:, 0]
                spans.append((float(xs.min()), float(xs.max())))
            out[str(coll.get_label())] = sorted(spans)
    return out


def test_active_intervals_of_experiment_b() -> None:
    spans = active_intervals(experiment_b())
    assert list(spans) == ["Align", "Push", "Shake", "Done"]  # order of first activation
    assert spans["Align"] == [(0.0, pytest.approx(3.0))]
    assert spans["Push"] == [(pytest.approx(3.0), pytest.approx(7.5))]
    assert spans["Shake"] == [(pytest.approx(5.0), pytest.approx(7.0))]
    assert spans["Done"] == [(pytest.approx(7.5), pytest.approx(160 * TICK_S))]


def test_a_skill_active_twice_gets_two_bands() -> None:
    active = [(), ("Wait",), ("Wait",), (), ("Wait",)]
    samples = [TickSample(t_s=0.1 * k, active=a) for k, a in enumerate(active)]
    spans = active_intervals(samples)
    assert spans == {"Wait": [(0.1, 0.30000000000000004), (0.4, pytest.approx(0.5))]}


@settings(max_examples=60, deadline=None)
@given(
    st.lists(st.sets(st.sampled_from(["Align", "Push", "Shake", "Wait"])), min_size=1, max_size=30)
)
def test_spans_cover_a_tick_exactly_when_the_skill_was_active(active: list[set[str]]) -> None:
    samples = [TickSample(t_s=0.05 * k, active=tuple(sorted(a))) for k, a in enumerate(active)]
    spans = active_intervals(samples)
    for sample in samples:
        for skill in ["Align", "Push", "Shake", "Wait"]:
            covered = any(s <= sample.t_s < e for s, e in spans.get(skill, []))
            assert covered == (skill in sample.active)


def test_bands_appear_where_skills_were_active() -> None:
    fig = build_fig8(experiment_b(), title="B")
    bands = _bands(fig)
    assert set(bands) == {"Align", "Push", "Shake", "Done"}
    assert bands["Shake"] == [(pytest.approx(5.0), pytest.approx(7.0))]
    assert bands["Align"] == [(pytest.approx(0.0), pytest.approx(3.0))]
    # Shake and Push overlap: superposition, not a switch.
    (push,), (shake,) = bands["Push"], bands["Shake"]
    assert push[0] < shake[0] < shake[1] < push[1]
    labels = [t.get_text() for t in fig.axes[2].get_yticklabels()]
    assert labels == ["Align", "Push", "Shake", "Done"]
    colours = {
        str(c.get_label()): np.asarray(c.get_facecolor())[0] for c in fig.axes[2].collections
    }
    assert len({tuple(float(v) for v in c) for c in colours.values()}) == 4  # one colour per skill


def test_skill_onsets_are_marked_in_the_data_axes() -> None:
    fig = build_fig8(experiment_b())
    for ax in fig.axes[:2]:
        onsets = {
            str(ln.get_gid()): float(np.asarray(ln.get_xdata())[0])
            for ln in ax.get_lines()
            if ln.get_gid() is not None
        }
        # Align starts with the run: no line at the left edge.
        assert onsets == {
            "Push": pytest.approx(3.0),
            "Shake": pytest.approx(5.0),
            "Done": pytest.approx(7.5),
        }


def test_series_are_error_in_mm_and_force_norm() -> None:
    samples = experiment_b()
    fig = build_fig8(samples)
    ax_err, ax_force = fig.axes[0], fig.axes[1]
    lines = {line.get_label(): line for line in ax_err.get_lines()}
    z_mm = np.asarray(lines["$z$"].get_ydata())
    want = [s.truth["error_to_true_target"][2] * 1e3 for s in samples]
    assert np.allclose(z_mm, want)
    (force,) = [ln for ln in ax_force.get_lines() if str(ln.get_label()).startswith("$")]
    expected = [math.hypot(*s.wrench[:3]) for s in samples]
    assert np.allclose(np.asarray(force.get_ydata()), expected)
    assert ax_err.get_ylabel().startswith("error to true")
    assert ax_force.get_ylabel() == "force [N]"
    assert fig.axes[2].get_xlabel() == "time [s]"


def test_tick_axis_counts_tree_ticks() -> None:
    fig = build_fig8(experiment_b())
    (top,) = fig.axes[0].child_axes
    assert top.get_xlabel() == "tree ticks"
    fig.draw_without_rendering()  # the secondary axis takes its limits at draw time
    assert fig.axes[2].get_xlim() == pytest.approx((0.0, 8.0))
    assert top.get_xlim() == pytest.approx((0.0, 160.0))  # 20 Hz: 8 s are 160 ticks


def test_force_limit_line_and_missing_truth_are_drawn_honestly() -> None:
    samples = [TickSample(t_s=0.05 * k, wrench=(0.0, 0.0, float(k), 0, 0, 0)) for k in range(5)]
    samples.append(TickSample(t_s=0.25, wrench=(math.nan, 0, 0, 0, 0, 0), active=("Push",)))
    fig = build_fig8(samples, force_limit_n=10.0)
    ax_err, ax_force = fig.axes[0], fig.axes[1]
    x_line = next(ln for ln in ax_err.get_lines() if ln.get_label() == "$x$")
    assert np.all(np.isnan(np.asarray(x_line.get_ydata())))  # no truth: a gap, not zeros
    limit = next(ln for ln in ax_force.get_lines() if ln.get_label() == "limit")
    assert np.asarray(limit.get_ydata()).tolist() == [10.0, 10.0]
    force = next(ln for ln in ax_force.get_lines() if str(ln.get_label()).startswith("$"))
    assert math.isnan(float(np.asarray(force.get_ydata())[-1]))


def test_writes_png_and_svg(tmp_path: Path) -> None:
    png = plot_fig8(experiment_b(), tmp_path / "fig8.png", title="Experiment B")
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    svg = plot_fig8(experiment_b(), tmp_path / "fig8.svg")
    text = svg.read_text()
    assert "<svg" in text and "Shake" in text  # svg.fonttype none keeps labels as text


def test_single_sample_and_unsorted_input(tmp_path: Path) -> None:
    one = [TickSample(t_s=0.0, active=("Align",))]
    assert _bands(build_fig8(one))["Align"] == [(0.0, pytest.approx(0.05))]
    shuffled = list(reversed(experiment_b(40)))
    assert _bands(build_fig8(shuffled))["Align"] == [(0.0, pytest.approx(2.0))]


def test_bad_input_is_a_typed_error(tmp_path: Path) -> None:
    with pytest.raises(SampleFormatError, match="no samples"):
        plot_fig8([], tmp_path / "a.png")
    with pytest.raises(SampleFormatError) as info:
        plot_fig8(experiment_b(3), tmp_path / "a.jpg")
    assert info.value.field == "suffix"


def test_skill_colours_fixed_for_paper_skills_and_distinct_otherwise() -> None:
    colours = skill_colours(["Push", "Grasp", "Align", "Screw"])
    assert colours["Push"] == SKILL_COLOURS["Push"]
    assert colours["Align"] == SKILL_COLOURS["Align"]
    assert len(set(colours.values())) == 4


def _press_samples() -> list[TickSample]:
    out = []
    for i in range(40):
        pressing = 10 <= i < 30
        out.append(
            TickSample(
                t_s=0.05 * i,
                active=("Press",) if pressing else ("Approach",),
                wrench=(0.0, 0.0, 14.0 + (i % 3) if pressing else 0.0, 0.0, 0.0, 0.0),
                truth={"error_to_true_target": [0.001 * i, -0.0005 * i, 0.0], "pad_n": 15.0},
                signals={"ft_sensor": {"ForceZMean": 15.0 if pressing else 0.0}},
            )
        )
    return out


def test_the_press_plot_draws_what_the_tree_read_the_truth_and_the_path() -> None:
    samples = _press_samples()
    fig = build_press(
        samples,
        force_target_n=15.0,
        truth_force="pad_n",
        signal=("ft_sensor", "ForceZMean"),
        path_skill="Press",
    )
    ax_force, ax_err, ax_skill, ax_path = fig.axes[:4]
    assert ax_err.get_ylabel().startswith("tool to true")
    lines = {str(ln.get_label()): ln for ln in ax_force.get_lines()}
    read = np.asarray(lines["ForceZMean (tree)"].get_ydata())
    assert np.allclose(read, [s.signals["ft_sensor"]["ForceZMean"] for s in samples])
    assert np.allclose(np.asarray(lines["true contact"].get_ydata()), 15.0)
    assert np.allclose(
        np.asarray(lines["$F_z$ sample"].get_ydata()), [s.wrench[2] for s in samples]
    )
    paths = {str(ln.get_label()): ln for ln in ax_path.get_lines()}
    press_x = np.asarray(paths["Press"].get_xdata())
    # the Press line is drawn only over the ticks Press was active (NaN elsewhere)
    assert np.isnan(press_x[:10]).all() and np.isnan(press_x[30:]).all()
    assert np.allclose(press_x[10:30], [i * 1.0 for i in range(10, 30)])
    assert ax_skill.get_xlabel() == "time [s]"


def test_press_plot_writes_a_file(tmp_path: Path) -> None:
    out = plot_press(_press_samples(), tmp_path / "press.png", signal=("ft_sensor", "ForceZMean"))
    assert out.stat().st_size > 10_000
    with pytest.raises(SampleFormatError):
        plot_press([], tmp_path / "empty.png")

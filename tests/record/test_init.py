"""The package namespace: plot names are public but matplotlib loads only on first use."""

from __future__ import annotations

import subprocess
import sys

import pytest

import motiontree.record as record


def test_importing_the_package_does_not_load_matplotlib() -> None:
    # a fresh interpreter: this test process may have loaded matplotlib already
    code = "import sys, motiontree.record; print('matplotlib' in sys.modules)"
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=60
    )
    assert out.stdout.strip() == "False"


def test_plot_names_resolve_to_the_plot_module() -> None:
    from motiontree.record import plot

    assert record.plot_fig8 is plot.plot_fig8
    assert record.build_fig8 is plot.build_fig8
    assert record.active_intervals is plot.active_intervals
    assert set(record.__all__) >= {"plot_fig8", "build_fig8", "active_intervals"}


def test_unknown_name_is_an_attribute_error() -> None:
    with pytest.raises(AttributeError, match="no_such_name"):
        record.no_such_name  # noqa: B018

"""The compiled library's BLAS calls are numpy's (the same function, layout and arguments:
the arm law's products and inverse bit for bit, a singular matrix refused where numpy
raises), its array layout is the Python side's, and a library older than its C source is
refused rather than run."""

from __future__ import annotations

import importlib.util
import os
import shutil
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from motiontree.runtime.compiled import layout, native
from tests.runtime.compiled_helpers import NATIVE, needs_compiled, ptr

pytestmark = needs_compiled


@settings(max_examples=40, deadline=None)
@given(nv=st.integers(6, 14), seed=st.integers(0, 2**32 - 1), scale=st.floats(1e-3, 1e3))
def test_the_laws_products_and_inverse_are_numpys(nv: int, seed: int, scale: float) -> None:
    assert NATIVE is not None
    native.check_blas(NATIVE.lib, NATIVE.dgemv, NATIVE.dgemm, NATIVE.dgesv, sizes=(nv,))
    rng = np.random.default_rng(seed)
    a = rng.standard_normal((6, 6)) * scale
    a = a @ a.T + np.eye(6) * scale  # Λ⁻¹: symmetric positive definite
    out, work = np.zeros((6, 6)), np.zeros(72)
    ipiv, ints = np.zeros(6, dtype=np.int64), np.zeros(4, dtype=np.int64)
    assert NATIVE.lib.mt_inv(NATIVE.dgesv, ptr(a), 6, ptr(out), ptr(work), ptr(ipiv), ptr(ints))
    assert np.array_equal(out, np.linalg.inv(a))


def test_a_singular_matrix_is_refused_where_numpy_raises() -> None:
    assert NATIVE is not None
    a = np.ones((6, 6))
    out, work = np.full((6, 6), 7.0), np.zeros(72)
    ipiv, ints = np.zeros(6, dtype=np.int64), np.zeros(4, dtype=np.int64)
    with pytest.raises(np.linalg.LinAlgError):
        np.linalg.inv(a)
    assert not NATIVE.lib.mt_inv(NATIVE.dgesv, ptr(a), 6, ptr(out), ptr(work), ptr(ipiv), ptr(ints))
    assert np.all(out == 7.0)  # nothing written: the robot's Λ keeps its last value


def test_the_librarys_layout_is_the_python_sides() -> None:
    assert NATIVE is not None
    reported = np.zeros(64, dtype=np.int64)
    n = NATIVE.lib.mt_layout(ptr(reported))
    layout.check(reported[:n])
    with pytest.raises(OSError, match="layout"):
        bad = reported[:n].copy()
        bad[3] += 1
        layout.check(bad)


def test_the_loop_struct_is_the_librarys() -> None:
    from motiontree.runtime.compiled.loop import struct_mismatch

    assert NATIVE is not None
    assert struct_mismatch(NATIVE.layout) is None
    assert struct_mismatch((*NATIVE.layout[:-1], NATIVE.layout[-1] + 8)) is not None


def test_a_library_older_than_its_source_is_refused(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    spec = importlib.util.find_spec("motiontree.runtime.compiled._kernels")
    assert spec is not None and spec.origin is not None
    lib = tmp_path / Path(spec.origin).name
    shutil.copy(spec.origin, lib)
    source = tmp_path / "_kernels.c"
    source.write_text("/* edited after the build */\n", encoding="utf-8")
    stale = lib.stat().st_mtime + 10.0
    os.utime(source, (stale, stale))
    fake = importlib.util.spec_from_file_location("motiontree.runtime.compiled._kernels", lib)
    monkeypatch.setattr(importlib.util, "find_spec", lambda name: fake)
    with pytest.raises(OSError, match=r"older than _kernels\.c"):
        native._library()

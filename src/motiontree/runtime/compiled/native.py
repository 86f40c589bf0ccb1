"""The compiled library and the C functions it calls: MuJoCo's and numpy's own BLAS/LAPACK.

The compiled path must compute what the reference computes *bit for bit*, so the library
(``_kernels.c``, built by the package's install) calls the very functions the reference
calls: MuJoCo's ``mj_step1`` / ``mj_step2`` / ``mj_jacSite`` / ``mj_solveM`` /
``mju_subQuat`` / ``mju_rotVecQuat`` (the ``libmujoco`` the Python bindings use) and the
BLAS/LAPACK numpy's ``dot``, ``matmul`` and ``linalg.inv`` call (``cblas_dgemv``,
``cblas_dgemm``, ``dgesv``: OpenBLAS kernels use FMA and blocked sums, which a plain loop
does not reproduce). Their addresses are found here and handed to the library; the BLAS is
accepted only after a self-check shows the library's calls reproduce numpy exactly.
"""

from __future__ import annotations

import ctypes
import glob
import importlib.util
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from motiontree.runtime.compiled import layout

_P = ctypes.c_void_p
_L = ctypes.c_int64


@dataclass(frozen=True)
class Native:
    """The loaded library and the addresses of the C functions its kernels call."""

    lib: ctypes.CDLL
    layout: tuple[int, ...]
    """What ``mt_layout`` reports: the array layout, then the loop struct's size and offsets."""
    mj_step1: int
    mj_step2: int
    mj_jac_site: int
    mj_solve_m: int
    mju_sub_quat: int
    mju_rot_vec_quat: int
    dgemv: int
    dgemm: int
    dgesv: int


def _address(lib: ctypes.CDLL, name: str) -> int:
    addr = ctypes.cast(getattr(lib, name), ctypes.c_void_p).value
    if not addr:
        raise OSError(f"{name}: no address")
    return int(addr)


def _library() -> ctypes.CDLL:
    """The built ``_kernels`` library (a C file without Python API: loaded, not imported)."""
    spec = importlib.util.find_spec("motiontree.runtime.compiled._kernels")
    if spec is None or spec.origin is None:
        raise OSError(
            "the _kernels library is not built (pip install -e . builds it; it needs a C compiler)"
        )
    source = Path(spec.origin).with_name("_kernels.c")
    if source.is_file() and source.stat().st_mtime > Path(spec.origin).stat().st_mtime:
        raise OSError(
            "the _kernels library is older than _kernels.c: rebuild it (make setup, or "
            "pip install -e .)"
        )
    lib = ctypes.CDLL(spec.origin)
    for name in ("mt_gemv", "mt_gemv_t"):
        getattr(lib, name).argtypes = [_P, _P, _L, _L, _P, _P]
        getattr(lib, name).restype = None
    for name in ("mt_gemm_nt", "mt_gemm_nn", "mt_gemm_tn"):
        getattr(lib, name).argtypes = [_P, _P, _P, _L, _L, _L, _P]
        getattr(lib, name).restype = None
    lib.mt_inv.argtypes = [_P, _P, _L, _P, _P, _P, _P]
    lib.mt_inv.restype = ctypes.c_int
    lib.mt_mg_step.argtypes = [_P, _P, _P, _P]
    lib.mt_mg_step.restype = None
    lib.mt_sup_period.argtypes = [_P] * 8
    lib.mt_sup_period.restype = ctypes.c_int
    lib.mt_periods.argtypes = [_P, _L, ctypes.c_int, _P]
    lib.mt_periods.restype = ctypes.c_int
    lib.mt_layout.argtypes = [_P]
    lib.mt_layout.restype = _L
    return lib


def _mujoco_library() -> ctypes.CDLL:
    import mujoco

    here = Path(mujoco.__file__).parent
    for pattern in ("libmujoco.so*", "libmujoco*.dylib", "mujoco.dll"):
        found = sorted(glob.glob(str(here / pattern)))
        if found:
            return ctypes.CDLL(found[0])  # the already loaded library: the same handle
    raise OSError(f"no MuJoCo library next to {mujoco.__file__}")


_BLAS_NAMES = (
    # (cblas_dgemv, cblas_dgemm, dgesv) with 64-bit integers: numpy >= 2 wheels'
    # scipy-openblas64, then a plain ILP64 OpenBLAS
    ("scipy_cblas_dgemv64_", "scipy_cblas_dgemm64_", "scipy_dgesv_64_"),
    ("cblas_dgemv64_", "cblas_dgemm64_", "dgesv_64_"),
)


def _numpy_blas() -> tuple[int, int, int]:
    """Addresses of the BLAS numpy itself calls: the BLAS library mapped from numpy's
    installation (its wheel's ``numpy.libs``)."""
    root = os.path.dirname(os.path.dirname(np.__file__))
    candidates: list[str] = []
    try:
        with open("/proc/self/maps", encoding="utf-8") as maps:
            for line in maps:
                path = line.rsplit(" ", 1)[-1].strip()
                blas = "blas" in os.path.basename(path).lower() and path.startswith(root)
                if blas and path not in candidates:
                    candidates.append(path)
    except OSError:
        pass
    candidates += glob.glob(os.path.join(root, "numpy.libs", "*openblas*"))
    for path in candidates:
        lib = ctypes.CDLL(path)
        for names in _BLAS_NAMES:
            try:
                a, b, c = (_address(lib, n) for n in names)
            except (AttributeError, OSError):
                continue
            return a, b, c
    raise OSError("numpy's ILP64 BLAS (cblas_dgemv, cblas_dgemm, dgesv) was not found")


def _p(a: np.ndarray) -> int:
    return int(a.ctypes.data)


def check_blas(lib: ctypes.CDLL, gemv: int, gemm: int, gesv: int, sizes: Any = (6, 8)) -> None:
    """The library's BLAS calls reproduce numpy's ``dot``, ``matmul`` and ``inv`` of the
    arm's law bit for bit for these numbers of dofs (raises :class:`OSError` otherwise)."""
    rng = np.random.default_rng(20261216)
    for nv in sizes:
        for _ in range(10):
            jac = rng.standard_normal((6, nv)) * rng.uniform(0.01, 10.0)
            x, f = rng.standard_normal(nv), rng.standard_normal(6)
            minv_jt = rng.standard_normal((6, nv))
            sq = rng.standard_normal((nv, nv))
            lam = jac @ minv_jt.T + 6.0 * np.eye(6)
            got = [np.zeros(6), np.zeros(nv), np.zeros(nv)]
            lib.mt_gemv(gemv, _p(jac), 6, nv, _p(x), _p(got[0]))
            lib.mt_gemv_t(gemv, _p(jac), 6, nv, _p(f), _p(got[1]))
            lib.mt_gemv(gemv, _p(sq), nv, nv, _p(x), _p(got[2]))
            want = [np.zeros(6), np.zeros(nv), np.zeros(nv)]
            np.dot(jac, x, out=want[0])
            np.dot(jac.T, f, out=want[1])
            np.dot(sq, x, out=want[2])
            a, b, c = np.zeros((6, 6)), np.zeros((6, nv)), np.zeros((nv, nv))
            lib.mt_gemm_nt(gemm, _p(jac), _p(minv_jt), 6, 6, nv, _p(a))
            lib.mt_gemm_nn(gemm, _p(lam), _p(minv_jt), 6, nv, 6, _p(b))
            lib.mt_gemm_tn(gemm, _p(jac), _p(b), nv, nv, 6, _p(c))
            inv, work = np.zeros((6, 6)), np.zeros(72)
            ipiv, ints = np.zeros(6, dtype=np.int64), np.zeros(4, dtype=np.int64)
            ok = lib.mt_inv(gesv, _p(lam), 6, _p(inv), _p(work), _p(ipiv), _p(ints))
            same = (
                all(np.array_equal(g, w) for g, w in zip(got, want, strict=True))
                and np.array_equal(a, jac @ minv_jt.T)
                and np.array_equal(b, lam @ minv_jt)
                and np.array_equal(c, jac.T @ b)
                and ok == 1
                and np.array_equal(inv, np.linalg.inv(lam))
            )
            if not same:
                raise OSError("the BLAS found does not reproduce numpy's products bit for bit")


def native() -> Native:
    """The library and the C functions of the compiled path (raises :class:`OSError` when
    one is missing, the layouts differ or the BLAS does not reproduce numpy exactly)."""
    lib = _library()
    reported = np.zeros(64, dtype=np.int64)
    count = lib.mt_layout(_p(reported))
    layout.check(reported[:count])
    mj = _mujoco_library()
    gemv, gemm, gesv = _numpy_blas()
    check_blas(lib, gemv, gemm, gesv)
    return Native(
        lib=lib,
        layout=tuple(int(x) for x in reported[:count]),
        mj_step1=_address(mj, "mj_step1"),
        mj_step2=_address(mj, "mj_step2"),
        mj_jac_site=_address(mj, "mj_jacSite"),
        mj_solve_m=_address(mj, "mj_solveM"),
        mju_sub_quat=_address(mj, "mju_subQuat"),
        mju_rot_vec_quat=_address(mj, "mju_rotVecQuat"),
        dgemv=gemv,
        dgemm=gemm,
        dgesv=gesv,
    )

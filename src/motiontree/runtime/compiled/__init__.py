"""The compiled 1 kHz path: the runtime's control loop without per-period Python.

``Run._control`` runs, between two tree ticks, the supervisor's checks, the MG step, the
reference, the robot's impedance law, MuJoCo's split step, the truth statistics and the
signal filters of every period. The reference implementation is Python (the objects of
:mod:`motiontree.safety`, :mod:`motiontree.motion`, :mod:`motiontree.sim`,
:mod:`motiontree.runtime.signals`); ``_kernels.c`` is the same arithmetic in C, built by
the package's install (``pip install -e .``: a C compiler is all it needs, no Python
headers), calling MuJoCo and numpy's BLAS through their C entry points — so all the
periods between two ticks are one call, and the results are the reference's bit for bit
(tests/runtime/test_compiled_*.py). Faults, NaNs and every logged event go through the
reference objects (:mod:`.layout`).

It is the default wherever it is available (the library built, MuJoCo's library and
numpy's BLAS found and reproducing numpy exactly); ``MOTIONTREE_COMPILED=0`` in the
environment, or ``Run(spec, compiled=False)``, runs the reference loop instead.
:func:`native_path` says whether it is available and why not.
"""

from __future__ import annotations

import logging
import os
from typing import Any

ENV = "MOTIONTREE_COMPILED"
"""``0`` / ``off`` / ``false`` / ``no``: run the reference loop."""
_native: Any = None
_reason: str | None = None


def enabled_by_env() -> bool:
    """False when ``MOTIONTREE_COMPILED`` switches the compiled path off."""
    return os.environ.get(ENV, "1").strip().lower() not in ("0", "off", "false", "no")


def native_path() -> tuple[Any, str | None]:
    """(the :class:`~.native.Native` library and functions, None) or (None, why the
    compiled path is unavailable); found once per process."""
    global _native, _reason
    if _native is None and _reason is None:
        try:
            from motiontree.runtime.compiled.native import native

            _native = native()
        except OSError as e:  # not built, no MuJoCo library, a BLAS that is not numpy's
            _reason = str(e)
            logging.getLogger("motiontree.runtime").warning(
                "the compiled 1 kHz path is unavailable, runs use the reference loop: %s",
                _reason,
            )
    return _native, _reason


def loop_for(run: Any) -> tuple[Any, str | None]:
    """(a :class:`~.loop.CompiledLoop` for ``run``, None) or (None, why not)."""
    nat, reason = native_path()
    if nat is None:
        return None, reason
    from motiontree.runtime.compiled.loop import CompiledLoop, ineligible, struct_mismatch

    why = struct_mismatch(nat.layout) or ineligible(run)
    if why is not None:
        return None, why
    return CompiledLoop(run, nat), None


__all__ = ["ENV", "enabled_by_env", "loop_for", "native_path"]

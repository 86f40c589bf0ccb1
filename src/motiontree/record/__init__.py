"""motiontree.record: tick samples, crash-safe MCAP recordings and Fig. 8-style plots.

Write a run with :class:`McapRecorder`, read it back with :func:`read_samples` (also after a
crash), and plot it with :func:`plot_fig8`::

    with terminate_gracefully(), McapRecorder("run.mcap", metadata={"task": "piston"}) as rec:
        for sample in run():
            rec.write(sample)
    plot_fig8(read_samples("run.mcap"), "fig8.png")
"""

from typing import TYPE_CHECKING, Any

from motiontree.record.errors import RecordingError, RecordingFileError, SampleFormatError
from motiontree.record.mcap_recorder import (
    McapRecorder,
    Recording,
    read_recording,
    read_samples,
    status_at,
)
from motiontree.record.mcap_recover import Recovery, recover_recording
from motiontree.record.schemas import TOPICS
from motiontree.record.signals import TerminationRequested, terminate_gracefully
from motiontree.record.trace import TickSample

if TYPE_CHECKING:
    from motiontree.record.plot import active_intervals, build_fig8, plot_fig8

# the plot names load matplotlib (~0.6 s); they are imported on first use, so recording
# and reading (the run loop, the CLI's other commands) never pay for it
_LAZY_PLOT_NAMES = ("active_intervals", "build_fig8", "plot_fig8")


def __getattr__(name: str) -> Any:
    if name in _LAZY_PLOT_NAMES:
        from motiontree.record import plot

        value = getattr(plot, name)
        globals()[name] = value  # later lookups skip this hook
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [
    "TOPICS",
    "McapRecorder",
    "Recording",
    "RecordingError",
    "RecordingFileError",
    "Recovery",
    "SampleFormatError",
    "TerminationRequested",
    "TickSample",
    "active_intervals",
    "build_fig8",
    "plot_fig8",
    "read_recording",
    "read_samples",
    "recover_recording",
    "status_at",
    "terminate_gracefully",
]

"""motiontree.record: tick samples, crash-safe MCAP recordings and Fig. 8-style plots.

Write a run with :class:`McapRecorder`, read it back with :func:`read_samples` (also after a
crash), and plot it with :func:`plot_fig8`::

    with terminate_gracefully(), McapRecorder("run.mcap", metadata={"task": "piston"}) as rec:
        for sample in run():
            rec.write(sample)
    plot_fig8(read_samples("run.mcap"), "fig8.png")
"""

from motiontree.record.errors import RecordingError, RecordingFileError, SampleFormatError
from motiontree.record.mcap_recorder import (
    McapRecorder,
    Recording,
    read_recording,
    read_samples,
    status_at,
)
from motiontree.record.plot import active_intervals, build_fig8, plot_fig8
from motiontree.record.schemas import TOPICS
from motiontree.record.signals import TerminationRequested, terminate_gracefully
from motiontree.record.trace import TickSample

__all__ = [
    "TOPICS",
    "McapRecorder",
    "Recording",
    "RecordingError",
    "RecordingFileError",
    "SampleFormatError",
    "TerminationRequested",
    "TickSample",
    "active_intervals",
    "build_fig8",
    "plot_fig8",
    "read_recording",
    "read_samples",
    "status_at",
    "terminate_gracefully",
]

"""motiontree.monitor — watch a run tick: a local web page and live Foxglove (issue 15).

``motiontree run TASK --serve`` opens a page (127.0.0.1, a per-run token) showing the tree
in the paper's notation coloured by status, the active primitives and the superposed
MotionConfig of the tick, the task's Fig. 8 as it happens, the safety events, and an
e-stop button that goes through the supervisor; ``--foxglove`` serves the recording's
channels over the Foxglove WebSocket protocol; ``motiontree view RECORDING.mcap`` replays
a recording in the same page. The run hands its ticks to a bounded queue and never waits
for a viewer. See docs/monitor.md.

Example::

    from motiontree.monitor import LiveMonitor, MonitorOptions
    run = Run(RunSpec(task="piston"))
    with LiveMonitor(run, MonitorOptions(serve=True)) as mon:
        print(mon.url)
        mon.finish(run.run(on_sample=mon.on_sample))
"""

from motiontree.monitor.address import check_bind
from motiontree.monitor.control import MONITOR_COMMAND, CommandGate, RateLimit
from motiontree.monitor.errors import MonitorError
from motiontree.monitor.foxglove_live import FoxgloveLive
from motiontree.monitor.hub import Snapshots, Streamer
from motiontree.monitor.live import LiveMonitor, MonitorOptions, view_of_run
from motiontree.monitor.pace import Pacer
from motiontree.monitor.replay import replay_server, view_of_recording
from motiontree.monitor.server import MonitorServer

__all__ = [
    "MONITOR_COMMAND",
    "CommandGate",
    "FoxgloveLive",
    "LiveMonitor",
    "MonitorError",
    "MonitorOptions",
    "MonitorServer",
    "Pacer",
    "RateLimit",
    "Snapshots",
    "Streamer",
    "check_bind",
    "replay_server",
    "view_of_recording",
    "view_of_run",
]

"""Watching a run live: the page server and/or Foxglove, fed from the run's ticks.

:class:`LiveMonitor` wraps a built :class:`~motiontree.runtime.Run`. Its
:meth:`~LiveMonitor.on_sample` is the run's ``on_sample`` hook: in the run's thread it
only hands the tick's :class:`~motiontree.record.trace.TickSample` (and the safety and
run events new since the last tick) to a bounded queue
(:class:`~motiontree.monitor.hub.Snapshots`) and, when paced, waits for the wall clock.
The streaming thread turns them into page frames and Foxglove messages. The page's
e-stop is the supervisor's :meth:`~motiontree.safety.Supervisor.estop` — the path
SIGINT takes.

Example::

    run = Run(RunSpec(task="piston", time_limit_s=3.0))
    with LiveMonitor(run, MonitorOptions(serve=True)) as mon:
        print(mon.url)
        mon.wait_for_viewer(30.0)
        result = run.run(on_sample=mon.on_sample)
        mon.finish(result)
"""

from __future__ import annotations

import secrets
import time
from collections.abc import Callable
from dataclasses import dataclass
from types import TracebackType
from typing import Any

from motiontree.monitor.address import check_bind
from motiontree.monitor.control import RESUME_REFUSED, CommandGate, event_json
from motiontree.monitor.errors import MonitorError
from motiontree.monitor.foxglove_live import DEFAULT_PORT as FOXGLOVE_PORT
from motiontree.monitor.foxglove_live import FoxgloveLive
from motiontree.monitor.hub import Snapshots, Streamer
from motiontree.monitor.pace import Pacer
from motiontree.monitor.server import MonitorServer
from motiontree.monitor.view import View, charts_for, describe_nodes, tick_frame, tree_svg
from motiontree.record.trace import TickSample
from motiontree.runtime import Run, RunResult


@dataclass(frozen=True)
class MonitorOptions:
    """How a run is watched: ``serve`` the page on ``bind:port`` (0: a free port),
    ``foxglove`` on ``bind:foxglove_port``; a non-loopback ``bind`` needs
    ``allow_remote``. ``speed``: simulated s per wall s (1 real time, 0 unpaced);
    ``queue``: the hand-off's capacity in ticks; ``client_queue``: the tick frames a
    page may have waiting to be sent."""

    serve: bool = False
    port: int = 0
    bind: str = "127.0.0.1"
    allow_remote: bool = False
    foxglove: bool = False
    foxglove_port: int = FOXGLOVE_PORT
    speed: float = 1.0
    queue: int = 256
    client_queue: int = 64


@dataclass(frozen=True)
class Snapshot:
    """One tick as handed from the run to the streaming thread."""

    index: int
    sample: TickSample
    safety_events: tuple[dict[str, Any], ...]
    events: tuple[dict[str, Any], ...]


def view_of_run(run: Run, *, speed: float = 1.0) -> View:
    """What the page draws of ``run``: its tree (the run's own, with its params), the
    task's plot as charts with its limits, and what is running."""
    task = run.task
    opts = dict(task.plot_options)
    threshold = None
    asked = None
    if task.plot == "fig8" and opts.get("force_limit_param"):
        name = str(opts["force_limit_param"])
        value = run.tree.blackboard.data.get(name)
        if isinstance(value, int | float) and not isinstance(value, bool):
            threshold = (name, float(value))
    if task.plot == "press" and opts.get("force_param"):
        value = run.params.get(str(opts["force_param"]))
        asked = float(value) if isinstance(value, int | float) else None
    truth_force = opts.get("truth_force") if task.plot == "press" else None
    charts = charts_for(
        task.plot,
        threshold=threshold,
        asked_n=asked,
        truth_force=truth_force,
        safety_limit_n=run.supervisor.limits.force_limit_n,
    )
    info = {
        "mode": "live",
        "task": task.name,
        "robot": run.robot_name,
        "variant": run.variant,
        "seed": run.spec.seed,
        "params": {k: v for k, v in run.params.items() if v is not None},
        "tick_hz": run.tick_hz,
        "time_limit_s": run.time_limit_s,
        "speed": speed,
        "skills": list(task.report_skills),
        "commands": True,
        "resume": RESUME_REFUSED,
    }
    return View(
        nodes=describe_nodes(run.tree),
        svg=tree_svg(run.tree),
        charts=charts,
        plot=task.plot,
        truth_force=truth_force,
        info=info,
    )


def _event(e: Any) -> dict[str, Any]:
    return {"t_s": e.t_s, "kind": e.kind, "cause": e.cause}


class LiveMonitor:
    """A run watched through the page and/or Foxglove (module docstring). A context
    manager: leaving it stops the servers (also on an exception)."""

    def __init__(self, run: Run, options: MonitorOptions) -> None:
        if not (options.serve or options.foxglove):
            raise ValueError("LiveMonitor: nothing to serve (neither serve nor foxglove)")
        check_bind(options.bind, options.allow_remote)
        self.run = run
        self.options = options
        self.token = secrets.token_hex(16)
        self.snapshots = Snapshots(options.queue)
        try:
            self.pacer = Pacer(options.speed)
        except ValueError as e:
            raise MonitorError("--speed", str(e)) from None
        self.view = view_of_run(run, speed=options.speed) if options.serve else None
        self.server: MonitorServer | None = None
        self.foxglove: FoxgloveLive | None = None
        self.gate: CommandGate | None = None
        self._streamer: Streamer | None = None
        self._index = 0
        self._n_safety = 0
        self._n_events = 0

    # --- lifecycle --------------------------------------------------------------------------
    def start(self) -> LiveMonitor:
        o, sup = self.options, self.run.supervisor
        sinks = []
        try:
            if self.view is not None:
                self.gate = CommandGate(
                    self.token, estop=sup.estop, stopped=lambda: sup.stopped, now_s=sup.now
                )
                self.server = MonitorServer(
                    self.view.as_json(),
                    token=self.token,
                    gate=self.gate,
                    bind=o.bind,
                    port=o.port,
                    allow_remote=o.allow_remote,
                    client_queue=o.client_queue,
                    extra_stats=self._hub_stats,
                ).start()
                sinks.append(self._page_sink(self.server, self.view))
            if o.foxglove:
                self.foxglove = FoxgloveLive(
                    bind=o.bind, port=o.foxglove_port, allow_remote=o.allow_remote
                ).start()
                sinks.append(self._foxglove_sink(self.foxglove))
        except BaseException:
            self.close()
            raise
        self._streamer = Streamer(self.snapshots, sinks).start()
        return self

    def __enter__(self) -> LiveMonitor:
        return self.start()

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()

    @property
    def url(self) -> str | None:
        """The page's address, token in its fragment (None: not serving)."""
        return self.server.url if self.server is not None else None

    def wait_for_viewer(self, timeout_s: float) -> bool:
        """Wait up to ``timeout_s`` for a page to connect or a Foxglove client to
        subscribe; whether one did."""
        deadline = time.monotonic() + timeout_s
        while True:
            if self.server is not None and self.server.connected.is_set():
                return True
            if self.foxglove is not None and self.foxglove.subscribed.is_set():
                return True
            left = deadline - time.monotonic()
            if left <= 0:
                return False
            time.sleep(min(0.05, left))

    # --- the run's thread -------------------------------------------------------------------
    def on_sample(self, sample: TickSample) -> None:
        """The run's ``on_sample``: hand the tick over (never waits for a viewer), then
        pace."""
        sup_events, run_events = self.run.supervisor.events, self.run.events
        new_safety = tuple(_event(e) for e in sup_events[self._n_safety :])
        new_events = tuple(dict(e) for e in run_events[self._n_events :])
        self._n_safety, self._n_events = len(sup_events), len(run_events)
        self.snapshots.offer(Snapshot(self._index, sample, new_safety, new_events))
        self._index += 1
        self.pacer.wait_until(sample.t_s)

    # --- the streaming thread ---------------------------------------------------------------
    def _page_sink(self, server: MonitorServer, view: View) -> Callable[[list[Snapshot]], None]:
        def to_page(batch: list[Snapshot]) -> None:
            frames = []
            for snap in batch:
                frame = tick_frame(
                    view,
                    snap.index,
                    snap.sample,
                    safety_events=snap.safety_events,
                    events=snap.events,
                )
                frame["hub_dropped"] = self.snapshots.dropped
                frames.append(frame)
            server.publish(frames)

        return to_page

    def _foxglove_sink(self, fox: FoxgloveLive) -> Callable[[list[Snapshot]], None]:
        def to_foxglove(batch: list[Snapshot]) -> None:
            for snap in batch:
                fox.publish(snap.sample)

        return to_foxglove

    def _hub_stats(self) -> dict[str, Any]:
        return {
            "hub_offered": self.snapshots.offered,
            "hub_dropped": self.snapshots.dropped,
            "paced_wait_s": self.pacer.waited_s,
        }

    # --- the end ----------------------------------------------------------------------------
    def stats(self) -> dict[str, Any]:
        """Frames handed over and dropped (the hand-off's, the pages'), Foxglove ticks."""
        out: dict[str, Any] = self._hub_stats()
        if self.server is not None:
            s = self.server.stats()
            out.update(
                page_frames=s["frames"],
                page_dropped=s["dropped"],
                page_clients=len(s["clients"]),
                refused=s["stream_refusals"] + s["command_refusals"],
            )
        if self.foxglove is not None:
            out["foxglove_ticks"] = self.foxglove.published
        return out

    def finish(self, result: RunResult) -> None:
        """The run is over: deliver what is queued, tell the pages how it ended, close;
        the commands' log goes into ``result.events`` and the counters into
        ``result.timing`` (``monitor_*``: they differ between runs, as wall-clock
        figures do)."""
        if self._streamer is not None:
            self._streamer.stop()
        end = {
            "type": "end",
            "outcome": result.outcome,
            "ended": result.ended,
            "success": result.success,
            "sim_time_s": result.sim_time_s,
            "safety_events": result.safety_events,
        }
        if self.gate is not None:
            result.events.extend(event_json(e) for e in self.gate.log)
            result.events.sort(key=lambda e: float(e["t_s"]))
        self.close(end=end)
        for k, v in self.stats().items():
            result.timing[f"monitor_{k}"] = float(v)

    def close(self, *, end: dict[str, Any] | None = None) -> None:
        if self._streamer is not None:
            self._streamer.stop()
        if self.server is not None:
            self.server.stop(end=end)
        if self.foxglove is not None:
            self.foxglove.stop()

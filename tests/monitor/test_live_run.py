"""A watched run: the e-stop over the page's API stops it within 2 ticks, through the
supervisor; clients that stall or send garbage leave the run exactly as it is unwatched."""

from __future__ import annotations

import json
import threading
from typing import Any

import pytest

from motiontree.monitor import LiveMonitor, MonitorOptions
from motiontree.runtime import Run, RunSpec
from tests.monitor._client import command, stalled_client, stream, wait_until

pytest.importorskip("mujoco")
pytestmark = pytest.mark.slow

SPEC = RunSpec(
    task="piston",
    variant="A",
    params={"misalignment_mm": 3.0},
    seed=1,
    robot="gantry",
    time_limit_s=5.0,
    tick_hz=100.0,  # 500 frames in 5 s: more than a stalled client's buffers take
)


def comparable(summary: dict[str, Any]) -> dict[str, Any]:
    """A run's summary without what differs between runs anyway (wall clock) or what the
    monitor adds (its log in ``events``)."""
    return {k: v for k, v in summary.items() if k not in ("timing", "events")}


def test_stalled_garbage_and_leaving_clients_change_nothing_in_the_run() -> None:
    plain = Run(SPEC).run().summary()
    run = Run(SPEC)
    left: list[int] = []
    with LiveMonitor(run, MonitorOptions(serve=True, speed=0.0)) as mon:
        assert mon.server is not None
        port = mon.server.port
        stalled = stalled_client(port, mon.token)
        junk = stalled_client(port, mon.token)  # then garbage: no WebSocket frame at all
        junk.sendall(b"\x81\x05estop" + bytes(range(256)))

        def leave_mid_run() -> None:  # reads a few batches, then is gone without a word
            with stream(port, mon.token) as ws:
                for _ in range(4):
                    left.append(len(ws.recv(10)))
                ws.socket.close()  # the connection cut, no closing handshake

        leaver = threading.Thread(target=leave_mid_run)
        leaver.start()
        wait_until("the stalled and the leaving client", lambda: len(mon.server.clients) >= 2)  # type: ignore[union-attr]
        result = run.run(on_sample=mon.on_sample)
        leaver.join(10.0)
        mon.finish(result)
        stalled.close()
        junk.close()
    assert len(left) == 4  # it did read, then left while the run went on
    watched = result.summary()
    assert comparable(watched) == comparable(plain)
    assert watched["outcome"] == "ok" and watched["sim_time_s"] == 5.0
    tm = watched["timing"]
    assert tm["monitor_hub_offered"] == 501 and tm["monitor_hub_dropped"] == 0
    assert tm["monitor_page_dropped"] > 0  # the stalled client's, counted


def test_an_estop_from_the_page_api_stops_the_run_within_two_ticks() -> None:
    run = Run(RunSpec(task="piston", variant="C", seed=1, robot="gantry", time_limit_s=3.0))
    pressed: dict[str, Any] = {}
    with LiveMonitor(run, MonitorOptions(serve=True, speed=1.0)) as mon:
        assert mon.server is not None
        port, token = mon.server.port, mon.token
        base = f"http://127.0.0.1:{port}"

        def page() -> None:  # what the page does: watch the frames, press at tick 20
            with stream(port, token) as ws:
                json.loads(ws.recv(10))
                while True:
                    msg = json.loads(ws.recv(10))
                    f = msg["frames"][-1] if msg.get("type") == "ticks" else {"i": -1}
                    if f["i"] >= 20:
                        pressed["refused"] = command(base, None, command="estop")[0]
                        pressed["frame"] = f
                        pressed["answer"] = command(
                            base, token, command="estop", page_tick=f["i"], page_t_s=f["t_s"]
                        )
                        return

        watcher = threading.Thread(target=page)
        watcher.start()
        mon.wait_for_viewer(20.0)
        result = run.run(on_sample=mon.on_sample)
        mon.finish(result)
        watcher.join(10.0)
    assert pressed["refused"] == 401
    assert pressed["answer"][0] == 200
    assert result.outcome == "stopped(estop)" and result.ended == "safety_stop"
    (stop,) = result.safety_events
    assert stop["cause"].startswith("emergency stop: monitor command from 127.0.0.1")
    late_ticks = (stop["t_s"] - pressed["frame"]["t_s"]) * run.tick_hz
    assert 0.0 < late_ticks <= 2.0, late_ticks
    logged = [e for e in result.events if e["kind"] == "monitor_command"]
    assert [e["detail"]["status"] for e in logged] == [401, 200]
    assert logged[1]["detail"]["page_tick"] == pressed["frame"]["i"]

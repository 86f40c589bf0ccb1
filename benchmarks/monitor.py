"""What watching a run costs the run: real-time factor with the monitor against without.

Not a test. One spec (piston, experiment A at 3 mm, seed 1, 20 s simulated: 401 ticks, it
never succeeds so every run is the same length), unpaced (``speed 0``: pacing would make
every real-time factor 1), in rounds of:

* ``none``    — the run as ``motiontree run`` makes it (every tick's sample kept);
* ``page``    — ``--serve`` with one page connected: a real headless Chromium showing it
  (selenium + Debian's chromedriver), or, without them, a WebSocket client reading every
  frame (the line says which);
* ``stalled`` — ``--serve`` with one client that handshakes and never reads a byte;
* ``foxglove`` (``--foxglove``) — live Foxglove with one client subscribed to every channel.

Each round runs every condition once, starting with another each round, so outside load on
the shared 2-core machine (runs of one spec vary by ±20 % there) hits them alike. The
ratio to ``none`` is the median of the rounds' ratios; "best to best" compares the fastest
runs. CPU time, which other users' load moves far less: the run thread's against none's,
and the other threads' (the monitor's streaming, server and Foxglove threads; the browser
is another process) — with the GIL, the most they can take from the run thread. Prints a
line per round, one per condition and, last,
``page_rtf_ratio=… stalled_rtf_ratio=… stalled_dropped=…``.

Run: ``.venv/bin/python benchmarks/monitor.py [--repeat 8] [--robot iiwa] [--foxglove]``
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import socket
import statistics
import sys
import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from motiontree.monitor import LiveMonitor, MonitorOptions
from motiontree.runtime import Run, RunSpec

# the test suite's clients (a page's WebSocket, the stalled one): one copy, in tests/
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from tests.monitor._client import stalled_client, stream, wait_until


def spec(robot: str) -> RunSpec:
    return RunSpec(
        task="piston",
        variant="A",
        params={"misalignment_mm": 3.0},
        seed=1,
        robot=robot,
        time_limit_s=20.0,
    )


class Browser:
    """One headless Chromium for all rounds (None fields: not installed)."""

    def __init__(self) -> None:
        self.driver: Any = None
        chromium, driver = shutil.which("chromium"), shutil.which("chromedriver")
        if chromium and driver:
            from selenium import webdriver
            from selenium.webdriver.chrome.service import Service

            opts = webdriver.ChromeOptions()
            opts.binary_location = chromium
            for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--no-proxy-server",
                        "--disable-dev-shm-usage", "--window-size=1500,940"):  # fmt: skip
                opts.add_argument(arg)
            from selenium.common.exceptions import SessionNotCreatedException

            try:
                self.driver = webdriver.Chrome(
                    service=Service(executable_path=driver), options=opts
                )
            except SessionNotCreatedException:  # Chromium slow to start on a loaded machine
                self.driver = webdriver.Chrome(
                    service=Service(executable_path=driver), options=opts
                )

    @property
    def kind(self) -> str:
        return "headless Chromium" if self.driver is not None else "WebSocket reader"

    def quit(self) -> None:
        if self.driver is not None:
            self.driver.quit()


Figures = tuple[float, float, float, dict[str, Any]]
"""Of one run: wall real-time factor, the run thread's CPU s, the other threads' CPU s
(the monitor's: streaming, server, Foxglove), the monitor's counters."""


def timed(run: Run, **kw: Any) -> tuple[Any, float, float]:
    """The run's result, the CPU time of this (the run's) thread in it, and that of the
    process's other threads (the browser is another process: not counted), s."""
    proc0, main0 = time.process_time(), time.thread_time()
    result = run.run(**kw)
    main = time.thread_time() - main0
    return result, main, time.process_time() - proc0 - main


def alone(robot: str) -> Figures:
    """The run as ``motiontree run`` does it without ``--serve``: every sample kept."""
    kept: list[Any] = []
    result, main, other = timed(Run(spec(robot)), on_sample=kept.append)
    return result.timing["real_time_factor"], main, other, {}


def watched(
    robot: str, options: MonitorOptions, attach: Callable[[LiveMonitor], Callable[[], None]]
) -> Figures:
    """The run as ``motiontree run --serve`` does it (samples kept, then handed to the
    monitor) with the client ``attach`` connects (it returns its closer)."""
    run = Run(spec(robot))
    kept: list[Any] = []

    def keep(sample: Any) -> None:
        kept.append(sample)
        mon.on_sample(sample)

    with LiveMonitor(run, options) as mon:
        close = attach(mon)
        if not mon.wait_for_viewer(30.0):
            raise SystemExit("benchmark: the client did not connect")
        browser0 = browser_cpu_s()
        result, main, other = timed(run, on_sample=keep)
        browser = browser_cpu_s() - browser0
        mon.finish(result)
        close()
    return result.timing["real_time_factor"], main, other, {**mon.stats(), "browser": browser}


def browser_cpu_s() -> float:
    """CPU time of every Chromium process on the machine so far (Linux /proc), s."""
    total = 0.0
    tick = os.sysconf("SC_CLK_TCK")
    for pid in (p for p in os.listdir("/proc") if p.isdigit()):
        try:
            with open(f"/proc/{pid}/comm") as f:
                if "chrom" not in f.read():
                    continue
            with open(f"/proc/{pid}/stat") as f:
                fields = f.read().rsplit(")", 1)[1].split()
        except OSError:  # gone meanwhile
            continue
        total += (int(fields[11]) + int(fields[12])) / tick  # utime + stime
    return total


def attach_page(browser: Browser) -> Callable[[LiveMonitor], Callable[[], None]]:
    def attach(mon: LiveMonitor) -> Callable[[], None]:
        if browser.driver is not None:
            browser.driver.get(mon.url)
            return lambda: None
        if mon.server is None:
            raise SystemExit("benchmark: no page server")
        ws = stream(mon.server.port, mon.token)
        reader = threading.Thread(target=_read_all, args=(ws,), daemon=True)
        reader.start()
        return ws.close

    return attach


def _read_all(ws: Any) -> None:
    try:
        while True:
            ws.recv()
    except Exception:  # closed at the end of the run
        return


def attach_stalled(mon: LiveMonitor) -> Callable[[], None]:
    if mon.server is None:
        raise SystemExit("benchmark: no page server")
    s: socket.socket = stalled_client(mon.server.port, mon.token)
    return s.close


def attach_foxglove(mon: LiveMonitor) -> Callable[[], None]:
    from websockets.sync.client import connect
    from websockets.typing import Subprotocol

    if mon.foxglove is None:
        raise SystemExit("benchmark: no Foxglove server")
    ws = connect(
        f"ws://127.0.0.1:{mon.foxglove.port}",
        subprotocols=[Subprotocol("foxglove.sdk.v1")],
        proxy=None,
        legacy=True,  # a plain connection object, closed by the closer returned
    )
    ids: list[int] = []
    while len(ids) < 5:
        msg = json.loads(ws.recv(10))
        if msg["op"] == "advertise":
            ids += [c["id"] for c in msg["channels"]]
    ws.send(
        json.dumps(
            {
                "op": "subscribe",
                "subscriptions": [{"id": i, "channelId": c} for i, c in enumerate(ids)],
            }
        )
    )
    fox = mon.foxglove
    wait_until("every channel subscribed", lambda: fox.subscriptions == len(ids))
    threading.Thread(target=_read_all, args=(ws,), daemon=True).start()
    return ws.close


def load() -> str:
    """The 1-minute load average (Linux), as the machine's own word on how shared it is."""
    try:
        with open("/proc/loadavg") as f:
            return f.read().split()[0]
    except OSError:
        return "?"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=8)
    ap.add_argument("--robot", default="iiwa")
    ap.add_argument("--foxglove", action="store_true", help="also time live Foxglove")
    args = ap.parse_args()
    browser = Browser()
    print(f"load average at the start: {load()}")
    serve = MonitorOptions(serve=True, speed=0.0)
    fox = MonitorOptions(foxglove=True, foxglove_port=0, speed=0.0)
    conditions: list[tuple[str, Callable[[], Figures]]] = [
        ("none", lambda: alone(args.robot)),
        ("page", lambda: watched(args.robot, serve, attach_page(browser))),
        ("stalled", lambda: watched(args.robot, serve, attach_stalled)),
    ]
    if args.foxglove:
        conditions.append(("foxglove", lambda: watched(args.robot, fox, attach_foxglove)))
    got: dict[str, list[Figures]] = {name: [] for name, _ in conditions}
    try:
        for r in range(args.repeat):
            k = r % len(conditions)  # each round starts with another condition
            for name, measure in conditions[k:] + conditions[:k]:
                got[name].append(measure())
            print(f"round {r + 1}: " + ", ".join(f"{n} {v[-1][0]:.2f}x" for n, v in got.items()))
    finally:
        browser.quit()
    print(
        f"spec: piston A 3 mm, {args.robot}, 20 s simulated (401 ticks), unpaced; "
        f"page client: {browser.kind}; {args.repeat} rounds; load average now {load()} "
        f"on {os.cpu_count()} cores"
    )
    ratio: dict[str, float] = {}
    none_wall = [n[0] for n in got["none"]]
    none_main = statistics.median(n[1] for n in got["none"])
    for name, runs in got.items():
        wall = [w for w, _, _, _ in runs]
        # the ratio within each round (its runs follow each other), then the median
        ratio[name] = statistics.median(w / n for w, n in zip(wall, none_wall, strict=True))
        best = max(wall) / max(none_wall)
        main = statistics.median(m for _, m, _, _ in runs)
        other = statistics.median(o for _, _, o, _ in runs)
        line = (
            f"{name:9s} real-time factor median {statistics.median(wall):.2f}x (min "
            f"{min(wall):.2f}, max {max(wall):.2f}); ratio to none: median of rounds "
            f"{ratio[name]:.3f}, best to best {best:.3f}; CPU: run thread {main:.2f} s "
            f"({main / none_main:.3f} of none's), other threads {other:.3f} s "
            f"({other / main:.1%} of the run thread's)"
        )
        if runs[0][3]:
            hub = max(st["hub_dropped"] for _, _, _, st in runs)
            pages = sorted({st.get("page_dropped", 0) for _, _, _, st in runs})
            line += f"; dropped: hand-off at most {hub}, page frames {pages}"
            browser = statistics.median(st["browser"] for _, _, _, st in runs)
            if browser > 0.005:
                line += f"; the browser's CPU {browser:.2f} s a run"
        print(line)
    dropped = statistics.median(st["page_dropped"] for _, _, _, st in got["stalled"])
    print(
        f"page_rtf_ratio={ratio['page']:.3f} stalled_rtf_ratio={ratio['stalled']:.3f} "
        f"stalled_dropped={dropped:.0f}"
    )


if __name__ == "__main__":
    main()

"""The monitor in a real headless Chromium during a piston run (``motiontree run piston
--serve``): the page shows the node statuses the recording has for the same ticks, its
force chart has every sample of the run, its E-STOP button stops the run within 2 ticks
(outcome ``stopped(estop)``, exit 3), and a request without the token is refused.

Needs Debian's ``chromium`` and ``chromium-driver`` (``make test`` installs them where it
can: scripts/install-chromium.sh); without them this test SKIPS, saying so. It leaves a
screenshot of the page mid-run; with ``MOTIONTREE_MONITOR_SCREENSHOT=FILE.png`` it writes it
there too, in 64 colours (docs/img/monitor.png is made so).
"""

from __future__ import annotations

import json
import math
import os
import re
import shutil
import struct
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import pytest

from motiontree.record import McapRecorder, read_samples
from tests.monitor._client import command, http

pytest.importorskip("mujoco")
pytestmark = pytest.mark.slow

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
CHROMEDRIVER = shutil.which("chromedriver")
ESTOP_AT_TICK = 24
WINDOW = (1500, 940)


def browser() -> Any:
    if CHROMIUM is None or CHROMEDRIVER is None:
        pytest.skip(
            "no chromium / chromedriver on this machine: apt-get install chromium "
            "chromium-driver (make test does it where it is root and apt is there)"
        )
    webdriver = pytest.importorskip("selenium.webdriver")
    from selenium.webdriver.chrome.service import Service

    opts = webdriver.ChromeOptions()
    opts.binary_location = CHROMIUM
    for arg in (
        "--headless=new",
        "--no-sandbox",  # root in a container
        "--disable-gpu",
        "--disable-dev-shm-usage",
        "--no-proxy-server",
        f"--window-size={WINDOW[0]},{WINDOW[1]}",
    ):
        opts.add_argument(arg)
    # the system's chromedriver, named: selenium-manager never downloads anything
    from selenium.common.exceptions import SessionNotCreatedException

    try:
        return webdriver.Chrome(service=Service(executable_path=CHROMEDRIVER), options=opts)
    except SessionNotCreatedException:
        # once, on the loaded 2-core machine: Chromium did not write its DevToolsActivePort
        # within chromedriver's wait, and a start right after came up: one retry
        return webdriver.Chrome(service=Service(executable_path=CHROMEDRIVER), options=opts)


READ_PAGE = """
const shown = Number(document.getElementById('tick').dataset.shown);
const st = {};
document.querySelectorAll('[data-path]').forEach(
    (e) => { st[e.getAttribute('data-path')] = e.getAttribute('data-status'); });
return {shown: shown, state: document.body.dataset.state, statuses: st,
        t: document.getElementById('time').textContent};
"""


def start_run(tmp_path: Path) -> tuple[subprocess.Popen[str], str]:
    cmd = [
        sys.executable, "-m", "motiontree.cli", "run", "piston", "--robot", "gantry",
        "--seed", "1", "--time-limit-s", "3", "--serve", "--wait-s", "60",
        "--record", str(tmp_path / "run.mcap"), "--json",
    ]  # fmt: skip
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
    proc = subprocess.Popen(
        cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env, cwd=tmp_path
    )
    assert proc.stdout is not None
    line = proc.stdout.readline()
    m = re.search(r"open (http://127\.0\.0\.1:\d+/#token=[0-9a-f]+)", line)
    if m is None:
        proc.kill()
        raise AssertionError(f"no monitor address printed: {line!r} {proc.stderr.read()!r}")  # type: ignore[union-attr]
    return proc, m.group(1)


def png_size(path: Path) -> tuple[int, int]:
    head = path.read_bytes()[:24]
    assert head[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    w, h = struct.unpack(">II", head[16:24])
    return w, h


def test_the_page_shows_the_run_and_its_estop_stops_it(tmp_path: Path) -> None:
    driver = browser()
    proc, url = start_run(tmp_path)
    base = url.split("/#token=")[0]
    seen: dict[int, dict[str, str]] = {}
    try:
        driver.get(url)
        pressed_at = None
        deadline = time.monotonic() + 60.0
        refused = None
        while time.monotonic() < deadline:
            page = driver.execute_script(READ_PAGE)
            if page["shown"] >= 0 and page["state"] == "live":
                seen[page["shown"]] = page["statuses"]
            if pressed_at is None and page["shown"] >= ESTOP_AT_TICK:
                driver.save_screenshot(str(tmp_path / "live.png"))  # the docs' picture
                refused = command(base, None, command="estop")  # no token, mid-run
                driver.find_element("id", "estop").click()
                pressed_at = page["shown"]
            if page["state"] in ("stopped", "ended"):
                break
            time.sleep(0.02)
        shot = tmp_path / "ended.png"
        driver.save_screenshot(str(shot))
        chart = driver.execute_script(
            "const c = window.motiontree.charts.force.plot.data; return [c[0], c[1]];"
        )
        pressed = driver.execute_script("return window.motiontree.estopPressed;")
        resources = driver.execute_script(
            "return performance.getEntriesByType('resource').map((r) => r.name);"
        )
        end_text = driver.find_element("id", "state").text
    finally:
        driver.quit()
        out, err = proc.communicate(timeout=60)
    assert proc.returncode == 3, (out[-2000:], err[-2000:])  # stopped by the safety layer
    result = json.loads(out.strip().splitlines()[-1])
    samples = read_samples(tmp_path / "run.mcap")

    # what the page showed is what the recording has for those ticks
    assert len(seen) >= 15, sorted(seen)
    for tick, statuses in seen.items():
        assert statuses == dict(samples[tick].statuses), tick
    assert len({json.dumps(s, sort_keys=True) for s in seen.values()}) >= 2  # it changed

    # the force chart has the run's samples, every one
    t_chart, f_chart = chart
    assert t_chart == [s.t_s for s in samples]
    norms = [math.sqrt(sum(x * x for x in s.wrench[:3])) for s in samples]
    assert f_chart == pytest.approx(norms, rel=1e-12, abs=1e-12)

    # the page's e-stop stopped the run through the supervisor within 2 ticks
    assert pressed_at is not None and pressed["page_tick"] >= ESTOP_AT_TICK
    assert result["outcome"] == "stopped(estop)" and result["ended"] == "safety_stop"
    (stop,) = result["safety_events"]
    assert stop["kind"] == "estop" and "monitor command from 127.0.0.1" in stop["cause"]
    late_ticks = (stop["t_s"] - pressed["page_t_s"]) * 20.0
    assert 0.0 < late_ticks <= 2.0, (stop, pressed)
    assert "ended: stopped(estop)" in end_text

    # the request without the token was refused and is in the log; nothing else stopped it
    assert refused is not None and refused[0] == 401
    logged = [e for e in result["events"] if e["kind"] == "monitor_command"]
    assert [(e["detail"]["status"], e["detail"]["accepted"]) for e in logged] == [
        (401, False),
        (200, True),
    ]
    assert result["timing"]["monitor_page_dropped"] == 0

    # nothing came from outside this machine
    assert resources and all(r.startswith(base + "/") for r in resources), resources
    for png in (tmp_path / "live.png", shot):
        assert png_size(png)[0] >= 1000 and png.stat().st_size > 20_000  # a page, not blank
    target = os.environ.get("MOTIONTREE_MONITOR_SCREENSHOT")
    if target:  # 64 colours: a third of the size, the same picture for the docs
        from PIL import Image

        with Image.open(tmp_path / "live.png") as im:
            im.convert("RGB").quantize(64).save(target, optimize=True)


def test_the_replay_page_of_a_recording(tmp_path: Path) -> None:
    """``motiontree view``: the same page, every tick of the recording, a slider."""
    driver = browser()
    from motiontree.monitor import replay_server
    from motiontree.runtime import RunSpec
    from motiontree.runtime.outputs import run_with_outputs

    mcap = tmp_path / "run.mcap"
    spec = RunSpec(task="piston", variant="C", seed=1, robot="gantry", time_limit_s=1.0)
    run_with_outputs(spec, record_path=mcap, raw_replay=False)
    samples = read_samples(mcap)
    moved = tmp_path / "moved.mcap"  # its task file gone: the page draws an outline
    with McapRecorder(moved, metadata={"task": "piston", "task_file": "/no/such/task.yaml"}) as r:
        for s in samples:
            r.write(s)
    pages = []
    try:
        for path in (mcap, moved):
            server = replay_server(path).start()
            try:
                driver.get(server.url)
                for _ in range(500):
                    if driver.execute_script("return window.motiontree.frames.length;") == len(
                        samples
                    ):
                        break
                    time.sleep(0.02)
                command_url = f"http://127.0.0.1:{server.port}/api/command"
                assert http(command_url, method="POST")[0] == 404
                driver.execute_script(
                    "const s = document.getElementById('slider'); s.value = 7;"
                    "s.dispatchEvent(new Event('input'));"
                )
                pages.append(driver.execute_script(READ_PAGE))
                assert driver.find_element("id", "estop").get_attribute("disabled") is not None
                svg = driver.execute_script("return !!document.querySelector('#tree svg');")
                assert svg is (path == mcap and shutil.which("dot") is not None)
            finally:
                server.stop()
    finally:
        driver.quit()
    for page in pages:
        assert page["shown"] == 7 and page["state"] == "ended"
        assert page["statuses"] == dict(samples[7].statuses)

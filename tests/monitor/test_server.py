"""The page server on 127.0.0.1: the token on every API route, Host and Origin checks, no
outside resources, and clients that stall or send garbage change nothing."""

from __future__ import annotations

import json
import re
import socket
from collections.abc import Iterator
from typing import Any

import pytest
from websockets.exceptions import ConnectionClosed, InvalidStatus

from motiontree.monitor import MonitorError, MonitorServer, check_bind
from motiontree.monitor.server import STATIC_DIR
from tests.monitor._client import command, http, stalled_client, stream, wait_until
from tests.monitor.test_control import TOKEN, FakeRun

HELLO: dict[str, Any] = {
    "info": {"mode": "live", "commands": True},
    "nodes": [],
    "charts": [],
    "svg": None,
}


Served = tuple[MonitorServer, FakeRun]


@pytest.fixture
def served() -> Iterator[tuple[MonitorServer, FakeRun]]:
    run = FakeRun()
    server = MonitorServer(HELLO, token=TOKEN, gate=run.gate(), client_queue=16).start()
    try:
        yield server, run
    finally:
        server.stop()


def base(server: MonitorServer) -> str:
    return f"http://127.0.0.1:{server.port}"


def frame(i: int, pad: int = 0) -> dict[str, object]:
    return {"type": "tick", "i": i, "t_s": i * 0.05, "pad": "x" * pad}


def test_without_the_token_the_stream_state_and_commands_are_refused(served: Served) -> None:
    server, run = served
    assert http(f"{base(server)}/api/stream")[0] == 401
    assert http(f"{base(server)}/api/state")[0] == 401
    status, _, hdrs = http(
        f"{base(server)}/api/state", headers={"Authorization": "Bearer " + "f" * 32}
    )
    assert status == 401 and hdrs["WWW-Authenticate"].startswith("Bearer")
    with pytest.raises(InvalidStatus) as e:
        stream(server.port, None)
    assert e.value.response.status_code == 401
    with pytest.raises(InvalidStatus):
        stream(server.port, "0" * 32)
    assert command(base(server), None, command="estop")[0] == 401
    assert command(base(server), "0" * 32, command="estop")[0] == 401
    assert run.estops == []
    assert server.stats()["stream_refusals"] == 5  # the two state and three stream requests


def test_with_the_token_the_page_gets_its_view_the_history_and_every_frame(served: Served) -> None:
    server, run = served
    server.publish([frame(0)])
    wait_until("the first frame in the history", lambda: len(server.history) == 1)
    with stream(server.port, TOKEN) as ws:
        assert ws.subprotocol == "motiontree.v1"
        hello = json.loads(ws.recv(10))
        assert hello["type"] == "hello" and hello["info"]["mode"] == "live"
        assert [f["i"] for f in hello["history"]] == [0]
        for i in range(1, 5):
            server.publish([frame(i)])
        server.publish([frame(5), frame(6)])  # a batch: one message
        got = [json.loads(ws.recv(10)) for _ in range(5)]
        assert {m["type"] for m in got} == {"ticks"}
        assert [[f["i"] for f in m["frames"]] for m in got] == [[1], [2], [3], [4], [5, 6]]
        status, answer = command(base(server), TOKEN, command="estop", page_tick=4)
        assert status == 200 and answer["accepted"] and len(run.estops) == 1
        event = json.loads(ws.recv(10))  # the command's log entry reaches the page too
        assert event["type"] == "event" and event["event"]["kind"] == "monitor_command"
    state = http(f"{base(server)}/api/state", headers={"Authorization": f"Bearer {TOKEN}"})[1]
    assert state["frames"] == 7 and state["dropped"] == 0


def test_another_host_or_origin_is_refused(served: Served) -> None:
    server, run = served
    auth = {"Authorization": f"Bearer {TOKEN}"}
    # a page on another site whose name was rebound to 127.0.0.1 sends its own Host
    assert http(f"{base(server)}/", headers={"Host": "evil.example:80"})[0] == 403
    assert http(f"{base(server)}/api/state", headers={**auth, "Host": "evil.example"})[0] == 403
    status, _, _ = http(
        f"{base(server)}/api/command",
        method="POST",
        body=b'{"command": "estop"}',
        headers={**auth, "Content-Type": "application/json", "Origin": "http://evil.example"},
    )
    assert status == 403 and run.estops == []
    with pytest.raises(InvalidStatus):
        stream(server.port, TOKEN, origin="http://evil.example")


def test_the_page_loads_nothing_from_outside(served: Served) -> None:
    server, _ = served
    status, _, hdrs = http(f"{base(server)}/")
    csp = hdrs["Content-Security-Policy"]
    assert status == 200 and "default-src 'none'" in csp and "script-src 'self'" in csp
    html = (STATIC_DIR / "index.html").read_text()
    refs = re.findall(r'(?:src|href)="([^"]+)"', html)
    assert refs and all(r.startswith("/static/") for r in refs), refs
    for r in refs:  # every one is shipped (and served)
        assert (STATIC_DIR / r.removeprefix("/static/")).is_file()
        assert http(f"{base(server)}{r}")[0] == 200
    license_text = (STATIC_DIR / "vendor" / "uPlot.LICENSE").read_text()
    assert "MIT License" in license_text and "Leon Sorokin" in license_text
    assert http(f"{base(server)}/static/../server.py")[0] in (403, 404)


def test_a_stalled_client_loses_frames_the_others_get_them_all(served: Served) -> None:
    server, _ = served
    stalled = stalled_client(server.port, TOKEN)
    try:
        with stream(server.port, TOKEN) as ws:
            json.loads(ws.recv(10))  # hello
            wait_until("both clients", lambda: len(server.clients) == 2)
            got = []
            for i in range(400):  # ~2 KB each: far more than the stalled client's buffers
                server.publish([frame(i, pad=2000)])
                got += [f["i"] for f in json.loads(ws.recv(10))["frames"]]
            assert got == list(range(400))
            wait_until(
                "frames dropped for the stalled client",
                lambda: server.stats()["dropped"] > 0,
            )
            by_peer = server.stats()["clients"]
            assert sorted(c["dropped"] > 0 for c in by_peer) == [False, True]
    finally:
        stalled.close()


def test_garbage_from_a_client_changes_nothing(served: Served) -> None:
    server, run = served
    raw = socket.create_connection(("127.0.0.1", server.port))
    raw.sendall(b"\x00\xffNOT HTTP AT ALL\r\n\r\n")
    assert raw.recv(100).split(b"\r\n")[0].endswith(b" 400 Bad Request")
    raw.close()
    with stream(server.port, TOKEN) as ws:
        json.loads(ws.recv(10))
        ws.send("estop")  # the stream takes no commands: ignored
        ws.send(b"\x00\x01")
        wait_until("the messages counted", lambda: server.clients[0].ignored == 2)
        ws.send("x" * 10_000)  # over the 4 KiB a client may send: cut off
        with pytest.raises(ConnectionClosed):
            while True:
                ws.recv(10)
    assert run.estops == []
    with stream(server.port, TOKEN) as ws:  # the server goes on serving
        assert json.loads(ws.recv(10))["type"] == "hello"


def test_binding_beyond_loopback_needs_the_explicit_flag() -> None:
    for addr in ("0.0.0.0", "::", "192.0.2.1"):  # noqa: S104 - refusing them is the test
        with pytest.raises(MonitorError, match="--allow-remote") as e:
            check_bind(addr, allow_remote=False)
        assert e.value.field == "--bind"
        check_bind(addr, allow_remote=True)  # allowed when asked (nothing is bound here)
    with pytest.raises(MonitorError, match="IP address"):
        check_bind("example.org", allow_remote=False)
    for addr in ("127.0.0.1", "::1", "localhost", "127.0.0.2"):
        check_bind(addr, allow_remote=False)
    with pytest.raises(MonitorError, match="--bind"):
        MonitorServer(HELLO, token=TOKEN, bind="0.0.0.0")  # noqa: S104 - refused, not bound


def test_a_port_in_use_is_a_clear_error(served: Served) -> None:
    server, _ = served
    with pytest.raises(MonitorError, match=f"cannot listen on 127.0.0.1:{server.port}"):
        MonitorServer(HELLO, token=TOKEN, port=server.port).start()

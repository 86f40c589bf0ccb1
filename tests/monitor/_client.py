"""Clients of a monitor server for the tests: HTTP without proxies, the WebSocket with
the token as the page sends it, and a raw socket that handshakes and then never reads."""

from __future__ import annotations

import base64
import json
import os
import socket
import time
import urllib.error
import urllib.request
from collections.abc import Callable
from typing import Any

from websockets.sync.client import ClientConnection, connect

_OPENER = urllib.request.build_opener(urllib.request.ProxyHandler({}))


def http(
    url: str,
    *,
    method: str = "GET",
    body: bytes | None = None,
    headers: dict[str, str] | None = None,
) -> tuple[int, dict[str, Any], dict[str, str]]:
    """(status, JSON body or {}, headers) of one request; never raises for a status."""
    if not url.startswith("http://127.0.0.1:"):
        raise ValueError(f"the tests talk to this machine's loopback only, not {url!r}")
    req = urllib.request.Request(url, data=body, method=method, headers=headers or {})  # noqa: S310 - checked above
    try:
        with _OPENER.open(req, timeout=10) as r:
            data, status, hdrs = r.read(), r.status, dict(r.headers)
    except urllib.error.HTTPError as e:
        data, status, hdrs = e.read(), e.code, dict(e.headers)
    try:
        parsed = json.loads(data)
    except ValueError:
        parsed = {}
    return status, parsed if isinstance(parsed, dict) else {}, hdrs


def command(base: str, token: str | None, **body: Any) -> tuple[int, dict[str, Any]]:
    headers = {"Content-Type": "application/json"}
    if token is not None:
        headers["Authorization"] = f"Bearer {token}"
    status, answer, _ = http(
        f"{base}/api/command", method="POST", body=json.dumps(body).encode(), headers=headers
    )
    return status, answer


def stream(port: int, token: str | None, **kw: Any) -> ClientConnection:
    protos = ["motiontree.v1"] + ([f"bearer.{token}"] if token is not None else [])
    return connect(
        f"ws://127.0.0.1:{port}/api/stream",
        subprotocols=protos,  # type: ignore[arg-type]
        proxy=None,
        compression=None,
        max_size=None,
        **kw,
    )


def stalled_client(port: int, token: str) -> socket.socket:
    """A WebSocket client that handshakes with the token and then never reads a byte
    (a small receive buffer: the server notices soon)."""
    s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
    s.connect(("127.0.0.1", port))
    key = base64.b64encode(os.urandom(16)).decode()
    s.sendall(
        (
            f"GET /api/stream HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nUpgrade: websocket\r\n"
            f"Connection: Upgrade\r\nSec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n"
            f"Sec-WebSocket-Protocol: motiontree.v1, bearer.{token}\r\n\r\n"
        ).encode()
    )
    head = b""
    while b"\r\n\r\n" not in head:
        head += s.recv(1)  # the response head only, byte by byte: nothing of the frames
    assert head.startswith(b"HTTP/1.1 101"), head
    return s


def wait_until(what: str, cond: Callable[[], bool], timeout_s: float = 20.0) -> None:
    """Poll ``cond`` until it holds (a network event, not a fixed sleep); fail naming it."""
    deadline = time.monotonic() + timeout_s
    while not cond():
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out waiting for {what}")
        time.sleep(0.01)

"""The monitor's web server: the page, its event stream and its commands (aiohttp, in a
thread of its own with its own event loop).

Routes: ``/`` the page and ``/static/...`` its files (shipped in the package: the page
loads nothing from anywhere else); ``/api/stream`` the WebSocket of frames (a ``hello``
with the view and the history so far, then one ``tick`` frame per tick, ``event`` s, and
``end``); ``/api/command`` (POST, see :mod:`motiontree.monitor.control`); ``/api/state``
the counters. Every API route needs the run's token: ``Authorization: Bearer <token>``,
or, for the WebSocket (a browser cannot set its headers), the subprotocol
``bearer.<token>`` next to ``motiontree.v1`` — the token never appears in a URL the
server sees (the page gets it from the URL fragment).

Bound to 127.0.0.1 unless told otherwise (``allow_remote``); on a loopback address the
``Host`` header must name it (no DNS rebinding), and a browser's ``Origin`` must be this
server. Each client has its own bounded queue: a client that does not keep up loses its
oldest frames (counted in ``/api/state``), one that stalls for ``stall_timeout_s`` is cut
off, and what a client sends is ignored (at most 4 KiB a message). Nothing a client does
reaches the run but an accepted command.

Example::

    server = MonitorServer(view_json, token=secrets.token_hex(16), gate=gate).start()
    print(server.url)            # http://127.0.0.1:PORT/#token=...
    server.publish([frame])      # from any thread; a batch of ticks is one message
    server.stop()
"""

from __future__ import annotations

import asyncio
import contextlib
import hmac
import json
import logging
import socket
import threading
from collections import deque
from collections.abc import Callable, Mapping, Sequence
from importlib import resources
from pathlib import Path
from typing import Any

from aiohttp import WSMsgType, web

from motiontree.monitor.address import bind_socket, check_bind
from motiontree.monitor.control import CommandGate, event_json
from motiontree.monitor.errors import MonitorError
from motiontree.monitor.outbox import Outbox
from motiontree.record.schemas import encode_json
from motiontree.safety import SafetyEvent

log = logging.getLogger("motiontree.monitor")

PROTOCOL = "motiontree.v1"
STATIC_DIR = Path(str(resources.files("motiontree.monitor") / "static"))
MAX_CLIENT_MESSAGE_BYTES = 4096
SEND_BUFFER_BYTES = 64 * 1024
"""A page's kernel send buffer and aiohttp's write buffer: with the client's queue, all a
client that stops reading holds of ours before its frames are dropped."""
_CSP = (
    "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self' data:; "
    "connect-src 'self'; base-uri 'none'; form-action 'none'; frame-ancestors 'none'"
)


class _Client:
    """One connected page: its socket, its :class:`~motiontree.monitor.outbox.Outbox`,
    its counters."""

    def __init__(
        self, ws: web.WebSocketResponse, peer: str, max_frames: int, transport: Any
    ) -> None:
        self.ws = ws
        self.transport = transport
        self.peer = peer
        self.outbox = Outbox(max_frames)
        self.sent = 0
        self.ignored = 0
        self.stalled = False
        self.sender: asyncio.Task[None] | None = None

    def stats(self) -> dict[str, Any]:
        return {
            "peer": self.peer,
            "sent": self.sent,
            "dropped": self.outbox.dropped,
            "ignored_messages": self.ignored,
            "stalled": self.stalled,
        }


class MonitorServer:
    """The page server (module docstring). ``hello`` is the view the page gets first (the
    JSON of :class:`~motiontree.monitor.view.View` and what is running); ``gate`` carries
    out commands (None: a replay, nothing to command); ``extra_stats()`` adds counters to
    ``/api/state`` (the hand-off's drops)."""

    def __init__(
        self,
        hello: Mapping[str, Any],
        *,
        token: str,
        gate: CommandGate | None = None,
        bind: str = "127.0.0.1",
        port: int = 0,
        allow_remote: bool = False,
        client_queue: int = 64,
        history_limit: int = 100_000,
        stall_timeout_s: float = 10.0,
        extra_stats: Callable[[], Mapping[str, Any]] | None = None,
    ) -> None:
        check_bind(bind, allow_remote)
        if len(token) < 16:
            raise MonitorError("token", "must be at least 16 characters")
        self.hello = dict(hello)
        self.token = token
        self.gate = gate
        self.bind = bind
        self._port = port
        self.allow_remote = allow_remote
        self.client_queue = client_queue
        self.stall_timeout_s = stall_timeout_s
        self.extra_stats = extra_stats
        self.history: deque[str] = deque(maxlen=history_limit)
        self.history_dropped = 0
        self.frames = 0
        self.stream_refusals = 0
        self.clients: list[_Client] = []
        self.past_clients: list[dict[str, Any]] = []
        self.connected = threading.Event()
        """Set when the first page has connected (and got its hello)."""
        self._ended: str | None = None
        self._loop: asyncio.AbstractEventLoop | None = None
        self._thread: threading.Thread | None = None
        self._ready = threading.Event()
        self._startup_error: BaseException | None = None
        if gate is not None:
            gate.on_log = self._command_logged

    # --- lifecycle (caller's thread) ------------------------------------------------------
    @property
    def port(self) -> int:
        return self._port

    @property
    def url(self) -> str:
        host = f"[{self.bind}]" if ":" in self.bind else self.bind
        return f"http://{host}:{self._port}/#token={self.token}"

    def start(self) -> MonitorServer:
        sock = bind_socket(self.bind, self._port)
        self._port = sock.getsockname()[1]
        self._thread = threading.Thread(
            target=self._serve, args=(sock,), name="motiontree-monitor-http", daemon=True
        )
        self._thread.start()
        self._ready.wait(30.0)
        if self._startup_error is not None or not self._ready.is_set():
            raise MonitorError("--serve", f"the server did not start: {self._startup_error!r}")
        return self

    def publish(self, frames: Sequence[Mapping[str, Any]]) -> None:
        """Send tick ``frames`` to every page as one message (any thread; never waits for
        a client): a batch costs one hand-over to the server's loop and one WebSocket
        message per page, however many ticks it holds."""
        loop = self._loop
        if loop is None or loop.is_closed() or not frames:
            return
        texts = [encode_json(f, "monitor", "tick").decode("utf-8") for f in frames]
        with contextlib.suppress(RuntimeError):  # the loop closed in between: nobody to tell
            loop.call_soon_threadsafe(self._broadcast, texts)

    def stop(self, *, end: Mapping[str, Any] | None = None, grace_s: float = 1.0) -> None:
        """Tell the pages ``end`` (the outcome), give them ``grace_s`` to take what is
        queued, close, and stop the thread."""
        loop, thread = self._loop, self._thread
        if loop is None or thread is None or not thread.is_alive():
            return
        text = None if end is None else encode_json(end, "monitor", "end").decode("utf-8")
        fut = asyncio.run_coroutine_threadsafe(self._close_all(text, grace_s), loop)
        with contextlib.suppress(Exception):
            fut.result(grace_s + 5.0)
        loop.call_soon_threadsafe(loop.stop)
        thread.join(10.0)

    def stats(self) -> dict[str, Any]:
        """The counters of ``/api/state`` (safe to read from any thread, roughly)."""
        clients = [c.stats() for c in list(self.clients)] + list(self.past_clients)
        out = {
            "frames": self.frames,
            "clients": clients,
            "dropped": sum(c["dropped"] for c in clients),
            "history_dropped": self.history_dropped,
            "stream_refusals": self.stream_refusals,
            "command_refusals": self.gate.refusals if self.gate is not None else 0,
        }
        if self.extra_stats is not None:
            out.update(self.extra_stats())
        return out

    # --- the server thread ----------------------------------------------------------------
    def _serve(self, sock: socket.socket) -> None:
        loop = asyncio.new_event_loop()
        asyncio.set_event_loop(loop)
        runner = web.AppRunner(
            self._app(), access_log=None, handle_signals=False, shutdown_timeout=1.0
        )
        try:
            loop.run_until_complete(runner.setup())
            loop.run_until_complete(web.SockSite(runner, sock).start())
        except Exception as e:
            self._startup_error = e
            self._ready.set()
            sock.close()
            loop.close()
            return
        self._loop = loop
        self._ready.set()
        try:
            loop.run_forever()
        finally:
            loop.run_until_complete(runner.cleanup())
            loop.close()

    def _app(self) -> web.Application:
        app = web.Application(
            client_max_size=MAX_CLIENT_MESSAGE_BYTES, middlewares=[self._guard_middleware]
        )
        app.router.add_get("/", self._page)
        app.router.add_get("/api/stream", self._stream)
        app.router.add_post("/api/command", self._command)
        app.router.add_get("/api/state", self._state)
        app.router.add_static("/static/", STATIC_DIR, show_index=False, follow_symlinks=False)
        return app

    @web.middleware
    async def _guard_middleware(self, request: web.Request, handler: Any) -> web.StreamResponse:
        problem = self._host_problem(request)
        if problem is not None:
            return web.json_response({"error": problem}, status=403)
        resp: web.StreamResponse = await handler(request)
        if not resp.prepared:
            resp.headers.setdefault("Content-Security-Policy", _CSP)
            resp.headers.setdefault("X-Content-Type-Options", "nosniff")
            resp.headers.setdefault("Referrer-Policy", "no-referrer")
            resp.headers.setdefault("X-Frame-Options", "DENY")
            resp.headers.setdefault("Cache-Control", "no-store")
        return resp

    def _host_problem(self, request: web.Request) -> str | None:
        """A loopback server answers only to its own names (a DNS-rebound page would send
        another Host); a browser's Origin must be this server."""
        host = request.headers.get("Host", "")
        if not self.allow_remote:
            names = {f"127.0.0.1:{self._port}", f"localhost:{self._port}", f"[::1]:{self._port}"}
            if host not in names:
                return f"Host {host!r} is not this monitor ({sorted(names)})"
        origin = request.headers.get("Origin")
        if origin is not None and origin != f"http://{host}":
            return f"Origin {origin!r} is not this monitor"
        return None

    async def _page(self, request: web.Request) -> web.StreamResponse:
        return web.FileResponse(STATIC_DIR / "index.html")

    def _authorized(self, request: web.Request) -> bool:
        auth = request.headers.get("Authorization", "")
        if auth.startswith("Bearer "):
            return self._token_ok(auth[len("Bearer ") :])
        protos = [p.strip() for p in request.headers.get("Sec-WebSocket-Protocol", "").split(",")]
        return any(p.startswith("bearer.") and self._token_ok(p[len("bearer.") :]) for p in protos)

    def _token_ok(self, given: str) -> bool:
        return hmac.compare_digest(given.strip().encode("utf-8"), self.token.encode("utf-8"))

    def _refused(self, request: web.Request, what: str) -> web.Response:
        self.stream_refusals += 1
        if self.stream_refusals <= 100:
            log.warning("monitor: %s from %s refused: no or wrong token", what, request.remote)
        return web.json_response(
            {"error": "missing or wrong token"},
            status=401,
            headers={"WWW-Authenticate": 'Bearer realm="motiontree monitor"'},
        )

    async def _state(self, request: web.Request) -> web.Response:
        if not self._authorized(request):
            return self._refused(request, "state request")
        return web.json_response(self.stats())

    async def _command(self, request: web.Request) -> web.Response:
        if self.gate is None:
            return web.json_response(
                {"error": "nothing to command: this monitor replays a recording"}, status=404
            )
        body = await request.read()
        status, answer = self.gate.handle(
            auth=request.headers.get("Authorization"),
            body=body,
            content_type=request.content_type,
            peer=str(request.remote),
        )
        headers = {"Retry-After": "1"} if status == 429 else {}
        if status == 401:
            headers["WWW-Authenticate"] = 'Bearer realm="motiontree monitor"'
        return web.json_response(answer, status=status, headers=headers)

    async def _stream(self, request: web.Request) -> web.StreamResponse:
        if not self._authorized(request):
            return self._refused(request, "event stream")
        offered = [p.strip() for p in request.headers.get("Sec-WebSocket-Protocol", "").split(",")]
        if request.headers.get("Sec-WebSocket-Protocol") is not None and PROTOCOL not in offered:
            return web.json_response({"error": f"subprotocol {PROTOCOL} expected"}, status=400)
        ws = web.WebSocketResponse(
            protocols=(PROTOCOL,),
            heartbeat=5.0,
            max_msg_size=MAX_CLIENT_MESSAGE_BYTES,
            compress=False,
            writer_limit=SEND_BUFFER_BYTES,
        )
        await ws.prepare(request)
        sock = request.transport.get_extra_info("socket") if request.transport else None
        if sock is not None:  # what a stalled client can hold of ours: this, then its queue
            with contextlib.suppress(OSError):
                sock.setsockopt(socket.SOL_SOCKET, socket.SO_SNDBUF, SEND_BUFFER_BYTES)
        client = _Client(ws, str(request.remote), self.client_queue, request.transport)
        client.outbox.offer(self._hello_text())  # the history as of now, then every new frame
        if self._ended is not None:
            client.outbox.offer(self._ended)
        self.clients.append(client)
        self.connected.set()
        sender = client.sender = asyncio.create_task(self._send_loop(client))
        try:
            async for msg in ws:  # the page sends nothing: whatever comes is ignored
                if msg.type in (WSMsgType.TEXT, WSMsgType.BINARY):
                    client.ignored += 1
        finally:
            sender.cancel()
            with contextlib.suppress(asyncio.CancelledError):
                await sender
            self.clients.remove(client)
            self.past_clients.append(client.stats())
        return ws

    def _hello_text(self) -> str:
        head = encode_json({**self.hello, "type": "hello"}, "monitor", "hello").decode("utf-8")
        return head[:-1] + ',"history":[' + ",".join(self.history) + "]}"

    async def _send_loop(self, client: _Client) -> None:
        while True:
            item = await client.outbox.next()
            if item is None:
                return
            text, frames = item
            try:
                await asyncio.wait_for(client.ws.send_str(text), self.stall_timeout_s)
            except TimeoutError:
                client.stalled = True
                log.warning("monitor: client %s stalled; cut off", client.peer)
                if client.transport is not None:
                    client.transport.abort()
                return
            except (ConnectionError, RuntimeError):  # gone while we were sending
                return
            client.sent += frames

    def _broadcast(self, texts: list[str]) -> None:
        self.frames += len(texts)
        overflow = len(self.history) + len(texts) - (self.history.maxlen or 0)
        self.history_dropped += max(0, overflow)
        self.history.extend(texts)
        message = '{"type":"ticks","frames":[' + ",".join(texts) + "]}"
        for c in self.clients:
            c.outbox.offer(message, len(texts))

    def _command_logged(self, event: SafetyEvent) -> None:
        # called by the gate inside a request handler: this thread, no hop needed
        text = json.dumps({"type": "event", "event": event_json(event)})
        self.history.append(text)  # a page that connects later sees it too
        for c in self.clients:
            c.outbox.offer(text)

    async def _close_all(self, end: str | None, grace_s: float) -> None:
        self._ended = end
        for c in list(self.clients):
            if end is not None:
                c.outbox.offer(end)
            c.outbox.offer(None)  # the sender stops after what is queued
        senders = [c.sender for c in self.clients if c.sender is not None]
        if senders:
            await asyncio.wait(senders, timeout=grace_s)
        for c in list(self.clients):
            if c.sender is not None and not c.sender.done():
                # it did not take what was queued within the grace: a stalled client gets
                # no closing handshake (it would not read it either), its connection is cut
                c.stalled = True
                c.sender.cancel()
                if c.transport is not None:
                    c.transport.abort()
                continue
            with contextlib.suppress(Exception):
                await asyncio.wait_for(c.ws.close(code=1001, message=b"run ended"), 0.5)

"""Live Foxglove: the channels of the MCAP recording, served over the Foxglove WebSocket
protocol while the run goes (the ``foxglove-sdk`` package's server).

The channels are the recording's — same topics, same schema names and JSON Schemas, same
channel metadata — and every message is the recording's bytes
(:func:`~motiontree.record.schemas.encode_json` of
:func:`~motiontree.record.schemas.sample_to_messages`) at the same log time (simulated
time, ns), so a layout made for recordings opens the live run as is. The server is
read-only: no client publishing, no services, no parameters. A slow client loses its
oldest messages in the SDK's per-client backlog (``message_backlog_size``); the run never
waits for it.

Example::

    fox = FoxgloveLive(port=8765).start()
    fox.publish(sample)          # from the streaming thread
    fox.stop()
"""

from __future__ import annotations

import json
import threading
from typing import Any

from motiontree.monitor.address import check_bind
from motiontree.monitor.errors import MonitorError
from motiontree.record.schemas import CHANNEL_METADATA, SCHEMAS, encode_json, sample_to_messages
from motiontree.record.trace import TickSample

DEFAULT_PORT = 8765
"""Foxglove's usual WebSocket port."""


class FoxgloveLive:
    """A Foxglove WebSocket server with the recording's channels (module docstring).
    :attr:`subscribed` is set when a client first subscribes to a channel."""

    def __init__(
        self,
        *,
        bind: str = "127.0.0.1",
        port: int = DEFAULT_PORT,
        allow_remote: bool = False,
        name: str = "motiontree",
        backlog: int = 1024,
    ) -> None:
        check_bind(bind, allow_remote)
        if isinstance(port, bool) or not isinstance(port, int) or not 0 <= port <= 65535:
            raise MonitorError("--foxglove-port", f"expected a port 0..65535, got {port!r}")
        self.bind = bind
        self._port = port
        self.name = name
        self.backlog = backlog
        self.subscribed = threading.Event()
        self.subscriptions = 0
        """Channel subscriptions so far (all clients)."""
        self.published = 0
        self._server: Any = None
        self._context: Any = None  # kept: the SDK unadvertises a dropped context's channels
        self._channels: dict[str, Any] = {}

    @property
    def port(self) -> int:
        return int(self._server.port) if self._server is not None else self._port

    @property
    def url(self) -> str:
        return f"ws://{self.bind}:{self.port}"

    def start(self) -> FoxgloveLive:
        import foxglove
        from foxglove.websocket import ServerListener

        me = self

        class _Listener(ServerListener):
            def on_subscribe(self, client: Any, channel: Any) -> None:
                me.subscriptions += 1
                me.subscribed.set()

        # a context of our own: channels and server of this run only, nothing global
        ctx = self._context = foxglove.Context()
        try:
            self._server = foxglove.start_server(
                name=self.name,
                host=self.bind,
                port=self._port,
                context=ctx,
                server_listener=_Listener(),
                message_backlog_size=self.backlog,
            )
        except Exception as e:  # the SDK's own error type: the port taken, the address bad
            raise MonitorError(
                "--foxglove-port", f"cannot serve on {self.bind}:{self._port}: {e}"
            ) from None
        for topic, (schema_name, schema) in SCHEMAS.items():
            self._channels[topic] = foxglove.Channel(
                topic,
                schema=foxglove.Schema(
                    name=schema_name,
                    encoding="jsonschema",
                    data=json.dumps(schema).encode("utf-8"),
                ),
                message_encoding="json",
                context=ctx,
                metadata=CHANNEL_METADATA.get(topic, {}),
            )
        return self

    def publish(self, sample: TickSample) -> None:
        """Log one tick on every channel (the recording's bytes, log time = ``t_s``)."""
        source = f"foxglove#{self.published}"
        log_time_ns = round(sample.t_s * 1e9)
        for topic, message in sample_to_messages(sample).items():
            channel = self._channels[topic]
            if channel.has_sinks():  # nobody subscribed: not even encoded
                channel.log(encode_json(message, source, topic), log_time=log_time_ns)
        self.published += 1

    def stop(self) -> None:
        if self._server is not None:
            for ch in self._channels.values():
                ch.close()
            self._server.stop()
            self._server = None

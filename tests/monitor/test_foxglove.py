"""Live Foxglove: a Foxglove WebSocket client subscribes to the run's channels and gets
what the MCAP recording of the same run holds — same channels, schemas and bytes, at the
same log times."""

from __future__ import annotations

import contextlib
import json
import struct
import threading
from pathlib import Path
from typing import Any

import pytest
from mcap.reader import make_reader
from websockets.exceptions import ConnectionClosed
from websockets.sync.client import connect

from motiontree.monitor import LiveMonitor, MonitorOptions
from motiontree.record import McapRecorder
from motiontree.record.schemas import SCHEMAS
from motiontree.runtime import Run, RunSpec
from tests.monitor._client import wait_until

pytest.importorskip("mujoco")
pytestmark = pytest.mark.slow

MESSAGE_DATA = 0x01  # the Foxglove WebSocket protocol's binary opcode for a message


class FoxgloveClient:
    """The protocol's client side, as Foxglove Studio speaks it: read ``serverInfo`` and
    ``advertise``, subscribe to every channel, collect ``messageData``."""

    def __init__(self, ws: Any) -> None:
        self.ws = ws
        self.channels: dict[int, dict[str, Any]] = {}
        self.got: dict[str, list[tuple[int, bytes]]] = {}
        self.thread = threading.Thread(target=self._read, daemon=True)

    def subscribe_all(self, n_channels: int) -> None:
        while len(self.channels) < n_channels:
            msg = json.loads(self.ws.recv(10))
            if msg["op"] == "advertise":
                self.channels.update({c["id"]: c for c in msg["channels"]})
        subs = [{"id": i, "channelId": cid} for i, cid in enumerate(self.channels)]
        self._sub_topic = {i: self.channels[cid]["topic"] for i, cid in enumerate(self.channels)}
        self.ws.send(json.dumps({"op": "subscribe", "subscriptions": subs}))
        self.thread.start()

    def _read(self) -> None:
        try:
            while True:
                data = self.ws.recv()
                if isinstance(data, bytes) and data[0] == MESSAGE_DATA:
                    sub, log_time = struct.unpack_from("<IQ", data, 1)
                    self.got.setdefault(self._sub_topic[sub], []).append((log_time, data[13:]))
        except ConnectionClosed:
            return

    def count(self) -> int:
        return sum(len(v) for v in self.got.values())


def mcap_channels(path: Path) -> tuple[dict[str, Any], dict[str, list[tuple[int, bytes]]]]:
    with path.open("rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        assert summary is not None
        channels = {c.topic: (summary.schemas[c.schema_id], c) for c in summary.channels.values()}
        f.seek(0)
        messages: dict[str, list[tuple[int, bytes]]] = {}
        for _, channel, message in make_reader(f).iter_messages(log_time_order=False):
            messages.setdefault(channel.topic, []).append((message.log_time, message.data))
    return channels, messages


def test_a_foxglove_client_gets_the_recordings_channels_and_bytes(tmp_path: Path) -> None:
    run = Run(RunSpec(task="piston", variant="C", seed=1, robot="gantry", time_limit_s=2.0))
    mcap = tmp_path / "run.mcap"
    opts = MonitorOptions(foxglove=True, foxglove_port=0, speed=0.0)
    stack = contextlib.ExitStack()
    with LiveMonitor(run, opts) as mon, McapRecorder(mcap) as rec:
        assert mon.foxglove is not None
        ws = connect(
            f"ws://127.0.0.1:{mon.foxglove.port}",
            subprotocols=["foxglove.sdk.v1", "foxglove.websocket.v1"],  # type: ignore[list-item]
            proxy=None,
        )
        stack.enter_context(ws)
        client = FoxgloveClient(ws)
        client.subscribe_all(len(SCHEMAS))
        fox = mon.foxglove
        wait_until("every channel subscribed", lambda: fox.subscriptions == len(SCHEMAS))

        def both(sample: Any) -> None:
            rec.write(sample)
            mon.on_sample(sample)

        result = run.run(on_sample=both)
        n = rec.samples_written
        wait_until("every message at the client", lambda: client.count() == n * len(SCHEMAS))
        mon.finish(result)
    stack.close()
    assert n == 41 and result.timing["monitor_foxglove_ticks"] == n
    channels, recorded = mcap_channels(mcap)
    advertised = {c["topic"]: c for c in client.channels.values()}
    assert set(advertised) == set(channels) == set(SCHEMAS)
    for topic, (schema, channel) in channels.items():
        live = advertised[topic]
        assert (live["encoding"], live["schemaName"], live["schemaEncoding"]) == (
            channel.message_encoding,
            schema.name,
            schema.encoding,
        )
        assert json.loads(live["schema"]) == json.loads(schema.data)
        assert live.get("metadata", {}) == dict(channel.metadata)
        assert client.got[topic] == recorded[topic], topic  # same bytes, same log times
    assert len(recorded["/tree/status"]) == n

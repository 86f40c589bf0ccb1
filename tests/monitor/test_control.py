"""The page's commands: the token, the body, the rate limit, the log (no server here: the
gate is what the server hands every command request to)."""

from __future__ import annotations

import json

from hypothesis import given
from hypothesis import strategies as st

from motiontree.monitor.control import (
    MAX_LOGGED_REFUSALS,
    MONITOR_COMMAND,
    RESUME_REFUSED,
    CommandGate,
    RateLimit,
)

TOKEN = "0123456789abcdef0123456789abcdef"  # noqa: S105 - a test token
JSON = "application/json"


class FakeRun:
    def __init__(self) -> None:
        self.estops: list[str] = []
        self.t = 1.25

    @property
    def stopped(self) -> bool:
        return bool(self.estops)

    def gate(self, clock: list[float] | None = None) -> CommandGate:
        c = clock if clock is not None else [0.0]
        return CommandGate(
            TOKEN,
            estop=self.estops.append,
            stopped=lambda: self.stopped,
            now_s=lambda: self.t,
            clock=lambda: c[0],
        )


def body(**kw: object) -> bytes:
    return json.dumps(kw).encode()


def test_a_command_without_the_token_is_refused_and_changes_nothing() -> None:
    run = FakeRun()
    gate = run.gate()
    for auth in (None, "", "Bearer", "Bearer wrong", f"Basic {TOKEN}", f"Bearer {TOKEN}x"):
        status, answer = gate.handle(
            auth=auth, body=body(command="estop"), content_type=JSON, peer="127.0.0.1"
        )
        assert status == 401 and answer["accepted"] is False
    assert run.estops == []
    assert [e.detail["status"] for e in gate.log] == [401] * 6
    assert all(e.kind == MONITOR_COMMAND and not e.detail["accepted"] for e in gate.log)


def test_an_estop_goes_to_the_supervisor_and_is_logged_with_the_page_tick() -> None:
    run = FakeRun()
    gate = run.gate()
    status, answer = gate.handle(
        auth=f"Bearer {TOKEN}",
        body=body(command="estop", page_tick=24, page_t_s=1.2),
        content_type=JSON,
        peer="127.0.0.1:5555",
    )
    assert status == 200 and answer["accepted"] is True and answer["run_t_s"] == 1.25
    assert run.estops == ["emergency stop: monitor command from 127.0.0.1:5555 (page at tick 24)"]
    (entry,) = gate.log
    assert entry.t_s == 1.25 and entry.detail["page_tick"] == 24 and entry.detail["accepted"]


def test_garbage_is_refused_naming_what_is_wrong() -> None:
    run = FakeRun()
    gate = run.gate()
    cases = [
        (b"\xff\xfe", JSON, 400, "not JSON"),
        (b"[1, 2]", JSON, 400, "JSON object"),
        (body(command="launch"), JSON, 400, "command"),
        (body(command="estop", tick=3), JSON, 400, "unknown field(s) ['tick']"),
        (body(command="estop", page_tick=-1), JSON, 400, "page_tick"),
        (body(command="estop", page_tick=True), JSON, 400, "page_tick"),
        (b'{"command": "estop", "page_t_s": NaN}', JSON, 400, "page_t_s"),
        (body(command="estop"), "text/plain", 415, "Content-Type"),
    ]
    for raw, ctype, want, needle in cases:
        status, answer = gate.handle(auth=f"Bearer {TOKEN}", body=raw, content_type=ctype, peer="p")
        assert (status, needle in answer["error"]) == (want, True), (raw, answer)
    assert run.estops == []


def test_resume_is_refused_with_the_supervisors_reason() -> None:
    run = FakeRun()
    status, answer = run.gate().handle(
        auth=f"Bearer {TOKEN}", body=body(command="resume"), content_type=JSON, peer="p"
    )
    assert status == 409 and answer["error"] == RESUME_REFUSED


def test_commands_are_rate_limited_but_an_estop_is_never_refused_before_the_stop() -> None:
    run = FakeRun()
    clock = [0.0]
    gate = run.gate(clock)
    ok = f"Bearer {TOKEN}"
    answers = [
        gate.handle(auth=ok, body=body(command="resume"), content_type=JSON, peer="p")[0]
        for _ in range(6)
    ]
    assert answers == [409, 409, 409, 409, 429, 429]  # a burst of 4, then refused
    status, _ = gate.handle(auth=ok, body=body(command="estop"), content_type=JSON, peer="p")
    assert status == 200 and len(run.estops) == 1  # the bucket is empty: the stop goes anyway
    status, _ = gate.handle(auth=ok, body=body(command="estop"), content_type=JSON, peer="p")
    assert status == 429  # stopped already: a second e-stop is only a command
    clock[0] = 1.0  # 2 per second refill
    statuses = [
        gate.handle(auth=ok, body=body(command="estop"), content_type=JSON, peer="p")[0]
        for _ in range(3)
    ]
    assert statuses == [200, 200, 429] and len(run.estops) == 1


def test_a_flood_of_refusals_is_counted_not_logged_without_bound() -> None:
    run = FakeRun()
    gate = run.gate()
    for _ in range(MAX_LOGGED_REFUSALS + 50):
        gate.handle(auth=None, body=b"", content_type=JSON, peer="p")
    assert len(gate.log) == MAX_LOGGED_REFUSALS
    assert gate.refusals == MAX_LOGGED_REFUSALS + 50 and gate.refusals_not_logged == 50


@given(st.lists(st.floats(min_value=0.0, max_value=5.0), min_size=1, max_size=60))
def test_the_bucket_never_lets_more_through_than_burst_plus_refill(gaps: list[float]) -> None:
    t = [0.0]
    limit = RateLimit(2.0, 4, clock=lambda: t[0])
    allowed = 0
    for gap in gaps:
        t[0] += gap
        allowed += limit.allow()
    assert allowed <= 4 + 2.0 * t[0] + 1e-9

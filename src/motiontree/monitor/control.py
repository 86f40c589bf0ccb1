"""The page's commands to the run — e-stop, resume — checked, rate-limited and logged.

Every command needs the run's token (``Authorization: Bearer <token>``) and a JSON body
``{"command": "estop" | "resume", "page_tick": N, "page_t_s": S}`` (the tick the page was
showing when pressed). An accepted e-stop goes the way SIGINT goes: the supervisor's
:meth:`~motiontree.safety.Supervisor.estop`, acted on at the next control period and
logged there as the ``estop`` safety event. Every command, accepted or refused, is also
logged here as a :class:`~motiontree.safety.SafetyEvent` of kind ``monitor_command``
(on the ``motiontree.safety`` logger, on the page, in the run's ``events``).

Commands share one token bucket (``burst`` at most, refilled at ``rate_per_s``); one
over it is refused with 429. An e-stop with the right token is never refused while the
robot is not yet stopped: refusing a stop would be the unsafe direction. A resume is
refused (409) with the supervisor's reason: a stop latches until a restart.

Example::

    gate = CommandGate(token, estop=sup.estop, stopped=lambda: sup.stopped, now_s=sup.now)
    status, answer = gate.handle(auth="Bearer " + token, body=b'{"command": "estop"}',
                                 content_type="application/json", peer="127.0.0.1")
"""

from __future__ import annotations

import hmac
import json
import logging
import math
import time
from collections.abc import Callable
from typing import Any

from motiontree.safety import SafetyEvent

log = logging.getLogger("motiontree.safety")

MONITOR_COMMAND = "monitor_command"
"""The ``kind`` of a command's log entry."""
COMMANDS = ("estop", "resume")
RESUME_REFUSED = (
    "the supervisor latches a stop: the robot holds and the run ends after its hold; "
    "start a new run to go on"
)
MAX_LOGGED_REFUSALS = 100
"""Refusals logged one by one; beyond this they are only counted (a flood of bad
requests must not grow the log without bound)."""
_BODY_FIELDS = {"command", "page_tick", "page_t_s"}


class RateLimit:
    """A token bucket: at most ``burst`` at once, refilled at ``rate_per_s``."""

    def __init__(
        self, rate_per_s: float, burst: int, *, clock: Callable[[], float] = time.monotonic
    ) -> None:
        if not (rate_per_s > 0 and math.isfinite(rate_per_s)) or burst < 1:
            raise ValueError(
                f"RateLimit: need rate_per_s > 0 and burst >= 1, got {rate_per_s}, {burst}"
            )
        self.rate_per_s = float(rate_per_s)
        self.burst = int(burst)
        self._clock = clock
        self._tokens = float(burst)
        self._t = clock()

    def allow(self) -> bool:
        """Take one token if there is one."""
        now = self._clock()
        self._tokens = min(self.burst, self._tokens + (now - self._t) * self.rate_per_s)
        self._t = now
        if self._tokens >= 1.0:
            self._tokens -= 1.0
            return True
        return False


class CommandGate:
    """Checks a command request and carries it out (see the module docstring).

    ``estop(cause)`` stops the run (the supervisor's ``estop``), ``stopped()`` says whether
    it is stopped, ``now_s()`` is the run's clock for the log, ``on_log(event)`` is told of
    every log entry (the page server pushes it to the pages)."""

    def __init__(
        self,
        token: str,
        *,
        estop: Callable[[str], None],
        stopped: Callable[[], bool],
        now_s: Callable[[], float],
        rate_per_s: float = 2.0,
        burst: int = 4,
        clock: Callable[[], float] = time.monotonic,
        on_log: Callable[[SafetyEvent], None] | None = None,
    ) -> None:
        if not token:
            raise ValueError("CommandGate: an empty token would let any request through")
        self._token = token.encode("utf-8")
        self._estop = estop
        self._stopped = stopped
        self._now_s = now_s
        self.limit = RateLimit(rate_per_s, burst, clock=clock)
        self.on_log = on_log
        self.log: list[SafetyEvent] = []
        self.refusals = 0
        self.refusals_not_logged = 0

    def authorized(self, authorization: str | None) -> bool:
        """Whether an ``Authorization`` header carries the run's token (constant time)."""
        if not authorization or not authorization.startswith("Bearer "):
            return False
        return self.token_matches(authorization[len("Bearer ") :])

    def token_matches(self, given: str) -> bool:
        return hmac.compare_digest(given.strip().encode("utf-8"), self._token)

    def handle(
        self, *, auth: str | None, body: bytes, content_type: str, peer: str
    ) -> tuple[int, dict[str, Any]]:
        """``(HTTP status, JSON answer)`` of one command request; never raises for bad
        input (a request is untrusted: its problem is the answer)."""
        if not self.authorized(auth):
            return self._refuse(
                401, "missing or wrong token (Authorization: Bearer <token>)", peer, {}
            )
        if content_type != "application/json":
            return self._refuse(
                415, f"expected Content-Type application/json, got {content_type!r}", peer, {}
            )
        req, problem = parse_command(body)
        if req is None:
            return self._refuse(400, problem, peer, {})
        where: dict[str, Any] = {k: req[k] for k in ("page_tick", "page_t_s") if k in req}
        command = req["command"]
        if command == "estop" and not self._stopped():
            self.limit.allow()  # counts against the bucket, never refused (module docstring)
            cause = f"emergency stop: monitor command from {peer}" + (
                f" (page at tick {req['page_tick']})" if "page_tick" in req else ""
            )
            self._estop(cause)
            self._record(command, True, 200, "e-stop requested from the supervisor", peer, where)
            return 200, {"accepted": True, "command": command, "run_t_s": self._now_s()}
        if not self.limit.allow():
            return self._refuse(429, "too many commands: rate limited", peer, where, command)
        if command == "estop":
            self._record(command, True, 200, "already stopped", peer, where)
            return 200, {"accepted": True, "command": command, "already_stopped": True}
        return self._refuse(409, RESUME_REFUSED, peer, where, command)

    def _refuse(
        self,
        status: int,
        reason: str,
        peer: str,
        where: dict[str, Any],
        command: str | None = None,
    ) -> tuple[int, dict[str, Any]]:
        self.refusals += 1
        if self.refusals > MAX_LOGGED_REFUSALS:
            self.refusals_not_logged += 1
        else:
            self._record(command, False, status, reason, peer, where)
        return status, {"accepted": False, "error": reason}

    def _record(
        self,
        command: str | None,
        accepted: bool,
        status: int,
        reason: str,
        peer: str,
        where: dict[str, Any],
    ) -> None:
        what = command or "request"
        verdict = "accepted" if accepted else f"refused ({status})"
        event = SafetyEvent(
            self._now_s(),
            MONITOR_COMMAND,
            f"monitor {what} from {peer} {verdict}: {reason}",
            {"command": command, "accepted": accepted, "status": status, "peer": peer, **where},
        )
        self.log.append(event)
        (log.warning if accepted or status != 401 else log.error)("monitor command: %s", event)
        if self.on_log is not None:
            self.on_log(event)


def parse_command(body: bytes) -> tuple[dict[str, Any] | None, str]:
    """A command body checked: ``(request, "")`` or ``(None, what is wrong)``."""
    try:
        req = json.loads(body)
    except (UnicodeDecodeError, json.JSONDecodeError) as e:
        return None, f"body is not JSON: {e}"
    if not isinstance(req, dict):
        return None, f"body must be a JSON object, got {type(req).__name__}"
    unknown = sorted(set(req) - _BODY_FIELDS)
    if unknown:
        return None, f"unknown field(s) {unknown}; expected {sorted(_BODY_FIELDS)}"
    if req.get("command") not in COMMANDS:
        return None, f"command: expected one of {list(COMMANDS)}, got {req.get('command')!r}"
    tick = req.get("page_tick", 0)
    if isinstance(tick, bool) or not isinstance(tick, int) or tick < 0:
        return None, f"page_tick: expected an integer >= 0, got {tick!r}"
    t = req.get("page_t_s", 0.0)
    if isinstance(t, bool) or not isinstance(t, int | float) or not math.isfinite(t):
        return None, f"page_t_s: expected a finite number, got {t!r}"
    return req, ""


def event_json(event: SafetyEvent) -> dict[str, Any]:
    """A log entry as the run's ``events`` and the page carry it."""
    return {
        "t_s": event.t_s,
        "kind": event.kind,
        "cause": event.cause,
        "detail": dict(event.detail),
    }

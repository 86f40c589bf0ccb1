"""Where the monitor listens: loopback unless asked otherwise, and a clear error when the
address or the port cannot be used.

Example::

    check_bind("0.0.0.0", allow_remote=False)   # MonitorError: --bind: ... --allow-remote
    sock = bind_socket("127.0.0.1", 0)           # any free port
"""

from __future__ import annotations

import ipaddress
import socket

from motiontree.monitor.errors import MonitorError


def check_bind(address: str, allow_remote: bool) -> None:
    """Refuse a non-loopback address unless ``allow_remote`` (:class:`MonitorError`)."""
    if address == "localhost":
        return
    try:
        ip = ipaddress.ip_address(address)
    except ValueError:
        raise MonitorError(
            "--bind", f"expected an IP address (or localhost), got {address!r}"
        ) from None
    if not ip.is_loopback and not allow_remote:
        raise MonitorError(
            "--bind",
            f"{address} is reachable from other machines, and the monitor can e-stop the "
            "run and shows its data: pass --allow-remote to bind it anyway",
        )


def bind_socket(address: str, port: int, field: str = "--port") -> socket.socket:
    """A listening TCP socket on ``address:port`` (0: any free port)."""
    if isinstance(port, bool) or not isinstance(port, int) or not 0 <= port <= 65535:
        raise MonitorError(field, f"expected a port 0..65535 (0: any free one), got {port!r}")
    family = socket.AF_INET6 if ":" in address else socket.AF_INET
    try:
        return socket.create_server((address, port), family=family)
    except OSError as e:
        raise MonitorError(field, f"cannot listen on {address}:{port}: {e.strerror or e}") from None

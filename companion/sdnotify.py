"""systemd notifications (READY, STATUS, STOPPING, WATCHDOG) over the ``NOTIFY_SOCKET`` datagram socket.

Nothing happens when ``NOTIFY_SOCKET`` is unset (run by hand, in tests, in containers). A leading ``@``
names a socket in the abstract namespace. The watchdog interval comes from ``WATCHDOG_USEC`` and applies
only when ``WATCHDOG_PID`` is unset or is this process.
"""

from __future__ import annotations

import os
import socket

__all__ = ["Notifier"]


class Notifier:
    """Send sd_notify messages; every method is a no-op without ``NOTIFY_SOCKET``."""

    def __init__(self, environ: dict[str, str] | None = None) -> None:
        env = os.environ if environ is None else environ
        addr = env.get("NOTIFY_SOCKET")
        self._addr: str | bytes | None = None
        if addr:
            self._addr = b"\0" + addr[1:].encode() if addr.startswith("@") else addr
        self.watchdog_s: float | None = None
        usec = env.get("WATCHDOG_USEC")
        pid = env.get("WATCHDOG_PID")
        if usec and (pid is None or pid == str(os.getpid())):
            try:
                self.watchdog_s = int(usec) / 1e6
            except ValueError:
                self.watchdog_s = None
        self._sock: socket.socket | None = None
        self.sent: int = 0

    @property
    def enabled(self) -> bool:
        """True when running under systemd with a notify socket."""
        return self._addr is not None

    def notify(self, *lines: str) -> bool:
        """Send ``lines`` as one datagram; False when disabled or the socket is gone."""
        if self._addr is None:
            return False
        try:
            if self._sock is None:
                self._sock = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM | socket.SOCK_CLOEXEC)
            self._sock.sendto("\n".join(lines).encode(), self._addr)
            self.sent += 1
            return True
        except OSError:
            return False

    def ready(self, status: str = "") -> bool:
        """READY=1 (with a STATUS line when given)."""
        return self.notify("READY=1", *([f"STATUS={status}"] if status else []))

    def status(self, text: str) -> bool:
        """STATUS=text: what `systemctl status` shows."""
        return self.notify(f"STATUS={text}")

    def stopping(self) -> bool:
        """STOPPING=1 at the start of shutdown."""
        return self.notify("STOPPING=1")

    def watchdog(self) -> bool:
        """WATCHDOG=1: only call while frames, inference and telemetry are healthy."""
        return self.notify("WATCHDOG=1")

    def close(self) -> None:
        """Close the socket."""
        if self._sock is not None:
            self._sock.close()
            self._sock = None

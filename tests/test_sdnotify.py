"""sd_notify: messages reach a socket standing in for systemd; nothing happens without NOTIFY_SOCKET."""

from __future__ import annotations

import os
import socket

from companion.sdnotify import Notifier


def test_messages_reach_the_notify_socket(tmp_path):
    """READY, STATUS, WATCHDOG and STOPPING arrive as datagrams on NOTIFY_SOCKET (what systemd reads)."""
    path = str(tmp_path / "notify")
    srv = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
    srv.bind(path)
    srv.settimeout(2)
    try:
        n = Notifier({"NOTIFY_SOCKET": path, "WATCHDOG_USEC": "4000000", "WATCHDOG_PID": str(os.getpid())})
        assert n.enabled and n.watchdog_s == 4.0
        assert n.ready("model loaded")
        assert srv.recv(1024) == b"READY=1\nSTATUS=model loaded"
        n.watchdog()
        assert srv.recv(1024) == b"WATCHDOG=1"
        n.stopping()
        assert srv.recv(1024) == b"STOPPING=1"
        n.close()
    finally:
        srv.close()


def test_abstract_namespace_socket():
    """A leading '@' names an abstract-namespace socket (how systemd may hand it over)."""
    name = f"saa-test-{os.getpid()}"
    srv = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
    srv.bind("\0" + name)
    srv.settimeout(2)
    try:
        n = Notifier({"NOTIFY_SOCKET": "@" + name})
        assert n.status("running")
        assert srv.recv(1024) == b"STATUS=running"
    finally:
        srv.close()


def test_disabled_without_socket_and_watchdog_for_other_pid():
    """No NOTIFY_SOCKET: every call is a no-op. WATCHDOG_PID of another process: no watchdog for us."""
    n = Notifier({})
    assert not n.enabled and not n.ready() and not n.watchdog()
    m = Notifier({"NOTIFY_SOCKET": "/nonexistent", "WATCHDOG_USEC": "1000000", "WATCHDOG_PID": "1"})
    assert m.watchdog_s is None

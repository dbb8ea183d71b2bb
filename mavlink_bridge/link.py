"""pymavlink connections speaking the ``saa`` dialect, and a tlog writer that works on every link type.

pymavlink builds a connection for its global dialect; :func:`open_link` swaps in a ``MAVLink`` object of
the generated ``saa`` dialect (MAVLink 2), so the same connection encodes and decodes SAA_DETECTION.
``setup_logfile()`` is silently ignored on UDP links in pymavlink 2.4.50, so :class:`TlogWriter` writes the
log itself (8-byte big-endian UNIX microseconds, then the raw frame, as MAVProxy's ``.tlog``).
"""

from __future__ import annotations

import struct
import time
from pathlib import Path
from types import ModuleType
from typing import Any

from mavlink_bridge.config import serial_device
from mavlink_bridge.dialect import load_dialect
from mavlink_bridge.errors import LinkError

__all__ = ["open_link", "receive", "TlogWriter", "local_port"]

MAVLINK_V1_HEADER_LEN = 6  # pymavlink's HEADER_LEN_V1; a fresh parser expects this + 2 bytes


def open_link(url: str, system_id: int, component_id: int, dialect: ModuleType | None = None) -> Any:
    """Open a pymavlink connection (udpin:, udpout:, tcp:, tcpin:, /dev/ttyX[:BAUD]) speaking the saa dialect."""
    from pymavlink import mavutil

    mod = dialect or load_dialect()
    serial = serial_device(url)  # /dev/ttyX:BAUD: pymavlink itself would take it for a UDP host and port
    device, kw = (url, {}) if serial is None else (serial[0], {"baud": serial[1]} if serial[1] else {})
    try:
        conn = mavutil.mavlink_connection(
            device, source_system=system_id, source_component=component_id, autoreconnect=True, **kw
        )
    except ImportError as e:  # pyserial is a dependency; a trimmed install may lack it
        raise LinkError(f"{url}: cannot open the MAVLink connection (missing module {e.name})") from None
    except (OSError, ValueError, OverflowError) as e:
        raise LinkError(f"{url}: cannot open the MAVLink connection ({e})") from None
    conn.mav = mod.MAVLink(conn, srcSystem=system_id, srcComponent=component_id)
    conn.mav.robust_parsing = True
    conn.WIRE_PROTOCOL_VERSION = "2.0"
    conn.first_byte = False  # stop pymavlink switching back to its global dialect on the first frame
    return conn


def local_port(conn: Any) -> int:
    """The local port a pymavlink UDP or TCP-listen connection is bound to (useful with port 0)."""
    sock = getattr(conn, "listen", None) or getattr(conn, "port", None)
    try:
        return int(sock.getsockname()[1])
    except (AttributeError, OSError) as e:
        raise LinkError(f"{conn.address}: not a bound socket connection") from e


def receive(conn: Any, max_messages: int = 1000) -> tuple[list[Any], int]:
    """Drain what is waiting on ``conn``: (decoded messages, frames rejected as bad or badly signed).

    Rejected: garbage, truncated or oversized frames, wrong CRCs, unsigned or badly signed frames on a signed
    link, and frames of an unknown message id (their CRC cannot be checked); a run of garbage bytes counts
    once. At most ``max_messages`` reads per call, so a flood cannot hold the caller; what is left waits for
    the next call (and the kernel drops what overflows the socket buffer, so memory stays bounded).

    UDP links are parsed one datagram at a time: a MAVLink frame never spans datagrams, so the incomplete
    frame a truncated or oversized datagram leaves behind is rejected instead of swallowing the datagrams
    after it (pymavlink's own UDP reader keeps one byte stream across datagrams, and its ``recv_msg``
    returns None after such a datagram though more are waiting).
    """
    from pymavlink import mavutil

    if isinstance(conn, mavutil.mavudp):
        return _receive_datagrams(conn, max_messages)
    msgs: list[Any] = []
    bad = 0
    for _ in range(max_messages):
        try:
            m = conn.recv_msg()
        except (OSError, ConnectionError):
            break
        if m is None:  # stream links (TCP, serial) read until a message or nothing is left: drained
            break
        if m.get_msgId() < 0:  # BAD_DATA (-1) or UNKNOWN_<id> (-2)
            bad += 1
            continue
        msgs.append(m)
    return msgs, bad


def _receive_datagrams(conn: Any, max_datagrams: int) -> tuple[list[Any], int]:
    mav = conn.mav
    msgs: list[Any] = []
    bad = 0
    for _ in range(max_datagrams):
        try:
            data = conn.recv()  # one datagram; "" when none is waiting (also keeps udpin's peer list)
        except (OSError, ConnectionError):
            break
        if not data:
            break
        m = mav.parse_char(data)
        while m is not None:
            if m.get_msgId() < 0:
                bad += 1
            else:
                conn.post_message(m)  # pymavlink's per-system bookkeeping, as its recv_msg does
                msgs.append(m)
            m = mav.parse_char(b"")
        if mav.buf_len() > 0:  # the start of a frame whose rest will never come
            bad += 1
            _reset_parser(mav)
    return msgs, bad


def _reset_parser(mav: Any) -> None:
    """Forget a partial frame: the parser state of a freshly made pymavlink ``MAVLink`` object."""
    mav.buf = bytearray()
    mav.buf_index = 0
    mav.expected_length = MAVLINK_V1_HEADER_LEN + 2
    mav.have_prefix_error = False


class TlogWriter:
    """Append MAVLink frames to a ``.tlog``: 8-byte big-endian UNIX microseconds, then the frame bytes."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._f = open(self.path, "ab")  # noqa: SIM115 - kept open for the writer's life, closed in close()
        self.count = 0

    def write(self, msg: Any, unix_s: float | None = None) -> None:
        """Record one decoded message (its original bytes, signature included)."""
        t = time.time() if unix_s is None else unix_s
        self._f.write(struct.pack(">Q", int(t * 1e6)) + bytes(msg.get_msgbuf()))
        self.count += 1

    def flush(self) -> None:
        """Push buffered records to the OS."""
        self._f.flush()

    def close(self) -> None:
        """Flush and close the file."""
        if not self._f.closed:
            self._f.flush()
            self._f.close()

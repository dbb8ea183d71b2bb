"""The durable detection log: append-only JSON lines with a sequence number and a checksum each.

Line format: ``{"seq": N, "t_unix_us": ..., "event": ..., ...}*CRC\\n`` where CRC is the CRC-32 of the
JSON text as 8 hex digits. Records are written and flushed one by one, ``fdatasync``-ed at the configured
interval (and on close), the directory is synced when a file is created or rotated, and files rotate by
size (``detections-000001.jsonl``, ...). A torn or corrupt tail (a crash between write and sync, a
flipped byte) is dropped on read and reported, never fatal. After a restart the log resumes appending
with the next sequence number.

Storage faults (disk full, read-only directory) never stop detections going out over MAVLink: the
record waits in a bounded in-memory queue, the failure is reported through :attr:`DetectionLog.error`,
and the queue drains when writing works again. Records dropped because that queue overflowed are
counted, never silent.
"""

from __future__ import annotations

import contextlib
import json
import os
import time
import zlib
from collections import deque
from dataclasses import dataclass
from pathlib import Path
from typing import Any

__all__ = ["DetectionLog", "ReadResult", "read_log", "encode_line", "decode_line"]

PREFIX = "detections-"
SUFFIX = ".jsonl"


def encode_line(record: dict[str, Any]) -> bytes:
    """One record as a checksummed line."""
    text = json.dumps(record, separators=(",", ":"), sort_keys=True, allow_nan=False)
    return f"{text}*{zlib.crc32(text.encode()):08x}\n".encode()


def decode_line(line: bytes) -> dict[str, Any] | None:
    """The record of a line, or None when the line is torn or corrupt."""
    if not line.endswith(b"\n"):
        return None
    body = line[:-1]
    star = body.rfind(b"*")
    if star < 0 or len(body) - star - 1 != 8:
        return None
    text, crc = body[:star], body[star + 1 :]
    try:
        if int(crc, 16) != zlib.crc32(text):
            return None
        rec = json.loads(text)
    except (ValueError, UnicodeDecodeError):
        return None
    return rec if isinstance(rec, dict) and isinstance(rec.get("seq"), int) else None


@dataclass(frozen=True)
class ReadResult:
    """What reading a log found: the valid records in order and the damage it skipped."""

    records: list[dict[str, Any]]
    corrupt_lines: int
    torn_tail: bool
    files: int


def _files(directory: Path) -> list[Path]:
    return sorted(p for p in directory.glob(f"{PREFIX}*{SUFFIX}") if p.is_file())


def read_log(directory: str | Path) -> ReadResult:
    """Read every file of a log directory, dropping (and counting) torn or corrupt lines."""
    d = Path(directory)
    records, corrupt, torn = [], 0, False
    files = _files(d) if d.is_dir() else []
    for p in files:
        data = p.read_bytes()
        lines = data.split(b"\n")
        for i, raw in enumerate(lines):
            if i == len(lines) - 1:
                if raw:
                    torn = True  # no newline at the end: a write cut short
                break
            rec = decode_line(raw + b"\n")
            if rec is None:
                corrupt += 1
            else:
                records.append(rec)
    return ReadResult(records, corrupt, torn, len(files))


def _sync_dir(path: Path) -> None:
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


class DetectionLog:
    """Append-only, checksummed, size-rotated JSONL log of detections and track events."""

    def __init__(
        self,
        directory: str | Path,
        *,
        fsync_interval_s: float = 1.0,
        max_file_bytes: int = 16 * 1024 * 1024,
        max_pending: int = 100_000,
        clock=time.monotonic,
    ) -> None:
        self.directory = Path(directory)
        self.fsync_interval_s = fsync_interval_s
        self.max_file_bytes = max_file_bytes
        self.max_pending = max_pending
        self._clock = clock
        self._fh = None
        self._path: Path | None = None
        self._size = 0
        self._last_sync = clock()
        self._unsynced = False
        self._pending: deque[tuple[int, bytes]] = deque()
        self.error: str | None = None  # the last storage failure, None while writing works
        self.dropped = 0  # records lost because the pending queue overflowed during a long outage
        self.written = 0
        self.synced_seq = 0  # the highest sequence number known to be on disk (after fdatasync)
        self._last_written_seq = 0
        self.next_seq = self._recover()

    # -- the seam tests replace ------------------------------------------------------------------------

    def sync_file(self, fd: int) -> None:
        """Make the file's data durable (``fdatasync``); tests replace this to simulate a crash."""
        os.fdatasync(fd)

    # -- public ----------------------------------------------------------------------------------------

    def append(self, event: str, **fields: Any) -> int:
        """Log one record; returns its sequence number. Never raises for storage faults."""
        seq = self.next_seq
        self.next_seq += 1
        rec = {"seq": seq, "t_unix_us": int(time.time() * 1e6), "event": event, **fields}
        line = encode_line(rec)
        if len(self._pending) >= self.max_pending:
            self._pending.popleft()
            self.dropped += 1
        self._pending.append((seq, line))
        self._drain()
        if self._clock() - self._last_sync >= self.fsync_interval_s:
            self.sync()
        return seq

    def sync(self) -> None:
        """Flush and fdatasync now (also retries records waiting after a storage fault)."""
        self._drain()
        if self._fh is not None and self._unsynced:
            try:
                self._fh.flush()
                self.sync_file(self._fh.fileno())
                self._unsynced = False
                self.synced_seq = self._last_written_seq
            except OSError as e:
                self._fail(e)
        self._last_sync = self._clock()

    def close(self) -> None:
        """Sync and close the current file."""
        self.sync()
        if self._fh is not None:
            try:
                self._fh.close()
            except OSError as e:
                self._fail(e)
            self._fh = None

    @property
    def pending(self) -> int:
        """Records waiting to be written (non-zero only during a storage fault)."""
        return len(self._pending)

    # -- internals -------------------------------------------------------------------------------------

    def _recover(self) -> int:
        if not self.directory.is_dir():
            return 1
        res = read_log(self.directory)
        last = max((r["seq"] for r in res.records), default=0)
        self.synced_seq = last
        self._last_written_seq = last
        return last + 1

    def _fail(self, e: OSError) -> None:
        self.error = f"{self.directory}: {e.strerror or e}"
        if self._fh is not None:
            with contextlib.suppress(OSError):
                self._fh.close()
            self._fh = None

    def _open_new(self) -> None:
        self.directory.mkdir(parents=True, exist_ok=True)
        files = _files(self.directory)
        n = 1
        if files:
            last = files[-1]
            n = int(last.name[len(PREFIX) : -len(SUFFIX)]) + (1 if last.stat().st_size >= self.max_file_bytes else 0)
            # A file whose tail is torn is not appended to: the new record would follow garbage.
            if n == int(last.name[len(PREFIX) : -len(SUFFIX)]) and last.stat().st_size:
                with open(last, "rb") as f:
                    f.seek(-1, os.SEEK_END)
                    if f.read(1) != b"\n":
                        n += 1
        path = self.directory / f"{PREFIX}{n:06d}{SUFFIX}"
        created = not path.exists()
        self._fh = open(path, "ab")  # noqa: SIM115 - held open for the life of the log
        self._path = path
        self._size = path.stat().st_size
        if created:
            _sync_dir(self.directory)

    def _drain(self) -> None:
        while self._pending:
            rec_seq, line = self._pending[0]
            try:
                if self._fh is None or self._size >= self.max_file_bytes:
                    if self._fh is not None:
                        self._fh.flush()
                        self.sync_file(self._fh.fileno())
                        self._fh.close()
                        self._fh = None
                        self.synced_seq = self._last_written_seq
                    self._open_new()
                self._fh.write(line)
                self._fh.flush()
            except OSError as e:
                self._fail(e)
                return
            self._pending.popleft()
            self._size += len(line)
            self._unsynced = True
            self.written += 1
            self._last_written_seq = rec_seq
            self.error = None

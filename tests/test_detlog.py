"""The detection log: checksummed lines, torn and corrupt tails dropped, crash before sync, resume,
rotation, and storage faults that never lose an acknowledged record."""

from __future__ import annotations

import os
import time

from companion.detlog import DetectionLog, decode_line, encode_line, read_log


def files(d):
    return sorted(p for p in d.iterdir() if p.name.startswith("detections-"))


def test_round_trip_and_checksums(tmp_path):
    """Records read back in order with their fields; a line's checksum covers its JSON text."""
    log = DetectionLog(tmp_path)
    for i in range(5):
        assert log.append("detection", track_id=i, range_m=1000.0 + i) == i + 1
    log.close()
    res = read_log(tmp_path)
    assert [r["seq"] for r in res.records] == [1, 2, 3, 4, 5]
    assert res.records[2]["track_id"] == 2 and res.records[2]["event"] == "detection"
    assert res.corrupt_lines == 0 and not res.torn_tail
    line = encode_line({"seq": 1, "a": 1})
    assert decode_line(line) == {"seq": 1, "a": 1}
    assert decode_line(line.replace(b'"a":1', b'"a":2')) is None


def test_torn_tail_is_dropped_and_reported(tmp_path):
    """A write cut short (no newline) is dropped on read, reported as torn, and the log resumes after
    the last whole record in a new file (never appending after garbage)."""
    log = DetectionLog(tmp_path)
    for i in range(3):
        log.append("detection", i=i)
    log.close()
    (f,) = files(tmp_path)
    data = f.read_bytes()
    f.write_bytes(data + encode_line({"seq": 4, "i": 3})[:20])
    res = read_log(tmp_path)
    assert [r["seq"] for r in res.records] == [1, 2, 3] and res.torn_tail
    log2 = DetectionLog(tmp_path)
    assert log2.append("detection", i=4) == 4
    log2.close()
    assert len(files(tmp_path)) == 2
    assert [r["seq"] for r in read_log(tmp_path).records] == [1, 2, 3, 4]


def test_flipped_byte_drops_only_that_line(tmp_path):
    """A flipped byte in the middle corrupts one record, which is skipped and counted; the rest reads."""
    log = DetectionLog(tmp_path)
    for i in range(5):
        log.append("detection", i=i)
    log.close()
    (f,) = files(tmp_path)
    data = bytearray(f.read_bytes())
    second = data.index(b"\n") + 5
    data[second] ^= 0x01
    f.write_bytes(bytes(data))
    res = read_log(tmp_path)
    assert [r["seq"] for r in res.records] == [1, 3, 4, 5] and res.corrupt_lines == 1


def test_crash_before_sync_loses_only_unsynced_records(tmp_path):
    """Everything up to the last fdatasync survives a crash; synced_seq says how far that is. Here the
    sync seam records what was durable and the file is truncated to it, as a power cut would."""
    durable = {}

    class Log(DetectionLog):
        def sync_file(self, fd):
            super().sync_file(fd)
            durable["size"] = os.fstat(fd).st_size

    t = [0.0]
    log = Log(tmp_path, fsync_interval_s=10.0, clock=lambda: t[0])
    log.append("detection", i=1)
    log.sync()
    acknowledged = log.synced_seq
    log.append("detection", i=2)  # written, not yet synced
    (f,) = files(tmp_path)
    with open(f, "r+b") as fh:
        fh.truncate(durable["size"])
    res = read_log(tmp_path)
    assert acknowledged == 1 and [r["seq"] for r in res.records] == [1]


def test_fsync_interval_policy(tmp_path):
    """fdatasync runs at most once per interval (per-event flush, periodic sync), and on close."""
    calls = []
    t = [0.0]

    class Log(DetectionLog):
        def sync_file(self, fd):
            calls.append(t[0])

    log = Log(tmp_path, fsync_interval_s=1.0, clock=lambda: t[0])
    for k in range(10):
        t[0] = k * 0.25
        log.append("detection", k=k)
    log.close()
    assert calls == [1.0, 2.0, 2.25]  # at 1.0 and 2.0 s by interval, then on close
    assert log.synced_seq == 10


def test_rotation_by_size_keeps_every_record(tmp_path):
    """Files rotate at the size limit; reading all files gives every record once, in order."""
    log = DetectionLog(tmp_path, max_file_bytes=300)
    for i in range(40):
        log.append("detection", i=i, pad="x" * 20)
    log.close()
    assert len(files(tmp_path)) > 3
    assert [r["seq"] for r in read_log(tmp_path).records] == list(range(1, 41))


def test_resume_continues_the_sequence(tmp_path):
    """After a restart the sequence continues from the last record on disk."""
    a = DetectionLog(tmp_path)
    a.append("x")
    a.append("x")
    a.close()
    b = DetectionLog(tmp_path)
    assert b.append("x") == 3
    b.close()


def test_storage_failure_keeps_records_pending_and_drains(tmp_path):
    """A failing write (disk full) never raises: the record waits in memory, the error is reported, and
    the queue drains in order when writing works again — no acknowledged detection is lost."""
    fail = {"on": False}

    class Log(DetectionLog):
        def _open_new(self):
            if fail["on"]:
                raise OSError(28, "No space left on device")
            super()._open_new()

    log = Log(tmp_path / "log", max_file_bytes=10)  # rotate every record, so every write opens a file
    log.append("detection", i=1)
    fail["on"] = True
    log.append("detection", i=2)
    log.append("detection", i=3)
    assert log.pending == 2 and "No space left" in log.error
    fail["on"] = False
    log.append("detection", i=4)
    log.close()
    assert log.pending == 0 and log.error is None
    assert [r["seq"] for r in read_log(tmp_path / "log").records] == [1, 2, 3, 4]


CHILD = r"""
import sys, time
from companion.detlog import DetectionLog
log = DetectionLog(sys.argv[1], fsync_interval_s=float(sys.argv[2]))
while True:
    seq = log.append("detection", track_id=7, pad="x" * 50)
    if log.synced_seq >= seq:  # acknowledged: durable on disk
        print(seq, flush=True)
"""


def test_kill_minus_9_never_loses_an_acknowledged_record(tmp_path):
    """kill -9 at 20 random moments (appending continues across restarts): the log always parses, a torn
    tail at most is dropped, sequence numbers stay contiguous, and every record the writer had seen
    fdatasync-ed is there."""
    import random
    import subprocess
    import sys

    rng = random.Random(1)
    d = tmp_path / "log"
    acked: list[int] = []
    for _ in range(20):
        p = subprocess.Popen([sys.executable, "-c", CHILD, str(d), "0"], stdout=subprocess.PIPE, text=True)
        time.sleep(0.25 + rng.random() * 0.25)
        p.kill()
        out, _ = p.communicate(timeout=10)
        acked += [int(x) for x in out.split()]
        res = read_log(d)
        seqs = [r["seq"] for r in res.records]
        assert res.corrupt_lines == 0
        assert seqs == list(range(1, len(seqs) + 1))
        assert set(acked) <= set(seqs)
    assert len(acked) > 100

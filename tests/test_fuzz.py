"""Incoming MAVLink garbage: bounded coverage-guided fuzzing (atheris) plus the classic bad inputs."""

from __future__ import annotations

import os
import random
import subprocess
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))


def test_classic_bad_inputs_are_rejected_and_counted():
    """Random bytes, a truncated frame, a flipped CRC and an oversized length are counted as rejected
    (or ignored) and never raise; a valid frame after the garbage still decodes."""
    from fuzz_mavlink import BytesLink, D

    from mavlink_bridge.link import receive

    good = D.MAVLink_heartbeat_message(1, 3, 0, 0, 0, 3).pack(BytesLink(b"", False).mav)
    bad_crc = bytearray(good)
    bad_crc[-1] ^= 0xFF
    oversized = bytes([0xFD, 255]) + bytes(300)
    rng = random.Random(0)
    garbage = bytes(rng.randrange(256) for _ in range(4096))
    data = garbage + good[:-3] + bytes(bad_crc) + oversized + good
    msgs, bad = receive(BytesLink(data, False), max_messages=100_000)
    assert bad > 0
    assert msgs and msgs[-1].get_type() == "HEARTBEAT"


def test_unsigned_frames_are_rejected_on_a_signed_link():
    """With signing on, an unsigned heartbeat is not delivered."""
    from fuzz_mavlink import BytesLink, D

    from mavlink_bridge.link import receive

    unsigned = D.MAVLink_heartbeat_message(1, 3, 0, 0, 0, 3).pack(BytesLink(b"", False).mav)
    msgs, _ = receive(BytesLink(unsigned * 3, True))
    assert not [m for m in msgs if m.get_type() == "HEARTBEAT"]


@pytest.mark.timeout(120)
def test_bounded_fuzz_run_finds_no_crash(tmp_path):
    """atheris drives `receive` with mutated frames for a bounded time; any exception is a failure."""
    pytest.importorskip("atheris")
    seconds = os.environ.get("SAA_FUZZ_SECONDS", "15")
    # libFuzzer's RSS limit reads the process's peak RSS, which Linux carries across exec from the process it
    # was forked from: here the test suite's, 2 GB and more late in a run, which the default 2048 MB limit
    # took for the fuzzer's own ("out-of-memory" before its first input). A single allocation over 256 MB
    # is what a parser fault would make: that is the limit.
    r = subprocess.run(
        [sys.executable, str(HERE / "fuzz_mavlink.py"), f"-max_total_time={seconds}", "-print_final_stats=1",
         f"-artifact_prefix={tmp_path}/", "-rss_limit_mb=0", "-malloc_limit_mb=256"],
        capture_output=True, text=True, timeout=100, cwd=tmp_path,
    )  # fmt: skip
    assert r.returncode == 0, r.stderr[-3000:]
    assert "stat::number_of_executed_units" in r.stderr

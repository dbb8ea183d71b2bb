"""What this process uses, from /proc (Linux): memory, threads, open files, and the host's CPU steal.

The service puts the first three into its health report, so a leak in a long-running service shows in
``companion status`` and the journal; ``companion soak`` samples all of them.
"""

from __future__ import annotations

import os
import resource
from pathlib import Path

from detector.hoststat import cpu_times, steal_share  # the host's share, for the soak beside the bench

__all__ = ["rss_mb", "os_threads", "open_files", "cpu_times", "steal_share"]


def rss_mb() -> float:
    """Resident memory of this process now (MB), from /proc; falls back to the peak on other systems."""
    try:
        lines = Path("/proc/self/status").read_text().splitlines()
    except OSError:
        lines = []
    for line in lines:
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def open_files() -> int | None:
    """File descriptors this process holds (None where /proc is missing)."""
    try:
        return len(os.listdir("/proc/self/fd"))
    except OSError:
        return None


def os_threads() -> int | None:
    """Threads of this process, native ones included (MAVSDK's, OpenVINO's); None where /proc is missing."""
    try:
        return len(os.listdir("/proc/self/task"))
    except OSError:
        return None

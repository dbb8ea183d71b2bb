"""What this process uses, from /proc (Linux): memory, threads, open files, and the host's CPU steal.

The service puts the first three into its health report, so a leak in a long-running service shows in
``companion status`` and the journal; ``companion soak`` samples all of them.
"""

from __future__ import annotations

import os
import resource
from pathlib import Path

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


def cpu_times() -> tuple[int, int] | None:
    """(steal, total) jiffies of all CPUs since boot, from /proc/stat; None where it is missing. Steal is
    the time a virtual machine's CPUs waited for the host: a rate that falls while it rises is the host's."""
    try:
        fields = [int(v) for v in Path("/proc/stat").read_text().split("\n", 1)[0].split()[1:]]
    except (OSError, ValueError):
        return None
    return (fields[7] if len(fields) > 7 else 0), sum(fields[:8])


def steal_share(before: tuple[int, int] | None, after: tuple[int, int] | None) -> float | None:
    """The share of CPU time stolen by the host between two :func:`cpu_times` readings (0-1)."""
    if before is None or after is None or after[1] <= before[1]:
        return None
    return (after[0] - before[0]) / (after[1] - before[1])
